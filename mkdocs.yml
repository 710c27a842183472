site_name: plectoneme
site_description: Mechanics of twisted, stretched, fluctuating DNA (Purohit 2008 and beyond)
strict: true
docs_dir: docs
site_dir: site
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Getting started: index.md
  - User guide:
      - The command line: command-line.md
      - plectoneme curve: guide/curve.md
      - plectoneme fit: guide/fit.md
      - plectoneme simulate: guide/simulate.md
      - plectoneme buckled: guide/buckled.md
      - plectoneme plectoneme: guide/plectoneme.md
      - plectoneme shape: guide/shape.md
      - plectoneme figure: guide/figure.md
      - plectoneme figures: guide/figures.md
      - Data format: data-format.md
      - Models: models.md
      - "domains: history and findings": domains-history.md
      - Which model to trust: accuracy.md
  - Notes on the paper: paper-notes.md
  - Simulation:
      - The Monte Carlo: simulation.md
      - Reference data: data/README.md
  - API reference:
      - Errors, units, parameters: api/foundations.md
      - Rods (Sections 1-2): api/rods.md
      - Plectonemes (Section 3): api/plectonemes.md
      - Hat curves (Section 4): api/thermal.md
      - Models: api/models.md
      - Data and fitting: api/fitting.md
      - Monte Carlo: api/simulation.md
      - Figures and outputs: api/faces.md
      - Command line: api/cli.md
markdown_extensions:
  - tables
  - admonition
  - pymdownx.superfences
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
