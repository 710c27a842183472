"""The end loop's shape in the simulation against the Coyne loop's (docs/domains-history.md,
finding 17).

    PYTHONPATH=src python scripts/loop_profile.py DIR [DIR ...] [--json OUT]

DIR: snapshot directories of ``scripts/state_anatomy.py`` (XYZ files, segment 3 nm).  For
every snapshot with exactly one detected domain (docs/simulation.md 2c) the apex is the
vertex c at the middle of the detector's contacts (the median of (i + j)/2 over the pairs
closer than 10 nm and at least 45 nm apart along the chain), and the profile is the
distance |r(c - k) - r(c + k)| against the contour 2 k b between the two points.  A wrong
apex pairs points that are not mirror images, which makes the distances larger, so the
profile is an upper bound on the loop's width.  Beside it the same profile of the T = 0
Coyne loop (Purohit eqs. 8, 25; z1 = 2 m^2 - 1) at the torque of the buckled state,
m = tau / (2 sqrt(Kb F)) (``--m``, one per DIR: the simulation's torque at buckling), on a
0.5 nm grid.  The loop's width is the profile's first maximum.
"""

from __future__ import annotations

import argparse
import glob
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from state_anatomy import read_snapshot

from plectoneme.simulation.detect import DetectorSettings, detect_plectonemes

B_NM = 3.0
KMAX = 40


def profile(pos: np.ndarray, b: float = B_NM, settings: DetectorSettings | None = None
            ) -> np.ndarray | None:
    """Mirror distances |r(c-k) - r(c+k)|, k = 1..KMAX-1 (NaN beyond the chain), of the one
    detected domain of ``pos``; None if the configuration has not exactly one domain."""
    s = settings or DetectorSettings()
    dom = detect_plectonemes(pos, b, s, writhe=False)
    if len(dom) != 1:
        return None
    lo, hi = dom[0]["start"], dom[0]["end"]
    sub = pos[lo:hi + 1]
    d2 = np.sum((sub[:, None] - sub[None]) ** 2, -1)
    m_min = max(2, math.ceil(s.min_separation_nm / b - 1e-9))
    i, j = np.nonzero(np.triu(d2 < s.contact_distance_nm ** 2, k=m_min))
    if i.size == 0:
        return None
    c = round(float(np.median(i + j)) / 2.0) + lo
    kk = np.arange(1, KMAX)
    ok = (c - kk >= 0) & (c + kk < pos.shape[0])
    out = np.full(kk.size, np.nan)
    out[ok] = np.linalg.norm(pos[c - kk[ok]] - pos[c + kk[ok]], axis=1)
    return out


def coyne_profile(force: float, m: float, kb: float = 205.0, step: float = 0.5
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(contour 2 k step, mirror distance) of the continuum Coyne loop at m (Purohit eqs. 8,
    25: t_z = 1 - 2 (1 - m^2) sech^2(sqrt(1 - m^2) s / lambda), phi' = tau / (Kb (1 + t_z)))."""
    lam = math.sqrt(kb / force)
    tau = 2.0 * m * math.sqrt(kb * force)
    n = 2 * int(12 * lam / step)
    s = (np.arange(n) + 0.5 - n / 2) * step
    q = math.sqrt(1.0 - m * m)
    tz = 1.0 - 2.0 * q * q / np.cosh(q * s / lam) ** 2
    phi = np.cumsum(tau / (kb * (1.0 + tz))) * step
    st = np.sqrt(np.clip(1.0 - tz * tz, 0.0, None))
    t = np.stack([st * np.cos(phi), st * np.sin(phi), tz], axis=1)
    pos = np.vstack([[0.0, 0.0, 0.0], np.cumsum(t * step, axis=0)])
    c = n // 2
    k = np.arange(1, c)
    return 2.0 * k * step, np.linalg.norm(pos[c - k] - pos[c + k], axis=1)


def first_max(y: np.ndarray) -> int:
    """Index of the first local maximum of y (the last index if it only rises)."""
    for k in range(1, y.size - 1):
        if y[k] >= y[k - 1] and y[k] > y[k + 1]:
            return k
    return y.size - 1


def summarise(directory: str) -> dict:
    prof = []
    for f in sorted(glob.glob(str(Path(directory) / "snapshot_*.xyz"))):
        pos, _ = read_snapshot(f)
        p = profile(pos)
        if p is not None:
            prof.append(p)
    if not prof:
        raise SystemExit(f"{directory}: no snapshot with exactly one detected domain")
    a = np.array(prof)
    contour = 2.0 * np.arange(1, KMAX) * B_NM
    with warnings.catch_warnings():  # beyond the chain's ends every sample is NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(a, axis=0)
        quart = np.nanpercentile(a, [25, 75], axis=0)
    return {"dir": directory, "single_domain_samples": len(prof),
            "contour_nm": contour.tolist(), "mean_distance_nm": mean.tolist(),
            "quartiles_nm": quart.tolist()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--force", type=float, nargs="+", required=True, help="pN, one per DIR")
    ap.add_argument("--m", type=float, nargs="+", required=True,
                    help="the Coyne loop's m at the buckled state's torque, one per DIR")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    if not len(a.dirs) == len(a.force) == len(a.m):
        raise SystemExit("give one --force and one --m per DIR")
    res = []
    for d, F, m in zip(a.dirs, a.force, a.m, strict=True):
        r = summarise(d)
        cc, cd = coyne_profile(F, m)
        r.update(force_pN=F, m=m, coyne_distance_nm=np.interp(r["contour_nm"], cc, cd).tolist())
        res.append(r)
        mean, co = np.array(r["mean_distance_nm"]), np.array(r["coyne_distance_nm"])
        ks, kc = first_max(mean), first_max(co)
        r.update(loop_width_nm=float(mean[ks]), loop_width_contour_nm=r["contour_nm"][ks],
                 coyne_width_nm=float(co[kc]), coyne_width_contour_nm=r["contour_nm"][kc])
        print(f"{d}: F = {F:g} pN, {r['single_domain_samples']} single-domain snapshots; the "
              f"loop's widest point (first maximum): simulation {mean[ks]:.1f} nm at "
              f"{r['contour_nm'][ks]:.0f} nm of contour, Coyne (m = {m:g}) {co[kc]:.1f} nm at "
              f"{r['contour_nm'][kc]:.0f} nm")
        print("  contour nm:   " + " ".join(f"{x:5.0f}" for x in r["contour_nm"][1::3]))
        print("  simulation:   " + " ".join(f"{x:5.1f}" for x in mean[1::3]))
        print("  Coyne:        " + " ".join(f"{x:5.1f}" for x in co[1::3]))
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
