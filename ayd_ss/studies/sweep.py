"""Parameter sweeps: NMV_z, PSDs and eigenfrequencies over grids, in parallel, resumable.

:func:`sweep` evaluates the comfort chain over any grid of speed, anti-yaw damper
stiffness ``k`` and damping ``c`` (or any damper model and its own parameters),
mounting angle and track, for any base vehicle (``vehicle=``, default the paper's
reference vehicle), and returns an :class:`xarray.Dataset` with labelled dimensions and
units. The ``point`` dimension holds the vehicle description's output points
(``vehicle.description.points``: ``C``, ``B1``, ``B2`` for the reference vehicle).

What and how
    :class:`SweepSpec` (frozen) says what to compute: speeds, the damper/angle grid, the
    base vehicle, track, method, weighting and the optional outputs. :class:`Execution`
    (frozen) says how: executor, jobs, chunking, checkpoint file, resume, progress.
    :func:`run_sweep` takes the two; :func:`sweep` is the keyword form of the same call.
How the work is cut
    Configurations that share a vehicle (same damper and angle) are evaluated at every
    speed together. With the exact method and Maxwell dampers (the ``k`` x ``c`` grid, a
    list of Maxwell models) a task's vehicles x speeds go through one call of the
    batched closed form :func:`ayd_ss.comfort.batched.grid_variances` per track (one
    stacked eigendecomposition per configuration, no ComfortModel); the configurations it
    refuses (its robust fallback) or that warn are evaluated one by one instead, so
    their values, status and warnings are those of the per-configuration path
    (:data:`BATCHED` = ``False`` forces that path; both agree to 1e-9). Otherwise each
    vehicle builds one :class:`~ayd_ss.comfort.model.ComfortModel` and evaluates every
    speed with :meth:`~ayd_ss.comfort.model.ComfortModel.variances_batch`. PSDs and the
    modal analysis are per vehicle. A task is a chunk of vehicles and, for the costly
    methods (``"frequency"``, ``"pade"``), a block of speeds, sized from the method's
    cost to about half a second of work (:func:`chunk_layout`), so progress and
    checkpoints stay fine-grained with any method. A task returns plain arrays (texts
    as codes into a small table); the calling process takes them as they finish.
Memory
    Without ``out`` the result arrays are allocated once for the whole grid and each
    finished task is copied into them and dropped. With ``out`` a finished task goes to
    its checkpoint file and leaves memory; at the end the checkpoints are streamed into
    the output file slab by slab (a block of the first vehicle dimension and of the
    speeds, whole chunks of the file, at most about 16 MB of values at once), so the
    grid's float variables never exist whole in memory; only ``status`` (one small
    integer per point) and the modal results are gathered whole.
Output file
    NetCDF-4 (HDF5, written with h5netcdf): every variable in chunks of about 1 MiB
    cut along every dimension, so a slice along any dimension reads a bounded part of
    the file; gzip with ``compress=1..9``; ``status`` and ``modal_status`` as integer
    codes into a table of their distinct texts, decoded by :func:`load_sweep` and
    :func:`open_sweep` (see :mod:`ayd_ss.io.sweep_store`). The dataset returned by a sweep
    with ``out`` is opened *lazily* from that file: values are read when used;
    ``ds.load()`` reads them all into memory, ``ds.close()`` closes the file.
Checkpoints
    With ``out="results.nc"`` each finished task goes to ``results.nc.parts/`` (one
    ``.npz`` per task, written atomically) beside a manifest keyed by a hash of the
    grid. Re-running the same sweep with the same ``out`` after an interruption (Ctrl-C,
    a kill) finds the finished tasks and computes only the rest; the final dataset is
    the one an uninterrupted run gives. The final file is written to a temporary name
    and moved into place with :func:`os.replace`, so no half-written output ever exists,
    and the parts directory is then removed.
Workers
    The default pool's workers exit when the calling process dies (even by SIGKILL) and
    ignore SIGINT; on Ctrl-C the caller keeps every finished task, terminates the workers
    at once and re-raises :class:`KeyboardInterrupt` (see :mod:`ayd_ss.studies._workers`).
A dask cluster
    ``executor`` may be a ``dask.distributed.Client`` (or its ``get_executor()``), of a
    local or a real cluster::

        from distributed import Client
        client = Client("tcp://scheduler:8786")   # the scheduler's address
        ds = sweep(speeds, k=ks, c=cs, alpha_deg=alphas, executor=client, out="grid.nc")

    (``ayd-ss sweep --scheduler tcp://scheduler:8786`` on the command line.) The
    workers need the same ``ayd_ss`` version installed (and its dependencies): a task
    is the function ``_run_chunk`` of this module, sent by reference, with its vehicles
    and speeds; each result carries the worker's version and a task from another
    version is refused (``status`` ``"error: task failed: the worker runs ..."``). Only
    the calling process touches files: it writes every checkpoint as a result arrives
    and the final file, so the workers need no shared filesystem, and an interrupted
    cluster run resumes like a local one. Tasks are submitted with ``pure=False`` (a
    key per submission), so a re-run after an interrupt never meets the cancelled
    tasks of the previous run.
Failures
    A configuration that fails (an unstable vehicle, a variance that is not physical)
    is recorded in the ``status`` variable (``"ok"``, ``"warning: ..."`` or
    ``"error: ..."``) with NaN values; it never stops the sweep.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import itertools
import json
import logging
import math
import os
import sys
import uuid
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._threads import single_threaded_blas
from .._units import kmh_to_ms
from .._validation import in_range, one_of, positive, positive_int
from .._version import __version__
from ..comfort.model import Z95, ComfortModel
from ..dampers import DamperModel, Maxwell, damper_from_params
from ..dampers.registry import damper_label
from ..excitation.track import TrackSpectrum
from ..io import sweep_store as _store
from ..io.sweep_store import atomic_write as _atomic_write
from ..io.sweep_store import encode_text
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle
from ._workers import as_executor, process_pool, stop_pool

__all__ = ["sweep", "run_sweep", "SweepSpec", "Execution", "chunk_layout", "load_sweep",
           "open_sweep", "save_sweep", "parts_dir", "SWEEP_FORMAT"]

SWEEP_FORMAT = 3
"""Version of the checkpoint and dataset layout (part of the grid hash)."""

BATCHED = True
"""Evaluate the exact variances of Maxwell damper grids with the batched closed form
(:func:`ayd_ss.comfort.batched.grid_variances`, one call per task); ``False``: one
:class:`~ayd_ss.comfort.model.ComfortModel` per configuration. Both agree to 1e-9."""

MODES = ("bounce", "pitch", "bending")
"""Carbody modes of the reference vehicle; a sweep takes its modes from its vehicle
(:func:`ayd_ss.model.modal.carbody_modes`)."""

log = logging.getLogger(__name__)

_UNITS = {"speed_kmh": "km/h", "k": "N/m", "c": "N s/m", "alpha_deg": "deg", "f_hz": "Hz",
          "track_A": "rad m", "point_xi": "m"}
_LONG = {"speed_kmh": "running speed", "k": "anti-yaw damper stiffness",
         "c": "anti-yaw damper damping", "alpha_deg": "anti-yaw damper mounting angle",
         "f_hz": "frequency", "track_A": "ORE B176 roughness coefficient A",
         "point_xi": "longitudinal position of the point (forward positive)"}

# Seconds of work, measured on the 2-core development machine (benchmarks/bench_report.py
# prints the sweep timings): a vehicle's set-up, one speed by each variance method, one
# PSD frequency at one speed. Only their ratios matter: they size the tasks.
_COST_VEHICLE_S = 2e-3
_COST_SPEED_S = {"exact": 3e-5, "pade": 1.0, "frequency": 0.6}
_COST_SPEED_UNKNOWN_S = 1.0  # a method registered later: assume it is slow
_COST_PSD_S = 2e-5
# the batched closed form (exact, Maxwell): per configuration and per point, measured with
# benchmarks/bench_grid.py; a modal analysis per vehicle
_COST_BATCHED_VEHICLE_S = 1e-4
_COST_BATCHED_SPEED_S = 2.5e-5
_COST_MODAL_S = 2e-3
TASK_SECONDS = 0.5
"""Target work per task (and per checkpoint)."""
MAX_VEHICLES_PER_TASK = 64
MAX_BATCHED_VEHICLES_PER_TASK = 1024


def _methods() -> tuple[str, ...]:
    """The variance methods (the comfort registry; the one place sweep reads it)."""
    from ..comfort.model import METHODS

    return tuple(METHODS)


def _weightings() -> tuple[str, ...]:
    """The Wb parameter sets (the weighting registry; the one place sweep reads it)."""
    from ..weighting.filters import WEIGHTINGS

    return tuple(WEIGHTINGS)


def _indices() -> tuple[str, ...]:
    """The ride indices (the index registry; the one place sweep reads it)."""
    from ..comfort.indices import RIDE_INDICES

    return tuple(RIDE_INDICES)


def _index_tuple(index) -> tuple[str, ...]:
    """``index`` (a name or a list of names) as distinct registry names."""
    names = [index] if isinstance(index, str) else list(index) \
        if isinstance(index, (list, tuple)) else None
    if not names:
        raise ValueError(f"index={index!r} is not allowed: expected a name or a non-empty list "
                         f"of names of {list(_indices())}")
    out = tuple(one_of("index", n, _indices()) for n in names)
    if len(set(out)) != len(out):
        raise ValueError(f"index={index!r} is not allowed: expected distinct names")
    return out


def _index_weighting(index: str, weighting: str) -> str:
    """The weighting of ``index``: NMV takes the sweep's ``weighting``, the others their own."""
    from ..comfort.indices import RIDE_INDICES

    return weighting if index == "nmv" else RIDE_INDICES[index].weighting


