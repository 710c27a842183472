"""Sweeps over (force, turns): independent replica-exchange ladders, combined per point.

For each force the turns grid is one ladder (``exchange.run_ladder``: neighbouring
points exchange configurations, so both the unbuckled and the buckled state are sampled
at the transition). ``chains`` independent ladders run per force (different seeds,
parallel over local processes or a Dask cluster); even-numbered chains start from the
straight chain, odd-numbered ones from a buckled configuration. Each point's value is the
mean over the chains and its error the scatter between them (``transition.combine_chains``),
with the within-chain tau_int error beside it and a flag when they disagree.

Files in ``out`` (all written atomically, see ``storage``; ``out/.lock`` keeps a second
process out):

* ``chains/ladder_F{F}_c{k}_{grid}.json``: one finished ladder (per-point summaries,
  extension and domain-length histograms); ``checkpoints/`` the same ladders unfinished.
* ``point_F{F}_Lk{dLk}_{grid}.json``: the combined point; ``hist_F{F}_Lk{dLk}_{grid}.csv``
  its extension histogram (counts summed over chains).
* ``results.csv``: every finished point in the directory (all sweeps), merged;
  ``summary.csv``: the transition quantities of each (force, grid) with errors.  A value
  that is not available (NaN: e.g. the extension of a state never sampled) and a flag
  that cannot be assessed (``consistent`` with one chain, ``starts_agree`` without two
  chains from each start) are an empty cell in both, null in the point's JSON.

``{grid}`` is a short hash of the turns grid and the run's settings, so names are unique
per distinct input (forces and turns are written with 12 significant digits).
A re-run skips finished ladders, resumes unfinished ones from their checkpoints, extends
finished ones when only ``steps`` grew, and sets aside (``*.corrupt``) and recomputes
any file it cannot read.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import signal
import sys
import zipfile
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..curves import TRANSITION_QUANTITIES, transition_summary
from ..errors import ParameterError
from ..params import (
    check_finite,
    check_int,
    check_nonnegative,
    check_positive,
    parse_turns,  # noqa: F401  (re-exported)
)
from .detect import DetectorSettings
from .model import ChainModel
from .sampler import MoveSettings
from .storage import CheckpointError, DirectoryLock, set_aside, write_text_atomic
from .transition import (
    DOMAIN_BIN_NM,
    HISTOGRAM_BIN_NM,
    chain_statistics,
    combine_chains,
    histogram,
)

#: quantities combined over chains: (name, key of its within-chain error in a rung record
#: or None, name of the scatter error in the point, name of the within-chain error)
COMBINED = (
    ("extension_nm", "extension_sem_nm", "extension_sem_nm", "extension_sem_within_nm"),
    ("torque_pNnm", "torque_sem_pNnm", "torque_sem_pNnm", "torque_sem_within_pNnm"),
    ("writhe_turns", "writhe_sem_turns", "writhe_sem_turns", "writhe_sem_within_turns"),
    ("p_buckled", "p_buckled_sem_within", "p_buckled_sem", "p_buckled_sem_within"),
    ("extension_buckled_nm", None, "extension_buckled_sem_nm", None),
    ("extension_unbuckled_nm", None, "extension_unbuckled_sem_nm", None),
    ("mean_domains", "mean_domains_sem_within", "mean_domains_sem", "mean_domains_sem_within"),
    ("plectoneme_length_nm", None, "plectoneme_length_sem_nm", None),
    ("bead_turns", None, "bead_turns_sem", None),
)

CSV_COLUMNS = [
    "force_pN", "turns", "extension_nm", "extension_sem_nm", "extension_sem_within_nm",
    "torque_pNnm", "torque_sem_pNnm", "torque_sem_within_pNnm", "writhe_turns",
    "writhe_sem_turns", "p_buckled", "p_buckled_sem", "extension_buckled_nm",
    "extension_buckled_sem_nm", "extension_unbuckled_nm", "extension_unbuckled_sem_nm",
    "jump_here_nm", "mean_domains", "mean_domains_sem", "plectoneme_length_nm",
    "bead_turns", "state_switches", "extension_std_nm", "n_chains", "n_samples",
    "extension_chi2_dof", "consistent", "starts_agree", "equilibrated", "errors_reliable",
    "exchange_acceptance", "ensemble", "length_nm", "grid", "torque_imposed_pNnm",
]

SUMMARY_COLUMNS = ["force_pN", "length_nm", "grid", "n_points", "turns_min", "turns_max"] + [
    c for q in TRANSITION_QUANTITIES for c in (q, q + "_err")] + ["mean_domains_at_plateau"]


def _num(x: float) -> str:
    return format(float(x), ".12g")


def grid_key(force: float, turns: list[float], signature: dict) -> str:
    """Short hash of a ladder's inputs (the turns grid and every setting but steps)."""
    sig = {k: v for k, v in signature.items() if k != "steps"}
    text = json.dumps({"force": float(force).hex(), "turns": [float(t).hex() for t in turns],
                       "sig": sig}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def ladder_seed(seed: int, force: float, chain: int, grid: str) -> int:
    """Seed of chain ``chain`` of the ladder at ``force`` (exact float bits, no rounding)."""
    fbits = int(np.float64(force).view(np.uint64))
    key = (fbits & 0xFFFFFFFF, fbits >> 32, chain, int(grid, 16))
    return int(np.random.SeedSequence(seed, spawn_key=key).generate_state(1, np.uint64)[0] >> 1)


def point_seed(seed: int, force: float, turns: float) -> int:
    """Seed of a single point (F, dLk), from the exact float bits of both."""
    f = int(np.float64(force).view(np.uint64))
    t = int(np.float64(turns).view(np.uint64))
    key = (f & 0xFFFFFFFF, f >> 32, t & 0xFFFFFFFF, t >> 32)
    return int(np.random.SeedSequence(seed, spawn_key=key).generate_state(1, np.uint64)[0] >> 1)


def _die_with_parent() -> None:  # pragma: no cover - runs in worker processes
    """Worker initializer: ask the kernel for SIGTERM when the parent dies (Linux
    prctl PR_SET_PDEATHSIG), so orphaned workers do not finish the queue."""
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG = 1
        if os.getppid() == 1:
            os._exit(1)
    except OSError:
        pass
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C


def _rung_record(res) -> dict:
    s = res.summary()
    tr = res.diagnostics.get("transition", {})
    s.update(tr)
    z = res.extension_samples
    edges, counts = histogram(z, HISTOGRAM_BIN_NM)
    s["histogram"] = {"bin_nm": HISTOGRAM_BIN_NM, "left_edges_nm": edges.tolist(),
                      "counts": counts.tolist()}
    if res.domain_samples is not None and res.domain_samples.shape[0]:
        lengths = chain_statistics(z, res.writhe_samples, res.domain_samples,
                                   res.model.segment_length)["domain_lengths_nm"]
        de, dc = histogram(lengths, DOMAIN_BIN_NM, lo=0.0)
        s["domain_length_histogram"] = {"bin_nm": DOMAIN_BIN_NM, "left_edges_nm": de.tolist(),
                                        "counts": dc.tolist()}
    s["bead_turns"] = res.diagnostics.get("bead_turns")
    return s


def run_ladder_task(task: dict) -> dict:
    """Run one ladder (picklable entry point for workers); returns its JSON record."""
    from .exchange import buckled_start, run_ladder

    models = [ChainModel(**m) for m in task["models"]]
    moves = MoveSettings(**task["moves"])
    det = DetectorSettings(**task["detector"])
    out = Path(task["out"])
    name = task["name"]
    ckpt = out / "checkpoints" / f"{name}.npz"
    initial = None
    if task["start"] == "buckled":
        initial = buckled_start(models[-1], moves, n_moves=task["buckled_start_moves"],
                                seed=task["seed"], detector=det)
    kwargs = {"equilibrate": task["equilibrate"], "seed": task["seed"], "moves": moves,
                  "exchange": task["exchange"], "initial": initial, "checkpoint": ckpt,
                  "progress": task["progress"], "detector": det,
                  "checkpoint_interval": task.get("checkpoint_interval", 30.0),
                  "label": f"{name} ({task['index']}/{task['n_tasks']}) "}
    try:
        results, xstats = run_ladder(models, task["steps"], **kwargs)
    except CheckpointError as exc:
        aside = set_aside(ckpt)
        print(f"plectoneme simulate: note: {exc}; set aside as {aside.name}, recomputing",
              file=sys.stderr)
        results, xstats = run_ladder(models, task["steps"], **kwargs)
    record = {"task": task_signature(task), "name": name, "start": task["start"],
              "chain": task["chain"], "exchange": xstats,
              "rungs": [_rung_record(r) for r in results]}
    write_text_atomic(out / "chains" / f"{name}.json",
                      json.dumps(clean_json(record), indent=1, sort_keys=True, allow_nan=False))
    return record


def task_signature(task: dict) -> dict:
    keys = ("models", "moves", "steps", "equilibrate", "seed", "exchange", "start", "detector",
            "buckled_start_moves")
    return json.loads(json.dumps({k: task[k] for k in keys}))


def clean_json(v):
    """v with every non-finite float (at any depth) as None and numpy scalars as Python's:
    what ``json.dumps(..., allow_nan=False)`` takes."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: clean_json(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [clean_json(x) for x in v]
    if isinstance(v, (np.floating, np.integer)):
        return clean_json(v.item())
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def _f(x) -> float:
    return math.nan if x is None else float(x)


def _summed_histogram(rungs: list[dict], key: str, bin_nm: float) -> dict:
    """The histograms ``key`` of the rung records, counts summed bin by bin."""
    counts: dict[float, int] = {}
    for r in rungs:
        h = r.get(key) or {}
        for e, c in zip(h.get("left_edges_nm", []), h.get("counts", [])):
            counts[round(e, 6)] = counts.get(round(e, 6), 0) + int(c)
    edges = sorted(counts)
    return {"bin_nm": bin_nm, "left_edges_nm": edges, "counts": [counts[k] for k in edges]}


def overall_consistent(*tests: bool | None) -> bool | None:
    """The point's ``consistent`` from its quantities' chi^2 tests (extension, torque):
    False when any test fails, True when at least one was made and none failed, None when
    none could be made (one chain, or no within-chain errors: results.csv leaves the cell
    empty, the JSON has null).  The same convention as ``starts_agree``."""
    if any(t is False for t in tests):
        return False
    if any(t is True for t in tests):
        return True
    return None


def combine_point(records: list[dict], q: int) -> dict:
    """Combine rung ``q`` of the given ladder records (independent chains) into one point."""
    rungs = [r["rungs"][q] for r in records]
    m = rungs[0]["model"]
    pt: dict = {"force_pN": m["force"], "turns": m["turns"], "ensemble": m["ensemble"],
                "length_nm": m["length"], "torque_imposed_pNnm": m["torque_pNnm"]}
    for name, within_key, sem_name, within_name in COMBINED:
        vals = [_f(r.get(name)) for r in rungs]
        sems = [_f(r.get(within_key)) for r in rungs] if within_key else None
        c = combine_chains(vals, sems)
        pt[name], pt[sem_name] = c["mean"], c["sem"]
        if within_name is not None:
            pt[within_name] = c["sem_within"]
            pt[f"{name}_chi2_dof"] = c["chi2_dof"]
            pt[f"{name}_consistent"] = c["consistent"]
    pt["extension_chi2_dof"] = pt["extension_nm_chi2_dof"]
    pt["n_chains"] = len(rungs)
    pt["jump_here_nm"] = pt["extension_unbuckled_nm"] - pt["extension_buckled_nm"]
    pt["state_switches"] = int(sum(int(r.get("state_switches") or 0) for r in rungs))
    pt["extension_std_nm"] = float(np.sqrt(np.mean([_f(r.get("extension_std_nm")) ** 2
                                                   for r in rungs])))
    pt["n_samples"] = int(sum(int(r.get("n_samples") or 0) for r in rungs))
    diag = [r.get("diagnostics", {}) for r in rungs]
    pt["equilibrated"] = all(bool(d.get("equilibrated")) for d in diag)
    pt["errors_reliable"] = all(bool(d.get("errors_reliable")) for d in diag)
    pt["consistent"] = overall_consistent(pt["extension_nm_consistent"],
                                          pt["torque_pNnm_consistent"])
    # chains from the straight start against chains from the buckled start
    by_start: dict[str, list[float]] = {}
    for rec, r in zip(records, rungs):
        by_start.setdefault(rec["start"], []).append(_f(r.get("extension_nm")))
    if len(by_start) == 2 and all(len(v) >= 2 for v in by_start.values()):
        # two-sample comparison with the pooled within-group variance (a group's own
        # scatter from 2 chains would be too uncertain an error to judge by)
        a, b = (np.asarray(v) for v in by_start.values())
        pooled = ((a.size - 1) * a.var(ddof=1) + (b.size - 1) * b.var(ddof=1)) / (
            a.size + b.size - 2)
        se = math.sqrt(pooled * (1.0 / a.size + 1.0 / b.size))
        pt["starts_difference_nm"] = float(a.mean() - b.mean())
        pt["starts_difference_sem_nm"] = se
        pt["starts_agree"] = bool(abs(a.mean() - b.mean()) <= 2.0 * se) if se > 0 else True
    else:
        pt["starts_agree"] = None
    flat = [v for rec in records
            for v in (rec["exchange"].get("acceptance") or [])[max(q - 1, 0): q + 1]
            if v is not None]
    pt["exchange_acceptance"] = float(np.mean(flat)) if flat else None
    # the extension and domain-length histograms, summed over chains
    pt["histogram"] = _summed_histogram(rungs, "histogram", HISTOGRAM_BIN_NM)
    pt["domain_length_histogram"] = _summed_histogram(rungs, "domain_length_histogram",
                                                      DOMAIN_BIN_NM)
    pt["chains"] = [{"seed": r.get("seed"), "start": rec["start"],
                     "extension_nm": r.get("extension_nm"),
                     "extension_sem_nm": r.get("extension_sem_nm"),
                     "torque_pNnm": r.get("torque_pNnm"), "p_buckled": r.get("p_buckled")}
                    for rec, r in zip(records, rungs)]
    return clean_json(pt)


def sweep_summary(points: list[dict]) -> dict:
    """Transition quantities of one force's points (``curves.transition_summary``)."""
    pts = sorted(points, key=lambda p: p["turns"])

    def arr(k):
        return np.array([_f(p.get(k)) for p in pts])

    s = transition_summary(
        arr("turns"), arr("extension_nm"), arr("torque_pNnm"), arr("p_buckled"),
        arr("extension_buckled_nm"), arr("extension_unbuckled_nm"),
        extension_err_nm=arr("extension_sem_nm"), torque_err_pNnm=arr("torque_sem_pNnm"),
        p_buckled_err=arr("p_buckled_sem"),
        extension_buckled_err_nm=arr("extension_buckled_sem_nm"),
        extension_unbuckled_err_nm=arr("extension_unbuckled_sem_nm"))
    s["mean_domains_at_plateau"] = math.nan
    if math.isfinite(s["buckling_turns"]):
        t = arr("turns")
        sel = (t >= s["buckling_turns"] + 1) & (t <= s["buckling_turns"] + 6)
        if sel.any():
            s["mean_domains_at_plateau"] = float(np.nanmean(arr("mean_domains")[sel]))
    return s


def _point_files(out: Path) -> list[Path]:
    """Every combined point: fixed turns and trap (``_Lk``), fixed torque (``_tau``; before
    the fourth session of 2026-12-18 these were left out and a torque run's results.csv
    had its header only)."""
    return sorted([*out.glob("point_F*_Lk*.json"), *out.glob("point_F*_tau*.json")])


def _read_json(path: Path) -> dict | None:
    """A JSON file, or None after setting it aside when it cannot be read."""
    try:
        return json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        aside = set_aside(path)
        print(f"plectoneme simulate: note: {str(path)!r} is unreadable "
              f"({type(exc).__name__}); set aside as {aside.name}", file=sys.stderr)
        return None


def write_tables(out: Path) -> list[dict]:
    """Rewrite results.csv (every finished point in ``out``) and summary.csv; return points."""
    points = []
    for p in _point_files(out):
        d = _read_json(p)
        if d is not None and "turns" in d:
            points.append(d)
    points.sort(key=lambda r: (r["force_pN"], r.get("length_nm", 0), r.get("grid", ""),
                               r["turns"]))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in points:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in CSV_COLUMNS})
    write_text_atomic(out / "results.csv", buf.getvalue())
    groups: dict[tuple, list[dict]] = {}
    for r in points:
        # the transition summary is a function of the turns: fixed-torque points (whose
        # turns are the bead's, fluctuating) have none
        if r.get("ensemble") != "torque":
            groups.setdefault((r["force_pN"], r.get("length_nm"), r.get("grid")), []).append(r)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=SUMMARY_COLUMNS, extrasaction="ignore",
                       lineterminator="\n")
    w.writeheader()
    for (f, length, g), pts in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0)):
        s = sweep_summary(pts)
        row = {"force_pN": f, "length_nm": length, "grid": g, "n_points": len(pts),
               "turns_min": min(p["turns"] for p in pts),
               "turns_max": max(p["turns"] for p in pts)}
        row.update({k: ("" if not math.isfinite(v) else v) for k, v in s.items()
                    if k in SUMMARY_COLUMNS})
        w.writerow(row)
    write_text_atomic(out / "summary.csv", buf.getvalue())
    return points


