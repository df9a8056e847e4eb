"""Sweep tasks: what a task computes (top-level and picklable, it runs in a worker) and
how the tasks run (in this process, a local pool or a dask cluster)."""

from __future__ import annotations

import concurrent.futures as cf
import os
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..._threads import single_threaded_blas
from ..._version import __version__
from ...comfort.model import ComfortModel
from ...comfort.operating_point import OperatingPoint
from ...dampers import Maxwell, is_nonlinear
from ...excitation.track import TrackSpectrum
from ...io.sweep_store import encode_text
from ...model.vehicle import Vehicle
from .._workers import process_pool, stop_pool
from .plan import _configured_vehicle, _job_weightings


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
    # the elements whose nonlinear laws are linearised (the ``damper_element`` dim; empty
    # when no damper of the grid is nonlinear or no comfort result is asked)
    elements: tuple[str, ...] = ()
    # the speeds in m/s, checked once by the sweep (``speeds_kmh`` converted); left out of
    # the repr, which keys the checkpoints, since ``speeds_kmh`` already says them
    speeds_ms: tuple[float, ...] = field(default=(), repr=False)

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
        **_linearisation_arrays(job, (nt, ns)),
    }
    speeds = np.array(job.speeds_ms[s0:s1])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            veh = _configured_vehicle(job.vehicle, damper, alpha_deg)
        except Exception as exc:  # a failed vehicle is a result, not a crash
            res["status"][:] = "error: " + _one_line(exc)
            res["modal_status"] = np.array("error: " + _one_line(exc), dtype=object)
            return res
        if modal:  # eigenfrequencies exist even when the vehicle is unstable
            from ...model.modal import modal_analysis

            try:
                ma = modal_analysis(veh)
                res["freq"] = np.array([ma[m].frequency_hz for m in job.modes])
                res["zeta"] = np.array([ma[m].damping_ratio for m in job.modes])
            except Exception as exc:
                res["modal_status"] = np.array("error: " + _one_line(exc), dtype=object)
        if job.elements and is_nonlinear(damper):
            if ns:
                _linearised(job, veh, s0, s1, res)
            return _note_warnings(res, caught)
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
            for js in range(len(speeds)):
                if not nf or not str(res["status"][it, js]).startswith("ok"):
                    continue
                try:
                    G = model.psd_at(np.asarray(job.psd_f_hz, dtype=float),
                                     OperatingPoint(speeds[js:js + 1], spec, job.weighting),
                                     weighted=job.psd_weighted)
                    if not np.all(np.isfinite(G)):
                        raise ValueError("the PSD is not finite")
                    res["psd"][it, js] = G
                except Exception as exc:
                    res["status"][it, js] = "error: " + _one_line(exc)
    return _note_warnings(res, caught)


LINEARISATION_KEYS = ("c_eq", "sigma_v", "lin_error")
"""The arrays of a task with nonlinear dampers: per (track, speed) point each element's
``c_eq`` and ``sigma_v``, and the linearisation's estimated error."""


def _linearisation_arrays(job: _Job, shape: tuple[int, ...]) -> dict[str, np.ndarray]:
    """NaN arrays of :data:`LINEARISATION_KEYS` for points of ``shape`` (none without
    nonlinear dampers in the grid); NaN stays for a linear damper of a mixed grid."""
    if not job.elements:
        return {}
    ne = len(job.elements)
    return {"c_eq": np.full((*shape, ne), np.nan), "sigma_v": np.full((*shape, ne), np.nan),
            "lin_error": np.full(shape, np.nan)}


