"""Sweep datasets: the results of the tasks as a labelled :class:`xarray.Dataset`, in
memory or streamed from the checkpoints into a NetCDF file, and the files' readers."""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...comfort.model import Z95
from ...excitation.track import TrackSpectrum
from ...io import sweep_store as _store
from ...model.vehicle import Vehicle
from .checkpoints import SWEEP_FORMAT, _load_chunk, _part_path
from .plan import _index_weighting, _Plan, _track_A, _track_labels
from .tasks import LINEARISATION_KEYS, _Job, _one_line

_UNITS = {"speed_kmh": "km/h", "k": "N/m", "c": "N s/m", "alpha_deg": "deg", "f_hz": "Hz",
          "track_A": "rad m", "point_xi": "m"}

_NO_UNITS = {"damper_element": "vehicle element with a nonlinear anti-yaw damper law"}


_LONG = {"speed_kmh": "running speed", "k": "anti-yaw damper stiffness",
         "c": "anti-yaw damper damping", "alpha_deg": "anti-yaw damper mounting angle",
         "f_hz": "frequency", "track_A": "ORE B176 roughness coefficient A",
         "point_xi": "longitudinal position of the point (forward positive)"}


@dataclass(frozen=True)
class _Layout:
    """The grid's shape: vehicle dims (flat vehicle index in C order), tracks, speeds."""

    job: _Job
    plan: _Plan
    speeds: np.ndarray
    tracks: list
    track_dim: bool
    points: tuple

    @property
    def nveh(self) -> int:
        return len(self.plan.configs)

    @property
    def vshape(self) -> list[int]:
        return [len(v) for _, v in self.plan.vdims]

    @property
    def vnames(self) -> list[str]:
        return [d for d, _ in self.plan.vdims]

    @property
    def grid_dims(self) -> list[str]:
        """Dims of the arrays as computed: vehicles, track, speed (then per-variable)."""
        return [*self.vnames, "track", "speed_kmh"]


class _Results:
    """The grid's results in memory, filled as tasks finish (each task's data then dropped).

    ``floats=False`` keeps only the status and modal results (the streamed file's
    small part).
    """

    def __init__(self, layout: _Layout, floats: bool = True):
        job = layout.job
        nveh, nt, ns, npt = layout.nveh, len(layout.tracks), len(layout.speeds), \
            len(layout.points)
        nf, nw, nm = len(job.psd_f_hz or ()), len(job.weightings), len(job.modes)
        self.floats = floats
        self.vw = np.full((nveh, nw, nt, ns, npt), np.nan) if floats and job.nmv else None
        self.vu = np.full((nveh, nt, ns, npt), np.nan) if floats and job.nmv else None
        self.psd = np.full((nveh, nt, ns, nf, npt), np.nan) if floats and nf else None
        self.status = np.full((nveh, nt, ns), "", dtype=object)
        self.freq = np.full((nveh, nm), np.nan)
        self.zeta = np.full_like(self.freq, np.nan)
        self.mstat = np.full(nveh, "", dtype=object)
        ne = len(job.elements)
        self.lin = {"c_eq": np.full((nveh, nt, ns, ne), np.nan),
                    "sigma_v": np.full((nveh, nt, ns, ne), np.nan),
                    "lin_error": np.full((nveh, nt, ns), np.nan)} if floats and ne else None

    def add(self, task, data: Mapping[str, np.ndarray]) -> None:
        idx, s0, s1 = task
        a, b = idx[0], idx[-1] + 1  # a task's vehicles are consecutive
        table = np.asarray(data["status_text"], dtype=object)
        self.status[a:b, :, s0:s1] = table[data["status_code"]]
        if s0 == 0:  # the task with the first speed holds the modes
            self.freq[a:b], self.zeta[a:b] = data["freq"], data["zeta"]
            self.mstat[a:b] = table[data["modal_code"]]
        for name in ("vw", "vu", "psd"):
            target = getattr(self, name)
            if target is not None:
                _put(target, name, a, b, s0, s1, data[name])
        for name, target in (self.lin or {}).items():
            _put(target, name, a, b, s0, s1, data[name])

    def fail(self, task, why: str) -> None:
        idx, s0, s1 = task
        self.status[idx[0]:idx[-1] + 1, :, s0:s1] = why
        if s0 == 0:
            self.mstat[idx[0]:idx[-1] + 1] = why