def _job_weightings(index: tuple[str, ...], weighting: str) -> tuple[str, ...]:
    """Distinct weightings of the indices ``index``, in order."""
    return tuple(dict.fromkeys(_index_weighting(i, weighting) for i in index))


def _configured_vehicle(base: Vehicle, damper, alpha_deg: float) -> Vehicle:
    """``base`` with the grid's anti-yaw damper and mounting angle (degrees).

    The one place where the sweep builds a vehicle.
    """
    return dataclasses.replace(base, damper=damper, alpha_deg=float(alpha_deg))


def _point_info(vehicle: Vehicle) -> tuple[tuple[str, float, str], ...]:
    """(name, xi, description) of each output point of the vehicle's description."""
    return tuple((str(p.name), float(p.xi), str(getattr(p, "description", "") or p.name))
                 for p in vehicle.description.points)


def _vehicle_key(vehicle: Vehicle) -> str:
    """A stable text for the checkpoint hash: the vehicle's fields, not its caches."""
    varied = ("damper", "alpha", "alpha_deg")  # set by the grid
    return repr([(f.name, repr(getattr(vehicle, f.name)))
                 for f in dataclasses.fields(vehicle) if f.name not in varied])


# ---------------------------------------------------------------------------------------------
# the worker side: top-level, picklable
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Job:
    """Everything a task needs besides its vehicles (pickled once per task)."""

    vehicle: Vehicle  # the base vehicle; the grid sets its damper and angle
    points: tuple[str, ...]
    speeds_kmh: tuple[float, ...]
    tracks: tuple[TrackSpectrum, ...]
    method: str
    weighting: str
    nmv: bool
    psd_f_hz: tuple[float, ...] | None
    psd_weighted: bool
    modal: bool
    index: tuple[str, ...] = ("nmv",)
    modes: tuple[str, ...] = ("bounce", "pitch", "bending")  # the vehicle's carbody modes
    batched: bool = True  # exact Maxwell variances by the batched closed form

    @property
    def weightings(self) -> tuple[str, ...]:
        """Distinct weightings of the indices, in order (one ComfortModel each)."""
        return _job_weightings(self.index, self.weighting)


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")


def _valid(v: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(v)) and np.all(v > 0))


def _vehicle_result(job: _Job, damper, alpha_deg: float, s0: int, s1: int,
                    modal: bool, variances: bool = True) -> dict[str, np.ndarray]:
    """One vehicle at the speeds ``s0:s1`` (and its modes when ``modal``); without
    ``variances`` only the modes and PSDs (the variances come from the batched path)."""
    nt, ns, npt = len(job.tracks), s1 - s0, len(job.points)
    nf = len(job.psd_f_hz) if job.psd_f_hz is not None else 0
    nw = len(job.weightings)
    res = {
        "vw": np.full((nw, nt, ns, npt), np.nan), "vu": np.full((nt, ns, npt), np.nan),
        "status": np.full((nt, ns), "ok", dtype=object),
        "psd": np.full((nt, ns, nf, npt), np.nan),
        "freq": np.full(len(job.modes), np.nan), "zeta": np.full(len(job.modes), np.nan),
        "modal_status": np.array("ok", dtype=object),
    }
    speeds = np.array([kmh_to_ms(v) for v in job.speeds_kmh[s0:s1]])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            veh = _configured_vehicle(job.vehicle, damper, alpha_deg)
        except Exception as exc:  # a failed vehicle is a result, not a crash
            res["status"][:] = "error: " + _one_line(exc)
            res["modal_status"] = np.array("error: " + _one_line(exc), dtype=object)
            return res
        if modal:  # eigenfrequencies exist even when the vehicle is unstable
            from ..model.modal import modal_analysis

            try:
                ma = modal_analysis(veh)
                res["freq"] = np.array([ma[m].frequency_hz for m in job.modes])
                res["zeta"] = np.array([ma[m].damping_ratio for m in job.modes])
            except Exception as exc:
                res["modal_status"] = np.array("error: " + _one_line(exc), dtype=object)
        models: dict[str, ComfortModel] = {}  # one per weighting of the indices
        variances = variances and job.nmv
        needed = (job.weightings if variances else ()) + ((job.weighting,) if nf else ())
        if ns:
            try:
                for w in dict.fromkeys(needed):
                    models[w] = ComfortModel(veh, weighting=w)
            except Exception as exc:
                res["status"][:] = "error: " + _one_line(exc)
                return _note_warnings(res, caught)
        for it, spec in enumerate(job.tracks):
            if not models:
                break
            if variances:
                for iw, w in enumerate(job.weightings):
                    _variances(models[w], job, spec, speeds, res, it, iw)
            model = models.get(job.weighting)
            for js, v in enumerate(speeds):
                if not nf or not str(res["status"][it, js]).startswith("ok"):
                    continue
                try:
                    G = model.psd(np.asarray(job.psd_f_hz), float(v), spec,
                                  weighted=job.psd_weighted)
                    if not np.all(np.isfinite(G)):
                        raise ValueError("the PSD is not finite")
                    res["psd"][it, js] = G
                except Exception as exc:
                    res["status"][it, js] = "error: " + _one_line(exc)
    return _note_warnings(res, caught)


