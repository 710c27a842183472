"""``plectoneme simulate``: Monte Carlo of the twistable worm-like chain at fixed linking number.

Exit codes: 0 success, 2 bad input (one line on stderr naming the parameter and the
allowed range), 1 sampler failure, 130 interrupted (Ctrl-C; the message says where the
finished points and checkpoints are and how to resume).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
from pathlib import Path
from typing import Any

from .. import progress
from ..errors import ParameterError
from ..models.base import ParamSpec
from . import helpers as h

NAME = "simulate"

MAX_STEPS = 10**10
MAX_CHAINS = 1000
MAX_RUNGS = 1001  # points per ladder (turns or torques)
#: samples kept in memory per ladder (88 bytes each: extension, writhe and the detector's
#: 9 integers): rungs x (steps + equilibrate) / N; 2e7 samples = 1.8 GB
SAMPLE_BYTES = 88
MAX_SAMPLES = 2 * 10**7
MAX_SEGMENTS = 10000
MAX_WORKERS = 1024
MAX_SNAPSHOTS = 10000
DEFAULT_CONNECT_TIMEOUT = 10.0
PLOT_SUFFIXES: tuple[str, ...] = (".png", ".pdf", ".svg")

SEGMENT = ParamSpec("segment_length", 3.0, "nm", 0.1, 100.0, "segment length b; must divide L")
DIAMETER = ParamSpec("diameter", 4.0, "nm", 0.0, 100.0,
                     "hard-core diameter d (0: no excluded volume)")
TRAP = ParamSpec("trap_stiffness", math.nan, "pN nm/rad", 1e-9, 1e6, "torsional trap stiffness")
TIMEOUT = ParamSpec("connect_timeout", DEFAULT_CONNECT_TIMEOUT, "s", 0.1, 600.0,
                    "time allowed to connect to --scheduler")
CHECKPOINT = ParamSpec("checkpoint_interval", 30.0, "s", 0.0, 86400.0,
                       "seconds between a ladder's checkpoint writes")


def have_numba() -> bool:
    """numba importable (found without importing it: the parser stays fast)."""
    return importlib.util.find_spec("numba") is not None


NO_NUMBA = ("numba is not installed: simulate runs 100-250x slower (about 500 instead of "
            "9e4 moves/s); install it with: pip install 'plectoneme[simulation]'")


def configure_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``simulate`` to ``subparsers`` (its help says so when numba is missing)."""
    speed = "" if have_numba() else f"  WARNING: {NO_NUMBA}."
    p = h.add_subcommand(
        subparsers, NAME,
        summary="Monte Carlo of the twistable worm-like chain at fixed linking number",
        description=(
            "Metropolis Monte Carlo of a discrete twistable worm-like chain under force at "
            "fixed linking number (numba kernels; parallel on local cores with --workers or "
            "on a Dask cluster with --scheduler).  One JSON per (force, turns) point plus "
            "results.csv (with the reliability flags equilibrated and errors_reliable) in "
            "--out; a re-run skips finished points and resumes interrupted ones from their "
            "checkpoints.  The table marks unreliable points with *.  Units: nm, pN, pN nm, "
            "K, turns." + speed),
        examples=["plectoneme simulate --force 2 --turns 0:20:1 --steps 1e6 --seed 1 --out runs/",
                  ("plectoneme simulate --force 1 3 --turns 0:20:2 --steps 4e6 --out runs/ "
                   "--scheduler tcp://host:8786")])
    h.add_force(p, several=True)
    p.add_argument("--turns", nargs="+", default=[0.0], action=h.GridAction, quantity=h.TURNS,
                   max_points=MAX_RUNGS, metavar="N",
                   help=f"{h.TURNS.description}, turns: START:STOP:STEP (STOP included when on "
                        f"the grid) or a list; at most {MAX_RUNGS} points, each in "
                        f"{h.TURNS.range_text()}; with --ensemble trap the trap angle "
                        "(default: 0)")
    h.add_rod(p)
    p.add_argument("--segment-length", dest="segment_length", type=h.spec_type(SEGMENT),
                   default=SEGMENT.default, metavar="X",
                   help=f"{SEGMENT.description}, nm, in [0.1, 100]; L / b at most "
                        f"{MAX_SEGMENTS} segments {h.default_text(SEGMENT.default, 'nm')}")
    p.add_argument("--diameter", type=h.spec_type(DIAMETER), default=DIAMETER.default,
                   metavar="X", help=f"{DIAMETER.description}, nm, in [0, 100] "
                                     + h.default_text(DIAMETER.default, "nm"))
    p.add_argument("--writhe", choices=("gauss", "fuller"), default="fuller",
                   help="writhe method: fuller (Fuller increments with exact fallbacks and "
                        "block checks) or gauss (exact double sum every move) "
                        + h.default_text("fuller"))
    p.add_argument("--steps", required=True, type=h.int_type("steps", 1, MAX_STEPS), metavar="N",
                   help=f"attempted moves per point and chain after equilibration (required; "
                        f"1e6 allowed), at most {MAX_STEPS:.0e}, and points x (steps + "
                        f"equilibrate) / N at most {MAX_SAMPLES:.0e} samples per ladder "
                        f"({SAMPLE_BYTES} bytes each)")
    p.add_argument("--equilibrate", type=h.int_type("equilibrate", 0, MAX_STEPS), default=None,
                   metavar="N", help="attempted moves discarded first (default: steps / 10)")
    p.add_argument("--seed", type=h.int_type("seed", 0, 2**63 - 1), default=0, metavar="S",
                   help="random seed, an integer >= 0; each point's seed derives from it "
                        + h.default_text(0))
    h.add_out_dir(p, default=None, what="point_*.json, results.csv, checkpoints/")
    p.add_argument("--workers", type=h.int_type("workers", 1, MAX_WORKERS), default=None,
                   metavar="N", help=f"local worker processes, at most {MAX_WORKERS}; not with "
                                     "--scheduler (default: all cores)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="Dask distributed scheduler address, e.g. tcp://host:8786 "
                        "(default: none, local processes)")
    p.add_argument("--connect-timeout", dest="connect_timeout", type=h.spec_type(TIMEOUT),
                   default=TIMEOUT.default, metavar="SECONDS",
                   help="with --scheduler: give up connecting after SECONDS, in [0.1, 600] "
                        + h.default_text(TIMEOUT.default, "s"))
    p.add_argument("--checkpoint-interval", dest="checkpoint_interval",
                   type=h.spec_type(CHECKPOINT), default=CHECKPOINT.default, metavar="SECONDS",
                   help="write each ladder's checkpoint (checkpoints/*.npz, what an interrupted "
                        "run resumes from) once SECONDS have passed since the last, checked at "
                        "the end of each block of moves, in [0, 86400]; 0: after every block "
                        + h.default_text(CHECKPOINT.default, "s"))
    p.add_argument("--snapshots", type=h.int_type("snapshots", 0, MAX_SNAPSHOTS), default=0,
                   metavar="N", help="XYZ snapshots per point (sweeps write none: only 0 is "
                                     "accepted here; use sampler.simulate(..., snapshots=)) "
                                     + h.default_text(0))
    p.add_argument("--no-bead-wall", dest="no_bead_wall", action="store_true",
                   help="let the chain rise above the bead's attachment point (default: the "
                        "bead is a wall at the end's height z_N)")
    p.add_argument("--chains", type=h.int_type("chains", 1, MAX_CHAINS), default=4, metavar="N",
                   help="independent chains (replica-exchange ladders) per force; each point's "
                        f"error is the scatter between them (>= 2 for errors), at most "
                        f"{MAX_CHAINS} " + h.default_text(4))
    p.add_argument("--no-exchange", dest="no_exchange", action="store_true",
                   help="no replica exchange between neighbouring turns (default: exchange)")
    p.add_argument("--no-buckled-starts", dest="no_buckled_starts", action="store_true",
                   help="start every chain from the straight chain (default: odd-numbered "
                        "chains start from a buckled configuration)")
    p.add_argument("--bending", choices=("matched", "cosine"), default="matched",
                   help="discrete bending: matched (persistence length = Kb/kT exactly) or "
                        "cosine ((Kb/b)(1 - cos theta)) " + h.default_text("matched"))
    p.add_argument("--ensemble", choices=("turns", "torque", "trap"), default="turns",
                   help="turns (fixed linking number), torque (constant torque: give "
                        "--torque), trap (torsional spring --trap-stiffness at angle --turns) "
                        + h.default_text("turns"))
    p.add_argument("--torque", nargs="+", default=None, action=h.GridAction, quantity=h.TORQUE,
                   max_points=MAX_RUNGS, metavar="TAU",
                   help="imposed torques, pN nm, for --ensemble torque: a list or "
                        f"START:STOP:STEP, at most {MAX_RUNGS} (default: none)")
    p.add_argument("--trap-stiffness", dest="trap_stiffness", type=h.spec_type(TRAP),
                   default=None, metavar="K",
                   help="torsional trap stiffness k, pN nm/rad, in (0, 1e6], for --ensemble "
                        "trap (default: none)")
    h.add_progress(p)
    h.add_json(p, "the parameters and points")
    p.add_argument("--csv", metavar="FILE|-", default=None,
                   help="also write the results table (the columns of results.csv) to FILE "
                        "('-': stdout) (default: none)")
    p.add_argument("--plot", default=None, metavar="FILE",
                   help="draw the simulated hat curve against purohit2008 (both closures) and "
                        "marko2007 at the same parameters (one force; .png, .pdf or .svg); "
                        "the model numbers at the simulated turns go to FILE's stem + "
                        "'_models.csv' (default: none)")
    return p


