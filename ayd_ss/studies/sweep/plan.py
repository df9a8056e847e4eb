"""Sweep planning: the grid's values, its vehicles (damper x angle), tracks and the
task layout (how many vehicles and speeds a task holds)."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._validation import in_range, one_of, positive
from ...dampers import DamperModel, Maxwell, damper_from_params
from ...dampers.registry import damper_label
from ...excitation.track import TrackSpectrum
from ...model.parameters import VehicleParameters
from ...model.vehicle import Vehicle


def _methods() -> tuple[str, ...]:
    """The variance methods (the comfort registry; the one place sweep reads it)."""
    from ...comfort.model import METHODS

    return tuple(METHODS)


def _weightings() -> tuple[str, ...]:
    """The Wb parameter sets (the weighting registry; the one place sweep reads it)."""
    from ...weighting.filters import WEIGHTINGS

    return tuple(WEIGHTINGS)


def _indices() -> tuple[str, ...]:
    """The ride indices (the index registry; the one place sweep reads it)."""
    from ...comfort.indices import RIDE_INDICES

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
    from ...comfort.indices import RIDE_INDICES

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
    from ...comfort.model import as_spectrum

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


# Seconds of work, measured on the 2-core development machine (benchmarks/bench_report.py
# prints the sweep timings): a vehicle's set-up, one speed by each variance method, one
# PSD frequency at one speed. Only their ratios matter: they size the tasks.
_COST_VEHICLE_S = 2e-3


_COST_SPEED_S = {"exact": 3e-5, "pade": 1.0, "frequency": 0.6,
                 # a nonlinear damper: its Gaussian equivalent linearisation at each speed
                 # (3 to 7 exact evaluations, 6 to 20 ms; benchmarks/bench_nonlinear.py)
                 "equivalent-linear": 1e-2}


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