def _note_warnings(res, caught):
    if caught:
        note = "warning: " + "; ".join(sorted({str(w.message).splitlines()[0] for w in caught}))
        res["status"][res["status"] == "ok"] = note
        if str(res["modal_status"]) == "ok":
            res["modal_status"] = np.array(note, dtype=object)
    return res


def _variances(model, job: _Job, spec, speeds, res, it, iw=0) -> None:
    """Variances of weighting ``iw`` (the unweighted ones are the same for every weighting)."""
    if job.method == "exact":
        try:
            vw, vu = model.variances_batch(speeds, spec)
            if _valid(vw) and _valid(vu):
                res["vw"][iw, it], res["vu"][it] = vw, vu
                return
        except Exception:  # locate the failing speeds one by one below
            pass
    for js, v in enumerate(speeds):
        try:
            vw, vu = model.variances(float(v), spec, method=job.method)
            if not (_valid(vw) and _valid(vu)):
                raise ValueError(f"non-physical variances {vw}, {vu}")
            res["vw"][iw, it, js], res["vu"][it, js] = vw, vu
        except Exception as exc:
            res["status"][it, js] = "error: " + _one_line(exc)


def _run_chunk(job: _Job, configs: list[tuple[Any, float]], s0: int = 0,
               s1: int | None = None) -> dict[str, np.ndarray]:
    """Evaluate a task: vehicles ``configs`` at the speeds ``s0:s1``; arrays stacked over
    the task's vehicles. The modes are computed by the task that holds the first speed.

    One BLAS thread: the work is many small matrices, and the parallelism is the tasks
    (a pool process or a cluster worker per core)."""
    with single_threaded_blas():
        return _compute_chunk(job, configs, s0, s1)


def _compute_chunk(job: _Job, configs: list[tuple[Any, float]], s0: int,
                   s1: int | None) -> dict[str, np.ndarray]:
    s1 = len(job.speeds_kmh) if s1 is None else s1
    modal = job.modal and s0 == 0
    # the Maxwell vehicles of the task through the batch (which vehicles share a task
    # changes a value by rounding only, ~1e-16: the same task layout, as a resumed run
    # keeps, gives identical values), the others one by one
    batch = [j for j, (d, _) in enumerate(configs) if _batched(job, [configs[j]])]
    redo = np.ones(len(configs), bool)
    if batch:
        vw, vu, again = _grid_variances(job, [configs[j] for j in batch], s0, s1)
        redo[batch] = again
    nv, nt, ns, npt = len(configs), len(job.tracks), s1 - s0, len(job.points)
    nf, nm = len(job.psd_f_hz or ()), len(job.modes)
    # what _vehicle_result gives a vehicle with nothing to compute (batched variances, no
    # modes, no PSDs): built for the whole task at once
    chunk = {"vw": np.full((nv, len(job.weightings), nt, ns, npt), np.nan),
             "vu": np.full((nv, nt, ns, npt), np.nan),
             "status": np.full((nv, nt, ns), "ok", dtype=object),
             "psd": np.full((nv, nt, ns, nf, npt), np.nan),
             "freq": np.full((nv, nm), np.nan), "zeta": np.full((nv, nm), np.nan),
             "modal_status": np.full(nv, "ok", dtype=object)}
    if batch:
        keep = [b for b, j in enumerate(batch) if not redo[j]]
        rows = [batch[b] for b in keep]
        chunk["vw"][rows], chunk["vu"][rows] = vw[keep], vu[keep]
    for j, (d, a) in enumerate(configs):
        if redo[j] or modal or nf:
            out = _vehicle_result(job, d, a, s0, s1, modal, variances=bool(redo[j]))
            if not redo[j] and any(str(x).startswith("error") for x in out["status"].flat):
                # the vehicle or its PSD model failed: as the per-vehicle path says it
                redo[j] = True
                out = _vehicle_result(job, d, a, s0, s1, modal)
            for key, value in out.items():
                if redo[j] or key not in ("vw", "vu"):  # a 0-d text: its string
                    chunk[key][j] = value[()] if np.ndim(value) == 0 else value
    # the texts as codes into one small table: a task's "ok"s cost a byte each, not a
    # fixed-width string as long as its longest warning
    status, modal = chunk.pop("status"), chunk.pop("modal_status")
    codes, table = encode_text(np.concatenate([status.ravel(), modal.ravel()]))
    chunk["status_code"] = codes[:status.size].reshape(status.shape)
    chunk["modal_code"] = codes[status.size:].reshape(modal.shape)
    chunk["status_text"] = table.astype(str)
    chunk["version"] = np.array(__version__)  # the caller checks a remote worker's version
    return chunk


def _batched(job: _Job, configs) -> bool:
    """The variances of this task come from the batched closed form: exact method,
    Maxwell dampers only (the template of :mod:`ayd_ss.comfort.batched`)."""
    return (job.batched and job.nmv and job.method == "exact" and bool(configs)
            and _batchable(job.vehicle, configs))


def _batchable(vehicle, configs) -> bool:
    """A plain Vehicle (a subclass may describe itself otherwise than the batch's
    template reads it) and Maxwell dampers only."""
    return type(vehicle) is Vehicle and all(type(d) is Maxwell for d, _ in configs)


def _grid_variances(job: _Job, configs, s0: int, s1: int):
    """Variances of the task's vehicles x speeds by
    :func:`~ayd_ss.comfort.batched.grid_variances`, one call per track.

    Returns (vw (nv, nw, nt, ns, npt), vu (nv, nt, ns, npt), redo (nv,)): ``redo`` marks
    the vehicles to evaluate one by one instead: those the batch computed by its
    fallback or could not compute (so that their status and warnings are exactly those
    of the per-vehicle path), or all of them when the batch warned or failed.
    """
    from ..comfort.batched import grid_variances

    nv, nt, ns, npt = len(configs), len(job.tracks), s1 - s0, len(job.points)
    vw = np.full((nv, len(job.weightings), nt, ns, npt), np.nan)
    vu = np.full((nv, nt, ns, npt), np.nan)
    redo = np.zeros(nv, bool)
    speeds = np.array([kmh_to_ms(v) for v in job.speeds_kmh[s0:s1]])
    k = np.array([float(d.k) for d, _ in configs])
    c = np.array([float(d.c) for d, _ in configs])
    alpha = np.radians([float(a) for _, a in configs])
    for it, spec in enumerate(job.tracks):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                g = grid_variances(job.vehicle, speeds, k, c, alpha, track=spec,
                                   weightings=job.weightings)
            except Exception:  # the per-vehicle path says what is wrong, vehicle by vehicle
                redo[:] = True
                continue
        if tuple(g.points) != tuple(job.points):  # not the description's points
            redo[:] = True
            continue
        bad = g.fallback.any(axis=1) | (np.asarray(g.status) != "ok").any(axis=1)
        if caught and not bad.any():  # a warning not tied to a fallback vehicle
            bad[:] = True
        redo |= bad
        vw[:, :, it] = np.moveaxis(g.weighted, 0, 1)
        vu[:, it] = g.unweighted
    return vw, vu, redo