def _write_points(out: Path, records: list[dict], grid: str) -> list[dict]:
    pts = []
    for q in range(len(records[0]["rungs"])):
        pt = combine_point(records, q)
        pt["grid"] = grid
        stem = f"F{_num(pt['force_pN'])}_Lk{float(pt['turns']):+.12g}_{grid}"
        if pt["ensemble"] == "torque":
            stem = f"F{_num(pt['force_pN'])}_tau{float(pt['torque_imposed_pNnm']):+.12g}_{grid}"
        write_text_atomic(out / f"point_{stem}.json",
                          json.dumps(pt, indent=1, sort_keys=True, allow_nan=False))
        h = pt["histogram"]
        lines = ["extension_left_nm,extension_right_nm,count"]
        lines += [f"{e:g},{e + h['bin_nm']:g},{c}" for e, c in zip(h["left_edges_nm"],
                                                                   h["counts"])]
        write_text_atomic(out / f"hist_{stem}.csv", "\n".join(lines) + "\n")
        pts.append(pt)
    return pts


def run_sweep(
    forces,
    turns,
    *,
    steps: int,
    out: str | os.PathLike,
    equilibrate: int | None = None,
    seed: int = 0,
    model_options: dict | None = None,
    moves: MoveSettings | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    snapshots: int = 0,
    progress: bool = False,
    on_result=None,
    chains: int = 4,
    exchange: bool = True,
    buckled_starts: bool = True,
    buckled_start_moves: int = 500_000,
    detector: DetectorSettings | None = None,
    connect_timeout: float = 10.0,
    torques=None,
    checkpoint_interval: float = 30.0,
) -> list[dict]:
    """Simulate forces x turns as ``chains`` independent ladders per force; return the points.

    model_options : ChainModel fields other than force and turns.
    workers : local processes (default: number of cores); 1 runs in this process.
    scheduler : address of a Dask distributed scheduler ("tcp://host:8786").
    chains : independent ladders per force (>= 1; errors from their scatter need >= 2).
    exchange : replica exchange between neighbouring points of a ladder.
    buckled_starts : odd-numbered chains start from a buckled configuration.
    torques : with model_options ensemble = "torque", the imposed torques (pN nm) instead
        of ``turns`` (which is then ignored).
    on_result : optional callback(point) called as each point is combined.
    checkpoint_interval : seconds between a ladder's checkpoint writes (0: at every block;
        not part of a ladder's identity, so a resumed run may change it).
    Returns the combined points of this sweep, sorted by force and turns.
    """
    forces = [check_positive("force", f, "pN") for f in np.atleast_1d(forces)]
    opts = dict(model_options or {})
    for k in ("force", "turns"):
        opts.pop(k, None)
    ensemble = opts.get("ensemble", "turns")
    if ensemble == "torque":
        if torques is None:
            raise ParameterError("torques must be given for ensemble 'torque'")
        rung_values = sorted(check_finite("torque", t, "pN nm") for t in np.atleast_1d(torques))
        rung_key = "torque_pNnm"
    else:
        rung_values = sorted(check_finite("turns", t, "turns") for t in np.atleast_1d(turns))
        rung_key = "turns"
    if not forces or not rung_values:
        raise ParameterError("force and turns must each contain at least one value")
    if len(set(rung_values)) != len(rung_values):
        raise ParameterError("turns must not repeat a value")
    steps = check_int("steps", steps, 1)
    if equilibrate is not None:
        equilibrate = check_int("equilibrate", equilibrate, 0)
    chains = check_int("chains", chains, 1)
    checkpoint_interval = check_nonnegative("checkpoint_interval", checkpoint_interval, "s")
    if snapshots:
        raise ParameterError("snapshots are not written by sweeps; use simulate(..., snapshots=)")
    moves = moves or MoveSettings()
    det = detector or DetectorSettings()
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ParameterError(f"out: {str(out)!r} exists and is not a directory")
    for sub in ("", "checkpoints", "chains"):
        d = out / sub
        if d.is_symlink():
            raise ParameterError(f"out: {str(d)!r} is a symlink; refusing to write through it")
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    (out / "chains").mkdir(parents=True, exist_ok=True)
    with DirectoryLock(out):
        return _run_locked(forces, rung_values, rung_key, opts, steps, equilibrate, seed, moves,
                           det, out, workers, scheduler, progress, on_result, chains, exchange,
                           buckled_starts, buckled_start_moves, connect_timeout,
                           checkpoint_interval)


