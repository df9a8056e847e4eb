"""``ayd-ss sweep --scheduler``: a dask cluster runs the tasks, this process the files."""

import signal
import subprocess
import sys
import time

import distributed  # in the test extra: a missing dask must fail CI, not skip
import numpy as np
import pytest
import xarray as xr

import ayd_ss.cli.sweep as cli_sweep
from ayd_ss.cli import main
from ayd_ss.studies.sweep import load_sweep, parts_dir, sweep

# every dask.distributed cluster starts an HTTP server on port 8787 (with the dashboard
# off too): the clusters of these tests run in one xdist worker, one at a time
pytestmark = pytest.mark.xdist_group("dask_cluster")


@pytest.fixture(scope="module")
def address():
    """A scheduler reachable over TCP, its one worker a thread of this process."""
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        yield cluster.scheduler_address


def _one_line_error(capsys, argv, pattern):
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and pattern in lines[0], lines
    return lines[0]


def test_sweep_on_a_cluster_equals_the_local_sweep(address, tmp_path, capsys):
    out = tmp_path / "c.nc"
    argv = ["sweep", "--speed", "100", "250", "--k", "5e6", "1e7", "--c", "2e5", "5e5",
            "--chunk-size", "1", "--no-progress", "--scheduler", address, "--out", str(out)]
    assert main(argv) == 0, capsys.readouterr().err
    assert f"wrote {out}" in capsys.readouterr().out
    xr.testing.assert_identical(load_sweep(out), sweep([100.0, 250.0], k=[5e6, 1e7],
                                                       c=[2e5, 5e5], jobs=1,
                                                       chunk_size=1))


def test_unreachable_scheduler_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli_sweep, "CONNECT_TIMEOUT_S", 1.0)
    msg = _one_line_error(capsys, ["sweep", "--speed", "100", "--scheduler",
                                   "tcp://127.0.0.1:9", "--out", str(tmp_path / "x.nc")],
                          "--scheduler=tcp://127.0.0.1:9 is not allowed: no dask scheduler")
    assert "expected the address of a running scheduler" in msg
    assert not (tmp_path / "x.nc").exists() and not parts_dir(tmp_path / "x.nc").exists()


def test_missing_dask_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails as if absent
    _one_line_error(capsys, ["sweep", "--speed", "100", "--scheduler", "tcp://h:8786",
                             "--out", str(tmp_path / "x.nc")],
                    "dask.distributed is not installed; expected pip install 'ayd-ss[dask]'")


def test_jobs_and_scheduler_together_are_refused(tmp_path, capsys):
    _one_line_error(capsys, ["sweep", "--speed", "100", "--jobs", "2", "--scheduler",
                             "tcp://h:8786", "--out", str(tmp_path / "x.nc")],
                    "--jobs is not allowed with --scheduler")


def test_bad_compress_level_is_one_line(tmp_path, capsys):
    _one_line_error(capsys, ["sweep", "--speed", "100", "--compress", "12", "--out",
                             str(tmp_path / "x.nc")], "--compress=12 is not allowed")


# frequency integration: about 0.6 s per task (one vehicle, one speed), so the run is
# killed with tasks still to do
KILL_ARGV = ["--speed", "150", "300", "--k", "5e6", "1e7", "2e7", "5e7", "--c", "5e5",
             "--method", "frequency", "--chunk-size", "1", "--no-progress"]


def test_killed_cluster_sweep_resumes_with_only_the_rest(address, tmp_path):
    out = tmp_path / "k.nc"
    cmd = [sys.executable, "-m", "ayd_ss", "sweep", *KILL_ARGV, "--scheduler", address,
           "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    parts = parts_dir(out)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120 and proc.poll() is None:
        if len(list(parts.glob("chunk-*.npz"))) >= 2:
            break
        time.sleep(0.02)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=30)
    kept = len(list(parts.glob("chunk-*.npz")))
    assert 2 <= kept < 8 and not out.exists()
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"resumed {kept} of 8 chunks" in done.stderr
    got = load_sweep(out)
    assert bool((got.status == "ok").all())
    # every value, resumed or computed, equals the exact route (frequency to 1e-6)
    ref = sweep([150.0, 300.0], k=[5e6, 1e7, 2e7, 5e7], c=5e5, jobs=1)
    np.testing.assert_allclose(got.nmv, ref.nmv, rtol=1e-6)


@pytest.mark.parametrize("address", ["garbage", "tcp://host:port", "tcp://127.0.0.1:9"])
def test_bad_scheduler_address_fails_fast_in_one_line(tmp_path, address):
    """The real process: no half-built Client whose __del__ waits 20 s and prints a
    traceback at exit."""
    proc = subprocess.run([sys.executable, "-m", "ayd_ss", "sweep", "--speed", "100",
                           "--scheduler", address, "--out", str(tmp_path / "x.nc")],
                          capture_output=True, text=True, timeout=300)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert f"--scheduler={address} is not allowed" in lines[0]
    assert "expected the address of a running scheduler" in lines[0]