def _plot(points: list[dict[str, Any]], path: Path, opts: dict[str, Any]) -> None:
    from ..outfiles import atomic_path
    from ..simulation.plotting import compare_with_models

    shared = {k: opts[k] for k in ("bend_modulus", "twist_modulus", "temperature")}
    with atomic_path(path) as tmp:
        _, rows = compare_with_models(points, tmp, length=opts["length"], params=shared,
                                      segment_length=opts["segment_length"],
                                      diameter=opts["diameter"])
    text = h.table_csv(["model", "turns", "extension_nm", "torque_pNnm"], rows)
    h.write_text(str(path.with_name(path.stem + "_models.csv")), text)


def check_scheduler(address: str, timeout: float) -> None:
    """Parse the address and open one connection within ``timeout`` s; one-line error if not."""
    import asyncio

    try:
        from distributed.comm import connect
        from distributed.comm.addressing import parse_address, parse_host_port
    except ImportError:
        raise ParameterError("--scheduler needs dask.distributed: pip install "
                             "'plectoneme[distributed]'") from None
    try:
        scheme, loc = parse_address(address, strict=True)
        if scheme in ("tcp", "tls"):
            parse_host_port(loc)
    except (ValueError, TypeError) as exc:
        raise ParameterError(f"--scheduler {address!r} is not a scheduler address such as "
                             f"tcp://host:8786 ({' '.join(str(exc).split())})") from None

    async def probe() -> None:
        comm = await connect(address, timeout=timeout)
        await comm.close()

    try:
        asyncio.run(probe())
    except Exception as exc:  # noqa: BLE001 - any failure to connect is the address or network
        reason = " ".join(str(exc).split())[:160] or type(exc).__name__
        raise ParameterError(f"--scheduler {address!r}: cannot connect within {timeout:g} s "
                             f"({reason})") from None