def _equilibrate_of(out: Path, name: str, steps: int, equilibrate: int | None) -> int:
    """The equilibration of a ladder: the given one; else, when the ladder exists already
    (finished or checkpointed), the one it was run with, so that a re-run with a larger
    ``steps`` extends it; else the default steps // 10."""
    if equilibrate is not None:
        return equilibrate
    for path in (out / "chains" / f"{name}.json", out / "checkpoints" / f"{name}.npz"):
        try:
            if path.suffix == ".json":
                return int(json.loads(path.read_text())["task"]["equilibrate"])
            with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as f:
                return int(json.loads(str(f["meta"]))["equilibrate"])
        except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile):
            continue  # unreadable: set aside and recomputed when the ladder runs
    return steps // 10


def _run_locked(forces, rung_values, rung_key, opts, steps, equilibrate, seed, moves, det, out,
                workers, scheduler, progress, on_result, chains, exchange, buckled_starts,
                buckled_start_moves, connect_timeout, checkpoint_interval=30.0):
    groups: dict[float, dict] = {}
    tasks: list[dict] = []
    for f in forces:
        models = []
        for v in rung_values:
            kw = dict(opts, force=f, **{rung_key: v})
            if rung_key == "torque_pNnm":
                kw.setdefault("turns", 0.0)
            models.append(ChainModel(**kw))  # validates every point up front
        mdicts = [m.to_dict() for m in models]
        sig = {"models": mdicts, "moves": asdict(moves),
               "exchange": exchange, "detector": det.to_dict(), "chains": chains,
               "buckled_starts": buckled_starts, "seed": seed}
        grid = grid_key(f, rung_values, sig)
        groups[f] = {"grid": grid, "tasks": []}
        for c in range(chains):
            start = "buckled" if (buckled_starts and c % 2 == 1) else "straight"
            task = {"models": mdicts, "moves": asdict(moves), "steps": steps,
                    "equilibrate": _equilibrate_of(out, f"ladder_F{_num(f)}_c{c}_{grid}",
                                                   steps, equilibrate),
                    "seed": ladder_seed(seed, f, c, grid),
                    "exchange": exchange, "start": start, "detector": det.to_dict(),
                    "buckled_start_moves": buckled_start_moves, "out": str(out),
                    "progress": progress, "chain": c,
                    "checkpoint_interval": checkpoint_interval,
                    "name": f"ladder_F{_num(f)}_c{c}_{grid}"}
            tasks.append(task)
            groups[f]["tasks"].append(task)
    for i, t in enumerate(tasks):
        t["index"], t["n_tasks"] = i + 1, len(tasks)
    done: dict[str, dict] = {}
    todo = []
    for task in tasks:
        p = out / "chains" / f"{task['name']}.json"
        if p.exists():
            old = _read_json(p)
            if old is not None and old.get("task") == task_signature(task):
                done[task["name"]] = old
                continue
        todo.append(task)
    points: list[dict] = []

    def finish_group(f: float) -> None:
        g = groups[f]
        recs = [done[t["name"]] for t in g["tasks"]]
        pts = _write_points(out, recs, g["grid"])
        points.extend(pts)
        write_tables(out)
        if on_result is not None:
            for p in pts:
                on_result(p)

    def finished(rec: dict) -> None:
        done[rec["name"]] = rec
        for f, g in groups.items():
            if rec["name"] in {t["name"] for t in g["tasks"]} and \
                    all(t["name"] in done for t in g["tasks"]):
                finish_group(f)

    for f, g in groups.items():
        if all(t["name"] in done for t in g["tasks"]):
            finish_group(f)
    if todo:
        if scheduler is not None:
            _run_dask(todo, scheduler, connect_timeout, finished)
        else:
            nw = (os.cpu_count() or 1) if workers is None else check_int("workers", workers, 1)
            if nw == 1 or len(todo) == 1:
                for t in todo:
                    finished(run_ladder_task(t))
            else:
                ex = ProcessPoolExecutor(max_workers=min(nw, len(todo)),
                                         initializer=_die_with_parent)
                futs = [ex.submit(run_ladder_task, t) for t in todo]
                try:
                    for fut in as_completed(futs):
                        finished(fut.result())
                except BaseException:
                    # Ctrl-C or a failure: stop the workers now (they ignore SIGINT); their
                    # last checkpoints are consistent, finished ladders are on disk
                    procs = list(getattr(ex, "_processes", {}).values())
                    ex.shutdown(wait=False, cancel_futures=True)
                    for proc in procs:
                        proc.terminate()
                    raise
                ex.shutdown(wait=True)
    write_tables(out)
    return sorted(points, key=lambda r: (r["force_pN"], r["turns"]))


def _run_dask(todo, scheduler, connect_timeout, finished):
    try:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_as_completed
    except ImportError:  # pragma: no cover
        raise ParameterError("scheduler: dask.distributed is not installed "
                             "(pip install 'plectoneme[distributed]')") from None
    if not isinstance(scheduler, str) or "://" not in scheduler:
        raise ParameterError(f"scheduler must be an address like tcp://host:8786, "
                             f"got {scheduler!r}")
    try:
        client = Client(scheduler, timeout=f"{connect_timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ParameterError(f"scheduler: cannot connect to {scheduler!r} within "
                             f"{connect_timeout:g} s ({type(exc).__name__})") from None
    with client:
        futs = [client.submit(run_ladder_task, t, pure=False) for t in todo]
        for fut in dask_as_completed(futs):
            finished(fut.result())