_SPEED_AXIS = {"vw": 3, "vu": 2, "psd": 2,  # speed axis of each computed array
               "c_eq": 2, "sigma_v": 2, "lin_error": 2}


def _put(target, name, a, b, s0, s1, values) -> None:
    key = [slice(a, b)] + [slice(None)] * (target.ndim - 1)
    key[_SPEED_AXIS[name]] = slice(s0, s1)
    target[tuple(key)] = values


def _float_values(job: _Job, vw, vu, psd, lin=None) -> dict[str, tuple[np.ndarray, list[str]]]:
    """name -> (values (vehicles, track, speed, ...), the dims after speed) of each float
    variable, from the variances and PSDs of a block of vehicles and speeds (and, with
    nonlinear dampers, ``lin``: the arrays of :data:`~.tasks.LINEARISATION_KEYS`)."""
    from ...comfort.indices import RIDE_INDICES

    out: dict[str, tuple[np.ndarray, list[str]]] = {}
    if job.nmv:
        for name in job.index:
            rms = np.sqrt(vw[:, job.weightings.index(_index_weighting(name, job.weighting))])
            rms_name = "rms" if name == "nmv" else f"rms_{name}"
            # the registry's formula, on arrays; a failed point (NaN) stays NaN, as the
            # formulas refuse non-finite values
            values = np.full(rms.shape, np.nan)
            ok = np.isfinite(rms)
            if ok.any():
                values[ok] = RIDE_INDICES[name].from_rms(rms[ok])
            out[name] = (values, ["point"])
            out[rms_name] = (rms, ["point"])
        out["rms_unweighted"] = (np.sqrt(vu, out=vu), ["point"])  # vu is not used again
    if job.psd_f_hz:
        out["psd"] = (psd, ["f_hz", "point"])
    if job.elements:
        out["c_eq"] = (lin["c_eq"], ["damper_element"])
        out["sigma_v"] = (lin["sigma_v"], ["damper_element"])
        out["estimated_error"] = (lin["lin_error"], [])
    return out


def _float_shapes(layout: _Layout) -> dict[str, tuple[tuple[int, ...], list[str]]]:
    """Shapes (as computed) and trailing dims of the float variables."""
    job = layout.job
    nt, npt, nf = len(layout.tracks), len(layout.points), len(job.psd_f_hz or ())
    nw = len(job.weightings)
    ne = len(job.elements)
    vals = _float_values(job, np.empty((0, nw, nt, 0, npt)), np.empty((0, nt, 0, npt)),
                         np.empty((0, nt, 0, nf, npt)),
                         {"c_eq": np.empty((0, nt, 0, ne)), "sigma_v": np.empty((0, nt, 0, ne)),
                          "lin_error": np.empty((0, nt, 0))})
    return {name: ((layout.nveh, nt, len(layout.speeds), *a.shape[3:]), extra)
            for name, (a, extra) in vals.items()}