def _validate(args: argparse.Namespace) -> tuple[dict[str, Any], int, list[float] | None]:
    """Every check that needs no computing; returns (model options, equilibrate, torques)."""
    from ..simulation.model import ChainModel, n_segments

    if args.scheduler is not None and args.workers is not None:
        h.refuse_unless("--workers", "local runs", "with --scheduler (the cluster's workers "
                        "run the points)")
    if args.scheduler is None and args.connect_timeout != TIMEOUT.default:
        h.refuse_unless("--connect-timeout", "--scheduler", "local runs")
    if args.torque is not None and args.ensemble != "torque":
        h.refuse_unless("--torque", "--ensemble torque", f"--ensemble {args.ensemble}")
    if args.ensemble == "torque" and args.torque is None:
        raise ParameterError("torque: --ensemble torque needs --torque TAU [TAU ...]")
    if args.trap_stiffness is not None and args.ensemble != "trap":
        h.refuse_unless("--trap-stiffness", "--ensemble trap", f"--ensemble {args.ensemble}")
    if args.ensemble == "trap" and args.trap_stiffness is None:
        raise ParameterError("trap_stiffness: --ensemble trap needs --trap-stiffness K")
    if args.snapshots:
        raise ParameterError("snapshots: sweeps write no snapshots; use "
                             "plectoneme.simulation.sampler.simulate(..., snapshots=N)")
    n = n_segments(args.length, args.segment_length)
    if n > MAX_SEGMENTS:
        raise ParameterError(f"length / segment_length must be at most {MAX_SEGMENTS} segments, "
                             f"got {n}")
    if args.steps < n:
        raise ParameterError(f"steps must be at least the number of segments N = {n} (one "
                             f"sample is taken every N moves), got {args.steps}")
    equil = args.steps // 10 if args.equilibrate is None else args.equilibrate
    rungs = len(args.torque) if args.ensemble == "torque" else len(args.turns)
    samples = rungs * (args.steps + equil) / n
    if samples > MAX_SAMPLES:
        raise ParameterError(f"steps: points x (steps + equilibrate) / N = {samples:.3g} samples "
                             f"per ladder exceeds {MAX_SAMPLES:.0e} ({SAMPLE_BYTES} bytes each); use fewer "
                             "steps or points, or more segments")
    opts: dict[str, Any] = {
        "length": args.length, "segment_length": args.segment_length,
        "bend_modulus": args.bend_modulus, "twist_modulus": args.twist_modulus,
        "temperature": args.temperature, "diameter": args.diameter, "writhe": args.writhe,
        "bead_wall": not args.no_bead_wall, "bending": args.bending, "ensemble": args.ensemble,
        "trap_stiffness": 0.0 if args.trap_stiffness is None else args.trap_stiffness}
    torques = args.torque if args.ensemble == "torque" else None
    ChainModel(force=args.force[0], turns=0.0 if torques else args.turns[0],
               **(opts | ({"torque_pNnm": torques[0]} if torques else {})))  # validate
    if args.plot is not None:
        if len(args.force) != 1:
            raise ParameterError(f"--plot draws one force; got {len(args.force)} forces")
        from ..outfiles import check_file

        check_file("--plot", args.plot, PLOT_SUFFIXES)
    if args.json and args.csv == "-":
        raise ParameterError("--json and --csv - would both write to stdout; give --csv a file")
    if args.csv is not None:
        from ..outfiles import check_file

        check_file("--csv", args.csv, allow_stdout=True)
    h.check_out_dir("--out", args.out)
    return opts, equil, torques


