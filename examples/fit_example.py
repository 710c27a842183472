"""Measurement -> fit -> plot -> comparison with the Monte Carlo, on examples/mc_hat_curves.csv.

The "measurement" is this project's own Monte Carlo of a twistable worm-like chain
(L = 750 nm, b = 3 nm, d = 4 nm, Kb = 205, Kt = 431 pN nm^2, T = 300 K; see the file's
header), so the moduli a fit returns can be compared with the ones the simulation used.

    python examples/fit_example.py [--out DIR]

Writes DIR/fit_example.png (default: the current directory) and prints the fit report,
its warnings and the comparison.  Runs in a few seconds; kept runnable by
tests/test_examples.py.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from plectoneme.data import load_hat_data
from plectoneme.fitting import fit_hat_curves, plot_fit

HERE = Path(__file__).resolve().parent
DATA = HERE / "mc_hat_curves.csv"
#: the moduli the Monte Carlo was run with (pN nm^2)
MC_MODULI = {"bend_modulus": 205.0, "twist_modulus": 431.0}


def main(argv: list[str] | None = None) -> dict[str, dict[str, float]]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--out", type=Path, default=Path("."), help="directory for the PNG")
    args = ap.parse_args(argv)

    # 1. the measurement: force_pN, turns, extension_nm (+ errors, torque) per row
    data = load_hat_data(DATA)
    print(f"{data.n_points} points at forces {', '.join(f'{F:g}' for F in data.forces)} pN "
          f"from {DATA.name}")

    # 2. the fit: marko2007 (named; the default is domains since 2026-12-25), bend and
    #    twist moduli free, extension and torque with the simulation's own standard
    #    errors; profile-likelihood intervals
    result = fit_hat_curves(data, "marko2007", free="bend_modulus,twist_modulus",
                            use_torque=True, ci=True)
    print(result.report())

    # 3. the plot: data with error bars and the fitted curves, one panel per force
    args.out.mkdir(parents=True, exist_ok=True)
    png = plot_fit(data, result, args.out / "fit_example.png")
    print(f"plot: wrote {png}")

    # 4. the comparison with the Monte Carlo's inputs
    print("\nparameter       fit                      Monte Carlo input")
    out: dict[str, dict[str, float]] = {}
    for name, true in MC_MODULI.items():
        v, s = result.values[name], result.stderr[name]
        print(f"{name:15s} {v:8.1f} +/- {s:5.1f} pN nm^2   {true:6.1f} pN nm^2 "
              f"({(v - true) / true * 100:+.0f} %)")
        out[name] = {"fit": v, "stderr": s, "mc": true}
    if result.warnings:
        print("\nThe fit says why to be careful:")
        for w in result.warnings:
            print(f"  - {w}")
    return out


if __name__ == "__main__":
    main()
