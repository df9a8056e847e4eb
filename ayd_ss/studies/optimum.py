"""The anti-yaw damping that minimises NMV_z, and the paper's Table 3.

For a given damper stiffness ``k`` the comfort index at one carbody point is a smooth
function of the damping ``c`` with one interior minimum (paper, section 6). It is found
in two steps: a coarse logarithmic grid over ``bounds`` brackets the smallest value
(so a local dip elsewhere cannot capture the search), then a bounded Brent search on
``log10 c`` (:func:`scipy.optimize.minimize_scalar`) between the bracketing grid points
converges to better than ``rtol`` (1 %) in ``c``. A minimum on a bound is reported as an
error, never returned as an optimum.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._units import kmh_to_ms
from .._validation import ConvergenceError, in_range, one_of, positive, positive_int
from ..comfort.model import METHODS, POINTS, ComfortModel, as_spectrum, nmv_from_rms
from ..comfort.prepared import refuse_nonlinear
from ..excitation.track import TrackSpectrum
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle
from ..weighting.filters import WEIGHTINGS

__all__ = ["OptimalDamping", "Table3", "optimal_damping", "table3", "TABLE3_K"]

TABLE3_K = (5e6, 1e7, 5e7)
"""The damper stiffnesses of the paper's Table 3, N/m."""


@dataclass(frozen=True)
class OptimalDamping:
    """The NMV-minimising anti-yaw damping at one point.

    Attributes
    ----------
    c : float
        Optimal damping, N s/m.
    nmv : float
        NMV_z at ``c``.
    k : float
        Damper stiffness, N/m.
    point : str
        ``"center"``, ``"front"`` or ``"rear"``.
    speed_kmh, alpha_deg, track_A : float
        The operating point.
    nmv_no_ayd : float
        NMV_z at the same point without anti-yaw dampers.
    evaluations : int
        Vehicles evaluated (grid and search).
    index : str
        The ride index minimised (:data:`ayd_ss.comfort.indices.RIDE_INDICES`); for an
        index other than ``"nmv"``, ``nmv`` and ``nmv_no_ayd`` hold that index's values
        (also as :attr:`value` and :attr:`value_no_ayd`).
    """

    c: float
    nmv: float
    k: float
    point: str
    speed_kmh: float
    alpha_deg: float
    track_A: float
    nmv_no_ayd: float
    evaluations: int = 0
    index: str = "nmv"

    @property
    def value(self) -> float:
        """The minimised index at ``c`` (``nmv`` for ``index="nmv"``)."""
        return self.nmv

    @property
    def value_no_ayd(self) -> float:
        """The index without anti-yaw dampers."""
        return self.nmv_no_ayd

    @property
    def reduction_percent(self) -> float:
        """``100 (NMV_no_ayd - NMV) / NMV_no_ayd``."""
        return 100.0 * (self.nmv_no_ayd - self.nmv) / self.nmv_no_ayd


class _Objective:
    """NMV_z at the three points as a function of ``c``, cached (one vehicle per ``c``)."""

    def __init__(self, k, speed, alpha_deg, spec, weighting, params, method="exact",
                 from_rms=nmv_from_rms):
        self.k, self.speed, self.alpha, self.spec = k, speed, alpha_deg, spec
        self.weighting, self.params, self.method = weighting, params, method
        self.from_rms = from_rms  # the index's formula (registry)
        self.cache: dict[float, np.ndarray] = {}

    def __call__(self, c: float) -> np.ndarray:
        if c not in self.cache:
            veh = Vehicle.from_paper(self.k, c, self.alpha, params=self.params)
            vw, _ = ComfortModel(veh, weighting=self.weighting).variances(
                self.speed, self.spec, method=self.method)
            self.cache[c] = np.asarray(self.from_rms(np.sqrt(vw)), dtype=float)
        return self.cache[c]


def _no_ayd(speed, spec, weighting, params, method="exact", from_rms=nmv_from_rms) -> np.ndarray:
    veh = Vehicle.from_paper(anti_yaw=False, params=params)
    vw, _ = ComfortModel(veh, weighting=weighting).variances(speed, spec, method=method)
    return np.asarray(from_rms(np.sqrt(vw)), dtype=float)


def _check_bounds(bounds) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in bounds)
    except (TypeError, ValueError):
        raise ValueError(f"bounds={bounds!r} is not allowed: expected (c_min, c_max) in "
                         "N s/m") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"bounds={bounds!r} is not allowed: expected 0 < c_min < c_max "
                         "(N s/m)")
    return lo, hi