def _interrupted(out: str, finished: int, total: int) -> int:
    print(f"{h.PROG}: interrupted: {finished} of {total} points finished in this run; finished "
          f"points are in {out}/point_*.json and {out}/results.csv, finished chains in "
          f"{out}/chains/; unfinished ones continue from their last checkpoint in "
          f"{out}/checkpoints/ (written every 30 s); run the same command again to resume",
          file=sys.stderr)
    return 130


def execute(args: argparse.Namespace) -> int:
    """Run the ``simulate`` subcommand; returns the exit code."""
    from ..simulation.sweep import CSV_COLUMNS, run_sweep, sweep_summary

    opts, equil, torques = _validate(args)
    if args.scheduler is not None:
        check_scheduler(args.scheduler, args.connect_timeout)
    if not have_numba():
        h.warn(NO_NUMBA)
    rungs = torques if torques is not None else args.turns
    total = len(args.force) * len(rungs)
    finished = 0

    def on_result(point: dict[str, Any]) -> None:
        nonlocal finished
        finished += 1

    try:
        # the sampler's bar shows each ladder's moves with its "k/N" among the ladders
        points = run_sweep(args.force, args.turns, steps=args.steps, out=args.out,
                           equilibrate=args.equilibrate, seed=args.seed, model_options=opts,
                           workers=args.workers, scheduler=args.scheduler,
                           snapshots=args.snapshots,
                           progress=progress.enabled(not args.no_progress),
                           on_result=on_result, chains=args.chains,
                           exchange=not args.no_exchange,
                           buckled_starts=not args.no_buckled_starts, torques=torques,
                           connect_timeout=args.connect_timeout,
                           checkpoint_interval=args.checkpoint_interval)
    except KeyboardInterrupt:
        return _interrupted(str(args.out), finished, total)
    if args.plot is not None:
        _plot(points, Path(args.plot), opts)
    if args.csv is not None:
        h.write_text(args.csv, h.table_csv(CSV_COLUMNS, points))
    if args.json:
        params = dict(opts, forces_pN=args.force, turns=args.turns, steps=args.steps,
                      equilibrate=equil, seed=args.seed, out=str(args.out),
                      scheduler=args.scheduler, chains=args.chains, torques_pNnm=torques)
        pts = [{k: p.get(k) for k in CSV_COLUMNS} | {"diagnostics": {
            "equilibrated": p.get("equilibrated"), "errors_reliable": p.get("errors_reliable"),
            "consistent": p.get("consistent")}} for p in points]
        by_force: dict[float, list[dict[str, Any]]] = {}
        for p in points:
            by_force.setdefault(p["force_pN"], []).append(p)
        summaries = [{"force_pN": f} | sweep_summary(v) for f, v in sorted(by_force.items())]
        print(h.dump_json({"parameters": params, "points": pts, "summary": summaries},
                          indent=None))
    elif args.csv != "-":
        print(table(points))
    return 0


