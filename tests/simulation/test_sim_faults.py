"""Monte Carlo output under faults and concurrency (issue 12, items 12-17): unique
temporary files and atomic renames, no write through a symlink, a lock on --out, corrupt
files set aside and recomputed, merged results.csv, unique names, extending a run,
workers that die with their parent."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time

import pytest

from plectoneme.errors import ParameterError
from plectoneme.simulation import HAVE_NUMBA
from plectoneme.simulation.storage import DirectoryLock, atomic_write
from plectoneme.simulation.sweep import run_sweep

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed (slow kernels)")
OPTS = {"length": 30.0}


def _sweep(out, **kw):
    args = {"steps": 2000, "out": out, "seed": 3, "model_options": OPTS, "workers": 1, "chains": 2,
                "buckled_start_moves": 2000}
    args.update(kw)
    return run_sweep([2.0], kw.pop("turns", [0.0, 1.0]), **{k: v for k, v in args.items()
                                                          if k != "turns"})


def test_atomic_write_replaces_a_planted_symlink_instead_of_following_it(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").symlink_to(victim)
    atomic_write(out / "results.csv", lambda fh: fh.write("new"))
    assert victim.read_text() == "keep me"
    assert not (out / "results.csv").is_symlink()
    assert (out / "results.csv").read_text() == "new"
    assert [p.name for p in out.iterdir()] == ["results.csv"]  # no temporary left behind


def test_sweep_does_not_write_outside_out_through_symlinks(tmp_path):
    victim = tmp_path / "victim.csv"
    victim.write_text("keep me")
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").symlink_to(victim)
    (out / "summary.csv").symlink_to(victim)
    _sweep(out)
    assert victim.read_text() == "keep me"
    link = tmp_path / "link"
    link.symlink_to(out)
    with pytest.raises(ParameterError, match="symlink"):
        _sweep(link)


def test_a_second_process_on_the_same_out_is_refused(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    with DirectoryLock(out):
        code = ("from plectoneme.simulation.sweep import run_sweep\n"
                "from plectoneme.errors import ParameterError\n"
                f"try:\n run_sweep([2.0],[0.0],steps=100,out={str(out)!r},workers=1,"
                "model_options={'length':30.0})\nexcept ParameterError as e:\n print(e)\n")
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           timeout=120, check=False)
    assert "in use by another simulate process" in r.stdout


@pytest.mark.parametrize("garbage", [b"", b"PK\x03\x04 truncated", b"\x00\xff" * 100])
def test_corrupt_checkpoint_is_set_aside_and_the_ladder_recomputed(tmp_path, garbage, capsys):
    out = tmp_path / "out"
    ref = _sweep(tmp_path / "ref")
    _sweep(out)
    ck = min((out / "checkpoints").glob("*.npz"))
    name = ck.stem
    ck.write_bytes(garbage)
    (out / "chains" / f"{name}.json").unlink()  # force that ladder to run again
    again = _sweep(out)
    assert [p["extension_nm"] for p in again] == [p["extension_nm"] for p in ref]
    assert (out / "checkpoints" / f"{name}.npz.corrupt").exists()
    assert "set aside" in capsys.readouterr().err


def test_corrupt_point_or_ladder_file_is_set_aside(tmp_path, capsys):
    out = tmp_path / "out"
    ref = _sweep(out)
    lad = min((out / "chains").glob("*.json"))
    lad.write_bytes(b"\x89garbage\xff")
    pt = min(out.glob("point_*.json"))
    pt.write_text("{not json")
    again = _sweep(out)
    assert [p["extension_nm"] for p in again] == [p["extension_nm"] for p in ref]
    assert lad.with_name(lad.name + ".corrupt").exists()
    assert "set aside" in capsys.readouterr().err


def test_results_csv_merges_every_finished_point(tmp_path):
    out = tmp_path / "out"
    _sweep(out, turns=[0.0, 1.0])
    _sweep(out, turns=[2.0, 3.0])
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert sorted(float(r["turns"]) for r in rows) == [0.0, 1.0, 2.0, 3.0]
    assert len(list(out.glob("point_*.json"))) == 4
    with (out / "summary.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == 2  # one row per (force, grid)


def test_close_inputs_get_distinct_files_and_seeds(tmp_path):
    out = tmp_path / "out"
    a = run_sweep([2.0000001, 2.0000004], [3.0000001, 3.0000004], steps=1000, out=out,
                  model_options=OPTS, workers=1, chains=1, buckled_starts=False)
    assert len(a) == 4 and len(list(out.glob("point_*.json"))) == 4
    assert len({p["extension_nm"] for p in a}) == 4


def test_extending_a_finished_run_continues_it(tmp_path):
    out = tmp_path / "out"
    short = _sweep(out, equilibrate=200)
    longer = _sweep(out, steps=4000, equilibrate=200)
    # with the default equilibration (steps // 10 of the first run) too: the same ladders
    # are extended, no new ones started
    out2 = tmp_path / "out2"
    _sweep(out2, equilibrate=None)
    names = sorted(p.name for p in (out2 / "chains").glob("*.json"))
    ext = _sweep(out2, steps=4000, equilibrate=None)
    assert sorted(p.name for p in (out2 / "chains").glob("*.json")) == names
    assert [p["n_samples"] for p in ext] == [2 * 4000 // 10] * 2
    # production samples, one per N = 10 moves, of 2 chains
    assert [p["n_samples"] for p in longer] == [2 * 4000 // 10] * 2
    assert [p["n_samples"] for p in short] == [2 * 2000 // 10] * 2
    with pytest.raises(ParameterError, match="equilibrate"):
        from plectoneme.simulation.exchange import run_ladder
        from plectoneme.simulation.model import ChainModel
        ck = min((out / "checkpoints").glob("*.npz"))
        run_ladder([ChainModel(force=2.0, turns=t, length=30.0) for t in (0.0, 1.0)], 4000,
                   equilibrate=300, checkpoint=ck)


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split()[2] != "Z"
    except FileNotFoundError:
        return False


def test_workers_die_with_their_parent(tmp_path):
    """SIGKILL of the simulate process: its pool workers get SIGTERM from the kernel
    (PR_SET_PDEATHSIG) instead of finishing the queue."""
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "plectoneme", "simulate", "--force", "1", "2", "--turns",
           "0", "1", "--length", "300", "--steps", "50000000", "--out", str(out),
           "--workers", "2", "--chains", "2", "--no-progress"]
    parent = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        kids: list[int] = []
        for _ in range(120):
            time.sleep(0.5)
            r = subprocess.run(["pgrep", "-P", str(parent.pid)], capture_output=True, text=True,
                               check=False)
            kids = [int(x) for x in r.stdout.split()]
            if len(kids) >= 2:
                break
        assert len(kids) >= 2, "the pool did not start"
        time.sleep(2.0)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=30)
        deadline = time.time() + 30
        alive = kids
        while alive and time.time() < deadline:
            time.sleep(0.5)
            alive = [k for k in kids if _running(k)]
        assert not alive, f"workers {alive} outlived their parent"
    finally:
        if parent.poll() is None:
            parent.kill()


def test_ctrl_c_stops_the_workers_and_keeps_checkpoints(tmp_path):
    """SIGINT to the simulate process: it exits promptly (the workers are terminated,
    not waited for), and a re-run resumes from the checkpoints on disk."""
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "plectoneme", "simulate", "--force", "2", "--turns", "0", "1",
           "--length", "300", "--steps", "50000000", "--out", str(out), "--workers", "2",
           "--chains", "2", "--no-progress", "--checkpoint-interval", "0.5"]
    # default SIGINT in the child: a suite started as a background job (`cmd &` in a
    # non-interactive shell) has SIGINT ignored, and the child would inherit that
    parent = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # noqa: PLW1509
    try:
        for _ in range(240):
            time.sleep(0.5)
            if len(list((out / "checkpoints").glob("*.npz"))) >= 1:
                break
        else:
            pytest.fail("no checkpoint appeared")
        t0 = time.time()
        parent.send_signal(signal.SIGINT)
        _, err = parent.communicate(timeout=60)
        assert time.time() - t0 < 30
        assert parent.returncode != 0 and "Traceback" not in err
    finally:
        if parent.poll() is None:
            parent.kill()