# ---------------------------------------------------------------------------------------------
# the grid
# ---------------------------------------------------------------------------------------------
def _grid(name: str, values, check) -> np.ndarray:
    try:
        arr = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        arr = np.empty((0, 0))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name}={values!r} is not allowed: expected a number or a non-empty "
                         "1-D list of numbers")
    out = np.array([check(name, v) for v in arr], dtype=float)
    if len(np.unique(out)) != len(out):
        raise ValueError(f"{name}={values!r} is not allowed: expected distinct values")
    return out


def _damper_name(damper) -> str:
    if damper is None:
        return "none"
    if isinstance(damper, DamperModel):
        return damper_label(damper)
    return "user StateSpace"


@dataclass
class _Plan:
    vdims: list[tuple[str, np.ndarray]]  # vehicle dims, C order
    configs: list[tuple[Any, float]]  # (damper, alpha_deg) per flat vehicle index
    attrs: dict[str, Any]
    key: list  # what defines the vehicles, for the hash


def _plan(k, c, alpha_deg, damper, damper_params, anti_yaw) -> _Plan:
    alphas = _grid("alpha_deg", alpha_deg, lambda n, v: in_range(n, v, 0.0, 90.0, "deg"))
    attrs: dict[str, Any] = {}
    if damper is not None or not anti_yaw:
        for name, val in (("k", k), ("c", c)):
            if val is not None:
                why = "anti_yaw=False" if not anti_yaw else "damper"
                raise ValueError(f"{name}={val!r} is not allowed with {why}: expected {name}="
                                 "None (give a damper model's parameters in damper_params)")
    if damper_params is not None and not isinstance(damper, str):
        raise ValueError("damper_params is not allowed without damper=NAME: expected a damper "
                         "model name such as 'zener'")
    if not anti_yaw:
        if damper is not None:
            raise ValueError(f"damper={damper!r} is not allowed with anti_yaw=False: expected "
                             "one of them")
        attrs["damper"] = "none"
        dims = [("alpha_deg", alphas)]
        factories = [lambda combo: None]
        combos = [{"alpha_deg": a} for a in alphas]
    elif damper is None or isinstance(damper, str):
        if damper is None:
            ks = _grid("k", 1e7 if k is None else k, lambda n, v: positive(n, v, "N/m"))
            cs = _grid("c", 5e5 if c is None else c, lambda n, v: positive(n, v, "N s/m"))
            name, fixed, dims = "maxwell", {}, [("k", ks), ("c", cs)]
        else:
            name, fixed, dims = damper, {}, []
            for key, val in (damper_params or {}).items():
                if np.ndim(val) == 0:
                    fixed[key] = float(val)
                else:
                    dims.append((key, _grid(key, val, lambda n, v: float(v))))
            attrs.update({f"damper_{key}": v for key, v in fixed.items()})
        attrs["damper_model"] = name
        dims.append(("alpha_deg", alphas))
        combos = [dict(zip([d for d, _ in dims], vals))
                  for vals in itertools.product(*[v for _, v in dims])]
        cache: dict[tuple, DamperModel] = {}

        def make(combo, name=name, fixed=fixed):
            p = {**fixed, **{kk: float(vv) for kk, vv in combo.items() if kk != "alpha_deg"}}
            key = tuple(sorted(p.items()))
            if key not in cache:  # validates every value up front, one-line errors
                cache[key] = Maxwell(**p) if name == "maxwell" else damper_from_params(name, **p)
            return cache[key]

        factories = [make]
    else:
        if isinstance(damper, Mapping):
            labels, models = [str(x) for x in damper], list(damper.values())
        elif isinstance(damper, Sequence) and not isinstance(damper, str):
            models = list(damper)
            labels = [_damper_name(m) for m in models]
        else:
            models, labels = [damper], None
        if not models:
            raise ValueError("damper=[] is not allowed: expected at least one damper model")
        if labels is None:
            attrs["damper"] = _damper_name(models[0])
            dims = [("alpha_deg", alphas)]
            combos = [{"alpha_deg": a} for a in alphas]
            factories = [lambda combo, m=models[0]: m]
        else:
            if len(set(labels)) != len(labels):
                raise ValueError(f"damper labels {labels} are not allowed: expected distinct "
                                 "models (or pass a dict label -> model)")
            lab = np.array(labels, dtype=object)
            dims = [("damper", lab), ("alpha_deg", alphas)]
            by_label = dict(zip(labels, models))
            combos = [{"damper": d, "alpha_deg": a} for d in labels for a in alphas]
            factories = [lambda combo: by_label[combo["damper"]]]
    make = factories[0]
    configs = [(make(cb), float(cb["alpha_deg"])) for cb in combos]
    key = [repr(d) for d, _ in configs]
    return _Plan(dims, configs, attrs, key)


def _as_tracks(track) -> tuple[list, bool]:
    """ORE presets and coefficients, or any spectrum of the track protocol (FRA, tables)."""
    from ..comfort.model import as_spectrum

    if isinstance(track, (list, tuple, np.ndarray)):
        specs = [as_spectrum(t) for t in track]
        if not specs:
            raise ValueError("track=[] is not allowed: expected at least one track")
        return specs, True
    return [as_spectrum(track)], False


def _track_A(spec) -> float:
    """The ORE coefficient ``A`` (rad m), or nan for another kind of spectrum."""
    return float(spec.A) if isinstance(spec, TrackSpectrum) else math.nan


def _track_labels(tracks) -> list:
    """The ``track`` coordinate: ``A`` values when every track is ORE B176 (as before),
    else the spectra's names."""
    if all(isinstance(t, TrackSpectrum) for t in tracks):
        return [t.A for t in tracks]
    return [getattr(t, "name", "") or repr(t) for t in tracks]


def parts_dir(out: str | os.PathLike) -> Path:
    """The checkpoint directory of a sweep writing to ``out``: ``<out>.parts``.

    Raises
    ------
    ValueError
        For a path without a file name (``""``, ``"."``, ``"/"``, ``"dir/.."``) or an
        existing directory: the parts would land outside the target.
    """
    out = _out_file(out)
    return out.with_name(out.name + ".parts")


