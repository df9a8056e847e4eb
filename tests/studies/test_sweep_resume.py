"""Checkpointing: a sweep killed part-way resumes without recomputing, to the same result."""

import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from ayd_ss.studies.sweep import load_sweep, parts_dir, sweep

# 96 one-vehicle tasks: the batched closed form makes each a few ms, and the interrupt must
# land while tasks remain (with 24 tasks the window after the second checkpoint was ~0.15 s)
KS = [3e6, 5e6, 7e6, 1e7, 2e7, 3e7, 5e7, 8e7]
CS = [1e5, 1.5e5, 2e5, 3e5, 5e5, 7e5, 1e6, 1.5e6, 2e6, 3e6, 5e6, 8e6]
SPEEDS = "20:350:2"
SPEED_VALUES = np.arange(20.0, 351.0, 2.0)
ARGV = ["--speed", SPEEDS, "--k", *map(str, KS), "--c", *map(str, CS), "--jobs", "1",
        "--chunk-size", "1", "--no-progress"]


def _cli(out, *extra):
    # SIGINT as at a terminal: a test runner's worker process may ignore it, and a child
    # inherits that (Python then installs no KeyboardInterrupt handler)
    return subprocess.Popen([sys.executable, "-m", "ayd_ss", "sweep", *ARGV, "--out", str(out),
                             *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _interrupt(out, sig, minimum=2, timeout=300.0, extra=()):
    """Start the CLI sweep and send ``sig`` once ``minimum`` chunks are on disk (the
    timeout is generous: on a loaded machine the start-up alone can take 30 s)."""
    proc = _cli(out, *extra)
    parts = parts_dir(out)
    t0 = time.monotonic()
    while len(list(parts.glob("chunk-*.npz"))) < minimum and proc.poll() is None:
        if time.monotonic() - t0 > timeout:
            proc.kill()
            proc.communicate()
            raise AssertionError(f"fewer than {minimum} chunks after {timeout:g} s")
        time.sleep(0.01)
    assert proc.poll() is None, "the sweep finished before it could be interrupted"
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    return proc.returncode, err


def _reference():
    return sweep(SPEED_VALUES, k=KS, c=CS, jobs=1, chunk_size=1)  # the CLI's task layout


def test_killed_sweep_resumes_without_recomputing(tmp_path):
    out = tmp_path / "r.nc"
    code, _ = _interrupt(out, signal.SIGKILL)
    assert code == -signal.SIGKILL
    assert not out.exists()  # no (corrupt) output from a killed run
    parts = parts_dir(out)
    finished = sorted(p.name for p in parts.glob("chunk-*.npz"))
    n = len(KS) * len(CS)
    assert 2 <= len(finished) < n

    # Proof of reuse: a copy whose first finished chunk is doctored (variances x4, so
    # NMV x2) must keep the doctored values; a recomputed chunk would not.
    out2 = tmp_path / "copy.nc"
    shutil.copytree(parts, parts_dir(out2))
    victim = parts_dir(out2) / finished[0]
    with np.load(victim) as z:
        data = {key: z[key] for key in z.files}
    data["vw"] = data["vw"] * 4.0
    np.savez(victim, **data)
    doctored = sweep(SPEED_VALUES, k=KS, c=CS, jobs=1, chunk_size=1, out=out2)

    proc = _cli(out)  # the resumed run, exactly the same command
    stdout, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert f"resumed {len(finished)} of {n} chunks" in err
    assert out.exists() and not parts.exists()

    ref = _reference()
    resumed = load_sweep(out)
    xr.testing.assert_identical(resumed, ref)

    i = int(finished[0].split("-")[1].split(".")[0])  # flat vehicle index (chunk_size 1)
    ki, ci = divmod(i, len(CS))
    sel = dict(k=KS[ki], c=CS[ci])
    np.testing.assert_allclose(doctored.nmv.sel(**sel).values, 2 * ref.nmv.sel(**sel).values,
                               rtol=1e-12)
    xr.testing.assert_identical(doctored.nmv.drop_sel(k=KS[ki]), ref.nmv.drop_sel(k=KS[ki]))


def test_ctrl_c_exits_130_and_says_how_to_resume(tmp_path):
    out = tmp_path / "i.nc"
    # a finer speed grid (the last --speed wins): each task takes about four times longer,
    # so the signal lands while tasks remain even when this process is slow to poll
    code, err = _interrupt(out, signal.SIGINT, minimum=1, extra=("--speed", "20:350:0.5"))
    assert code == 130
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "re-run the same command to resume" in lines[0], err
    assert str(parts_dir(out)) in lines[0]
    assert len(list(parts_dir(out).glob("chunk-*.npz"))) >= 1 and not out.exists()
    assert os.path.isfile(parts_dir(out) / "manifest.json")


def test_finished_sweep_clears_temporaries_of_a_killed_run(tmp_path):
    """A SIGKILL during a chunk write leaves a temporary file; the re-run removes it."""
    from ayd_ss.studies.sweep import parts_dir, sweep

    out = tmp_path / "r.nc"
    parts = parts_dir(out)
    parts.mkdir()
    (parts / ".chunk-00000.npz.tmp-123-abcdef12").write_bytes(b"half a chunk")
    sweep([100.0, 200.0], k=[1e7], c=[5e5], jobs=1, out=out, progress=False)
    assert out.exists() and not parts.exists()


# -- issue 13 item 7: worker lifetime ---------------------------------------------------------
from tests.conftest import children_of as _children  # noqa: E402


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


# Frequency integration costs ~0.6 s per vehicle and speed, so tasks are running when the
# signal comes. Tasks now hold 2 vehicles at 1 speed (~1.2 s); the old layout put 2
# vehicles x 3 speeds (~3.6 s) in each of 3 tasks on 2 workers.
POOL_K = [5e6, 1e7, 2e7, 3e7, 5e7, 1e8]
POOL_SPEEDS = [100.0, 200.0, 300.0]
POOL_ARGV = ["--speed", *map(str, POOL_SPEEDS), "--k", *map(str, POOL_K), "--c", "5e5",
             "--method", "frequency", "--chunk-size", "2", "--jobs", "2", "--no-progress"]


def _pool_sweep(out):
    return subprocess.Popen([sys.executable, "-m", "ayd_ss", "sweep", *POOL_ARGV, "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _wait_for_workers(proc, out, timeout=60.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        workers = _children(proc.pid)
        if len(workers) >= 2 and len(list(parts_dir(out).glob("chunk-*.npz"))) >= 1:
            return workers
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    raise AssertionError("no workers and no finished task in time")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_of_the_main_process_leaves_no_orphan_workers(tmp_path):
    proc = _pool_sweep(tmp_path / "k.nc")
    workers = _wait_for_workers(proc, tmp_path / "k.nc")
    proc.kill()
    proc.wait(timeout=10)
    proc.stdout.close()  # not communicate(): orphaned workers would hold the pipes open
    proc.stderr.close()
    t0 = time.monotonic()
    while any(_alive(w) for w in workers) and time.monotonic() - t0 < 5.0:
        time.sleep(0.05)
    left = [w for w in workers if _alive(w)]
    for w in left:  # do not leave them running if the test fails
        os.kill(w, signal.SIGKILL)
    assert not left, "worker processes outlived their parent"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigint_stops_the_workers_within_2_s_and_keeps_finished_tasks(tmp_path):
    out = tmp_path / "i.nc"
    proc = _pool_sweep(out)
    workers = _wait_for_workers(proc, out)
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    stopped = time.monotonic() - t0
    while any(_alive(w) for w in workers) and time.monotonic() - t0 < 5.0:
        time.sleep(0.05)
    left = [w for w in workers if _alive(w)]
    for w in left:
        os.kill(w, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert not left
    assert stopped < 2.0, f"took {stopped:.2f} s"
    kept = len(list(parts_dir(out).glob("chunk-*.npz")))
    assert kept >= 1
    # the resumed run computes only the rest and gives the uninterrupted result
    done = subprocess.run([sys.executable, "-m", "ayd_ss", "sweep", *POOL_ARGV, "--out",
                           str(out)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert f"resumed {kept} of" in done.stderr
    got = load_sweep(out)
    assert bool((got.status == "ok").all())
    # nothing lost or doubled: every value equals the exact route (independent of the
    # frequency integration to 1e-6)
    ref = sweep(POOL_SPEEDS, k=POOL_K, c=5e5, jobs=1)
    np.testing.assert_allclose(got.nmv, ref.nmv, rtol=1e-6)
