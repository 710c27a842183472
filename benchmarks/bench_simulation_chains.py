"""Time to a target error with the error from independent chains (issue 10, item 6).

    python benchmarks/bench_simulation_chains.py [--json out.json] [--chains 4] [--quick]

The conditions of the comparison with the reference C++ code: L = 748 nm, b = 3.4 nm
(N = 220), d = 4 nm, Kb = 205, Kt = 431 pN nm^2, T = 300 K, F = 2 pN. Two points:
10 turns (buckled; target SEM 5 nm, reference code 29 s, issue target <= 15 s) and 0 turns
(target SEM 1 nm, reference 3.3 s, target <= 1.7 s).

R independent chains (different seeds, from the straight chain, ``--equilibrate`` moves
discarded each) run in lockstep slices of ``--slice`` moves, all on one core, one after
the other. After every slice the error of the mean extension is the scatter between the
chains' means, std(ddof = 1) / sqrt(R); the clock stops when it reaches the target. The
clock is the CPU time of this process (time.process_time: the sum over all chains,
equilibration included, i.e. one core), so that the figure does not depend on what else
the machine runs; on an idle core it equals the wall time. The same numbers
divided by two are the wall time with both cores (two chains at a time). Also reported:
moves/s, tau_int of z per chain (moves), and the within-chain error for comparison.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from plectoneme.simulation import ChainModel, simulate
from plectoneme.simulation.sampler import MoveSettings

MODEL = {"force": 2.0, "length": 748.0, "segment_length": 3.4, "diameter": 4.0}


def time_to_target(turns: float, target: float, chains: int, equilibrate: int, slice_moves: int,
                   max_time: float, seed0: int = 100) -> dict:
    model = ChainModel(turns=turns, **MODEL)
    simulate(model, 2000, seed=0, progress=False)  # compile
    moves = MoveSettings(chunk_moves=slice_moves)
    with tempfile.TemporaryDirectory() as tmp:
        cks = [Path(tmp) / f"c{k}.npz" for k in range(chains)]
        cpu = 0.0
        history = []
        while True:
            res = []
            for k, ck in enumerate(cks):
                t = time.process_time()
                r = simulate(model, 10**9, equilibrate=equilibrate, seed=seed0 + k, moves=moves,
                             checkpoint=ck, checkpoint_interval=1e9, max_chunks=1,
                             progress=False, detector=None)
                cpu += time.process_time() - t
                res.append(r)
            done = res[0].moves_done
            if done <= equilibrate:
                continue
            z = np.array([r.extension_nm for r in res])
            sem = float(z.std(ddof=1) / math.sqrt(chains))
            within = float(math.sqrt(sum(r.extension_sem_nm**2 for r in res)) / chains)
            history.append((done, cpu, float(z.mean()), sem, within))
            print(f"  {done:>9d} moves/chain {cpu:7.1f} s  z = {z.mean():7.2f} +- {sem:5.2f} "
                  f"(within {within:5.2f}) nm", flush=True)
            if (sem <= target and len(history) >= 3) or cpu > max_time:
                taus = [r.tau_extension * r.moves.sample_every for r in res]
                return {"turns": turns, "target_sem_nm": target, "reached": sem <= target,
                        "one_core_s": cpu, "two_cores_s": cpu / 2, "chains": chains,
                        "moves_per_chain": done, "moves_per_s": chains * done / cpu,
                        "extension_nm": float(z.mean()), "extension_sem_nm": sem,
                        "extension_sem_within_nm": within,
                        "tau_int_z_moves": [float(t) for t in taus],
                        "history": history}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter,
                                 allow_abbrev=False)
    ap.add_argument("--json", default=None)
    ap.add_argument("--chains", type=int, default=4)
    ap.add_argument("--quick", action="store_true", help="loose targets, short")
    ap.add_argument("--max-time", type=float, default=900.0)
    args = ap.parse_args(argv)
    res = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
           "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
           "cores": os.cpu_count(), "python": platform.python_version(), "model": MODEL}
    runs = [(10.0, 5.0, 500_000, 100_000), (0.0, 1.0, 50_000, 20_000)]
    if args.quick:
        runs = [(10.0, 20.0, 200_000, 50_000), (0.0, 3.0, 20_000, 10_000)]
    for turns, target, eq, sl in runs:
        print(f"dLk = {turns:g}: target SEM {target} nm, {args.chains} chains, {eq} moves "
              "equilibration each")
        r = time_to_target(turns, target, args.chains, eq, sl, args.max_time)
        res[f"dLk{turns:g}"] = r
        print(f"  -> {r['one_core_s']:.1f} s on one core ({r['two_cores_s']:.1f} s on two), "
              f"{r['moves_per_s']:.3g} moves/s, reached = {r['reached']}")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