def _out_file(out) -> Path:
    """``out`` as a file path, refused when it names no file (one-line ValueError)."""
    text = os.fspath(out)
    path = Path(text)
    if not str(text).strip() or path.name in ("", ".", "..") or str(text).endswith(os.sep):
        raise ValueError(f"out={str(text)!r} is not allowed: expected a file path such as "
                         "'results.nc'")
    if path.is_dir():
        raise ValueError(f"out={str(text)!r} is not allowed: it is a directory; expected a "
                         "file path such as 'results.nc'")
    return path


def _task_cost(method: str, n_tracks: int, nf: int, batched: bool = False,
               modal: bool = False) -> tuple[float, float]:
    """(seconds per vehicle, seconds per speed of one vehicle), from the method's cost."""
    extra = _COST_MODAL_S if modal else 0.0
    if batched:  # a ComfortModel per vehicle only for the PSDs
        return (_COST_BATCHED_VEHICLE_S + extra + (_COST_VEHICLE_S if nf else 0.0),
                n_tracks * (_COST_BATCHED_SPEED_S + nf * _COST_PSD_S))
    per_speed = _COST_SPEED_S.get(method, _COST_SPEED_UNKNOWN_S)
    return _COST_VEHICLE_S + extra, n_tracks * (per_speed + nf * _COST_PSD_S)


def chunk_layout(n_vehicles: int, n_speeds: int, *, method: str = "exact", n_tracks: int = 1,
                 n_psd: int = 0, chunk_size: int | None = None, batched: bool = False,
                 modal: bool = False) -> tuple[int, int]:
    """Vehicles and speeds per task, about :data:`TASK_SECONDS` of work each.

    Parameters
    ----------
    n_vehicles, n_speeds : int
        Grid sizes.
    method : str
        Variance method: ``"frequency"`` and ``"pade"`` cost about 1e4 times more per
        speed than ``"exact"``, so their tasks hold one vehicle and a block of speeds.
    n_tracks, n_psd : int
        Tracks, and PSD frequencies per speed.
    chunk_size : int, optional
        Vehicles per task (fixed by the caller); the speeds are still split when one
        vehicle's speeds exceed the target.
    batched : bool
        The variances come from the batched closed form (exact method, Maxwell dampers):
        about a tenth of the per-vehicle cost, up to
        :data:`MAX_BATCHED_VEHICLES_PER_TASK` vehicles per task.
    modal : bool
        A modal analysis per vehicle too.

    Returns
    -------
    (int, int)
        Vehicles per task, speeds per task.

    Examples
    --------
    >>> from ayd_ss.studies.sweep import chunk_layout
    >>> chunk_layout(100, 331, method="exact")[1]
    331
    >>> chunk_layout(100, 331, method="frequency")
    (1, 1)
    >>> chunk_layout(20000, 50, batched=True)
    (370, 50)
    """
    fixed, per_speed = _task_cost(method, n_tracks, n_psd, batched, modal)
    speeds = max(1, min(n_speeds, math.floor(TASK_SECONDS / per_speed))) \
        if per_speed > 0 else n_speeds
    if speeds >= n_speeds:
        speeds = n_speeds
    if chunk_size is not None:
        return min(chunk_size, max(1, n_vehicles)), speeds
    per_vehicle = fixed + per_speed * speeds
    cap = MAX_BATCHED_VEHICLES_PER_TASK if batched else MAX_VEHICLES_PER_TASK
    vehicles = max(1, min(cap, n_vehicles, math.floor(TASK_SECONDS / per_vehicle)))
    if speeds < n_speeds:
        vehicles = 1
    return vehicles, speeds


# ---------------------------------------------------------------------------------------------
# checkpoints
# ---------------------------------------------------------------------------------------------
def _save_chunk(parts: Path, i: int, data: dict, run_id: str) -> None:
    def write(tmp):
        with open(tmp, "wb") as fh:
            np.savez(fh, run_id=np.array(run_id), **data)

    _atomic_write(_part_path(parts, i), write)


def _load_chunk(path: Path, keys=None) -> dict[str, np.ndarray]:
    """The arrays of a part (only ``keys`` when given: an npz member is read on access)."""
    with np.load(path, allow_pickle=False) as z:
        return {key: z[key] for key in z.files if key != "run_id" and (keys is None
                                                                      or key in keys)}


def _clear_parts(parts: Path) -> None:
    if parts.is_dir():
        # a run killed mid-write leaves its temporary files (.chunk-*.npz.tmp-*) behind too
        for pattern in ("chunk-*.npz", ".chunk-*.npz.tmp-*", ".manifest.json.tmp-*"):
            for p in parts.glob(pattern):
                p.unlink(missing_ok=True)
        (parts / "manifest.json").unlink(missing_ok=True)
        try:
            parts.rmdir()
        except OSError:  # someone else's file in there: leave the directory
            pass


def _part_path(parts: Path, i: int) -> Path:
    return parts / f"chunk-{i:05d}.npz"


_PART_KEYS = frozenset({"vw", "vu", "psd", "freq", "zeta", "status_code", "modal_code",
                        "status_text"})


def _open_parts(parts: Path, grid_hash: str, n_chunks: int, resume: bool,
                run_id: str) -> set[int]:
    """The finished tasks found in ``parts`` (their data stay on disk)."""
    manifest = parts / "manifest.json"
    done: set[int] = set()
    if parts.is_dir():
        ok = False
        if resume and manifest.exists():
            try:
                ok = json.loads(manifest.read_text()).get("grid_hash") == grid_hash
            except (OSError, ValueError):
                ok = False
        if ok:
            for p in sorted(parts.glob("chunk-*.npz")):
                i = int(p.stem.split("-")[1])
                try:
                    with np.load(p, allow_pickle=False) as z:  # reads the index only
                        if not _PART_KEYS <= set(z.files) or not 0 <= i < n_chunks:
                            raise ValueError("not a part of this sweep")
                    done.add(i)
                except Exception:  # a damaged part (should not happen: writes are atomic)
                    p.unlink()
        else:
            _clear_parts(parts)
    parts.mkdir(parents=True, exist_ok=True)
    info = {"grid_hash": grid_hash, "n_chunks": n_chunks, "format": SWEEP_FORMAT, "runs": []}
    if done and manifest.exists():
        info = json.loads(manifest.read_text())
    info["runs"].append({"run_id": run_id, "resumed": sorted(done)})
    _atomic_write(manifest, lambda tmp: tmp.write_text(json.dumps(info, indent=1)))
    return done


# ---------------------------------------------------------------------------------------------
# public API
# ---------------------------------------------------------------------------------------------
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


