"""The sweep on a dask.distributed cluster (the optional ``dask`` extra)."""

import concurrent.futures as cf
import time

import distributed  # in the test extra: a missing dask must fail CI, not skip
import numpy as np
import pytest
import xarray as xr

import ayd_ss.studies.sweep.api as sweep_api
import ayd_ss.studies.sweep.tasks as sweep_tasks
from ayd_ss.studies.sweep import parts_dir, sweep

# every dask.distributed cluster starts an HTTP server on port 8787 (with the dashboard
# off too): the clusters of these tests run in one xdist worker, one at a time
pytestmark = pytest.mark.xdist_group("dask_cluster")


def test_dask_executor_equals_serial(tmp_path):
    kw = dict(speed_kmh=[100.0, 250.0, 300.0], k=[5e6, 1e7], c=[1e5, 5e5, 1e6], chunk_size=2)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        ds = sweep(**kw, executor=client.get_executor(), out=tmp_path / "d.nc")
    xr.testing.assert_identical(ds, sweep(**kw, jobs=1))
    assert (tmp_path / "d.nc").is_file()


def test_a_client_itself_is_accepted_as_executor():
    kw = dict(speed_kmh=[120.0, 300.0], k=[5e6, 1e7], c=5e5, chunk_size=1)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1,
                            dashboard_address=None) as client:
        ds = sweep(**kw, executor=client)
    xr.testing.assert_identical(ds, sweep(**kw, jobs=1))
    assert bool((ds.status == "ok").all())


# -- checkpoints and resume on a cluster (issue 15 item 3) -----------------------------------
class _Counting(cf.Executor):
    """Delegates to ``inner``, counting the tasks submitted."""

    def __init__(self, inner):
        self.inner, self.submitted = inner, 0

    def submit(self, fn, /, *args, **kwargs):
        self.submitted += 1
        return self.inner.submit(fn, *args, **kwargs)


GRID = dict(speed_kmh=[80.0, 160.0, 240.0, 320.0], k=[5e6, 1e7, 2e7, 5e7], c=[2e5, 5e5, 1e6],
            chunk_size=1, modal=True)


_REAL_RUN_CHUNK = sweep_tasks._run_chunk
_STARTED: list[int] = []


def _slow_after_three(*args, **kwargs):
    """``_run_chunk``, sleeping 0.3 s from the fourth task on. Module level, so that dask
    pickles it by reference and every task shares ``_STARTED`` (a closure would be pickled
    by value, its counter copied per task)."""
    _STARTED.append(1)
    if len(_STARTED) > 3:
        time.sleep(0.3)
    return _REAL_RUN_CHUNK(*args, **kwargs)


def test_interrupted_dask_sweep_resumes_with_only_the_rest(tmp_path, monkeypatch):
    out = tmp_path / "d.nc"
    n = 4 * 3  # one vehicle per task
    real_save = sweep_api._save_chunk
    saved = []

    def save_then_interrupt(parts, i, data, run_id):
        real_save(parts, i, data, run_id)
        saved.append(i)
        if len(saved) == 3:  # Ctrl-C in the caller while the cluster runs the rest
            raise KeyboardInterrupt

    # Tasks after the third take 0.3 s each: without that, a fast worker could finish all
    # of them before the interrupt, and the run would not be interrupted part-way.
    real_run = sweep_tasks._run_chunk
    _STARTED.clear()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        monkeypatch.setattr(sweep_api, "_save_chunk", save_then_interrupt)
        monkeypatch.setattr(sweep_tasks, "_run_chunk", _slow_after_three)
        with pytest.raises(KeyboardInterrupt):
            sweep(**GRID, executor=client, out=out)
        monkeypatch.setattr(sweep_api, "_save_chunk", real_save)
        monkeypatch.setattr(sweep_tasks, "_run_chunk", real_run)
        kept = sorted(p.name for p in parts_dir(out).glob("chunk-*.npz"))
        assert 3 <= len(kept) < n and not out.exists()
        # pure=False as sweep() makes it for a Client: a resubmitted key of a task
        # cancelled by the interrupt would otherwise come back cancelled
        counting = _Counting(client.get_executor(pure=False))
        ds = sweep(**GRID, executor=counting, out=out)
    assert counting.submitted == n - len(kept)  # only the rest was computed
    assert not parts_dir(out).exists()
    xr.testing.assert_identical(ds.load(), sweep(**GRID, jobs=1))


def test_a_worker_with_another_version_is_refused(tmp_path, monkeypatch):
    kw = dict(speed_kmh=[120.0, 300.0], k=[5e6, 1e7], c=5e5, chunk_size=1)
    real = sweep_tasks._run_chunk

    def old_worker(*args):
        data = real(*args)
        data["version"] = np.array("0.0.1")
        return data

    monkeypatch.setattr(sweep_tasks, "_run_chunk", old_worker)
    with cf.ThreadPoolExecutor(1) as pool:
        ds = sweep(**kw, executor=pool, out=tmp_path / "v.nc")
    assert not (tmp_path / "v.nc").exists()  # nothing written from a foreign worker
    assert all("the worker runs ayd_ss 0.0.1" in s for s in ds.status.values.ravel())
    assert np.isnan(ds.nmv.values).all()


def test_dask_executors_get_a_key_per_submission():
    from ayd_ss.studies._workers import as_executor

    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1,
                            dashboard_address=None) as client:
        for given in (client, client.get_executor(), client.get_executor(retries=1)):
            ex = as_executor(given)
            assert ex._kwargs["pure"] is False
            a, b = ex.submit(sum, [1, 2]), ex.submit(sum, [1, 2])
            assert a.result() == b.result() == 3
        assert as_executor(client.get_executor(retries=1))._kwargs["retries"] == 1
