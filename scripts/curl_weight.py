"""The curl's Gaussian weight on the simulated chain: the Coyne loop as a saddle of the
discrete chain at fixed force and torque, and its fluctuation determinant.

    PYTHONPATH=src python scripts/curl_weight.py [--force F ...] [--m M ...] [--json OUT]

The chain is the simulator's (bonds of b = 3 nm, joint stiffness kappa matched to the
persistence length Kb/kT, docs/simulation.md 2a; tangents clamped along z at both ends of
a window of W lambda), its energy at fixed torque tau with the twist integrated out

    E = kT kappa sum_i (1 - t_i . t_{i+1}) - F b sum_i t_z,i - tau sum_i Omega(z, t_i, t_{i+1})

(Omega the Fuller solid angle of each bond pair, 2 pi Wr = sum Omega; exact for the loop,
whose tangents never reach -z).  The continuum Coyne loop (Purohit eqs. 8, 25: t_z = 1 -
2 (1 - m^2) sech^2(sqrt(1 - m^2) s / lambda), phi' = tau / (Kb (1 + t_z))) is refined to
the discrete stationary point by Newton's method, and the Hessian in each tangent's plane
gives, in the instanton form,

    Z_curl / Z_straight = exp(-dE/kT) sqrt(det H0 / |det' H|) (2 pi kT)^(-1)
                          x (2 pi |d t / d alpha|) x (N_pos |d t / d j|)

per position of the loop (N_pos = 1 here: a weight per bond), the two zero modes (rotation
about z, translation along the chain) by their collective coordinates, the one negative
mode (the loop's growth into a plectoneme, a saddle at fixed torque) by its modulus.
The computation is `plectoneme.loop_weight` (the domains model's end_loop 'instanton',
eq. D7, uses it); this is its command line (finding 16, docs/domains-history.md).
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
