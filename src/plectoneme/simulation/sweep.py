"""Parallel sweeps over (force, turns): local processes or a Dask distributed cluster.

Each point is an independent simulation with its own seed, derived from the
user's seed and the point (numpy SeedSequence with spawn key (F, dLk) in
micro-units), so a point's result does not depend on which other points are in
the sweep, on the number of workers, or on the order of completion.
Results are written per point as they finish (``point_F{F}_Lk{dLk}.json``) and
aggregated into ``results.csv``; a re-run skips points whose JSON exists with
identical parameters, and resumes interrupted points from their checkpoints
(``checkpoints/*.npz``).
"""

from __future__ import annotations

import csv
import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..params import parse_turns  # noqa: F401  (re-exported)
from ..params import check_finite, check_int, check_positive
from .model import ChainModel
from .sampler import MoveSettings, simulate

CSV_COLUMNS = [
    "force_pN", "turns", "extension_nm", "extension_sem_nm", "torque_pNnm", "torque_sem_pNnm",
    "writhe_turns", "writhe_sem_turns", "n_samples", "equilibrated", "errors_reliable",
]


def point_seed(seed: int, force: float, turns: float) -> int:
    """Seed of the point (F, dLk): SeedSequence(seed, spawn_key=(F, dLk) in micro-units)."""
    key = (int(round(force * 1e6)), int(round((turns + 1e6) * 1e6)))
    return int(np.random.SeedSequence(seed, spawn_key=key).generate_state(1, np.uint64)[0] >> 1)


def point_name(force: float, turns: float) -> str:
    return f"point_F{force:g}_Lk{turns:+g}"


def run_point(task: dict) -> dict:
    """Simulate one point (picklable entry point for workers); returns the JSON summary."""
    model = ChainModel(**task["model"])
    moves = MoveSettings(**task["moves"])
    out = Path(task["out"])
    name = point_name(model.force, model.turns)
    snap_dir = out / "snapshots" / name if task["snapshots"] else None
    res = simulate(
        model, task["steps"], equilibrate=task["equilibrate"], seed=task["seed"], moves=moves,
        checkpoint=out / "checkpoints" / f"{name}.npz", progress=task["progress"],
        snapshots=task["snapshots"], snapshot_dir=snap_dir,
    )
    summary = res.summary()
    summary["task"] = task_signature(task)
    tmp = out / f"{name}.json.tmp"
    tmp.write_text(json.dumps(summary, indent=1, sort_keys=True, allow_nan=False))
    os.replace(tmp, out / f"{name}.json")
    return summary


def task_signature(task: dict) -> dict:
    return {k: task[k] for k in ("model", "moves", "steps", "equilibrate", "seed")}


def _write_csv(out: Path, rows: list[dict]) -> None:
    rows = sorted(rows, key=lambda r: (r["force_pN"], r["turns"]))
    tmp = out / "results.csv.tmp"
    with tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            row = dict(r)
            row["equilibrated"] = r.get("diagnostics", {}).get("equilibrated")
            row["errors_reliable"] = r.get("diagnostics", {}).get("errors_reliable")
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in CSV_COLUMNS})
    os.replace(tmp, out / "results.csv")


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
) -> list[dict]:
    """Simulate all points (F, dLk) of forces x turns; return their summaries.

    model_options : ChainModel fields other than force and turns.
    workers : local processes (default: number of cores); 1 runs in this process.
    scheduler : address of a Dask distributed scheduler ("tcp://host:8786");
        if given, points are submitted there instead of to local processes.
    on_result : optional callback(summary) called as each point finishes.
    """
    forces = [check_positive("force", f, "pN") for f in np.atleast_1d(forces)]
    turns = [check_finite("turns", t, "turns") for t in np.atleast_1d(turns)]
    if not forces or not turns:
        raise ParameterError("force and turns must each contain at least one value")
    steps = check_int("steps", steps, 1)
    equilibrate = steps // 10 if equilibrate is None else check_int("equilibrate", equilibrate, 0)
    snapshots = check_int("snapshots", snapshots, 0)
    opts = dict(model_options or {})
    for k in ("force", "turns"):
        opts.pop(k, None)
    moves = moves or MoveSettings()
    out = Path(out)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    tasks: list[dict] = []
    for f in forces:
        for t in turns:
            model = ChainModel(force=f, turns=t, **opts)  # validates every point up front
            tasks.append({
                "model": model.to_dict(), "moves": asdict(moves), "steps": steps,
                "equilibrate": equilibrate, "seed": point_seed(seed, f, t), "out": str(out),
                "snapshots": snapshots, "progress": progress,
            })
    done: list[dict] = []
    todo = []
    for task in tasks:
        m = task["model"]
        p = out / f"{point_name(m['force'], m['turns'])}.json"
        if p.exists():
            try:
                old = json.loads(p.read_text())
            except json.JSONDecodeError:
                old = {}
            if old.get("task") == json.loads(json.dumps(task_signature(task))):
                done.append(old)
                continue
        todo.append(task)

    def finish(summary):
        done.append(summary)
        _write_csv(out, done)
        if on_result is not None:
            on_result(summary)

    if done:
        _write_csv(out, done)
    if not todo:
        return sorted(done, key=lambda r: (r["force_pN"], r["turns"]))
    if scheduler is not None:
        from dask.distributed import Client, as_completed as dask_as_completed

        with Client(scheduler) as client:
            futs = [client.submit(run_point, t, pure=False) for t in todo]
            for fut in dask_as_completed(futs):
                finish(fut.result())
    else:
        nw = (os.cpu_count() or 1) if workers is None else check_int("workers", workers, 1)
        if nw == 1 or len(todo) == 1:
            for t in todo:
                finish(run_point(t))
        else:
            with ProcessPoolExecutor(max_workers=min(nw, len(todo))) as ex:
                futs = [ex.submit(run_point, t) for t in todo]
                for fut in as_completed(futs):
                    finish(fut.result())
    return sorted(done, key=lambda r: (r["force_pN"], r["turns"]))
