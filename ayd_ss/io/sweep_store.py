"""The sweep's files: chunked NetCDF-4 written slab by slab, and text variables as codes.

Layout on disk (``SWEEP_FORMAT`` 3)
    Every data variable of more than one dimension is stored in HDF5 chunks of about
    :data:`CHUNK_BYTES` (1 MiB), cut along every dimension, so a slice along any
    dimension (a speed, a ``k`` value, a point) reads a bounded part of the file; gzip
    compression is optional (``compress=1..9``).
    The text variables ``status`` and ``modal_status`` are stored as integer codes
    into one table of distinct strings, ``status_text`` (dimension ``status_code``):
    a million ``"ok"`` cost one byte each instead of a string each. :func:`open_dataset`
    and :func:`load_dataset` decode them back to the strings, so a dataset read back is
    identical to the one written (:func:`xarray.testing.assert_identical`).
Streaming
    :func:`write_streamed` writes a dataset whose large floating-point variables never
    exist whole in memory: the small part (coordinates, attributes, ``status`` and the
    modal variables) goes through :meth:`xarray.Dataset.to_netcdf`, then the large
    variables are created with :mod:`h5netcdf` and filled slab by slab from a callback,
    each slab a whole number of chunks.
"""

from __future__ import annotations

import math
import os
import uuid
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

import numpy as np

__all__ = ["CHUNK_BYTES", "SLAB_BYTES", "chunk_shape", "encode_text", "open_dataset",
           "load_dataset", "save_dataset", "write_streamed", "atomic_write"]

CHUNK_BYTES = 1 << 20
"""Target size of one HDF5 chunk (bytes)."""
SLAB_BYTES = 16 << 20
"""Target size of the float data written at once by :func:`write_streamed` (bytes)."""
TEXT_VARS = ("status", "modal_status")
TEXT_TABLE = "status_text"
TEXT_DIM = "status_code"
_CODED = "ayd_ss_codes"  # attribute marking a coded text variable: names the table


def atomic_write(path: Path, write: Callable[[Path], None]) -> None:
    """Run ``write(tmp)`` on a temporary name beside ``path``, then :func:`os.replace`."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def chunk_shape(shape: tuple[int, ...], itemsize: int, target: int | None = None,
                fixed: Mapping[int, int] | None = None) -> tuple[int, ...]:
    """Chunk sizes of at most ``target`` bytes: halve the largest free dimension until it fits.

    Parameters
    ----------
    shape : tuple of int
        Array shape.
    itemsize : int
        Bytes per element.
    target : int, optional
        Largest chunk in bytes (default :data:`CHUNK_BYTES`; a dimension is never cut
        below 1).
    fixed : dict, optional
        Axis -> chunk size imposed on that axis.

    Returns
    -------
    tuple of int

    Examples
    --------
    >>> from ayd_ss.io.sweep_store import chunk_shape
    >>> chunk_shape((50, 50, 50, 8, 3), 8)
    (13, 13, 25, 8, 3)
    >>> chunk_shape((10, 3), 8)
    (10, 3)
    """
    target = CHUNK_BYTES if target is None else target
    fixed = dict(fixed or {})
    out = [max(1, min(int(fixed.get(i, n)), n)) for i, n in enumerate(shape)]
    free = [i for i in range(len(shape)) if i not in fixed]
    while math.prod(out) * itemsize > target:
        i = max(free, key=lambda j: out[j], default=None)
        if i is None or out[i] == 1:
            break
        out[i] = math.ceil(out[i] / 2)
    return tuple(out)


def encode_text(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(codes, table) of a text array: ``table[codes]`` gives ``values`` back.

    The codes have the smallest signed integer type that holds them.
    """
    import pandas as pd

    codes, table = pd.factorize(np.asarray(values, dtype=object).ravel(), sort=False)
    dtype = np.int8 if len(table) < 127 else np.int16 if len(table) < 32767 else np.int32
    return (codes.astype(dtype).reshape(np.shape(values)),
            np.asarray([str(t) for t in table], dtype=object))


def _encode(ds):
    """``ds`` with its text variables as codes into one table (for writing)."""
    table: dict[str, int] = {}
    out = ds.copy(deep=False)
    for name in TEXT_VARS:
        if name not in ds or ds[name].dtype.kind not in "OUS":
            continue
        codes, local = encode_text(ds[name].values)
        remap = np.array([table.setdefault(t, len(table)) for t in local] or [0])
        codes = remap[codes] if codes.size else codes
        out[name] = ds[name].copy(data=codes)
        out[name].attrs = {**ds[name].attrs, _CODED: TEXT_TABLE}
    if table:
        n = len(table)
        dtype = np.int8 if n < 127 else np.int16 if n < 32767 else np.int32
        for name in TEXT_VARS:
            if name in out and out[name].attrs.get(_CODED):
                out[name] = out[name].astype(dtype, keep_attrs=True)
        out[TEXT_TABLE] = (TEXT_DIM, np.asarray(list(table), dtype=object))
        out[TEXT_TABLE].attrs["long_name"] = "the distinct texts of status and modal_status"
    return out