def _search(obj: _Objective, ip: int, lo: float, hi: float, rtol: float, grid_points: int):
    from scipy.optimize import minimize_scalar

    x = np.linspace(math.log10(lo), math.log10(hi), grid_points)
    f = np.array([obj(10.0 ** xi)[ip] for xi in x])
    j = int(np.argmin(f))
    if j in (0, len(x) - 1):
        side = "lower" if j == 0 else "upper"
        raise ConvergenceError(
            f"bounds=({lo:g}, {hi:g}) do not bracket the optimum of k={obj.k:g} at point "
            f"{list(POINTS)[ip]!r}: the index is smallest at the {side} bound c={10 ** x[j]:g} "
            "N s/m; widen the bounds")
    xatol = math.log10(1.0 + rtol) / 4.0
    res = minimize_scalar(lambda xi: obj(10.0 ** xi)[ip], bounds=(x[j - 1], x[j + 1]),
                          method="bounded", options={"xatol": xatol, "maxiter": 200})
    if not res.success:
        raise ConvergenceError(f"the optimum search for k={obj.k:g} did not converge: "
                               f"{res.message}")
    fbest = float(res.fun)
    if fbest > f[j] * (1 + 1e-12):  # Brent must not end above the grid's best point
        raise ConvergenceError(f"the optimum search for k={obj.k:g} ended at {fbest:.6g} "
                               f"above the grid value {f[j]:.6g}")
    return 10.0 ** float(res.x), fbest


def optimal_damping(
    k: float,
    *,
    speed_kmh: float = 300.0,
    alpha_deg: float = 10.0,
    point: str = "center",
    bounds: tuple[float, float] = (1e4, 1e7),
    track: str | float | TrackSpectrum = "low",
    weighting: str = "en12299",
    params: VehicleParameters | None = None,
    rtol: float = 0.01,
    grid_points: int = 25,
    method: str = "exact",
    index: str = "nmv",
) -> OptimalDamping:
    """The Maxwell anti-yaw damping ``c`` that minimises a ride index at one carbody point.

    Parameters
    ----------
    k : float
        Damper stiffness, N/m (> 0).
    speed_kmh : float
        km/h (default 300, the paper's).
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]`` (default 10).
    point : {"center", "front", "rear"}
    bounds : (float, float)
        Search interval for ``c``, N s/m.
    track : str, float or TrackSpectrum
        Default ``"low"`` (A = 1.080e-6 rad m).
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (the weighting of NMV).
    params : VehicleParameters, optional
    rtol : float
        Relative accuracy in ``c`` (default 1 %).
    grid_points : int
        Points of the bracketing log grid (>= 5).
    method : str
        A variance method of :data:`ayd_ss.comfort.methods.METHODS` (default ``"exact"``).
    index : str
        The ride index to minimise, a name of :data:`ayd_ss.comfort.indices.RIDE_INDICES`
        (default ``"nmv"``); another index fixes the weighting (a different
        ``weighting`` is refused) and is its registry formula of the weighted RMS.

    Returns
    -------
    OptimalDamping
        ``.c`` (N s/m), ``.nmv`` (the index value, also ``.value``) and the operating
        point.

    Raises
    ------
    ConvergenceError
        If the minimum lies on a bound or the search fails.

    Examples
    --------
    >>> from ayd_ss.studies.optimum import optimal_damping
    >>> opt = optimal_damping(1e7)
    >>> 1e4 < opt.c < 1e7 and opt.nmv < opt.nmv_no_ayd
    True
    """
    res = _optima(k, [point], speed_kmh, alpha_deg, bounds, track, weighting, params, rtol,
                  grid_points, method, index)
    return res[0]


def _index(index: str, weighting: str):
    """(weighting, formula) of the ride index ``index``, from the registry."""
    from ..comfort.indices import RIDE_INDICES

    ix = RIDE_INDICES[one_of("index", index, RIDE_INDICES)]
    if ix.name == "nmv":
        return weighting, nmv_from_rms
    if weighting not in ("en12299", ix.weighting):
        raise ValueError(f"weighting={weighting!r} is not allowed with index={index!r}: the "
                         f"index fixes the weighting ({ix.weighting!r})")
    return ix.weighting, ix.from_rms