@dataclass(frozen=True, eq=False)
class SweepSpec:
    """What a sweep computes (frozen). The parameters are those of :func:`sweep`.

    Nothing is checked until :func:`run_sweep`, which reports a bad value as a one-line
    ValueError naming it.

    Examples
    --------
    >>> from ayd_ss.studies.sweep import Execution, SweepSpec, run_sweep
    >>> spec = SweepSpec(speed_kmh=[100, 200], k=[5e6, 1e7], c=5e5)
    >>> run_sweep(spec, Execution(jobs=1)).nmv.sizes["k"]
    2
    """

    speed_kmh: Any
    k: Any = None
    c: Any = None
    alpha_deg: Any = 10.0
    track: Any = "low"
    damper: Any = None
    damper_params: Mapping[str, Any] | None = None
    anti_yaw: bool = True
    vehicle: Vehicle | None = None
    params: VehicleParameters | None = None
    nmv: bool = True
    psd_f_hz: Any = None
    psd_weighted: bool = False
    modal: bool = False
    method: str = "exact"
    weighting: str = "en12299"
    index: Any = ("nmv",)


@dataclass(frozen=True, eq=False)
class Execution:
    """How a sweep runs (frozen). The parameters are those of :func:`sweep`.

    Examples
    --------
    >>> from ayd_ss.studies.sweep import Execution
    >>> Execution(jobs=2, out="results.nc").resume
    True
    """

    executor: Any = None
    jobs: int | None = None
    chunk_size: int | None = None
    out: str | os.PathLike | None = None
    resume: bool = True
    progress: bool | None = None
    compress: int = 0


def sweep(
    speed_kmh,
    k=None,
    c=None,
    alpha_deg=10.0,
    *,
    track="low",
    damper=None,
    damper_params: Mapping[str, Any] | None = None,
    anti_yaw: bool = True,
    vehicle: Vehicle | None = None,
    params: VehicleParameters | None = None,
    nmv: bool = True,
    psd_f_hz=None,
    psd_weighted: bool = False,
    modal: bool = False,
    method: str = "exact",
    weighting: str = "en12299",
    index=("nmv",),
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    out: str | os.PathLike | None = None,
    resume: bool = True,
    progress: bool | None = None,
    compress: int = 0,
):
    """Evaluate NMV_z (and optionally PSDs, eigenfrequencies) over a grid.

    The keyword form of ``run_sweep(SweepSpec(...), Execution(...))``: the arguments up to
    ``weighting`` say what to compute (:class:`SweepSpec`), the rest how (:class:`Execution`).

    Parameters
    ----------
    speed_kmh : float or array_like
        Running speeds, km/h (> 0).
    k, c : float or array_like, optional
        Maxwell anti-yaw damper stiffness (N/m) and damping (N s/m); defaults 1e7 and
        5e5. Not allowed with ``damper`` or ``anti_yaw=False``.
    alpha_deg : float or array_like
        Mounting angles, degrees in ``[0, 90]``.
    track : str, float, TrackSpectrum or a list of them
        ``"low"`` (default, A = 1.080e-6 rad m), ``"high"`` or ``A``; a list adds a
        ``track`` dimension labelled by ``A``.
    damper : DamperModel, StateSpace, str, list or dict, optional
        The anti-yaw damper instead of Maxwell(k, c): one model (no extra dimension); a
        list of models (or ``None`` for no dampers), or a dict label -> model, gives a
        ``damper`` dimension; a model name (``"zener"``, ...) with ``damper_params``
        sweeps that model's own parameters: each list-valued parameter is a dimension
        named after it.
    damper_params : dict, optional
        Parameters of the named ``damper`` (SI units); scalars are fixed.
    anti_yaw : bool
        ``False``: the vehicle without anti-yaw dampers (no ``k``, ``c`` dimensions).
    vehicle : Vehicle, optional
        The base vehicle whose anti-yaw damper and mounting angle the grid varies; its
        description's output points make the ``point`` dimension. Default: the paper's
        reference vehicle.
    params : VehicleParameters, optional
        Shorthand for ``vehicle=Vehicle(params)``; not allowed with ``vehicle``.
    nmv : bool
        Compute ``nmv``, ``rms`` and ``rms_unweighted``.
    psd_f_hz : array_like, optional
        Frequencies (Hz) at which to compute the one-sided acceleration PSD ``psd``
        ((m/s^2)^2/Hz) at every speed.
    psd_weighted : bool
        PSD of the EN 12299-weighted acceleration instead.
    modal : bool
        Compute the frequencies of the vehicle's carbody modes (bounce, pitch and each
        bending mode the carbody has; ``frequency_hz``, damped, ``Im(lambda)/2pi``) and
        ``damping_ratio``.
    method : str
        Variance method, one of :data:`ayd_ss.comfort.model.METHODS` (``"exact"``,
        ``"pade"``, ``"frequency"``).
    weighting : str
        Weighting of ``nmv`` (and of a weighted ``psd``), one of
        :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
    index : str or list of str
        Ride indices of :data:`ayd_ss.comfort.indices.RIDE_INDICES` (``"nmv"``, ``"wz"``,
        ``"iso2631"``), default ``("nmv",)``. Each gets a variable of its name (units and
        ``long_name`` from the registry), computed from the weighted RMS with its own
        weighting (one comfort model per weighting per vehicle): ``nmv`` with ``rms``
        (weighting ``weighting``), every other index ``X`` with ``rms_X``.
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where tasks run. Default: a local process pool on ``jobs`` processes whose
        workers exit with this process. A Client of a cluster runs the tasks on its
        workers (same ``ayd_ss`` version there); this process still writes every file.
    jobs : int, optional
        Processes of the default pool (default: all cores); ``1`` runs in this process.
    chunk_size : int, optional
        Vehicles per task (default: about half a second of work, from the method's cost;
        see :func:`chunk_layout`).
    out : path, optional
        NetCDF output file (not a directory), chunked, written slab by slab from the
        checkpoints in ``<out>.parts/`` (which enable resuming). The returned dataset
        is then opened lazily from this file (``ds.load()`` reads it into memory).
    resume : bool
        Reuse a finished ``out`` or finished tasks of the same grid (default). ``False``
        recomputes everything.
    progress : bool, optional
        tqdm bar over tasks (default: when stderr is a terminal).
    compress : int
        gzip level of the ``out`` file's variables, 1-9; 0 (default) for none.

    Returns
    -------
    xarray.Dataset
        Data variables ``nmv``, ``rms``, ``rms_unweighted`` (dims ``speed_kmh``, the
        vehicle dims ``k``, ``c``, ``alpha_deg`` (or ``damper``/the damper's parameters),
        ``[track]``, ``point``), ``status`` (same without ``point``), and optionally
        ``psd`` (with ``f_hz``), ``frequency_hz``, ``damping_ratio``, ``modal_status``
        (vehicle dims, ``mode``). ``point`` holds the names of the description's output
        points (``C``, ``B1``, ``B2`` for the reference vehicle), with coordinates
        ``point_xi`` (m) and ``point_description``; ``mode`` the carbody modes of the
        vehicle (:func:`ayd_ss.model.modal.carbody_modes`: ``bounce``, ``pitch``, then
        ``bending``, ``bending_2``, ... as the carbody has them). In memory without
        ``out``; with ``out``, opened lazily from the file.

    Raises
    ------
    ValueError
        For bad grid values (one line naming the parameter); numerical failures of
        single configurations are recorded in ``status`` instead.
    KeyboardInterrupt
        Re-raised after finished tasks are on disk and the workers are stopped; re-run
        to resume.

    Examples
    --------
    >>> from ayd_ss.studies.sweep import sweep
    >>> ds = sweep([100, 200], k=[5e6, 1e7], c=5e5, jobs=1)
    >>> ds.nmv.dims
    ('speed_kmh', 'k', 'c', 'alpha_deg', 'point')
    >>> ds.point.values.tolist()
    ['C', 'B1', 'B2']
    >>> bool((ds.status == "ok").all())
    True
    """
    spec = SweepSpec(speed_kmh=speed_kmh, k=k, c=c, alpha_deg=alpha_deg, track=track,
                     damper=damper, damper_params=damper_params, anti_yaw=anti_yaw,
                     vehicle=vehicle, params=params, nmv=nmv, psd_f_hz=psd_f_hz,
                     psd_weighted=psd_weighted, modal=modal, method=method,
                     weighting=weighting, index=index)
    how = Execution(executor=executor, jobs=jobs, chunk_size=chunk_size, out=out,
                    resume=resume, progress=progress, compress=compress)
    return run_sweep(spec, how)


