"""Benchmark of the ``domains`` model (issue 11): hat curve warm and in a fresh process, and a fit.

Run: ``PYTHONPATH=src python benchmarks/bench_domains.py [--json out.json] [--runs DIR]``.

Targets (issue 11): a 121-point hat curve <= 20 ms warm and <= 0.3 s in a fresh process,
a two-parameter fit to three forces <= 2 s.  Every time is given as wall time and as this
process's CPU time (the machine may be shared with Monte Carlo runs: the CPU time is the
cost of the code, the wall time what a user waits on the machine as it is); the load
average is recorded.

* warm_same: a 121-point hat curve (-20 to 20 turns, 2 pN, 750 nm: both chiralities, inside
  the model's range, which ends near 22 turns where the molecule is nearly all plectoneme) again (superhelix table
  cached), median of 20;
* warm_new: the same with length and moduli changed each repetition (no table reused),
  median of 10;
* warm_segment3, warm_new_segment3: the same two with the stretched part of the simulated
  chain (segment_length 3 nm, as against the simulation);
* fresh: ``python -c "import numpy; from plectoneme.models import get_model; curve(...)"``
  in a new process: wall time of the whole process (interpreter start included, median of
  5) and the time inside it from before the imports to the result;
* import: ``import plectoneme.models`` alone, inside the fresh process;
* bytecode: the fresh processes run with plectoneme's bytecode cached (``__pycache__``), as
  after any first run of an installed package (pip compiles a wheel's at install): one
  untimed process writes it first, also where the environment sets
  PYTHONDONTWRITEBYTECODE (this sandbox does; without the cache every process compiles
  plectoneme's sources again, about 60 ms, and the fresh process took 0.35 s instead of
  0.27 s, bench_domains_2026-12-24f.json against _2026-12-24g.json);
* fit: two-parameter fit (bend_modulus, twist_modulus) with plectoneme.fitting to
  synthetic domains data at 1, 2, 3 pN (21 turns each from 0 to 15, 2 nm noise), from a start 10% off:
  the first fit in the process (scipy.optimize imported on first use; lmfit, ~1 s more,
  only for confidence intervals and posteriors since 2026-12-24g) and the same fit again;
  with ``--runs``, also to the simulation's curves at the forces that exist there.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np


def _timed(fn, reps: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    wall, cpu = [], []
    for k in range(reps):
        t, c = time.perf_counter(), time.process_time()
        fn(k)
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return 1e3 * float(np.median(wall)), 1e3 * float(np.median(cpu))


def main(runs: str | None = None) -> dict:
    from plectoneme.data import HatData
    from plectoneme.fitting import fit_hat_curves, simulate_hat_data
    from plectoneme.models import get_model

    res: dict = {"load_average": os.getloadavg()[0]}
    m = get_model("domains")
    turns = np.linspace(-20.0, 20.0, 121)
    m.curve(2.0, turns)
    res["hat_curve_121_warm_same_ms"], res["hat_curve_121_warm_same_cpu_ms"] = _timed(
        lambda k: m.curve(2.0, turns), 20)
    res["hat_curve_121_warm_new_ms"], res["hat_curve_121_warm_new_cpu_ms"] = _timed(
        lambda k: m.curve(2.0, turns, {"length": 751.0 + k, "bend_modulus": 205.5 + 0.5 * k,
                                       "twist_modulus": 430.0 - k}), 10)
    # the model of the simulated chain (segment 3 nm: the discrete chain's table)
    m.curve(2.0, turns, {"segment_length": 3.0})
    res["hat_curve_121_warm_segment3_ms"], res["hat_curve_121_warm_segment3_cpu_ms"] = _timed(
        lambda k: m.curve(2.0, turns, {"segment_length": 3.0}), 20)
    res["hat_curve_121_warm_new_segment3_ms"], _ = _timed(
        lambda k: m.curve(2.0, turns, {"length": 751.0 + k, "segment_length": 3.0}), 10)
    # the scaling end loop with the neck (the default before the fourth session of
    # 2026-12-24; segment 3 nm)
    mi = get_model("domains", end_loop="scaling")
    mi.curve(2.0, turns, {"segment_length": 3.0})
    res["scaling_hat_curve_121_warm_same_ms"], _ = _timed(
        lambda k: mi.curve(2.0, turns, {"segment_length": 3.0}), 20)
    res["scaling_hat_curve_121_warm_new_ms"], _ = _timed(
        lambda k: mi.curve(2.0, turns, {"length": 751.0 + k, "bend_modulus": 205.5 + 0.5 * k,
                                        "segment_length": 3.0}), 10)
    # plectoneme's bytecode, written once (see the docstring)
    env_write = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run([sys.executable, "-c", "import plectoneme.models, plectoneme.fitting"],
                   check=True, env=env_write)
    import importlib.util

    import plectoneme.models.domains as _dm
    res["bytecode_cached"] = os.path.exists(importlib.util.cache_from_source(_dm.__file__))
    res["environment_dont_write_bytecode"] = bool(os.environ.get("PYTHONDONTWRITEBYTECODE"))
    code_i = ("import time; t=time.perf_counter(); import numpy as np; "
              "from plectoneme.models import get_model; "
              "get_model('domains', end_loop='scaling').curve(2.0, "
              "np.linspace(-20, 20, 121), {'segment_length': 3.0}); "
              "print(time.perf_counter()-t)")
    walls_i = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", code_i], capture_output=True, text=True,
                       check=True, env=dict(os.environ))
        walls_i.append(time.perf_counter() - t)
    res["scaling_fresh_process_wall_s"] = float(np.median(walls_i))
    code = ("import time; t=time.perf_counter(); c=time.process_time(); import numpy as np; "
            "t1=time.perf_counter(); from plectoneme.models import get_model; "
            "t2=time.perf_counter(); "
            "get_model('domains').curve(2.0, np.linspace(-20, 20, 121)); "
            "print(time.perf_counter()-t, time.process_time()-c, t2-t1)")
    walls, inside, cpu, imp = [], [], [], []
    for _ in range(5):
        t = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True, env=dict(os.environ))
        walls.append(time.perf_counter() - t)
        a, b, c = (float(x) for x in out.stdout.split())
        inside.append(a)
        cpu.append(b)
        imp.append(c)
    res["fresh_process_wall_s"] = float(np.median(walls))
    res["fresh_process_inside_s"] = float(np.median(inside))
    res["fresh_process_inside_cpu_s"] = float(np.median(cpu))
    res["import_plectoneme_models_s"] = float(np.median(imp))

    data = simulate_hat_data("domains", [1.0, 2.0, 3.0], np.linspace(0.0, 15.0, 21),
                             noise_nm=2.0, seed=3)
    t, c = time.perf_counter(), time.process_time()
    fit = fit_hat_curves(data, "domains", free=("bend_modulus", "twist_modulus"),
                         initial={"bend_modulus": 225.0, "twist_modulus": 390.0})
    res["fit_two_params_three_forces_s"] = time.perf_counter() - t
    res["fit_two_params_three_forces_cpu_s"] = time.process_time() - c
    res["fit_values"] = {k: float(v) for k, v in fit.values.items()
                         if k in ("bend_modulus", "twist_modulus")}
    res["fit_nfev"] = int(fit.nfev)
    # the first fit in a process includes importing scipy.optimize (lmfit is not imported
    # for a plain fit); the same fit again is the cost of the fit itself
    t, c = time.perf_counter(), time.process_time()
    fit_hat_curves(data, "domains", free=("bend_modulus", "twist_modulus"),
                   initial={"bend_modulus": 225.0, "twist_modulus": 390.0})
    res["fit_two_params_three_forces_again_s"] = time.perf_counter() - t
    res["fit_two_params_three_forces_again_cpu_s"] = time.process_time() - c
    if runs:
        from plectoneme.validation import find_conditions

        conds = [x for x in find_conditions(runs) if abs(x.length - 750.0) < 1e-9]
        if conds:
            cols = {k: np.concatenate([x.points[k] for x in conds])
                    for k in ("force_pN", "turns", "extension_nm", "extension_sem_nm",
                              "torque_pNnm", "torque_sem_pNnm")}
            d = HatData.from_arrays(cols["force_pN"], cols["turns"], cols["extension_nm"],
                                    np.maximum(cols["extension_sem_nm"], 1.0),
                                    cols["torque_pNnm"], source=str(runs),
                                    torque_err_pNnm=np.maximum(cols["torque_sem_pNnm"], 0.1))
            t = time.perf_counter()
            f2 = fit_hat_curves(d, "domains", free=("bend_modulus", "twist_modulus"),
                                initial={"bend_modulus": 225.0, "twist_modulus": 390.0},
                                use_torque=True)
            res["fit_simulation_forces"] = [float(x.force) for x in conds]
            res["fit_simulation_s"] = time.perf_counter() - t
            res["fit_simulation_values"] = {k: float(v) for k, v in f2.values.items()
                                            if k in ("bend_modulus", "twist_modulus")}
    res["load_average_end"] = os.getloadavg()[0]
    return res


if __name__ == "__main__":
    runs = sys.argv[sys.argv.index("--runs") + 1] if "--runs" in sys.argv else None
    r = main(runs)
    print(json.dumps(r, indent=2))
    if "--json" in sys.argv:
        with open(sys.argv[sys.argv.index("--json") + 1], "w") as fh:
            json.dump(r, fh, indent=2)