def _dataset(layout: _Layout, res: _Results, floats):
    """The sweep's dataset from the status/modal results and the float variables."""
    import xarray as xr

    job, plan, points, tracks = layout.job, layout.plan, layout.points, layout.tracks
    nt, ns = len(tracks), len(layout.speeds)
    vshape, vnames, grid_dims = layout.vshape, layout.vnames, layout.grid_dims
    order = ["speed_kmh", *vnames] + (["track"] if layout.track_dim else [])

    coords: dict[str, Any] = {"speed_kmh": ("speed_kmh", layout.speeds),
                              "point": [p[0] for p in points],
                              "point_xi": ("point", [p[1] for p in points]),
                              "point_description": ("point", [p[2] for p in points]),
                              "track": ("track", _track_labels(tracks))}
    for name, vals in plan.vdims:
        coords[name] = (name, vals)
    data: dict[str, Any] = {"status": (grid_dims, res.status.reshape(vshape + [nt, ns]))}
    if job.modal:
        nm = len(job.modes)
        coords["mode"] = list(job.modes)
        data["frequency_hz"] = ([*vnames, "mode"], res.freq.reshape(vshape + [nm]))
        data["damping_ratio"] = ([*vnames, "mode"], res.zeta.reshape(vshape + [nm]))
        data["modal_status"] = (vnames, res.mstat.reshape(vshape))
    for name, (a, extra) in floats.items():
        data[name] = (grid_dims + extra, a.reshape(vshape + [nt, ns] + list(a.shape[3:])))
    if job.psd_f_hz:
        coords["f_hz"] = ("f_hz", np.asarray(job.psd_f_hz))
    if job.elements:
        coords["damper_element"] = ("damper_element", list(job.elements))
    ds = xr.Dataset(data, coords=coords)
    if not layout.track_dim:
        ds = ds.isel(track=0, drop=True).assign_coords(track_A=_track_A(tracks[0]))
    ds = ds.transpose(*order, ...)
    _annotate(ds, job, plan)
    return ds


def _write_from_parts(path: Path, layout: _Layout, chunks, parts: Path, attrs, compress):
    """Stream the checkpoints of a finished sweep into a chunked NetCDF file.

    The float variables are written slab by slab (a block of the first vehicle
    dimension and of the speeds, whole chunks of the file); only the status and modal
    results are gathered whole (one small integer or a few floats per point).
    """
    small = _Results(layout, floats=False)
    for i, task in enumerate(chunks):
        small.add(task, _load_chunk(_part_path(parts, i),
                                    ("status_code", "modal_code", "status_text", "freq",
                                     "zeta")))
    shapes = _float_shapes(layout)
    placeholders = {name: (np.broadcast_to(np.nan, shape), extra)
                    for name, (shape, extra) in shapes.items()}
    template = _dataset(layout, small, placeholders)
    template.attrs.update(attrs)
    del small
    job = layout.job
    vshape, vnames = layout.vshape, layout.vnames
    per_row = math.prod(vshape[1:])  # flat vehicles per index of the first vehicle dim
    large = {name: (template[name].dims.index(vnames[0]),
                    template[name].dims.index("speed_kmh")) for name in shapes}
    spans = [(idx[0], idx[-1] + 1, s0, s1) for idx, s0, s1 in chunks]
    cache: dict[int, dict] = {}
    need = {"vw", "vu"} if job.nmv else set()
    need |= {"psd"} if job.psd_f_hz else set()
    need |= set(LINEARISATION_KEYS) if job.elements else set()

    def fill(r0, r1, c0, c1):
        a, b = r0 * per_row, r1 * per_row
        nt, npt, nf = len(layout.tracks), len(layout.points), len(job.psd_f_hz or ())
        ne = len(job.elements)
        shp = {"vw": (b - a, len(job.weightings), nt, c1 - c0, npt),
               "vu": (b - a, nt, c1 - c0, npt), "psd": (b - a, nt, c1 - c0, nf, npt),
               "c_eq": (b - a, nt, c1 - c0, ne), "sigma_v": (b - a, nt, c1 - c0, ne),
               "lin_error": (b - a, nt, c1 - c0)}
        buf = {name: np.full(shp[name], np.nan) if name in need else None for name in shp}
        used = set()
        for i, (ta, tb, ts0, ts1) in enumerate(spans):
            va, vb, sa, sb = max(a, ta), min(b, tb), max(c0, ts0), min(c1, ts1)
            if va >= vb or sa >= sb:
                continue
            if i not in cache:
                cache[i] = _load_chunk(_part_path(parts, i), need)
            used.add(i)
            for name in need:
                src = cache[i][name]
                key = [slice(va - ta, vb - ta)] + [slice(None)] * (src.ndim - 1)
                key[_SPEED_AXIS[name]] = slice(sa - ts0, sb - ts0)
                _put(buf[name], name, va - a, vb - a, sa - c0, sb - c0, src[tuple(key)])
        for i in set(cache) - used:  # keep only what the next slab may share
            del cache[i]
        vals = _float_values(job, buf["vw"], buf["vu"], buf["psd"], buf)
        out = {}
        for name, (v, extra) in vals.items():
            src_dims = layout.grid_dims + extra
            v = v.reshape([r1 - r0, *vshape[1:], *v.shape[1:]])
            if not layout.track_dim:
                v = v.take(0, axis=src_dims.index("track"))
                src_dims = [d for d in src_dims if d != "track"]
            out[name] = np.transpose(v, [src_dims.index(d) for d in template[name].dims])
        return out

    path.parent.mkdir(parents=True, exist_ok=True)
    _store.write_streamed(path, template, large, fill, vshape[0], len(layout.speeds),
                          engine=_engine(), compress=compress)