def _linearised(job: _Job, veh: Vehicle, s0: int, s1: int, res) -> None:
    """Every (track, speed) point of a vehicle with nonlinear dampers, by its Gaussian
    equivalent linearisation (:func:`~ayd_ss.comfort.equivalent_linear.linearise`, the
    route of :func:`ayd_ss.evaluate`): the variances of ``job.weighting`` are those of
    the fixed point, the other weightings' (the ride indices) those of the linearised
    vehicle (the route of :func:`ayd_ss.ride_index`), and the PSDs too. A point whose
    estimated error exceeds the warning threshold gets the warning in its status."""
    from ...comfort.equivalent_linear import accuracy_warning, linearise_at

    nf = len(job.psd_f_hz or ())
    for it, spec in enumerate(job.tracks):
        for js, v_kmh in enumerate(job.speeds_kmh[s0:s1]):
            point = OperatingPoint(np.array(job.speeds_ms[s0 + js:s0 + js + 1]), spec,
                                   job.weighting, v_kmh)
            try:
                lin = linearise_at(veh, point)
                vw, vu = lin.variances
                vws = [vw if w == job.weighting else ComfortModel(
                       lin.description, weighting=w).variances_at(
                           point.with_weighting(w))[0][0]
                       for w in (job.weightings if job.nmv else ())]
                if not all(_valid(x) for x in vws) or (job.nmv and not _valid(vu)):
                    raise ValueError(f"non-physical variances {vws}, {vu}")
                G = None
                if nf:
                    model = ComfortModel(lin.description, weighting=job.weighting)
                    G = model.psd_at(np.asarray(job.psd_f_hz, dtype=float), point,
                                     weighted=job.psd_weighted)
                    if not np.all(np.isfinite(G)):
                        raise ValueError("the PSD is not finite")
            except Exception as exc:  # a failed point is a result (NaN), not a crash
                res["status"][it, js] = "error: " + _one_line(exc)
                continue
            for iw, x in enumerate(vws):
                res["vw"][iw, it, js] = x
            if job.nmv:
                res["vu"][it, js] = vu
            if G is not None:
                res["psd"][it, js] = G
            d = [lin.dampers.get(n) for n in job.elements]
            res["c_eq"][it, js] = [x.c_eq if x else np.nan for x in d]
            res["sigma_v"][it, js] = [x.sigma_v if x else np.nan for x in d]
            res["lin_error"][it, js] = lin.estimated_error
            msg = accuracy_warning(lin)
            if msg is not None:
                res["status"][it, js] = "warning: " + msg


def _note_warnings(res, caught):
    if caught:
        note = "warning: " + "; ".join(sorted({str(w.message).splitlines()[0] for w in caught}))
        res["status"][res["status"] == "ok"] = note
        if str(res["modal_status"]) == "ok":
            res["modal_status"] = np.array(note, dtype=object)
    return res


def _variances(model, job: _Job, spec, speeds, res, it, iw=0) -> None:
    """Variances of weighting ``iw`` (the unweighted ones are the same for every weighting)
    at the task's checked speeds (m/s)."""
    point = OperatingPoint(speeds, spec, model.weighting)
    if job.method == "exact":
        try:
            vw, vu = model.variances_at(point)
            if _valid(vw) and _valid(vu):
                res["vw"][iw, it], res["vu"][it] = vw, vu
                return
        except Exception:  # locate the failing speeds one by one below
            pass
    for js in range(len(speeds)):
        try:
            vw, vu = model.variances_at(point[js:js + 1], job.method)
            vw, vu = vw[0], vu[0]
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
             "modal_status": np.full(nv, "ok", dtype=object),
             **_linearisation_arrays(job, (nv, nt, ns))}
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
    from ...comfort.batched import grid_variances

    nv, nt, ns, npt = len(configs), len(job.tracks), s1 - s0, len(job.points)
    vw = np.full((nv, len(job.weightings), nt, ns, npt), np.nan)
    vu = np.full((nv, nt, ns, npt), np.nan)
    redo = np.zeros(nv, bool)
    speeds = np.array(job.speeds_ms[s0:s1])
    k = np.array([float(d.k) for d, _ in configs])
    c = np.array([float(d.c) for d, _ in configs])
    alpha = np.radians([float(a) for _, a in configs])
    for it, spec in enumerate(job.tracks):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                g = grid_variances(job.vehicle, OperatingPoint(speeds, spec), k, c, alpha,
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
