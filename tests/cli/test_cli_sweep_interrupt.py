"""Ctrl-C during ``ayd-ss sweep --jobs 2``: the process ends within 2 s of the signal, with
one line on stderr and exit code 130, every time; the finished tasks stay on disk."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from ayd_ss.studies.sweep import parts_dir

# Frequency integration: about 0.6 s per vehicle and speed, so tasks of one vehicle are
# running on both workers when the signal comes (it is sent as soon as the first task is on
# disk), and most of the twelve are still to do: the sweep cannot have finished.
ARGV = ["--speed", "300", "--k", *(f"{k:.3g}" for k in np.geomspace(5e6, 1e8, 12)),
        "--c", "5e5", "--method", "frequency", "--chunk-size", "1", "--jobs", "2",
        "--no-progress"]
RUNS = 20


from tests.conftest import children_of as _children  # noqa: E402


def _start(out):
    proc = subprocess.Popen([sys.executable, "-m", "ayd_ss", "sweep", *ARGV, "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    return proc, time.monotonic()


def _interrupt(proc, t0: float, out, delay: float):
    # both workers started and a task finished (generous: start-up alone can take 30 s on
    # a loaded machine)
    # (the cheap test first: listing /proc on every poll would compete with the sweep)
    while not (any(parts_dir(out).glob("chunk-*.npz")) and len(_children(proc.pid)) >= 2):
        assert proc.poll() is None, proc.communicate()
        if time.monotonic() - t0 > 600.0:
            proc.kill()
            raise AssertionError(f"no finished task after 600 s: {proc.communicate()}")
        time.sleep(0.01)
    workers = _children(proc.pid)
    time.sleep(delay)  # land the signal at different moments of the run
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        return None, err, workers
    return time.monotonic() - sent, err, (proc.returncode, workers)


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_ctrl_c_ends_within_2_s_with_one_line_every_time(tmp_path):
    failures = []
    for pair in range(0, RUNS, 2):
        # two sweeps at a time (start-up is most of a run): the second is interrupted just
        # after the first, while its own tasks still run; both on a doubly loaded machine
        started = [(run, *_start(tmp_path / f"s{run}.nc")) for run in (pair, pair + 1)]
        for run, proc, t0 in started:
            out = tmp_path / f"s{run}.nc"
            failures += _check(run, out, *_interrupt(proc, t0, out, 0.05 * (run % 8)))
    assert not failures, "\n".join(failures)


def _check(run: int, out, seconds, err, info) -> list[str]:
    """What went wrong in one interrupted run, checked as soon as it has ended."""
    failures = []
    if seconds is None:
        failures.append(f"run {run}: still running 30 s after SIGINT: {err!r}")
        for w in info:
            try:
                os.kill(w, signal.SIGKILL)
            except OSError:
                pass
        return failures
    code, workers = info
    lines = err.strip().splitlines()
    if code != 130 or seconds >= 2.0 or len(lines) != 1 \
            or "re-run the same command to resume" not in lines[0]:
        failures.append(f"run {run}: rc {code}, {seconds:.2f} s, stderr {err!r}")
    left = [w for w in workers if os.path.exists(f"/proc/{w}")
            and open(f"/proc/{w}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"]
    if left:
        failures.append(f"run {run}: workers {left} outlived the sweep")
        for w in left:
            os.kill(w, signal.SIGKILL)
    if not any(parts_dir(out).glob("chunk-*.npz")) or out.exists():
        failures.append(f"run {run}: the finished tasks were not kept")
    return failures