#: (flag shown in the table, key of the point that is False when the flag applies)
FLAGS: tuple[tuple[str, str], ...] = (("not-equilibrated", "equilibrated"),
                                      ("errors-unreliable", "errors_reliable"),
                                      ("chains-disagree", "consistent"),
                                      ("starts-disagree", "starts_agree"))


def flags(p: dict[str, Any]) -> list[str]:
    """The reliability flags of a point (empty when it is reliable).  One chain has no
    scatter to agree or disagree with (its ``consistent`` is None, not assessable; files
    written before said False): its point is flagged "single-chain" (no error from
    independent runs), never "chains-disagree"."""
    out = []
    for name, key in FLAGS:
        if key == "consistent" and p.get("n_chains") == 1:
            out.append("single-chain")
        elif p.get(key) is False:
            out.append(name)
    return out


def reliable(p: dict[str, Any]) -> bool:
    """A point is reliable when no flag applies (equilibrated, errors reliable, ...)."""
    return not flags(p)


def table(points: list[dict[str, Any]]) -> str:
    """The text table; unreliable points are marked ``*`` with their flags, and counted."""
    def f(v: Any, spec: str) -> str:
        return format(v, spec) if isinstance(v, (int, float)) and math.isfinite(v) else "nan"

    header = (f"{'F/pN':>6} {'turns':>7} {'z/nm':>9} {'sem':>6} {'M/pNnm':>8} {'sem':>6} "
              f"{'Wr':>7} {'P(b)':>5} {'dom':>5} {'n':>7}  flags")
    lines = [header]
    bad = 0
    for p in points:
        fl = flags(p)
        bad += bool(fl)
        lines.append(f"{p['force_pN']:6g} {p['turns']:7g} {f(p['extension_nm'], '9.2f')} "
                     f"{f(p['extension_sem_nm'], '6.2f')} {f(p['torque_pNnm'], '8.3f')} "
                     f"{f(p['torque_sem_pNnm'], '6.3f')} {f(p['writhe_turns'], '7.3f')} "
                     f"{f(p.get('p_buckled'), '5.2f')} {f(p.get('mean_domains'), '5.2f')} "
                     f"{p['n_samples']:7d}  {'*' + ','.join(fl) if fl else ''}")
    if bad:
        lines.append(f"* {bad} of {len(points)} points unreliable (flags; results.csv: "
                     "equilibrated, errors_reliable, consistent, starts_agree): run longer "
                     "or with more chains")
    return "\n".join(lines)
