"""The anti-yaw damping that minimises NMV_z, and the paper's Table 3.

For a given damper stiffness ``k`` the comfort index at one carbody point is a smooth
function of the damping ``c`` with one interior minimum (paper, section 6). It is found
in two steps: a coarse logarithmic grid over ``bounds`` brackets the smallest value
(so a local dip elsewhere cannot capture the search), then a bounded Brent search on
``log10 c`` (:func:`scipy.optimize.minimize_scalar`) between the bracketing grid points
converges to better than ``rtol`` (1 %) in ``c``. A minimum on a bound is reported as an
error, never returned as an optimum.

A nonlinear damper (``damper=BlowOffDamper(...)`` or a :class:`~ayd_ss.dampers.TableDamper`)
is designed the way its valve is tuned: its damping level. The search varies the law's
small-amplitude damping ``c = f'(0)`` (``c1`` of the bilinear law) with every slope scaled
by the same factor (``c2 / c1`` fixed; a table's forces scaled), at fixed ``k_s`` and knee
velocities (:meth:`~ayd_ss.dampers.blow_off.NonlinearDamper.with_damping`), and each
candidate is evaluated by Gaussian equivalent linearisation at the operating point
(:func:`ayd_ss.comfort.equivalent_linear.linearise`, the route of :func:`ayd_ss.evaluate`).
In the linear limit (``c1 = c2``, or ``v0`` far above the dashpot velocities) this is the
Maxwell search with ``k = k_s``, to the last digit.

Points are named as the vehicle names them (``"C"``, ``"B1"``, ``"B2"``); the aliases
``"center"``, ``"front"``, ``"rear"`` (:data:`ayd_ss.comfort.plant.REFERENCE_POINTS`) are
accepted on input, and results carry the canonical name.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._validation import ConvergenceError, in_range, one_of, positive, positive_int
from ..comfort.model import METHODS, ComfortModel, nmv_from_rms
from ..comfort.operating_point import OperatingPoint
from ..comfort.plant import REFERENCE_POINTS
from ..comfort.prepared import refuse_nonlinear
from ..dampers import is_nonlinear
from ..excitation.track import TrackSpectrum
from ..model.layout import POINTS as POINT_LABELS
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle
from ..weighting.filters import WEIGHTINGS

__all__ = ["OptimalDamping", "Table3", "optimal_damping", "table3", "TABLE3_K"]

TABLE3_K = (5e6, 1e7, 5e7)
"""The damper stiffnesses of the paper's Table 3, N/m."""

_POINTS = tuple(REFERENCE_POINTS.values())  # C, B1, B2: the paper vehicle's points, in order


def _point_name(point) -> str:
    """The canonical point name of ``point`` (an alias center/front/rear is accepted)."""
    name = REFERENCE_POINTS.get(point, point) if isinstance(point, str) else point
    if name not in _POINTS:
        raise ValueError(f"point={point!r} is not allowed: expected one of "
                         f"{', '.join(map(repr, _POINTS))} (or the aliases "
                         f"{', '.join(map(repr, REFERENCE_POINTS))})")
    return name