def _base_vehicle(vehicle, params) -> Vehicle:
    if vehicle is not None and params is not None:
        raise ValueError("params is not allowed with vehicle=: expected one of them (the "
                         "vehicle carries its parameters)")
    if params is not None and not isinstance(params, VehicleParameters):
        raise ValueError(f"params={params!r} is not allowed: expected a VehicleParameters")
    if vehicle is None:
        return Vehicle() if params is None else Vehicle(params=params)
    if not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected an ayd_ss Vehicle")
    return vehicle


def run_sweep(spec: SweepSpec, execution: Execution | None = None):
    """Run the sweep ``spec`` as ``execution`` says (see :func:`sweep` for both).

    Parameters
    ----------
    spec : SweepSpec
        What to compute.
    execution : Execution, optional
        How (default ``Execution()``: all cores, no checkpoint file).

    Returns
    -------
    xarray.Dataset
        As :func:`sweep`.
    """

    if not isinstance(spec, SweepSpec):
        raise ValueError(f"spec={spec!r} is not allowed: expected a SweepSpec")
    how = execution if execution is not None else Execution()
    if not isinstance(how, Execution):
        raise ValueError(f"execution={how!r} is not allowed: expected an Execution")
    speeds = _grid("speed_kmh", spec.speed_kmh, lambda n, v: positive(n, v, "km/h"))
    plan = _plan(spec.k, spec.c, spec.alpha_deg, spec.damper, spec.damper_params,
                 spec.anti_yaw)
    tracks, track_dim = _as_tracks(spec.track)
    method = one_of("method", spec.method, _methods())
    weighting = one_of("weighting", spec.weighting, _weightings())
    index = _index_tuple(spec.index)
    fgrid = None
    if spec.psd_f_hz is not None:
        f = np.atleast_1d(np.asarray(spec.psd_f_hz, dtype=float))
        if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0):
            raise ValueError("psd_f_hz is not allowed: expected a 1-D list of finite "
                             "frequencies >= 0 Hz")
        fgrid = tuple(map(float, f))
    if not (spec.nmv or fgrid or spec.modal):
        raise ValueError("nmv=False is not allowed without psd_f_hz or modal=True: expected "
                         "something to compute")
    base = _base_vehicle(spec.vehicle, spec.params)
    points = _point_info(base)
    from ..model.modal import carbody_modes

    modes = tuple(carbody_modes(base.description))
    base = dataclasses.replace(base)  # drop the cached description: tasks pickle the vehicle
    jobs = positive_int("jobs", how.jobs) if how.jobs is not None else None
    chunk_size = positive_int("chunk_size", how.chunk_size) \
        if how.chunk_size is not None else None
    executor = as_executor(how.executor)
    out_path = _out_file(how.out) if how.out is not None else None
    compress = _compress_level(how.compress)

    nveh = len(plan.configs)
    nsp = len(speeds)
    per_task, per_block = chunk_layout(
        nveh, nsp, method=method if spec.nmv else "exact",
        n_tracks=len(tracks) * (len(_job_weightings(index, weighting)) if spec.nmv else 1),
        n_psd=len(fgrid or ()), chunk_size=chunk_size, modal=bool(spec.modal),
        batched=bool(BATCHED and spec.nmv and method == "exact" and plan.configs
                     and _batchable(base, plan.configs)))
    chunks = [(list(range(i, min(i + per_task, nveh))), s0, min(s0 + per_block, nsp))
              for i in range(0, nveh, per_task) for s0 in range(0, nsp, per_block)]

    job = _Job(base, tuple(p[0] for p in points), tuple(map(float, speeds)), tuple(tracks),
               method, weighting, bool(spec.nmv), fgrid, bool(spec.psd_weighted),
               bool(spec.modal), index, modes, bool(BATCHED))
    hash_src = json.dumps([SWEEP_FORMAT, __version__, _vehicle_key(base), points,
                           repr(dataclasses.replace(job, vehicle=None)), plan.key,
                           [(d, list(map(str, v))) for d, v in plan.vdims], track_dim],
                          sort_keys=True)
    grid_hash = hashlib.sha256(hash_src.encode()).hexdigest()[:20]
    # the task layout also keys the checkpoints (not the result)
    parts_hash = hashlib.sha256(f"{grid_hash}:{per_task}:{per_block}".encode()).hexdigest()[:20]

    run_id = uuid.uuid4().hex[:12]
    done: set[int] = set()
    parts = None
    if out_path is not None:
        if how.resume and out_path.is_file():
            try:
                old = open_sweep(out_path)
                if old.attrs.get("grid_hash") == grid_hash:
                    log.info("%s already holds this sweep: nothing to compute", out_path)
                    return old
                old.close()
            except Exception:  # unreadable or foreign file: recompute and replace it
                pass
        parts = parts_dir(out_path)
        done = _open_parts(parts, parts_hash, len(chunks), how.resume, run_id)
        if done:
            log.info("resumed %d of %d chunks from %s", len(done), len(chunks), parts)

    layout = _Layout(job, plan, speeds, tracks, track_dim, points)
    # without a file the results go straight into arrays allocated once; with a file
    # each task goes to its checkpoint and leaves memory
    results = None

    def finish(i: int, data: dict) -> None:
        nonlocal results
        if parts is not None:
            _save_chunk(parts, i, data, run_id)
        else:
            if results is None:  # allocated after the pool forked: not in its workers
                results = _Results(layout)
            results.add(chunks[i], data)
        done.add(i)

    todo = [i for i in range(len(chunks)) if i not in done]
    failed: dict[int, str] = {}
    show = how.progress if how.progress is not None else sys.stderr.isatty()
    _execute(job, plan, chunks, todo, len(done), finish, failed, executor, jobs, show)
    attrs = {"grid_hash": grid_hash, "ayd_ss_version": __version__}

    if out_path is not None and not failed:
        _write_from_parts(out_path, layout, chunks, parts, attrs, compress)
        _clear_parts(parts)
        return open_sweep(out_path)
    if out_path is not None:
        log.warning("%d chunk(s) failed to run; %s not written, re-run to retry them",
                    len(failed), out_path)
        results = _Results(layout)
        for i in sorted(done):
            results.add(chunks[i], _load_chunk(_part_path(parts, i)))
    if results is None:  # no task finished
        results = _Results(layout)
    for i in range(len(chunks)):
        if i not in done:
            results.fail(chunks[i], failed.get(i, "error: not computed"))
    floats = _float_values(job, results.vw, results.vu, results.psd)
    ds = _dataset(layout, results, floats)
    ds.attrs.update(attrs)
    return ds


