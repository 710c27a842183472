"""The simulated chain's hard core in a superhelix: its chords sag toward the partner strand.

    PYTHONPATH=src python scripts/chord_hard_core.py [--segment B_NM] [--json FILE] [--writhe]

The simulator's strands are polygons of b-long segments (b = 3 nm) and its excluded volume
is a segment-segment distance >= d (``simulation.kernels._seg_seg_dist2``).  The model's
superhelix (``domains.superhelix``) is two continuous interwound helices of radius r and
pitch angle alpha, whose closest approach is 2 r (at the same height, on opposite sides of
the axis), so its hard core is 2 r >= d and its Odijk gap 2 r - d.  Put the vertices of two
polygons on those helices: each chord's midpoint lies at r cos(phi / 2) from the axis,
phi = b cos(alpha) / r the azimuth a chord spans (to O(b^2 / r^2)), i.e. it sags toward
the axis, which is toward the partner strand, by

    s = r (1 - cos(phi / 2)) ~ b^2 cos^2(alpha) / (8 r).                                  (H1)

The two polygons come closest where both sag: at a registry Delta (the fraction of a
segment by which strand 2's vertices are shifted against strand 1's, at the same height)
the smallest distance is 2 r - delta(Delta) with, in the parabolic approximation of the sag
(4 s u (1 - u) at the fraction u of a chord) and the two sags' maximum at
u = (1 - Delta) / 2,

    delta(Delta) = 2 s (1 - Delta^2),  Delta in [0, 1/2]   (2 s facing, 1.5 s staggered).   (H2)

(H2) takes the strands as parallel at their closest approach; they cross at an angle
2 (90 deg - alpha), so the closest points are not at one height and the staggered value
is 1.58-1.64 s, not 1.5 s, even as b -> 0.  This script computes delta exactly, with the
simulator's own segment distance, on polygons inscribed in the model's superhelix at the
plateau torques of 0.4-5 pN, and its average over a uniform registry (the registry costs ~0.01 kT per correlation length of the
superhelix, so it is not held: the strands slide), which gives the effective hard core
2 r - gamma b^2 cos^2(alpha) / r of ``scripts/domains_experiments.py chord GAMMA``:

    gamma = <delta> r / (b^2 cos^2 alpha) = <delta> / (8 s):                          (H3)

(1/4) (1 - 1/12) = 0.229 in the approximation (H2); exactly, 0.232-0.235 at b = 3 nm over
0.4-5 pN (0.234 as b -> 0 at 2 pN's alpha).

``--writhe`` adds, at each superhelix, the writhe per length of the two polygons over the
continuum's sin(2 alpha) / (4 pi r) (the Gauss double sum of the simulator's own
segment-pair solid angle, ``simulation.kernels._omega_seg``, over an infinite periodic
plectoneme: the segments of one period of strand 1 against all the others within +-14
periods), and the law the model uses for it (domains.polygon_writhe_factor, eq. P3),
1 + (b kappa)^2 / 6 with kappa = cos^2(alpha) / r.

docs/domains-history.md, finding 26.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from plectoneme.models import domains as D
from plectoneme.simulation.kernels import _omega_seg, _seg_seg_dist2
from plectoneme.units import KB_PN_NM_PER_K

#: the model's superhelix at the simulation's parameters (Kb 205 pN nm^2, 300 K, d 4 nm)
KB, T, DIAMETER = 205.0, 300.0, 4.0
#: plateau torques of the reference (pN nm; docs/data/*_summary.csv, 750 nm) at 0.4-5 pN
PLATEAU = {0.4: 7.16, 0.5: 8.0, 1.0: 12.0, 2.0: 18.3, 3.0: 24.2, 4.0: 29.7, 5.0: 35.0}


def chord_angle(r: float, alpha: float, b: float) -> float:
    """The helix angle theta spanned by a chord of length b between two vertices on the
    helix (r cos theta, r sin theta, r theta tan alpha)."""
    ta = math.tan(alpha)
    return brentq(lambda x: 2 * r * r * (1 - math.cos(x)) + (r * x * ta) ** 2 - b * b,
                  1e-9, 2 * math.pi)


def polygon_gap(r: float, alpha: float, b: float, registry: float, turns: int = 3) -> float:
    """2 r minus the smallest segment-segment distance between the two interwound polygons
    (strand 2 at azimuth + pi, its vertices shifted by ``registry`` of a chord's angle)."""
    dth = chord_angle(r, alpha, b)
    ta = math.tan(alpha)
    n = math.ceil(turns * 2 * math.pi / dth)

    def strand(phase: float, shift: float) -> np.ndarray:
        th = (np.arange(-n, n + 1) + shift) * dth
        return np.stack([r * np.cos(th + phase), r * np.sin(th + phase), r * th * ta], axis=1)

    p, q = strand(0.0, 0.0), strand(math.pi, registry)
    mid = n  # compare the middle of strand 1 with all of strand 2 (the ends do not matter)
    best = math.inf
    for k in range(mid - 3, mid + 3):
        for j in range(q.shape[0] - 1):
            best = min(best, _seg_seg_dist2(p[k], p[k + 1], q[j], q[j + 1]))
    return 2 * r - math.sqrt(best)


def sag(r: float, alpha: float, b: float) -> float:
    """Eq. (H1), exact: the chord midpoint's sag r (1 - cos(theta / 2))."""
    return r * (1 - math.cos(chord_angle(r, alpha, b) / 2))


def registry_average(r: float, alpha: float, b: float, points: int = 11) -> tuple[float, list]:
    """<delta> over a uniform registry in [0, 1/2] (trapezoid; symmetric about 1/2), and
    the (registry, delta) pairs."""
    reg = np.linspace(0.0, 0.5, points)
    dl = [polygon_gap(r, alpha, b, float(x)) for x in reg]
    return float(np.trapezoid(dl, reg) / 0.5), list(zip(reg.tolist(), dl))


def polygon_writhe_ratio(r: float, alpha: float, b: float, periods: int = 14) -> float:
    """Writhe per length of two interwound b-polygons (vertices on the helices of radius r,
    pitch angle alpha; strand 2 at azimuth + pi, run downward) over the continuum's
    sin(2 alpha) / (4 pi r): the writhe of each segment of one period of strand 1 is half
    its Gauss sum against every other segment (Omega / 2 pi per pair), per b."""
    ta = math.tan(alpha)
    dth = chord_angle(r, alpha, b)
    n = int(periods * 2 * math.pi / dth)
    th = np.arange(-n, n + 1) * dth
    s1 = np.stack([r * np.cos(th), r * np.sin(th), r * th * ta], axis=1)
    s2 = np.stack([r * np.cos(th + math.pi), r * np.sin(th + math.pi), r * th * ta],
                  axis=1)[::-1]
    segs = [(s1[i], s1[i + 1]) for i in range(len(s1) - 1)]
    segs += [(s2[i], s2[i + 1]) for i in range(len(s2) - 1)]
    n1 = len(s1) - 1
    m = int(2 * math.pi / dth)
    ks = range(n1 // 2 - m // 2, n1 // 2 - m // 2 + m)
    total = 0.0
    for k in ks:
        p1, p2 = segs[k]
        for j, (p3, p4) in enumerate(segs):
            if j < n1 and abs(j - k) <= 1:
                continue  # itself and its neighbours (coplanar: no writhe)
            total += _omega_seg(p1, p2, p3, p4)
    per_length = 0.5 * total / (2 * math.pi) / len(ks) / b
    return abs(per_length) / (math.sin(2 * alpha) / (4 * math.pi * r))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--segment", type=float, default=3.0, help="segment length b, nm")
    ap.add_argument("--json", help="write the table here")
    ap.add_argument("--writhe", action="store_true",
                    help="also the polygons' writhe per length over the continuum's (eq. P3)")
    a = ap.parse_args(argv)
    if not 0 < a.segment <= 5:
        ap.error(f"--segment must lie in (0, 5] nm, got {a.segment}")
    kT = KB_PN_NM_PER_K * T
    rows = []
    print(f"b = {a.segment:g} nm, d = {DIAMETER:g} nm; the model's superhelix of b-polygons "
          f"(eqs. P1-P3) at each plateau torque (confinement {D.DEFAULT_CONFINEMENT:g})")
    print("| F (pN) | tau (pN nm) | 2r (nm) | alpha (deg) | s (nm) | delta/s facing | "
          "delta/s staggered | <delta> (nm) | gamma | <delta> / (2r - d) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for F, tau in PLATEAU.items():
        _, _, rr, aa = D.superhelix(np.array([tau]), KB, kT, DIAMETER, D.DEFAULT_CONFINEMENT,
                                    a.segment)
        r, al = float(rr[0]), float(aa[0])
        s = sag(r, al, a.segment)
        mean, pairs = registry_average(r, al, a.segment)
        gamma = mean * r / (a.segment**2 * math.cos(al) ** 2)
        row = {"force_pN": F, "torque_pNnm": tau, "two_r_nm": 2 * r,
               "alpha_deg": math.degrees(al), "sag_nm": s,
               "delta_facing_nm": pairs[0][1], "delta_staggered_nm": pairs[-1][1],
               "delta_mean_nm": mean, "gamma": gamma, "registry_delta": pairs}
        line = (f"| {F:g} | {tau:.2f} | {2 * r:.3f} | {math.degrees(al):.1f} | {s:.4f} | "
                f"{pairs[0][1] / s:.3f} | {pairs[-1][1] / s:.3f} | {mean:.4f} | {gamma:.4f} | "
                f"{mean / (2 * r - DIAMETER):.3f} |")
        if a.writhe:
            row["writhe_ratio"] = polygon_writhe_ratio(r, al, a.segment)
            row["writhe_law"] = float(D.polygon_writhe_factor(np.array(r), np.array(al),
                                                              a.segment))
            line += f" writhe {row['writhe_ratio']:.4f} (law {row['writhe_law']:.4f}) |"
        rows.append(row)
        print(line)
    if a.json:
        Path(a.json).write_text(json.dumps({"segment_nm": a.segment, "diameter_nm": DIAMETER,
                                            "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
