"""Is the Odijk confinement of the superhelix different for the simulated (discrete) chain?

    PYTHONPATH=src python scripts/discrete_confinement.py [--json FILE]

The domains model's superhelix pays c kT / (A^(1/3) (2r - d)^(2/3)) per length for
confining each strand to the gap 2r - d (docs/models.md, "Superhelix"), the continuum
law of a worm-like chain between hard walls (Burkhardt, J. Phys. A 30, L167 (1997):
1.1036 kT / (A^(1/3) h^(2/3)) per length and per confined direction).  The simulation's
chain has segments of b = 3 nm, and the deflection length lambda_d = (A h^2)^(1/3) is
about b at 2 pN (h = 1.1 nm: 3.9 nm), 2.8 b at 0.4 pN (h = 3.45 nm).  If the discrete
chain's confinement differed from the continuum's by a factor that depends on
lambda_d / b, the constant c calibrated at 2 pN would carry it wrongly to low force
(docs/domains-history.md, finding 24).

The discrete chain: vertices x_i (one transverse direction) b apart, bending energy
(A kT / 2b) theta_i^2 with theta_i = (x_{i+1} - 2 x_i + x_{i-1}) / b (the small-angle
form of the simulator's joints), every vertex in [-h/2, h/2] (a straight segment between
two vertices inside a slit is inside).  Its free energy per length relative to the free
chain is -(kT / b) ln Lambda, Lambda the largest eigenvalue of the transfer matrix in
(x_{i-1}, x_i), normalised by the free chain's Gaussian integral; on n-point grids across
the slit, whose error falls as 1/n (the hard walls), extrapolated from n and 1.3 n
(Richardson, first order).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigs

from plectoneme.units import KB_PN_NM_PER_K

#: Burkhardt's constant of a worm-like chain between two hard walls (per direction)
BURKHARDT_SLIT = 1.1036
KT = KB_PN_NM_PER_K * 300.0  # pN nm, the simulation's temperature (docs/simulation.md)
KB = 205.0  # pN nm^2, the simulation's bending modulus


def continuum(h: float, A: float) -> float:
    """Burkhardt's confinement free energy per length (kT per nm) in a slit of width h."""
    return BURKHARDT_SLIT / (A ** (1.0 / 3.0) * h ** (2.0 / 3.0))


def discrete_on_grid(h: float, b: float, A: float, n: int, tol: float = 1e-12,
                     max_iter: int = 5000) -> float:
    """The discrete chain's confinement free energy per length (kT per nm) on an n-point
    grid across the slit (the largest eigenvalue of the (x_{i-1}, x_i) transfer matrix)."""
    if not (h > 0 and b > 0 and A > 0 and n >= 10):
        raise ValueError(f"need h, b, A > 0 and n >= 10, got h={h}, b={b}, A={A}, n={n}")
    x = np.linspace(-h / 2.0, h / 2.0, n)
    dx = x[1] - x[0]
    k = A / (2.0 * b ** 3)
    if dx * np.sqrt(2.0 * k) > 0.5:
        raise ValueError(f"grid too coarse: dx = {dx:.3g} nm against the joint's "
                         f"width {1 / np.sqrt(2 * k):.3g} nm; raise n")
    a, i, j = x[:, None, None], x[None, :, None], x[None, None, :]
    K = np.exp(-k * (j - 2.0 * i + a) ** 2) * dx / np.sqrt(np.pi / k)

    def step(v: np.ndarray) -> np.ndarray:
        return np.einsum("aij,ai->ij", K, v.reshape(n, n)).ravel()

    # the Perron eigenvalue by ARPACK (a power iteration normalised by the largest entry
    # stalls at 1 for stiff chains: the central straight states lose no weight until the
    # walls' effect has crossed the slit)
    op = LinearOperator((n * n, n * n), matvec=step, dtype=float)
    try:
        vals = eigs(op, k=1, which="LM", tol=tol, maxiter=max_iter, v0=np.ones(n * n),
                    return_eigenvectors=False)
    except ArpackNoConvergence as exc:
        raise RuntimeError(f"eigenvalue did not converge (h={h}, b={b}, n={n})") from exc
    lam = float(np.real(vals[0]))
    return -np.log(lam) / b


def discrete(h: float, b: float, A: float, n: int = 100) -> float:
    """The n -> infinity value, from n and 1.3 n points (error ~ 1/n)."""
    n2 = round(1.3 * n)
    f1, f2 = discrete_on_grid(h, b, A, n), discrete_on_grid(h, b, A, n2)
    return (n2 * f2 - n * f1) / (n2 - n)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--json", help="write the table as JSON here")
    args = ap.parse_args(argv)
    A = KB / KT
    rows = []
    print("| b (nm) | gap h (nm) | lambda_d / b | discrete (kT/nm) | continuum (kT/nm) | ratio |")
    print("|---|---|---|---|---|---|")
    for b in (3.0, 1.5):
        for h in (1.1, 2.0, 3.45, 5.0):
            fd, fc = discrete(h, b, A), continuum(h, A)
            ld = (A * h * h) ** (1.0 / 3.0)
            rows.append({"b_nm": b, "gap_nm": h, "deflection_over_b": ld / b,
                         "discrete_kT_per_nm": fd, "continuum_kT_per_nm": fc,
                         "ratio": fd / fc})
            print(f"| {b:g} | {h:g} | {ld / b:.2f} | {fd:.4f} | {fc:.4f} | {fd / fc:.4f} |")
    if args.json:
        Path(args.json).write_text(json.dumps({"A_nm": A, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
