"""The sweep's public entry points: :class:`SweepSpec` (what), :class:`Execution` (how),
:func:`run_sweep` and its keyword form :func:`sweep`."""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import json
import logging
import os
import sys
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._validation import one_of, positive_int
from ..._version import __version__
from ...comfort.operating_point import OperatingPoint
from ...model.parameters import VehicleParameters
from ...model.vehicle import Vehicle
from .._workers import as_executor
from .checkpoints import (
    SWEEP_FORMAT,
    _clear_parts,
    _load_chunk,
    _open_parts,
    _out_file,
    _part_path,
    _save_chunk,
    parts_dir,
)
from .dataset import (
    _compress_level,
    _dataset,
    _float_values,
    _Layout,
    _Results,
    _write_from_parts,
    open_sweep,
)
from .plan import (
    _as_tracks,
    _base_vehicle,
    _grid,
    _index_tuple,
    _job_weightings,
    _methods,
    _plan,
    _point_info,
    _vehicle_key,
    _weightings,
    chunk_layout,
)
from .tasks import _batchable, _execute, _Job

log = logging.getLogger(__package__)  # the CLI's handler sits on ayd_ss.studies.sweep


def _finished_hash(path) -> str | None:
    """The grid hash of the finished sweep in ``path``, or None (not a readable sweep)."""
    try:
        with open_sweep(path) as ds:
            held = ds.attrs.get("grid_hash")
    except Exception:  # not NetCDF, damaged, unreadable: not a finished sweep
        return None
    return str(held) if held is not None else None


def _batched_enabled() -> bool:
    """:data:`ayd_ss.studies.sweep.BATCHED`, read when a sweep starts."""
    return bool(getattr(sys.modules[__package__], "BATCHED", True))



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
    overwrite: bool = True


class SweepExistsError(ValueError):
    """``out`` holds a finished sweep of another grid, and ``overwrite=False``."""

    def __init__(self, path, message: str):
        super().__init__(message)
        self.path = path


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
    overwrite: bool = True,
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
        named after it. A nonlinear law (:class:`~ayd_ss.dampers.BlowOffDamper`,
        ``"bilinear"``; :class:`~ayd_ss.dampers.TableDamper`) is linearised at every
        point (see Returns); its axes are its own parameters, e.g.
        ``damper="bilinear", damper_params={"k_s": 1e7, "c1": 5e5, "c2": 5e4,
        "v0": [0.002, 0.005, 0.01]}`` sweeps the blow-off velocity (a list for ``c1`` and
        one for ``c2`` make two dimensions; :meth:`~ayd_ss.dampers.BlowOffDamper.
        with_damping` gives the laws of one valve at several damping levels, for a list
        or dict ``damper``).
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
    overwrite : bool
        Replace an ``out`` file that holds a finished sweep of another grid (default).
        ``False`` refuses with :class:`SweepExistsError` (a ValueError) before any work;
        a finished ``out`` of the same sweep is reused either way (with ``resume``).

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

        With a nonlinear damper in the grid, every (vehicle, speed, track) point is the
        Gaussian equivalent linearisation of that vehicle there
        (:func:`ayd_ss.comfort.equivalent_linear.linearise`, the route of
        :func:`ayd_ss.evaluate`, whose result each point equals; the other indices and
        the PSDs are those of the linearised vehicle, as :func:`ayd_ss.ride_index`
        gives them). The dataset's ``method`` attribute is then ``"equivalent-linear"``
        (``linear_method`` the method of the grid's linear dampers, if any) and it
        holds ``c_eq`` (N s/m) and ``sigma_v`` (m/s), each damper's equivalent damping
        and RMS dashpot velocity (dims as ``status`` plus ``damper_element``, the
        nonlinear elements ``ayd_front_outer``, ...; NaN for a linear damper of the
        grid), and ``estimated_error``, the estimated relative error of the weighted
        RMS (:func:`~ayd_ss.comfort.equivalent_linear.estimated_error`); where it
        exceeds its ``warn_threshold`` attribute (2 %), ``status`` is the warning
        (``"warning: equivalent-linear result at sigma_v/v0 = ..."``). The modes
        (``modal``) are those of the small-amplitude law.

    Raises
    ------
    ValueError
        For bad grid values (one line naming the parameter, a bad nonlinear law
        included); numerical failures of single configurations (a linearisation that
        does not converge among them) are recorded in ``status`` instead. A nonlinear
        damper in ``vehicle`` is refused (the grid would replace it), and so is a
        ``method`` other than ``"exact"`` with a nonlinear damper in the grid.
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
                    resume=resume, progress=progress, compress=compress,
                    overwrite=overwrite)
    return run_sweep(spec, how)


