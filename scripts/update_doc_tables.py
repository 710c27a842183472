"""Regenerate the validation and reference tables of the docs from the data.

    python scripts/update_doc_tables.py [RUNS_DIR]      (default /work/runs)

Runs scripts/validation_table.py on docs/data (with --sensitivity, and --grid simulation)
and writes its tables into docs/models.md (both) and docs/accuracy.md; runs
docs/data/collect.py on RUNS_DIR (copying the sweeps' tables into docs/data) and writes the
reference table, the per-condition notes and the chi^2 table of docs/simulation.md 4.8; and
writes the README's side-by-side table from docs/figures/validation_table.json (made by
``plectoneme figure validation``: run that first).  Each block is replaced between its
table header and the next blank line; the prose around the tables is not touched.
"""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

RUNS = sys.argv[1] if len(sys.argv) > 1 else "/work/runs"
env = {**os.environ, "PYTHONPATH": "src"}


def run(*a):
    return subprocess.run(
        [sys.executable, "scripts/validation_table.py", "docs/data", *a],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    ).stdout


fine = run("--sensitivity")
grid = run("--grid", "simulation")
# split fine: main table + misses ; sensitivity
i = fine.index("Sensitivity of domains")
fine_main = fine[:i].rstrip() + "\n"
sens = fine[i:].rstrip() + "\n"
grid_main = grid.rstrip() + "\n"


def replace_block(s, start_pat, end_pat, new, occurrence=0):
    pos = -1
    for _ in range(occurrence + 1):
        pos = s.index(start_pat, pos + 1)
    end = s.index(end_pat, pos)
    end = s.index("\n", end) + 1
    return s[:pos] + new + s[end:]


p = "docs/models.md"
s = Path(p).read_text()
s = replace_block(
    s,
    "| condition | quantity | simulation | domains |",
    "Misses of domains outside the calibration condition:",
    fine_main,
    0,
)
s = (
    replace_block(
        s,
        "Sensitivity of domains to the detector's minimum contour (45 / 54 / 60 nm):",
        "\n\n",
        sens.rstrip() + "\n",
        0,
    )
    if False
    else s
)
# sensitivity block: from its title to the blank line after its table
a = s.index("Sensitivity of domains to the detector's minimum contour (45 / 54 / 60 nm):")
b = s.index("\n\n", s.index("|---|", a))
s = s[:a] + sens.rstrip() + s[b:]
s = replace_block(
    s,
    "| condition | quantity | simulation | domains |",
    "Misses of domains outside the calibration condition:",
    grid_main,
    1,
)
Path(p).write_text(s)
p = "docs/accuracy.md"
s = Path(p).read_text()
s = replace_block(
    s,
    "| condition | quantity | simulation | domains |",
    "Misses of domains outside the calibration condition:",
    fine_main,
    0,
)
Path(p).write_text(s)
print(fine_main[-900:])
print(sens)
print(grid_main[-1200:])
# simulation.md 4.8 from collect.py; --base docs/data: conditions and ladders whose raw
# sweep directories are not in RUNS (a new machine keeps docs/data only) come from the
# tables, so a new ladder in RUNS merges onto them (re-collecting from the tables alone
# reproduces them byte for byte)
out = subprocess.run(
    [sys.executable, "docs/data/collect.py", RUNS, "--base", "docs/data"],
    capture_output=True,
    text=True,
    env=env,
    check=True,
).stdout
lines = out.splitlines()
cond = [l for l in lines if re.match(r"^F[\d.]+_L\d+: ", l)]


def table_from(lines, header):
    """The Markdown table of ``lines`` that starts with the line beginning ``header``."""
    start = next(i for i, line in enumerate(lines) if line.startswith(header))
    out = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        out.append(line)
    return out


tab1 = table_from(lines, "| condition | ext0")
tab2 = table_from(lines, "| condition | points")
p = "docs/simulation.md"
s = Path(p).read_text()
a = s.index("| condition | ext0 (nm) | buckling (turns) |")
b = s.index("\n\n", a)
s = s[:a] + "\n".join(tab1) + s[b:]
a = s.index("Per condition (which ladders, errors above 3 nm, flags):\n\n") + len(
    "Per condition (which ladders, errors above 3 nm, flags):\n\n"
)
b = s.index("\n\n", a)
s = s[:a] + "\n".join("* " + c for c in cond) + s[b:]
a = s.index("| condition | points | n |")
b = s.index("\n\n", a)
s = s[:a] + "\n".join(tab2) + s[b:]
Path(p).write_text(s)
print("\n".join(tab1))


# README: the side-by-side table (all conditions; buckling, jump, slope, plateau)
subprocess.run([sys.executable, "scripts/validation_table.py", "docs/data", "--json",
                "docs/figures/validation_table.json"], capture_output=True, text=True, env=env,
               check=True)
with open("docs/figures/validation_table.json") as fh:
    d = json.load(fh)
names = {"buckling_turns": "buckling (turns)", "jump_nm": "jump (nm)",
         "post_buckling_slope_nm_per_turn": "slope (nm/turn)",
         "plateau_torque_pNnm": "plateau torque (pN nm)"}
models = ["domains", "marko2007", "purohit2008 free energy", "purohit2008 constant torque"]
rows = [("| F (pN), L (nm) | quantity | Monte Carlo | domains | marko2007 | "
         "purohit2008 free energy | purohit2008 constant torque |"),
        "|---|---|---|---|---|---|---|"]


def fmt(q, v):
    if v is None:  # not determined (NaN in the JSON): e.g. no buckling on the turns range
        return "-"
    return f"{v:.2f}" if q in ("buckling_turns", "plateau_torque_pNnm") else f"{v:.1f}"


for c in sorted(d, key=lambda c: (c["length_nm"], c["force_pN"])):
    for q, lab in names.items():
        qq = c["quantities"][q]
        sim, err = qq["simulation"]
        cells = [(f"**{fmt(q, qq[m][0])}**" if qq[m][1] else fmt(q, qq[m][0])) for m in models]
        rows.append(f"| {c['force_pN']:g}, {c['length_nm']:g} | {lab} | {fmt(q, sim)} +- "
                    f"{fmt(q, err)} | " + " | ".join(cells) + " |")
p = "README.md"
with open(p) as fh:
    s = fh.read()
a = s.index("| F (pN), L (nm) | quantity | Monte Carlo | domains |")
b = s.index("\n\n", a)
s = s[:a] + "\n".join(rows) + s[b:]
with open(p, "w") as fh:
    fh.write(s)
print("\n".join(rows))
