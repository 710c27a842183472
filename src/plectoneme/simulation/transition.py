"""Per-point statistics of the transition from the per-sample detector output.

A sample is *buckled* when the detector finds at least one plectoneme domain in it
(``detect.DetectorSettings``). From the samples of one chain (production only) this
module computes P(buckled), the mean extension of each state, the number of state
switches along the chain, the mean number of domains, the domain-length distribution
and the extension histogram; ``combine_chains`` then gives the mean over independent
chains with the error from their scatter (docs/simulation.md, "Errors").
"""

from __future__ import annotations

import math

import numpy as np

from .statistics import mean_and_error

#: bin width (nm) of the extension histograms written per point
HISTOGRAM_BIN_NM = 5.0
#: bin width (nm) of the domain-length histograms
DOMAIN_BIN_NM = 15.0


def chain_statistics(z: np.ndarray, wr: np.ndarray, dom: np.ndarray,
                     segment_length: float) -> dict:
    """State statistics of one chain's production samples.

    z, wr : extension (nm) and writhe (turns) per sample; dom : the detector output
    int64[n, 1 + 2 slots] (number of domains, then (start, end) vertex indices).
    Returns a dict of floats: p_buckled, extension_buckled_nm / _unbuckled_nm (NaN when
    the state has no sample), writhe of each state, mean_domains, state_switches (number
    of changes of the state along the chain), plectoneme_length_nm (mean total contour in
    domains), and the lists ``domain_lengths_nm`` (every stored domain's length) and
    ``domain_z_fraction`` is not computed here (positions need coordinates).
    """
    nd = dom[:, 0]
    if np.any(nd < 0):
        raise ValueError("detector output missing for some samples (detector off?)")
    buck = nd > 0
    nan = math.nan
    out: dict = {}
    out["p_buckled"] = float(buck.mean()) if buck.size else nan
    out["extension_buckled_nm"] = float(z[buck].mean()) if buck.any() else nan
    out["extension_unbuckled_nm"] = float(z[~buck].mean()) if (~buck).any() else nan
    out["writhe_buckled_turns"] = float(wr[buck].mean()) if buck.any() else nan
    out["writhe_unbuckled_turns"] = float(wr[~buck].mean()) if (~buck).any() else nan
    out["mean_domains"] = float(nd.mean()) if nd.size else nan
    out["state_switches"] = int(np.count_nonzero(np.diff(buck.astype(np.int8)))) if buck.size else 0
    starts = dom[:, 1::2]
    ends = dom[:, 2::2]
    lengths = np.where(starts >= 0, (ends - starts) * segment_length, 0.0)
    out["plectoneme_length_nm"] = float(lengths.sum(axis=1).mean()) if nd.size else nan
    out["domain_lengths_nm"] = lengths[starts >= 0]
    out["extension_std_nm"] = float(z.std()) if z.size else nan
    if buck.size >= 2:
        pb = mean_and_error(buck.astype(float))
        out["p_buckled_sem_within"] = pb["sem"]
        out["mean_domains_sem_within"] = mean_and_error(nd.astype(float))["sem"]
    else:
        out["p_buckled_sem_within"] = out["mean_domains_sem_within"] = nan
    return out


def histogram(values: np.ndarray, width: float, lo: float | None = None,
              hi: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Counts on bins of ``width`` aligned to multiples of it: (bin left edges, counts)."""
    v = np.asarray(values, float)
    if v.size == 0:
        return np.zeros(0), np.zeros(0, dtype=np.int64)
    lo = math.floor((v.min() if lo is None else lo) / width) * width
    hi = math.ceil((v.max() if hi is None else hi) / width + 1e-12) * width
    nb = max(round((hi - lo) / width), 1)
    counts, edges = np.histogram(v, bins=nb, range=(lo, lo + nb * width))
    return edges[:-1], counts


def combine_chains(values: list[float], within_sems: list[float] | None = None) -> dict:
    """Mean over independent chains and its error from their scatter.

    Returns mean, sem (std over chains / sqrt(R), ddof = 1; NaN for R < 2), sem_within
    (the chains' own errors combined, sqrt(sum sem_i^2) / R), n_chains, and
    chi2_dof = sum ((x_i - mean)^2 / sem_i^2) / (R - 1): about 1 when the within-chain
    errors describe the scatter; ``consistent`` is False when the probability of a chi^2
    that large is below 1% (the chains disagree beyond their errors: unequilibrated, or
    errors underestimated), True when it is not, and None when the test cannot be made:
    fewer than two chains with a value (one chain has nothing to disagree with; it was
    False, which flagged every single-chain point as "chains disagree"), or a chain
    without a positive within-chain error (it was True).
    """
    from scipy.stats import chi2 as chi2_dist

    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], float)
    r = x.size
    out: dict = {"n_chains": int(r)}
    if r == 0:
        return out | {"mean": math.nan, "sem": math.nan, "sem_within": math.nan,
                      "chi2_dof": math.nan, "consistent": None}
    mean = float(x.mean())
    sem = float(x.std(ddof=1) / math.sqrt(r)) if r >= 2 else math.nan
    out |= {"mean": mean, "sem": sem}
    if within_sems is not None:
        s = np.asarray([w for v, w in zip(values, within_sems)
                        if v is not None and math.isfinite(v)], float)
        ok = np.isfinite(s) & (s > 0)
        out["sem_within"] = float(math.sqrt(np.sum(s[ok] ** 2)) / r) if ok.all() else math.nan
        if r >= 2 and ok.all():
            c = float(np.sum((x - mean) ** 2 / s**2))
            out["chi2_dof"] = c / (r - 1)
            out["consistent"] = bool(chi2_dist.sf(c, r - 1) >= 0.01)
        else:
            out["chi2_dof"] = math.nan
            out["consistent"] = None  # not assessable (see above)
    return out