def _annotate(ds, job, plan) -> None:
    for name in list(ds.coords):
        if name in _UNITS:
            ds[name].attrs.update(units=_UNITS[name], long_name=_LONG[name])
        elif name == "track" and ds[name].dtype.kind == "f":
            ds[name].attrs.update(units="rad m", long_name="ORE B176 roughness coefficient A")
        elif name == "track":
            ds[name].attrs.update(long_name="track spectrum")
    ds["point"].attrs["long_name"] = "output point of the vehicle description"
    for name, text in _NO_UNITS.items():
        if name in ds.coords:
            ds[name].attrs["long_name"] = text
    for name, _ in plan.vdims:
        if name not in _UNITS and name != "damper":
            ds[name].attrs["long_name"] = f"damper parameter {name} (SI units)"
    var_attrs = {
        "nmv": {"units": "1", "long_name": "comfort index NMV_z = 6 Phi^-1(0.95) a_w "
                "(EN 12299, Gaussian form)"},
        "rms": {"units": "m s-2", "long_name": f"{job.weighting} Wab-weighted RMS vertical "
                "acceleration a_w"},
        "rms_unweighted": {"units": "m s-2", "long_name": "RMS vertical acceleration"},
        "psd": {"units": "m2 s-4 Hz-1", "long_name": "one-sided PSD of the "
                + ("weighted " if job.psd_weighted else "") + "vertical acceleration"},
        "frequency_hz": {"units": "Hz", "long_name": "damped carbody eigenfrequency "
                         "Im(lambda)/2pi"},
        "damping_ratio": {"units": "1", "long_name": "modal damping ratio"},
        "status": {"long_name": "'ok', 'warning: ...' or 'error: ...' (values then NaN)"},
        "modal_status": {"long_name": "'ok', 'warning: ...' or 'error: ...'"},
        "c_eq": {"units": "N s/m", "long_name": "Gaussian equivalent damping E[f'(v)] of the "
                 "element's nonlinear dashpot at the point (NaN: a linear law)"},
        "sigma_v": {"units": "m s-1", "long_name": "RMS dashpot velocity of the element in the "
                    "equivalent linear vehicle"},
        "estimated_error": {"units": "1", "long_name": "estimated relative error of the "
                            "equivalent-linear weighted RMS (it reads low; largest over the "
                            "dampers); the status warns above warn_threshold"},
    }
    from ...comfort.indices import RIDE_INDICES
    from ...weighting.filters import WEIGHTINGS

    for name in job.index:
        if name == "nmv" or name not in ds:
            continue
        ix = RIDE_INDICES[name]
        wname = getattr(WEIGHTINGS[ix.weighting], "name", ix.weighting)
        var_attrs[name] = {"units": "1" if ix.unit == "-" else ix.unit.replace("/s^2", " s-2"),
                           "long_name": f"ride index {ix.symbol} ({name}) from the "
                           f"{ix.weighting}-weighted RMS"}
        var_attrs[f"rms_{name}"] = {"units": "m s-2", "long_name": f"{ix.weighting} ({wname})"
                                    "-weighted RMS vertical acceleration a_w"}
    for name, attrs in var_attrs.items():
        if name in ds:
            ds[name].attrs.update(attrs)
    if "estimated_error" in ds:
        from ...comfort.equivalent_linear import WARN_ERROR

        ds["estimated_error"].attrs["warn_threshold"] = WARN_ERROR
    ds.attrs.update({
        "title": "ayd_ss sweep: vertical ride comfort with anti-yaw dampers",
        "reference": "Dumitriu & Stanica, Applied Sciences 10, 8167 (2020)",
        **_method_attrs(job),
        "weighting": job.weighting,
        **({} if job.index == ("nmv",) else {"indices": " ".join(job.index)}),
        "tracks": ", ".join(f"{t.name or 'A'}={t.A:g} rad m" if isinstance(t, TrackSpectrum)
                            else str(getattr(t, "name", "") or t) for t in job.tracks),
        "Z95": Z95, "format": SWEEP_FORMAT,
        "vehicle": _vehicle_text(job.vehicle),
        **{key: (v if isinstance(v, (str, float, int)) else str(v))
           for key, v in plan.attrs.items()},
    })


