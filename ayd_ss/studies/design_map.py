"""Design map of the anti-yaw damper: critical speed and vertical comfort over ``(k, c)``.

At a given mounting angle, for each Maxwell damper ``(k, c)`` on a grid:

* the linear critical speed of the lateral model (:func:`ayd_ss.critical_speed`), and
* the vertical comfort index NMV_z at a chosen running speed and carbody point of the
  vertical vehicle (``vehicle=``, default the paper's; its own anti-yaw damper and angle
  are replaced by the grid's Maxwell damper, :func:`ayd_ss.evaluate`).

The trade-off is the paper's point: stiffer, more strongly damped anti-yaw dampers keep the
bogies stable to higher speed but pass more vibration into the carbody.
:func:`best_design` picks the grid point with the lowest NMV_z among those whose critical
speed reaches a required value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._threads import one_blas_thread
from .._validation import in_range, one_of, positive
from ..lateral.model import LateralVehicle
from ..lateral.parameters import LateralParameters
from ..lateral.stability import critical_speed

__all__ = ["design_map", "best_design", "refine_design", "Design", "POINT_NAMES"]

POINT_NAMES = {"C": "center", "B1": "front", "B2": "rear"}
"""Carbody points of the vertical comfort index: C (centre), B1 (front bogie), B2 (rear)."""


def _grid(name: str, values, default) -> np.ndarray:
    arr = np.asarray(default if values is None else values, dtype=float).ravel()
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name}={values!r} is not allowed: expected positive finite values")
    return np.unique(arr)


@one_blas_thread  # one small eigenproblem after another
def design_map(
    k_values=None,
    c_values=None,
    *,
    alpha_deg: float = 10.0,
    speed_kmh: float = 300.0,
    point: str = "C",
    track: str | float = "low",
    params: LateralParameters | None = None,
    max_speed_kmh: float = 600.0,
    step_kmh: float = 2.5,
    vehicle=None,
):
    """Critical speed and NMV_z over the ``(k, c)`` plane of the anti-yaw damper.

    Parameters
    ----------
    k_values, c_values : array_like, optional
        Maxwell stiffness (N/m) and damping (N s/m) grids; default 9 log-spaced values each
        over the paper's ranges, 1e6-1e8 N/m and 1e5-5e6 N s/m.
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]``.
    speed_kmh : float
        Running speed of the comfort index, km/h.
    point : str
        Carbody point of the comfort index: a point name of ``vehicle`` (``C``, ``B1``,
        ``B2`` for the paper's vehicle; ``center``, ``front``, ``rear`` also name those).
    track : str or float
        Vertical track quality for NMV_z (see :func:`ayd_ss.nmv`).
    params : LateralParameters, optional
        Lateral coach data (default :class:`~ayd_ss.lateral.LateralParameters`).
    max_speed_kmh, step_kmh : float
        Critical-speed search range and grid (see :func:`ayd_ss.critical_speed`).
    vehicle : Vehicle, optional
        The vertical vehicle of NMV_z (e.g. :func:`ayd_ss.load_vehicle`); default the
        paper's. ``params`` is the lateral model's data, independent of it.

    Returns
    -------
    xarray.Dataset
        Dims ``(k, c)``. ``critical_speed_kmh``: ``inf`` where the model is stable up to
        ``max_speed_kmh`` (the attribute says so); ``hunting_frequency_hz``; ``nmv_z``.
        Attributes: the inputs, and the values without anti-yaw dampers
        (``critical_speed_no_ayd_kmh``, ``nmv_z_no_ayd``).

    Examples
    --------
    >>> from ayd_ss import design_map
    >>> ds = design_map([5e6, 5e7], [1e5, 1e6], speed_kmh=300)
    >>> ds["nmv_z"].dims, ds.attrs["point"]
    (('k', 'c'), 'C')
    """
    import dataclasses

    import xarray as xr

    from ..comfort.model import evaluate_at
    from ..comfort.operating_point import OperatingPoint
    from ..dampers import Maxwell
    from ..model.vehicle import Vehicle

    k_arr = _grid("k_values", k_values, np.logspace(6, 8, 9))
    c_arr = _grid("c_values", c_values, np.logspace(5, math.log10(5e6), 9))
    alpha_deg = in_range("alpha_deg", alpha_deg, 0.0, 90.0, "deg")
    # the one conversion of the speed ((0, 600] km/h) and track for every grid point
    at = OperatingPoint.from_kmh(speed_kmh, track)
    speed_kmh = float(speed_kmh)
    if vehicle is None:
        vehicle = Vehicle()
    elif not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected an ayd_ss Vehicle")
    names = [str(q.name) for q in vehicle.description.points]
    aliases = {n: n for n in names}
    aliases.update({alias: n for n, alias in POINT_NAMES.items() if n in names})
    point = aliases[one_of("point", point, list(aliases))]

    def nmv_z(damper) -> float:  # the vehicle with this anti-yaw damper (None: none)
        veh = dataclasses.replace(vehicle, damper=damper, alpha_deg=alpha_deg)
        return float(evaluate_at(veh, at)[point].nmv)

    p = params or LateralParameters()
    vc = np.full((k_arr.size, c_arr.size), np.inf)
    fh = np.full_like(vc, np.nan)
    nz = np.empty_like(vc)
    for i, k in enumerate(k_arr):
        for j, c in enumerate(c_arr):
            veh = LateralVehicle.from_paper(k, c, alpha_deg, params=p)
            res = critical_speed(veh, max_speed_kmh=max_speed_kmh, step_kmh=step_kmh)
            if res.unstable_at_min_speed:
                vc[i, j] = 0.0
            elif res.critical_speed_kmh is not None:
                vc[i, j] = res.critical_speed_kmh
                fh[i, j] = res.hunting_frequency_hz
            nz[i, j] = nmv_z(Maxwell(k=float(k), c=float(c)))
    base = critical_speed(anti_yaw=False, params=p, max_speed_kmh=max_speed_kmh,
                          step_kmh=step_kmh)
    base_nmv = nmv_z(None)
    return xr.Dataset(
        {"critical_speed_kmh": (("k", "c"), vc, {
            "units": "km/h", "long_name": "linear critical speed",
            "note": f"inf: no instability up to max_speed_kmh = {max_speed_kmh:g} km/h"}),
         "hunting_frequency_hz": (("k", "c"), fh, {"units": "Hz"}),
         "nmv_z": (("k", "c"), nz, {"long_name": f"NMV_z at {point}, {speed_kmh:g} km/h"})},
        coords={"k": ("k", k_arr, {"units": "N/m"}), "c": ("c", c_arr, {"units": "N s/m"})},
        attrs={"alpha_deg": alpha_deg, "speed_kmh": speed_kmh, "point": point,
               "track": str(track), "max_speed_kmh": float(max_speed_kmh),
               "critical_speed_no_ayd_kmh": (math.inf if base.critical_speed_kmh is None
                                             else base.critical_speed_kmh),
               "nmv_z_no_ayd": float(base_nmv)})


@dataclass(frozen=True)
class Design:
    """The chosen ``(k, c)`` of :func:`best_design` (``k is None``: no grid point feasible)."""

    k: float | None
    c: float | None
    nmv_z: float | None
    critical_speed_kmh: float | None
    min_critical_speed_kmh: float
    feasible_points: int
    grid_points: int
    edge: tuple[str, ...] = ()
    """Where the choice lies on the edge of the searched ranges: ``"k min"``, ``"k max"``,
    ``"c min"``, ``"c max"`` (the optimum may lie beyond it)."""
    grid_choice: tuple[float, float, float] | None = None
    """``(k, c, nmv_z)`` of the grid point that :func:`refine_design` started from."""

    def to_dict(self, ds=None) -> dict:
        out = {"k": self.k, "c": self.c, "nmv_z": self.nmv_z, "on_edge": bool(self.edge),
               "edge": list(self.edge),
               "critical_speed_kmh": (None if self.critical_speed_kmh is None
                                      or math.isinf(self.critical_speed_kmh)
                                      else self.critical_speed_kmh),
               "min_critical_speed_kmh": self.min_critical_speed_kmh,
               "feasible_points": self.feasible_points, "grid_points": self.grid_points}
        if self.k is not None and math.isinf(self.critical_speed_kmh or 0.0) and ds is not None:
            out["note"] = (f"no instability below {ds.attrs['max_speed_kmh']:g} km/h for the "
                           "chosen damper")
        if self.grid_choice is not None:
            out["grid_k"], out["grid_c"], out["grid_nmv_z"] = self.grid_choice
        if self.k is None:
            out["message"] = (f"no (k, c) on the grid reaches a critical speed of "
                              f"{self.min_critical_speed_kmh:g} km/h")
        if ds is not None:
            out.update({"speed_kmh": ds.attrs["speed_kmh"], "point": ds.attrs["point"],
                        "alpha_deg": ds.attrs["alpha_deg"],
                        "nmv_z_no_ayd": ds.attrs["nmv_z_no_ayd"]})
        return out


def best_design(ds, min_critical_speed_kmh: float) -> Design:
    """The grid point with the lowest NMV_z whose critical speed is at least the given one.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`design_map`.
    min_critical_speed_kmh : float
        Required critical speed, km/h; at most the map's ``max_speed_kmh`` (above it the
        constraint cannot be checked).

    Returns
    -------
    Design

    Examples
    --------
    >>> from ayd_ss import design_map
    >>> from ayd_ss.studies.design_map import best_design
    >>> ds = design_map([5e6, 5e7], [1e5, 1e6])
    >>> d = best_design(ds, 300)
    >>> d.critical_speed_kmh >= 300
    True
    """
    vmin = positive("min_critical_speed_kmh", min_critical_speed_kmh, "km/h")
    if vmin > ds.attrs["max_speed_kmh"]:
        raise ValueError(f"min_critical_speed_kmh={vmin:g} is not allowed: expected at most "
                         f"the map's max_speed_kmh={ds.attrs['max_speed_kmh']:g}")
    vc = ds["critical_speed_kmh"].values
    nz = ds["nmv_z"].values
    ok = vc >= vmin
    n = int(ok.sum())
    if n == 0:
        return Design(None, None, None, None, vmin, 0, vc.size)
    masked = np.where(ok, nz, np.inf)
    i, j = np.unravel_index(int(np.argmin(masked)), masked.shape)
    k, c = float(ds["k"].values[i]), float(ds["c"].values[j])
    return Design(k, c, float(nz[i, j]), float(vc[i, j]), vmin, n, vc.size,
                  edge=_edge(k, c, ds["k"].values, ds["c"].values))


def _edge(k: float, c: float, ks, cs) -> tuple[str, ...]:
    where = []
    for name, v, axis in (("k", k, ks), ("c", c, cs)):
        if len(axis) > 1 and v <= axis[0] * (1 + 1e-12):
            where.append(f"{name} min")
        elif len(axis) > 1 and v >= axis[-1] * (1 - 1e-12):
            where.append(f"{name} max")
    return tuple(where)


def _between(axis, v: float, n: int) -> np.ndarray:
    """``n`` log-spaced values between the neighbours of ``v`` on ``axis`` (and ``v``)."""
    i = int(np.argmin(np.abs(np.log(axis) - math.log(v))))
    lo, hi = axis[max(i - 1, 0)], axis[min(i + 1, len(axis) - 1)]
    return np.unique(np.append(np.geomspace(lo, hi, n), v))


def refine_design(design: Design, ds, *, n: int = 5, rounds: int = 2, **map_kwargs) -> Design:
    """Refine a grid choice between its neighbours on finer log grids.

    Each round evaluates a :func:`design_map` of ``n`` x ``n`` (k, c) values between the
    neighbours of the current choice (never beyond the first grid's ranges) and keeps its
    :func:`best_design`. The result's ``edge`` says whether it lies on the first grid's
    range limits, where the true optimum may lie outside the searched ranges.

    Parameters
    ----------
    design : Design
        From :func:`best_design` on ``ds``.
    ds : xarray.Dataset
        The :func:`design_map` of ``design``.
    n, rounds : int
        Values per axis of each refinement grid, and the number of refinements.
    **map_kwargs
        The keywords ``ds`` was made with (``alpha_deg``, ``speed_kmh``, ``point``,
        ``track``, ``params``, ``max_speed_kmh``, ``vehicle``...).

    Returns
    -------
    Design
        The refined choice (its ``feasible_points`` and ``grid_points`` are the first
        grid's), with ``grid_choice`` the grid point it started from.
    """
    if design.k is None:
        return design
    ks0, cs0 = np.asarray(ds["k"].values, float), np.asarray(ds["c"].values, float)
    best, ks, cs = design, ks0, cs0
    for _ in range(int(rounds)):
        ks, cs = _between(ks, best.k, n), _between(cs, best.c, n)
        sub = design_map(ks, cs, **map_kwargs)
        cand = best_design(sub, design.min_critical_speed_kmh)
        if cand.k is not None and cand.nmv_z <= best.nmv_z:
            best = cand
    return dataclasses.replace(
        best, feasible_points=design.feasible_points, grid_points=design.grid_points,
        edge=_edge(best.k, best.c, ks0, cs0), grid_choice=(design.k, design.c, design.nmv_z))