_NONLINEAR_INSTEAD = ("damper=<the law> (or damper='bilinear' with damper_params, whose "
                      "list values are dimensions) and a base vehicle without it")


def _nonlinear_elements(base: Vehicle, plan, comfort: bool, method: str) -> tuple[str, ...]:
    """The elements whose nonlinear laws the sweep linearises (empty: none, or no comfort
    result asked: the modes take the small-amplitude law).

    A nonlinear damper in the base vehicle, which the grid's dampers would silently
    replace, is refused in one line; so is a method other than ``"exact"`` with a
    nonlinear damper in the grid (the linearisation iterates on exact variances).
    """
    from ...comfort.prepared import refuse_nonlinear
    from ...dampers import is_nonlinear
    from ...dampers.nonlinear_dynamics import nonlinear_elements

    refuse_nonlinear(base, "sweep (as the base vehicle: the grid sets its damper)",
                     _NONLINEAR_INSTEAD)
    law = next((d for d, _ in plan.configs if is_nonlinear(d)), None) if comfort else None
    if law is None:
        return ()
    if method != "exact":
        raise ValueError(f"method={method!r} is not allowed with a nonlinear damper "
                         f"({law.kind}): its Gaussian equivalent linearisation iterates on "
                         "exact variances; expected method='exact'")
    veh = dataclasses.replace(base, damper=law)
    return tuple(nonlinear_elements(veh.description))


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
    tracks, track_dim = _as_tracks(spec.track)
    weighting = one_of("weighting", spec.weighting, _weightings())
    # the one conversion of the speeds ((0, 600] km/h, to m/s): the tasks take them in SI
    point = OperatingPoint.from_kmh(spec.speed_kmh, tracks[0], weighting, name="speed_kmh")
    speeds = _grid("speed_kmh", spec.speed_kmh, lambda n, v: float(v))
    plan = _plan(spec.k, spec.c, spec.alpha_deg, spec.damper, spec.damper_params,
                 spec.anti_yaw)
    method = one_of("method", spec.method, _methods())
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
    elements = _nonlinear_elements(base, plan, spec.nmv or fgrid is not None, method)
    points = _point_info(base)
    from ...model.modal import carbody_modes

    modes = tuple(carbody_modes(base.description))
    base = dataclasses.replace(base)  # drop the cached description: tasks pickle the vehicle
    jobs = positive_int("jobs", how.jobs) if how.jobs is not None else None
    chunk_size = positive_int("chunk_size", how.chunk_size) \
        if how.chunk_size is not None else None
    executor = as_executor(how.executor)
    out_path = _out_file(how.out) if how.out is not None else None
    compress = _compress_level(how.compress)

    batched = _batched_enabled()
    nveh = len(plan.configs)
    nsp = len(speeds)
    per_task, per_block = chunk_layout(
        nveh, nsp, method="equivalent-linear" if elements else method if spec.nmv
        else "exact",
        n_tracks=len(tracks) * (len(_job_weightings(index, weighting)) if spec.nmv else 1),
        n_psd=len(fgrid or ()), chunk_size=chunk_size, modal=bool(spec.modal),
        batched=bool(batched and spec.nmv and method == "exact" and plan.configs
                     and _batchable(base, plan.configs)))
    chunks = [(list(range(i, min(i + per_task, nveh))), s0, min(s0 + per_block, nsp))
              for i in range(0, nveh, per_task) for s0 in range(0, nsp, per_block)]

    job = _Job(base, tuple(p[0] for p in points), tuple(map(float, speeds)), tuple(tracks),
               method, weighting, bool(spec.nmv), fgrid, bool(spec.psd_weighted),
               bool(spec.modal), index, modes, batched, elements,
               tuple(point.speeds.tolist()))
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
        if not how.overwrite and out_path.is_file():
            held = _finished_hash(out_path)
            if held is not None and held != grid_hash:
                raise SweepExistsError(out_path, f"out={str(out_path)!r} is not allowed: it "
                                       "holds a finished sweep of another grid; expected a new "
                                       "path (or overwrite=True to replace it)")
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
    floats = _float_values(job, results.vw, results.vu, results.psd, results.lin)
    ds = _dataset(layout, results, floats)
    ds.attrs.update(attrs)
    return ds