def _method_attrs(job: _Job) -> dict[str, Any]:
    """The dataset's ``method``: ``"equivalent-linear"`` when a damper of the grid is
    nonlinear (its linear ones, if any, then by ``linear_method``)."""
    if not job.elements:
        return {"method": job.method}
    from ...comfort.equivalent_linear import TOLERANCE

    return {"method": "equivalent-linear", "linear_method": job.method,
            "linearisation": "Gaussian statistical linearisation of each nonlinear dashpot, "
                             f"c_eq = E[f'(v)], fixed point to a relative {TOLERANCE:g}"}


def _vehicle_text(vehicle: Vehicle) -> str:
    """The base vehicle as a vehicle file without its damper (the grid sets the dampers),
    so a dataset says which vehicle made it: ``vehicle_from_toml(ds.attrs["vehicle"])``."""
    from ...model.vehicle_file import vehicle_to_toml

    try:
        return vehicle_to_toml(dataclasses.replace(vehicle, damper=None))
    except Exception as exc:  # a vehicle the file format cannot hold (a subclass, say)
        return f"{type(vehicle).__name__} (not writable as a vehicle file: {_one_line(exc)})"


def _engine() -> str:
    """The NetCDF-4 engine: h5netcdf (needs h5py), else netCDF4."""
    import importlib.util

    if importlib.util.find_spec("h5netcdf") and importlib.util.find_spec("h5py"):
        return "h5netcdf"
    if importlib.util.find_spec("netCDF4"):
        return "netcdf4"
    raise ImportError("writing NetCDF needs h5netcdf with h5py (pip install h5netcdf h5py) "
                      "or netCDF4")


def save_sweep(ds, path: str | os.PathLike, *, compress: int = 0) -> Path:
    """Write a sweep dataset to chunked NetCDF-4 atomically (a temporary file, then
    :func:`os.replace`).

    Variables are stored in chunks of about 1 MiB cut along every dimension; ``status``
    and ``modal_status`` as codes into a table of their distinct texts (decoded again by
    :func:`load_sweep` and :func:`open_sweep`). ``compress`` is a gzip level (1-9; 0,
    the default, for none).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _store.save_dataset(ds, path, engine=_engine(), compress=_compress_level(compress))
    return path


def _compress_level(compress) -> int:
    if isinstance(compress, bool) or not isinstance(compress, (int, np.integer)) \
            or not 0 <= compress <= 9:
        raise ValueError(f"compress={compress!r} is not allowed: expected a gzip level, an "
                         "integer in [0, 9] (0: no compression)")
    return int(compress)


def _existing(path) -> Path:
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"path={str(path)!r} is not allowed: expected an existing NetCDF file")
    return path


def load_sweep(path: str | os.PathLike):
    """Read a sweep dataset written by :func:`sweep` or :func:`save_sweep` into memory.

    The file is closed on return. See :func:`open_sweep` for the lazy form.
    """
    return _store.load_dataset(_existing(path), engine=_engine())


def open_sweep(path: str | os.PathLike):
    """Open a sweep dataset lazily: values are read from the file when used.

    ``ds.load()`` reads everything into memory; ``ds.close()`` closes the file. The
    ``status`` texts are decoded on opening (one small integer per point on disk).
    """
    return _store.open_dataset(_existing(path), engine=_engine())