def _decode(ds):
    """The inverse of :func:`_encode` (text variables back to strings, table dropped)."""
    if TEXT_TABLE not in ds:
        return ds
    table = np.asarray(ds[TEXT_TABLE].values, dtype=object)
    for name in TEXT_VARS:
        if name in ds and ds[name].attrs.get(_CODED) == TEXT_TABLE:
            codes = np.asarray(ds[name].values)
            attrs = {k: v for k, v in ds[name].attrs.items() if k != _CODED}
            ds[name] = ds[name].copy(data=table[codes])
            ds[name].attrs = attrs
    return ds.drop_vars(TEXT_TABLE)


def _encodings(ds, compress: int, skip: Iterable[str] = ()) -> dict[str, dict]:
    enc: dict[str, dict] = {}
    for name, var in ds.data_vars.items():
        if name in skip or var.ndim == 0 or var.dtype.kind == "O":
            continue
        e: dict = {"chunksizes": chunk_shape(var.shape, var.dtype.itemsize)}
        if compress:
            e.update(zlib=True, complevel=int(compress), shuffle=True)
        enc[name] = e
    return enc


def save_dataset(ds, path: Path, *, engine: str, compress: int = 0) -> None:
    """Write an in-memory dataset (coded texts, chunked variables) atomically."""
    enc = _encode(ds)
    atomic_write(path, lambda tmp: enc.to_netcdf(tmp, engine=engine,
                                                 encoding=_encodings(enc, compress)))


def open_dataset(path: Path, *, engine: str):
    """The dataset at ``path``, lazily: values are read when used (``ds.load()`` reads all).

    The coded text variables are decoded on opening (one small integer per point).
    """
    import xarray as xr

    return _decode(xr.open_dataset(path, engine=engine))


def load_dataset(path: Path, *, engine: str):
    """The dataset at ``path`` read into memory, the file closed."""
    import xarray as xr

    return _decode(xr.load_dataset(path, engine=engine))


def _coordinates_attr(ds, dims: tuple[str, ...]) -> str:
    """What xarray writes as a variable's ``coordinates``: its non-index coordinates."""
    names = [n for n, c in ds.coords.items() if n not in ds.dims and set(c.dims) <= set(dims)]
    return " ".join(sorted(names))


def write_streamed(path: Path, template, large: Mapping[str, tuple[int, int]],
                   fill: Callable[[int, int, int, int], Mapping[str, np.ndarray]],
                   n_rows: int, n_cols: int, *, engine: str, compress: int = 0) -> None:
    """Write ``template`` to ``path`` atomically, its ``large`` variables slab by slab.

    Parameters
    ----------
    path : Path
        The NetCDF-4 file.
    template : xarray.Dataset
        The dataset as it will read back: the large variables may hold placeholders
        (e.g. :func:`numpy.broadcast_to` of NaN): only their dims, shape, dtype and
        attributes are used.
    large : dict
        Name -> (row axis, column axis) of each large variable: the two axes along
        which slabs are cut (e.g. the first vehicle dimension and the speed).
    fill : callable
        ``fill(r0, r1, c0, c1)`` -> name -> the values of rows ``r0:r1`` and columns
        ``c0:c1`` of each large variable (the other axes whole).
    n_rows, n_cols : int
        Lengths of the row and column axes.
    engine : str
        Must be ``"h5netcdf"``.
    compress : int
        gzip level 1-9, 0 for none.
    """
    import h5netcdf

    if engine != "h5netcdf":
        raise ImportError("streaming a sweep to NetCDF needs h5netcdf and h5py "
                          "(pip install h5netcdf h5py)")
    small = _encode(template.drop_vars(list(large)))
    # one chunk length along the row and column axes for every large variable, so every
    # slab is a whole number of chunks of each
    widest = max(large, key=lambda n: template[n].size)
    var = template[widest]
    r_ax, c_ax = large[widest]
    base = chunk_shape(var.shape, var.dtype.itemsize)
    r_chunk, c_chunk = base[r_ax], base[c_ax]
    per_cell = sum(template[n].size // (n_rows * n_cols) * template[n].dtype.itemsize
                   for n in large)
    rows = r_chunk
    cols = n_cols
    while rows * cols * per_cell > SLAB_BYTES and cols > c_chunk:
        cols = max(c_chunk, (cols // 2 // c_chunk) * c_chunk)

    def write(tmp: Path) -> None:
        small.to_netcdf(tmp, engine=engine, encoding=_encodings(small, compress))
        with h5netcdf.File(tmp, "a") as f:
            targets = {}
            for name, (ra, ca) in large.items():
                v = template[name]
                chunks = chunk_shape(v.shape, v.dtype.itemsize,
                                     fixed={ra: r_chunk, ca: c_chunk})
                kw = dict(compression="gzip", compression_opts=int(compress),
                          shuffle=True) if compress else {}
                h = f.create_variable(name, v.dims, dtype=v.dtype, chunks=chunks,
                                      fillvalue=np.nan, **kw)
                for key, val in v.attrs.items():
                    h.attrs[key] = val
                coords = _coordinates_attr(template, v.dims)
                if coords:
                    h.attrs["coordinates"] = coords
                targets[name] = (h, ra, ca)
            for r0 in range(0, n_rows, rows):
                r1 = min(r0 + rows, n_rows)
                for c0 in range(0, n_cols, cols):
                    c1 = min(c0 + cols, n_cols)
                    block = fill(r0, r1, c0, c1)
                    for name, (h, ra, ca) in targets.items():
                        key = [slice(None)] * h.ndim
                        key[ra], key[ca] = slice(r0, r1), slice(c0, c1)
                        h[tuple(key)] = block[name]
                    del block

    atomic_write(path, write)
