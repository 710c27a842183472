"""The curl's Gaussian weight on the simulated chain: the Coyne loop as a saddle of the
discrete chain at fixed force and torque, and its fluctuation determinant.

    PYTHONPATH=src python scripts/curl_weight.py [--force F ...] [--m M ...] [--json OUT]

The chain, its energy at fixed torque and the instanton form of the weight are described in
`plectoneme.loop_weight`, which does the computation (the domains model's end_loop
'instanton', eq. D7, uses it); this is its command line (finding 16,
docs/domains-history.md).
"""

from __future__ import annotations

import argparse
import json
import sys

from plectoneme.loop_weight import Chain, coyne_guess, curl, frames, omega  # noqa: F401


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--force", type=float, nargs="+", default=[0.5, 1.0, 2.0, 4.0])
    ap.add_argument("--m", type=float, nargs="+", default=[0.45])
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    rows = []
    for F in a.force:
        for m in a.m:
            r = curl(F, m)
            rows.append(r)
            print(f"F {F:g} pN, m {m:g}: a {r['a']:.1f}, b/lambda {r['b_over_lambda']:.2f}, "
                  f"dE {r['dE_kT']:.3f} kT (continuum {r['eps0_continuum_kT']:.3f}), Wr "
                  f"{r['writhe']:.3f} ({r['writhe_continuum']:.3f}), negative modes "
                  f"{r['negative_modes']}, zero-mode eigs {r['zero_mode_eigs']}, ln det ratio "
                  f"{r['ln_det_ratio']:.3f}, ln J {r['ln_jacobians']:.3f}, ln weight/bond "
                  f"{r['ln_weight_per_bond']:.3f}", flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
