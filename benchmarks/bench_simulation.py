"""Benchmark of the Monte Carlo simulator (plain script).

    python benchmarks/bench_simulation.py [--json out.json] [--target-sem 5] [--quick]

Measures, at L = 750 nm, F = 2 pN, dLk = 10 turns (a buckled, plectonemic point):

1. attempted moves per second of both writhe methods ("fuller": O(1) Fuller increments
   with the pole on the rotation axis, z-pole and exact fallbacks; "gauss": exact
   incremental double sum), after numba compilation, in the buckled state: from a
   configuration equilibrated for --equilibrate moves (the time of that is reported too);
   and of "fuller" before buckling (dLk = 3, from the straight chain);
2. wall time (and moves) until the standard error of the extension reaches
   --target-sem nm (default 5), running the chain from the straight start (--method,
   default fuller; --equilibrate moves discarded) in slices of 100k moves
   (checkpoint/resume) and stopping when the error, estimated from the integrated
   autocorrelation time, is below the target and reliable (>= 50 tau_int samples), or
   when --max-time seconds have passed.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from plectoneme.simulation import ChainModel, simulate


def moves_per_second(method: str, moves: int, initial=None, turns: float = 10.0) -> float:
    model = ChainModel(force=2.0, turns=turns, length=750.0, writhe=method)
    simulate(model, 2000, seed=0, progress=False)  # compile / warm the cache
    t = time.perf_counter()
    simulate(model, moves, equilibrate=0, seed=1, initial=initial, progress=False)
    return moves / (time.perf_counter() - t)


def buckled_configuration(moves: int):
    model = ChainModel(force=2.0, turns=10.0, length=750.0)
    t = time.perf_counter()
    r = simulate(model, moves, equilibrate=0, seed=2, progress=False)
    return r.final_positions, time.perf_counter() - t, r.extension_samples[-1]


def time_to_sem(target: float, equilibrate: int, slice_chunks: int, max_moves: int,
                method: str, max_time: float) -> dict:
    model = ChainModel(force=2.0, turns=10.0, length=750.0, writhe=method)
    with tempfile.TemporaryDirectory() as tmp:
        ck = Path(tmp) / "bench.npz"
        t0 = time.perf_counter()
        while True:
            r = simulate(model, max_moves, equilibrate=equilibrate, seed=3, checkpoint=ck,
                         checkpoint_interval=1e9, max_chunks=slice_chunks, progress=False)
            el = time.perf_counter() - t0
            ok = bool(r.diagnostics.get("errors_reliable", False)) and bool(
                r.extension_sem_nm <= target)
            print(f"  {r.moves_done:>10d} moves {el:7.1f} s  z = {r.extension_nm:7.2f} +- "
                  f"{r.extension_sem_nm:6.2f} nm  Wr = {r.writhe_turns:6.3f}  "
                  f"tau_z = {r.tau_extension:6.1f} samples", flush=True)
            if ok or r.complete or el > max_time:
                return {"reached": bool(ok), "wall_time_s": el, "moves": r.moves_done,
                        "production_moves": r.moves_done - equilibrate,
                        "extension_nm": r.extension_nm, "extension_sem_nm": r.extension_sem_nm,
                        "writhe_turns": r.writhe_turns, "torque_pNnm": r.torque_pNnm,
                        "torque_sem_pNnm": r.torque_sem_pNnm,
                        "tau_extension_moves": r.tau_extension * r.moves.sample_every,
                        "diagnostics": r.diagnostics}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter,
                                 allow_abbrev=False)
    ap.add_argument("--json", default=None, help="write results to this JSON file")
    ap.add_argument("--target-sem", type=float, default=5.0, help="target SEM of z (nm)")
    ap.add_argument("--quick", action="store_true", help="short move-rate runs only")
    ap.add_argument("--method", default="fuller", choices=("gauss", "fuller"),
                    help="writhe method of the time-to-SEM run (default fuller)")
    ap.add_argument("--max-time", type=float, default=3600.0, help="cap of the SEM run (s)")
    ap.add_argument("--equilibrate", type=int, default=1_000_000, help="moves discarded")
    args = ap.parse_args(argv)
    res = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
           "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
           "cores": os.cpu_count(), "python": platform.python_version(),
           "point": {"length_nm": 750.0, "force_pN": 2.0, "turns": 10.0, "b_nm": 3.0,
                     "diameter_nm": 4.0}}
    n_eq = 200_000 if args.quick else args.equilibrate
    pos, t_eq, z_last = buckled_configuration(n_eq)
    res["buckled_start"] = {"moves": n_eq, "wall_time_s": t_eq, "z_end_nm": float(z_last)}
    print(f"buckled start: {n_eq} moves in {t_eq:.1f} s, z = {z_last:.1f} nm", flush=True)
    for method, n_rate in (("fuller", 50_000 if args.quick else 500_000),
                           ("gauss", 5_000 if args.quick else 20_000)):
        mv = moves_per_second(method, n_rate, initial=pos)
        res[f"moves_per_s_{method}"] = mv
        print(f"{method:>6}: {mv:10.0f} moves/s ({n_rate} moves from the buckled start)",
              flush=True)
    n_pre = 50_000 if args.quick else 500_000
    mv = moves_per_second("fuller", n_pre, turns=3.0)
    res["moves_per_s_fuller_prebuckling_dLk3"] = mv
    print(f"fuller: {mv:10.0f} moves/s before buckling (dLk = 3, {n_pre} moves from the "
          "straight chain)", flush=True)
    if not args.quick:
        print(f"time to SEM(z) <= {args.target_sem} nm ({args.method}):")
        t = time_to_sem(args.target_sem, equilibrate=args.equilibrate, slice_chunks=5,
                        max_moves=400_000_000, method=args.method, max_time=args.max_time)
        res["time_to_sem"] = dict(t, method=args.method, equilibrate=args.equilibrate)
        print(f"reached: {t['reached']} after {t['moves']} moves, {t['wall_time_s']:.1f} s")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1, default=str))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
