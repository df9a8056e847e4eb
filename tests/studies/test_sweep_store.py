"""The sweep's file: streamed slab by slab from the checkpoints, chunked, equal to memory."""

import control as ct
import h5py
import numpy as np
import pytest
import xarray as xr

from ayd_ss import Maxwell
from ayd_ss.io import sweep_store as _store
from ayd_ss.studies.sweep import load_sweep, open_sweep, parts_dir, save_sweep, sweep

SPEEDS = [80.0, 150.0, 220.0, 300.0, 350.0]
GRID = dict(speed_kmh=SPEEDS, k=[5e6, 1e7, 2e7, 5e7], c=[1e5, 5e5, 1e6],
            alpha_deg=[0.0, 10.0], modal=True, psd_f_hz=[0.5, 1.0, 4.0],
            track=["low", "high"], index=["nmv", "wz"])


@pytest.fixture(scope="module")
def in_memory():
    return sweep(**GRID, jobs=1)


def _record_slabs(monkeypatch):
    """Wrap the streaming writer's fill callback: the shapes of the slabs it returned."""
    seen = []
    real = _store.write_streamed

    def spy(path, template, large, fill, *a, **kw):
        def recording(*span):
            block = fill(*span)
            seen.append({name: v.shape for name, v in block.items()})
            return block
        return real(path, template, large, recording, *a, **kw)

    monkeypatch.setattr(_store, "write_streamed", spy)
    return seen


def test_streamed_file_equals_the_in_memory_sweep(tmp_path, monkeypatch, in_memory):
    # tiny chunks and slabs: many slabs, tasks that straddle slab boundaries, speed blocks
    monkeypatch.setattr(_store, "CHUNK_BYTES", 256)
    monkeypatch.setattr(_store, "SLAB_BYTES", 2048)
    seen = _record_slabs(monkeypatch)
    out = tmp_path / "s.nc"
    ds = sweep(**GRID, jobs=1, chunk_size=5, out=out)
    assert not parts_dir(out).exists()
    assert len(seen) > 4
    total = sum(in_memory[n].size for n in seen[0])
    assert max(sum(np.prod(s) for s in b.values()) for b in seen) < total / 4
    # returned lazily, from the file
    assert not ds.nmv.variable._in_memory and not ds.psd.variable._in_memory
    same_layout = sweep(**GRID, jobs=1, chunk_size=5)  # the last bit depends on the layout
    xr.testing.assert_identical(ds.load(), same_layout)
    xr.testing.assert_identical(load_sweep(out), same_layout)


def test_file_is_chunked_along_every_dimension_and_codes_the_texts(tmp_path, monkeypatch):
    monkeypatch.setattr(_store, "CHUNK_BYTES", 1024)
    out = tmp_path / "c.nc"
    ds = sweep(**GRID, jobs=1, out=out)
    with h5py.File(out, "r") as f:
        for name in ("nmv", "rms", "rms_wz", "rms_unweighted", "psd", "status"):
            chunks, shape = f[name].chunks, f[name].shape
            assert chunks is not None, name
            assert np.prod(chunks) * f[name].dtype.itemsize <= 1024
            if name != "status":  # 240 one-byte codes fit in one chunk
                assert any(c < n for c, n in zip(chunks, shape))
        assert f["status"].dtype == np.int8  # a code per point, not a string
        table = [t.decode() if isinstance(t, bytes) else t for t in f["status_text"][()]]
    assert "ok" in table
    assert set(np.unique(ds.status.values)) <= set(table)


def test_status_texts_survive_the_file(tmp_path):
    # a failing configuration and long error texts, as in the in-memory sweep
    neg = ct.ss([], [], [], [[0.0, -3e5]], inputs=["delta", "delta_dot"], outputs=["F"])
    kw = dict(speed_kmh=[100.0, 300.0], damper={"good": Maxwell(1e7, 5e5),
                                                 "negative damper": neg}, modal=True)
    mem = sweep(**kw, jobs=1)
    assert mem.status.sel(damper="negative damper").str.startswith("error").all()
    out = tmp_path / "f.nc"
    got = sweep(**kw, jobs=1, out=out, chunk_size=1)
    xr.testing.assert_identical(got.load(), mem)
    back = load_sweep(out)
    assert back.status.dtype == object and back.status.attrs == mem.status.attrs
    xr.testing.assert_identical(back, mem)


def test_save_and_load_of_an_in_memory_dataset(tmp_path, in_memory):
    path = save_sweep(in_memory, tmp_path / "m.nc")
    xr.testing.assert_identical(load_sweep(path), in_memory)
    with open_sweep(path) as lazy:
        assert not lazy.nmv.variable._in_memory
        xr.testing.assert_identical(lazy.load(), in_memory)


def test_compression_shrinks_the_file_and_changes_no_value(tmp_path, in_memory):
    plain = save_sweep(in_memory, tmp_path / "p.nc")
    small = save_sweep(in_memory, tmp_path / "z.nc", compress=6)
    assert small.stat().st_size < plain.stat().st_size
    xr.testing.assert_identical(load_sweep(small), in_memory)
    out = tmp_path / "s.nc"
    ds = sweep(**GRID, jobs=1, out=out, compress=6)
    with h5py.File(out, "r") as f:
        assert f["nmv"].compression == "gzip" and f["nmv"].compression_opts == 6
    xr.testing.assert_identical(ds.load(), in_memory)


@pytest.mark.parametrize("bad", [-1, 10, 2.5, True])
def test_bad_compression_level_is_one_line(bad, tmp_path):
    with pytest.raises(ValueError, match=r"compress=.* is not allowed: expected a gzip level"):
        sweep([100.0], jobs=1, out=tmp_path / "x.nc", compress=bad)


def test_chunk_shape_halves_the_largest_dimension():
    assert _store.chunk_shape((50, 50, 50, 8, 3), 8, target=1 << 20) == (13, 13, 25, 8, 3)
    assert np.prod(_store.chunk_shape((1000, 7), 8, target=4096)) * 8 <= 4096
    assert _store.chunk_shape((10, 100), 8, target=800, fixed={0: 2}) == (2, 50)
    assert _store.chunk_shape((3,), 8, target=1) == (1,)  # never below one element