@dataclass(frozen=True)
class OptimalDamping:
    """The NMV-minimising anti-yaw damping at one point.

    Attributes
    ----------
    c : float
        Optimal damping, N s/m (of a nonlinear damper: its small-amplitude damping
        ``f'(0)``, ``c1`` of the bilinear law).
    nmv : float
        NMV_z at ``c``.
    k : float
        Damper stiffness, N/m (of a nonlinear damper: its series stiffness ``k_s``).
    point : str
        ``"C"``, ``"B1"`` or ``"B2"``.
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
    method : str
        ``"exact"`` (or the variance method) for the Maxwell search,
        ``"equivalent-linear"`` for a nonlinear damper.
    damper : NonlinearDamper or None
        The optimal nonlinear law (the given law at damping level ``c``).
    linearisation : dict or None
        Of a nonlinear damper, at the optimum: each element's ``c_eq`` (N s/m),
        ``sigma_v`` (m/s), ``sigma_v_over_v0`` and estimated error, the largest estimated
        error and, when it exceeds 2 %, the ``warning``
        (:meth:`~ayd_ss.comfort.equivalent_linear.Linearisation.to_dict`).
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
    method: str = "exact"
    damper: object = None
    linearisation: dict | None = field(default=None, compare=False)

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
    """NMV_z at the three points as a function of ``c``, cached (one vehicle per ``c``).

    With a nonlinear ``law``, the vehicle carries ``law.with_damping(c)`` and its variances
    are those of its Gaussian equivalent linearisation; :attr:`lins` keeps each
    linearisation.
    """

    def __init__(self, k, point: OperatingPoint, alpha_deg, params, method="exact",
                 from_rms=nmv_from_rms, law=None):
        self.k, self.point, self.alpha = k, point, alpha_deg  # the checked speed and track
        self.weighting, self.params, self.method = point.weighting, params, method
        self.from_rms = from_rms  # the index's formula (registry)
        self.law = law
        self.cache: dict[float, np.ndarray] = {}
        self.lins: dict[float, object] = {}

    def __call__(self, c: float) -> np.ndarray:
        if c not in self.cache:
            if self.law is None:
                veh = Vehicle.from_paper(self.k, c, self.alpha, params=self.params)
                vw = ComfortModel(veh, weighting=self.weighting).variances_at(
                    self.point, self.method)[0][0]
            else:
                from ..comfort.equivalent_linear import linearise_at

                veh = Vehicle(params=self.params, damper=self.law.with_damping(c),
                              alpha_deg=self.alpha)
                lin = linearise_at(veh, self.point)
                vw = lin.variances[0]
                self.lins[c] = lin
            self.cache[c] = np.asarray(self.from_rms(np.sqrt(vw)), dtype=float)
        return self.cache[c]


def _no_ayd(point: OperatingPoint, params, method="exact",
            from_rms=nmv_from_rms) -> np.ndarray:
    veh = Vehicle.from_paper(anti_yaw=False, params=params)
    vw = ComfortModel(veh, weighting=point.weighting).variances_at(point, method)[0][0]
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
            f"{_POINTS[ip]!r}: the index is smallest at the {side} bound c={10 ** x[j]:g} "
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
    k: float | None = None,
    *,
    damper=None,
    speed_kmh: float = 300.0,
    alpha_deg: float = 10.0,
    point: str = "C",
    bounds: tuple[float, float] = (1e4, 1e7),
    track: str | float | TrackSpectrum = "low",
    weighting: str = "en12299",
    params: VehicleParameters | None = None,
    rtol: float = 0.01,
    grid_points: int = 25,
    method: str = "exact",
    index: str = "nmv",
) -> OptimalDamping:
    """The anti-yaw damping ``c`` that minimises a ride index at one carbody point.

    Parameters
    ----------
    k : float
        Stiffness of the Maxwell damper, N/m (> 0); not with ``damper``.
    damper : NonlinearDamper, optional
        A nonlinear law (:class:`~ayd_ss.dampers.BlowOffDamper`,
        :class:`~ayd_ss.dampers.TableDamper`) instead of the Maxwell damper: the search
        varies its damping level ``c = f'(0)`` (``c1``, with ``c2 / c1`` fixed), at fixed
        ``k_s`` and blow-off velocity, and evaluates each candidate by Gaussian
        equivalent linearisation (see the module docstring). Only with ``method="exact"``.
    speed_kmh : float
        km/h (default 300, the paper's).
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]`` (default 10).
    point : {"C", "B1", "B2"}
        The point (default ``"C"``); the aliases ``"center"``, ``"front"``, ``"rear"``
        are accepted, the result names the point canonically.
    bounds : (float, float)
        Search interval for ``c``, N s/m (of a nonlinear damper: for ``f'(0)``).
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
        point; for a nonlinear damper ``method="equivalent-linear"``, the optimal law
        ``.damper`` and, at the optimum, each damper's ``c_eq`` and ``sigma_v`` in
        ``.linearisation``.

    Raises
    ------
    ConvergenceError
        If the minimum lies on a bound or the search fails (or, for a nonlinear damper,
        a linearisation does not converge).

    Warns
    -----
    EquivalentLinearWarning
        For a nonlinear damper whose linearisation at the optimum has an estimated error
        above 2 % (:data:`ayd_ss.comfort.equivalent_linear.WARN_ERROR`).

    Examples
    --------
    >>> from ayd_ss.studies.optimum import optimal_damping
    >>> opt = optimal_damping(1e7)
    >>> 1e4 < opt.c < 1e7 and opt.nmv < opt.nmv_no_ayd, opt.point
    (True, 'C')
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> nl = optimal_damping(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.05), point="front")
    >>> nl.method, nl.point, nl.damper.c2 / nl.damper.c1
    ('equivalent-linear', 'B1', 0.1)
    """
    law = None
    if damper is not None:
        if not is_nonlinear(damper):
            raise ValueError(f"damper={damper!r} is not allowed: expected a nonlinear law "
                             "(BlowOffDamper, TableDamper); for a Maxwell damper give k")
        if k is not None:
            raise ValueError(f"k={k!r} is not allowed with damper=: the law's k_s is the "
                             "stiffness; expected k=None")
        if method != "exact":
            raise ValueError(f"method={method!r} is not allowed with a nonlinear damper "
                             f"({damper.kind}): its Gaussian equivalent linearisation "
                             "iterates on exact variances; expected method='exact'")
        law, k = damper, damper.k_s
    elif k is None:
        raise ValueError("k=None is not allowed: expected the Maxwell stiffness (N/m) or a "
                         "nonlinear damper=")
    res = _optima(k, [point], speed_kmh, alpha_deg, bounds, track, weighting, params, rtol,
                  grid_points, method, index, law)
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
            grid_points, method="exact", index="nmv", law=None) -> list[OptimalDamping]:
    refuse_nonlinear(params, "optimal_damping", "a VehicleParameters as params, and the "
                     "nonlinear law as damper=")
    k = positive("k", k, "N/m")
    alpha_deg = in_range("alpha_deg", alpha_deg, 0.0, 90.0, "deg")
    points = [_point_name(p) for p in points]
    lo, hi = _check_bounds(bounds)
    rtol = in_range("rtol", rtol, 1e-6, 0.5, closed=True)
    grid_points = positive_int("grid_points", grid_points)
    if grid_points < 5:
        raise ValueError(f"grid_points={grid_points} is not allowed: expected an integer >= 5")
    one_of("weighting", weighting, WEIGHTINGS)
    one_of("method", method, METHODS)
    weighting, from_rms = _index(index, weighting)
    # the one conversion of the speed ((0, 600] km/h) and track for every evaluation
    point = OperatingPoint.from_kmh(speed_kmh, track, weighting, one=True)
    speed_kmh = float(speed_kmh)
    obj = _Objective(k, point, alpha_deg, params, method, from_rms, law)
    base = _no_ayd(point, params, method, from_rms)
    out = []
    for p in points:
        ip = _POINTS.index(p)
        c, f = _search(obj, ip, lo, hi, rtol, grid_points)
        extra = {"method": method} if law is None else _nonlinear_optimum(obj, c)
        out.append(OptimalDamping(c=c, nmv=f, k=k, point=p, speed_kmh=speed_kmh,
                                  alpha_deg=alpha_deg, track_A=point.A,
                                  nmv_no_ayd=float(base[ip]), evaluations=len(obj.cache),
                                  index=index, **extra))
    return out


def _nonlinear_optimum(obj: _Objective, c: float) -> dict:
    """The fields of a nonlinear damper's optimum: its law and linearisation at ``c``
    (warned about when its estimated error exceeds the threshold)."""
    import warnings

    from ..comfort.equivalent_linear import EquivalentLinearWarning, accuracy_warning

    obj(c)  # the search's best point is cached: no new evaluation
    lin = obj.lins[c]
    info = lin.to_dict()
    msg = accuracy_warning(lin)
    if msg is not None:
        info["warning"] = msg
        warnings.warn(msg, EquivalentLinearWarning, stacklevel=4)
    return {"method": "equivalent-linear", "damper": obj.law.with_damping(c),
            "linearisation": info}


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
        return [{"k_N_per_m": r.k, "point": r.point, "point_label": POINT_LABELS[r.point],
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
            lines.append(f"| {r.k:.0e} | {POINT_LABELS[r.point]} ({r.point}) | {r.c:.3g} | "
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
        rows += _optima(float(k), list(_POINTS), speed_kmh, alpha_deg, bounds, track,
                        weighting, params, rtol, grid_points, method)
    return Table3(tuple(rows))