def _optima(k, points, speed_kmh, alpha_deg, bounds, track, weighting, params, rtol,
            grid_points, method="exact", index="nmv") -> list[OptimalDamping]:
    refuse_nonlinear(params, "optimal_damping", "a VehicleParameters (the search varies "
                     "Maxwell c); for a nonlinear damper, ayd_ss.evaluate(Vehicle(damper=...), "
                     "speed_kmh) or ayd_ss.studies.blow_off_study.blow_off_study")
    k = positive("k", k, "N/m")
    speed = kmh_to_ms(speed_kmh)
    speed_kmh = float(speed_kmh)
    alpha_deg = in_range("alpha_deg", alpha_deg, 0.0, 90.0, "deg")
    for p in points:
        one_of("point", p, list(POINTS))
    lo, hi = _check_bounds(bounds)
    rtol = in_range("rtol", rtol, 1e-6, 0.5, closed=True)
    grid_points = positive_int("grid_points", grid_points)
    if grid_points < 5:
        raise ValueError(f"grid_points={grid_points} is not allowed: expected an integer >= 5")
    one_of("weighting", weighting, WEIGHTINGS)
    one_of("method", method, METHODS)
    weighting, from_rms = _index(index, weighting)
    spec = as_spectrum(track)
    obj = _Objective(k, speed, alpha_deg, spec, weighting, params, method, from_rms)
    base = _no_ayd(speed, spec, weighting, params, method, from_rms)
    out = []
    for p in points:
        ip = list(POINTS).index(p)
        c, f = _search(obj, ip, lo, hi, rtol, grid_points)
        out.append(OptimalDamping(c=c, nmv=f, k=k, point=p, speed_kmh=speed_kmh,
                                  alpha_deg=alpha_deg, track_A=getattr(spec, "A", None),
                                  nmv_no_ayd=float(base[ip]), evaluations=len(obj.cache),
                                  index=index))
    return out


@dataclass(frozen=True)
class Table3:
    """The paper's Table 3: optimal damping and minimum NMV_z per ``k`` and point.

    Attributes
    ----------
    rows : tuple of OptimalDamping
        ``k``-major, points in the order C, B1, B2.
    """

    rows: tuple[OptimalDamping, ...]
    columns: tuple[str, ...] = field(default=(
        "k_N_per_m", "point", "point_label", "c_opt_Ns_per_m", "nmv_min", "nmv_no_ayd",
        "reduction_percent"))

    def records(self) -> list[dict]:
        """One dict per row, keys :attr:`columns`."""
        return [{"k_N_per_m": r.k, "point": r.point, "point_label": POINTS[r.point],
                 "c_opt_Ns_per_m": r.c, "nmv_min": r.nmv, "nmv_no_ayd": r.nmv_no_ayd,
                 "reduction_percent": r.reduction_percent} for r in self.rows]

    def to_csv(self, path: str | os.PathLike) -> Path:
        """Write the table as CSV (full precision)."""
        path = Path(path)
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(self.columns))
            w.writeheader()
            for rec in self.records():
                w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in rec.items()})
        return path

    def to_markdown(self) -> str:
        """A Markdown table (c to 3 significant figures, NMV to 3 decimals)."""
        r0 = self.rows[0]
        lines = [f"Optimal anti-yaw damping at {r0.speed_kmh:g} km/h, alpha = "
                 f"{r0.alpha_deg:g} deg, track A = {r0.track_A:.4g} rad m", "",
                 "| k (N/m) | point | c_opt (N s/m) | NMV_min | NMV without AYD | reduction |",
                 "|---:|:---|---:|---:|---:|---:|"]
        for r in self.rows:
            lines.append(f"| {r.k:.0e} | {r.point} ({POINTS[r.point]}) | {r.c:.3g} | "
                         f"{r.nmv:.3f} | {r.nmv_no_ayd:.3f} | {r.reduction_percent:.1f} % |")
        return "\n".join(lines) + "\n"

    def _repr_markdown_(self) -> str:
        return self.to_markdown()


def table3(
    ks=TABLE3_K,
    *,
    speed_kmh: float = 300.0,
    alpha_deg: float = 10.0,
    bounds: tuple[float, float] = (1e4, 1e7),
    track: str | float | TrackSpectrum = "low",
    weighting: str = "en12299",
    params: VehicleParameters | None = None,
    rtol: float = 0.01,
    grid_points: int = 25,
    method: str = "exact",
) -> Table3:
    """The paper's Table 3: for each ``k``, the optimal ``c`` and NMV_min at C, B1, B2.

    Parameters
    ----------
    ks : sequence of float
        Damper stiffnesses, N/m (default 5e6, 1e7, 5e7).
    speed_kmh, alpha_deg, bounds, track, weighting, params, rtol, grid_points, method
        As :func:`optimal_damping`.

    Returns
    -------
    Table3
        Nine rows for the default ``ks``.

    Examples
    --------
    >>> from ayd_ss.studies.optimum import table3
    >>> len(table3().rows)
    9
    """
    rows: list[OptimalDamping] = []
    for k in np.atleast_1d(np.asarray(ks, dtype=float)):
        rows += _optima(float(k), list(POINTS), speed_kmh, alpha_deg, bounds, track,
                        weighting, params, rtol, grid_points, method)
    return Table3(tuple(rows))