def _default_workers(jobs: int | None) -> int:
    return jobs or os.cpu_count() or 1


def _execute(job, plan, chunks, todo, n_done, finish, failed, executor, jobs, show):
    """Run the tasks ``todo``; ``finish(i, data)`` takes each result in this process."""
    # tqdm.auto warns in Jupyter without ipywidgets even for a disabled bar.
    if show:
        from tqdm.auto import tqdm
    else:
        from tqdm import tqdm

    finished: set[int] = set()

    def take(i, data):
        version = str(data.pop("version", __version__))
        if version != __version__:  # a cluster worker with another ayd_ss
            failed[i] = (f"error: task failed: the worker runs ayd_ss {version}, this "
                         f"process {__version__}")
            bar.update(1)
            return
        finish(i, data)
        finished.add(i)
        bar.update(1)

    def payload(i):
        idx, s0, s1 = chunks[i]
        return [plan.configs[v] for v in idx], s0, s1

    own = None
    if executor is None and todo and (_default_workers(jobs) > 1 and len(todo) > 1):
        own = executor = process_pool(min(_default_workers(jobs), len(todo)))
    bar = tqdm(total=len(chunks), initial=n_done, desc="sweep", unit="task",
               disable=not show, leave=False)
    futures: dict[Any, int] = {}
    try:
        if executor is None:
            for i in todo:
                take(i, _run_chunk(job, *payload(i)))
        else:
            futures = {executor.submit(_run_chunk, job, *payload(i)): i for i in todo}
            for fut in cf.as_completed(futures):
                i = futures.pop(fut)  # drop our reference: the result leaves memory
                try:
                    data = fut.result()
                except Exception as exc:  # infrastructure trouble: record, retry on re-run
                    failed[i] = "error: task failed: " + _one_line(exc)
                    bar.update(1)
                    continue
                take(i, data)
                del fut, data
    except KeyboardInterrupt:
        if own is not None:  # stop our workers first: nothing new starts meanwhile
            stop_pool(own)
            own = None
        for fut, i in futures.items():  # keep what finished before the interrupt
            fut.cancel()
            if i not in finished and fut.done() and not fut.cancelled() \
                    and fut.exception() is None:
                take(i, fut.result())
        raise
    finally:
        bar.close()
        if own is not None:
            own.shutdown(wait=True)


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

    def fail(self, task, why: str) -> None:
        idx, s0, s1 = task
        self.status[idx[0]:idx[-1] + 1, :, s0:s1] = why
        if s0 == 0:
            self.mstat[idx[0]:idx[-1] + 1] = why


_SPEED_AXIS = {"vw": 3, "vu": 2, "psd": 2}  # speed axis of each computed array


def _put(target, name, a, b, s0, s1, values) -> None:
    key = [slice(a, b)] + [slice(None)] * (target.ndim - 1)
    key[_SPEED_AXIS[name]] = slice(s0, s1)
    target[tuple(key)] = values


def _float_values(job: _Job, vw, vu, psd) -> dict[str, tuple[np.ndarray, list[str]]]:
    """name -> (values (vehicles, track, speed, ...), the dims after speed) of each float
    variable, from the variances and PSDs of a block of vehicles and speeds."""
    from ..comfort.indices import RIDE_INDICES

    out: dict[str, tuple[np.ndarray, list[str]]] = {}
    if job.nmv:
        for name in job.index:
            rms = np.sqrt(vw[:, job.weightings.index(_index_weighting(name, job.weighting))])
            rms_name = "rms" if name == "nmv" else f"rms_{name}"
            values = RIDE_INDICES[name].from_rms(rms)  # the registry's formula, on arrays
            out[name] = (np.asarray(values, dtype=float), ["point"])
            out[rms_name] = (rms, ["point"])
        out["rms_unweighted"] = (np.sqrt(vu, out=vu), ["point"])  # vu is not used again
    if job.psd_f_hz:
        out["psd"] = (psd, ["f_hz", "point"])
    return out


def _float_shapes(layout: _Layout) -> dict[str, tuple[tuple[int, ...], list[str]]]:
    """Shapes (as computed) and trailing dims of the float variables."""
    job = layout.job
    nt, npt, nf = len(layout.tracks), len(layout.points), len(job.psd_f_hz or ())
    nw = len(job.weightings)
    vals = _float_values(job, np.empty((0, nw, nt, 0, npt)), np.empty((0, nt, 0, npt)),
                         np.empty((0, nt, 0, nf, npt)))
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

    def fill(r0, r1, c0, c1):
        a, b = r0 * per_row, r1 * per_row
        nt, npt, nf = len(layout.tracks), len(layout.points), len(job.psd_f_hz or ())
        shp = {"vw": (b - a, len(job.weightings), nt, c1 - c0, npt),
               "vu": (b - a, nt, c1 - c0, npt), "psd": (b - a, nt, c1 - c0, nf, npt)}
        buf = {name: np.full(shp[name], np.nan) if name in need else None
               for name in ("vw", "vu", "psd")}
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
        vals = _float_values(job, buf["vw"], buf["vu"], buf["psd"])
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
    }
    from ..comfort.indices import RIDE_INDICES
    from ..weighting.filters import WEIGHTINGS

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
    ds.attrs.update({
        "title": "ayd_ss sweep: vertical ride comfort with anti-yaw dampers",
        "reference": "Dumitriu & Stanica, Applied Sciences 10, 8167 (2020)",
        "method": job.method, "weighting": job.weighting,
        **({} if job.index == ("nmv",) else {"indices": " ".join(job.index)}),
        "tracks": ", ".join(f"{t.name or 'A'}={t.A:g} rad m" if isinstance(t, TrackSpectrum)
                            else str(getattr(t, "name", "") or t) for t in job.tracks),
        "Z95": Z95, "format": SWEEP_FORMAT,
        "vehicle": _vehicle_text(job.vehicle),
        **{key: (v if isinstance(v, (str, float, int)) else str(v))
           for key, v in plan.attrs.items()},
    })


def _vehicle_text(vehicle: Vehicle) -> str:
    """The base vehicle as a vehicle file without its damper (the grid sets the dampers),
    so a dataset says which vehicle made it: ``vehicle_from_toml(ds.attrs["vehicle"])``."""
    from ..model.vehicle_file import vehicle_to_toml

    try:
        return vehicle_to_toml(dataclasses.replace(vehicle, damper=None))
    except Exception as exc:  # a vehicle the file format cannot hold (a subclass, say)
        return f"{type(vehicle).__name__} (not writable as a vehicle file: {_one_line(exc)})"
