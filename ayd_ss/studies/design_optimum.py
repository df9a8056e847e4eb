"""Multi-parameter design optimisation of the anti-yaw dampers (and the suspension).

:func:`optimal_design` minimises a speed-weighted NMV_z at one carbody point,
``f(theta) = sum_i w_i NMV_z(v_i; theta)``, over any subset of the Maxwell damper
parameters ``k``, ``c``, ``alpha_deg`` and the suspension fields of
:data:`ayd_ss.comfort.gradients.AFFINE_FIELDS`, with :func:`scipy.optimize.minimize`
(L-BFGS-B with bounds, or trust-constr) and the analytic exact-delay gradient of
:func:`ayd_ss.comfort.gradients.nmv_gradient` as ``jac``. Stiffnesses and dampings are
searched on ``log10`` (they span decades), the angle in degrees.

The vehicle is the paper's layout (``params=``) or any vertical :class:`~ayd_ss.Vehicle`
(``vehicle=``, e.g. ``ayd_ss.load_vehicle("manchester")`` or a carbody with bending modes
and its own points), whose anti-yaw damper and angle are replaced by the Maxwell ``(k, c,
alpha_deg)`` being optimised.

The 1-D problem (``vary=("c",)``, one speed) is the one :func:`ayd_ss.optimal_damping`
solves by grid and Brent search; the two agree on the reference (tested; on another
vehicle against a Brent search of ComfortModel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import ConvergenceError, one_of
from ..comfort.gradients import (
    AFFINE_FIELDS,
    DAMPER_PARAMETERS,
    nmv_gradient,
    point_rows,
    template_vehicle,
)
from ..comfort.operating_point import OperatingPoint
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle

__all__ = ["DesignOptimum", "optimal_design", "DEFAULT_BOUNDS"]

DEFAULT_BOUNDS = {"k": (1e6, 1e8), "c": (1e4, 1e7), "alpha_deg": (0.0, 30.0)}
"""Search bounds of the damper parameters (N/m, N s/m, degrees); a suspension field
defaults to a factor 3 either side of its current value."""


@dataclass(frozen=True)
class DesignOptimum:
    """The result of :func:`optimal_design`.

    Attributes
    ----------
    x : dict
        Optimal value of each varied parameter (SI, ``alpha_deg`` in degrees).
    objective : float
        ``sum_i w_i NMV_z(v_i)`` at ``x``.
    nmv : ndarray (len(speeds_kmh),)
        NMV_z at the point at each speed.
    gradient : dict
        ``d objective / d parameter`` at ``x`` (per unit of the parameter).
    projected_gradient : float
        Largest ``|d objective / d log10 theta|`` (``/ d alpha_deg`` for the angle) over
        the parameters not held by a bound: ~0 at a stationary point.
    at_bound : dict
        ``"lower"``, ``"upper"`` or ``None`` per parameter.
    point : str
    speeds_kmh, weights : ndarray
    success : bool
    message : str
    nit, nfev : int
        Iterations and objective (+ gradient) evaluations.
    """

    x: dict
    objective: float
    nmv: np.ndarray
    gradient: dict
    projected_gradient: float
    at_bound: dict
    point: str
    speeds_kmh: np.ndarray
    weights: np.ndarray
    success: bool
    message: str
    nit: int
    nfev: int


def _is_log(name: str) -> bool:
    return name != "alpha_deg"


def optimal_design(
    *,
    vary=("k", "c"),
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    speeds_kmh=300.0,
    weights=None,
    point: str = "C",
    bounds: dict | None = None,
    track="low",
    params: VehicleParameters | None = None,
    vehicle: Vehicle | None = None,
    weighting: str = "en12299",
    method: str = "L-BFGS-B",
    gtol: float = 1e-9,
    maxiter: int = 200,
) -> DesignOptimum:
    """Minimise a speed-weighted NMV_z over several design parameters at once.

    Parameters
    ----------
    vary : sequence of str
        Parameters to optimise: any of ``"k"``, ``"c"``, ``"alpha_deg"`` and
        :data:`~ayd_ss.comfort.gradients.AFFINE_FIELDS`.
    k, c, alpha_deg : float
        Starting values (and fixed values of the parameters not varied).
    speeds_kmh : float or array_like
        Speeds of the objective, km/h.
    weights : array_like, optional
        Weight of each speed (>= 0, not all zero; normalised to sum 1). Equal by default.
    point : str
        A point name of the vehicle (``C``, the default, ``B1``, ``B2`` on the reference) or
        one of the aliases ``center, front, rear`` of those it has; the result names the
        point by the vehicle's own name.
    bounds : dict, optional
        ``name -> (lo, hi)``; defaults :data:`DEFAULT_BOUNDS`. The start must lie inside.
    track, weighting
        As :func:`ayd_ss.comfort.gradients.nmv_gradient`.
    params : VehicleParameters, optional
        The paper's layout with these parameters (Table 2 by default); they also give the
        starting suspension values. Not together with ``vehicle``.
    vehicle : Vehicle, optional
        Any vertical vehicle (e.g. ``ayd_ss.load_vehicle("manchester")``): its
        parameters (the starting suspension values), carbody, points and wheelset
        distances; its own anti-yaw damper and angle are replaced by the Maxwell
        ``(k, c, alpha_deg)`` being optimised, as in
        :func:`ayd_ss.comfort.gradients.nmv_gradient`.
    method : {"L-BFGS-B", "trust-constr"}
    gtol : float
        Projected-gradient tolerance of the optimiser (in ``log10`` units).
    maxiter : int

    Returns
    -------
    DesignOptimum

    Raises
    ------
    ConvergenceError
        If the optimiser stops away from a stationary point.

    Examples
    --------
    >>> opt = optimal_design(vary=("c",), k=1e7)
    >>> 1e4 < opt.x["c"] < 1e7 and opt.at_bound["c"] is None
    True

    The Manchester coach (rigid carbody), damper and secondary stiffness at its leading
    bogie:

    >>> from ayd_ss import load_vehicle
    >>> opt = optimal_design(vary=("c", "k_secondary_bogie"), point="B1", speeds_kmh=200.0,
    ...                      vehicle=load_vehicle("manchester"))
    >>> opt.point, sorted(opt.x)
    ('B1', ['c', 'k_secondary_bogie'])
    """
    from scipy.optimize import Bounds, minimize

    vary = tuple(vary)
    if not vary or len(set(vary)) != len(vary):
        raise ValueError(f"vary={vary!r} is not allowed: expected distinct parameter names")
    for name in vary:
        one_of("vary", name, DAMPER_PARAMETERS + AFFINE_FIELDS)
    one_of("method", method, ["L-BFGS-B", "trust-constr"])
    template = template_vehicle(vehicle, params, "optimal_design")
    params = template.params
    names = [p.name for p in template.description.points]
    point = names[point_rows(names, (point,), "point")[0]]  # the canonical name
    # the one conversion of the speeds ((0, 600] km/h), track and weighting
    op = OperatingPoint.from_kmh(np.atleast_1d(speeds_kmh) if np.ndim(speeds_kmh) == 0
                                 else speeds_kmh, track, weighting, name="speeds_kmh")
    sp = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    at_speed = [op[i:i + 1] for i in range(len(op))]
    if weights is None:
        w = np.full(sp.size, 1.0 / sp.size)
    else:
        w = np.asarray(weights, dtype=float).reshape(-1)
        if w.shape != sp.shape or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
            raise ValueError(f"weights={weights!r} is not allowed: expected one finite "
                             "weight >= 0 per speed, not all zero")
        w = w / w.sum()
    start = {"k": k, "c": c, "alpha_deg": alpha_deg}
    start.update({f: getattr(params, f) for f in AFFINE_FIELDS})
    bnd = {}
    for name in vary:
        given = (bounds or {}).get(name)
        if given is None:
            given = DEFAULT_BOUNDS.get(name) or (start[name] / 3.0, start[name] * 3.0)
        lo, hi = (float(b) for b in given)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or (
                _is_log(name) and lo <= 0):
            raise ValueError(f"bounds[{name!r}]={given!r} is not allowed: expected finite "
                             "lo < hi" + (", lo > 0" if _is_log(name) else ""))
        if not lo <= start[name] <= hi:
            raise ValueError(f"{name}={start[name]!r} is not allowed: the start must lie "
                             f"within bounds[{name!r}]=({lo:g}, {hi:g})")
        bnd[name] = (lo, hi)
    unknown = set(bounds or {}) - set(vary)
    if unknown:
        raise ValueError(f"bounds={bounds!r} is not allowed: {sorted(unknown)} not in vary")

    def to_theta(z):
        return {n: (10.0 ** zi if _is_log(n) else float(zi)) for n, zi in zip(vary, z)}

    def evaluate(z):
        th = dict(start)
        th.update(to_theta(z))
        veh = template
        if any(f in vary for f in AFFINE_FIELDS):  # the same carbody and points
            veh = Vehicle(params.with_(**{f: th[f] for f in AFFINE_FIELDS if f in vary}),
                          None, carbody=template.carbody, points=template.points)
        f, g, per = 0.0, np.zeros(len(vary)), []
        for pt, wi in zip(at_speed, w):
            gr = nmv_gradient(pt, k=th["k"], c=th["c"], alpha_deg=th["alpha_deg"],
                              wrt=vary, vehicle=veh, points=(point,))
            per.append(gr.nmv[0])
            f += wi * gr.nmv[0]
            g += wi * gr.d_nmv[0]
        # chain rule to the search variables: d/dlog10 theta = theta ln 10 d/dtheta
        gz = np.array([gi * th[n] * math.log(10.0) if _is_log(n) else gi
                       for n, gi in zip(vary, g)])
        return f, gz, g, np.array(per), th

    cache: dict = {}

    def fun(z):
        key = tuple(np.asarray(z, dtype=float).tolist())
        if key not in cache:
            cache[key] = evaluate(np.asarray(key))
        f, gz, *_ = cache[key]
        return f, gz

    lo = np.array([math.log10(bnd[n][0]) if _is_log(n) else bnd[n][0] for n in vary])
    hi = np.array([math.log10(bnd[n][1]) if _is_log(n) else bnd[n][1] for n in vary])
    z0 = np.array([math.log10(start[n]) if _is_log(n) else start[n] for n in vary])
    z0 = np.clip(z0, lo, hi)  # log10 rounding at a bound; the start was checked above
    if method == "L-BFGS-B":
        res = minimize(fun, z0, jac=True, method=method, bounds=Bounds(lo, hi),
                       options={"gtol": gtol, "ftol": 1e-15, "maxiter": maxiter})
    else:
        res = minimize(fun, z0, jac=True, method=method, bounds=Bounds(lo, hi),
                       options={"gtol": gtol, "xtol": 1e-12, "maxiter": maxiter})
    z = np.clip(res.x, lo, hi)
    f, gz, g, per, th = evaluate(z)
    span = hi - lo
    at = {}
    pg = 0.0
    for i, n in enumerate(vary):
        if z[i] <= lo[i] + 1e-9 * span[i] and gz[i] > 0:
            at[n] = "lower"
        elif z[i] >= hi[i] - 1e-9 * span[i] and gz[i] < 0:
            at[n] = "upper"
        else:
            at[n] = None
            pg = max(pg, abs(gz[i]))
    if pg > 1e-5 * max(1.0, abs(f)):
        raise ConvergenceError(
            f"optimal_design stopped away from a stationary point (projected gradient "
            f"{pg:.2e}, {res.message}); try other bounds or a start nearer the optimum")
    return DesignOptimum(
        x={n: float(th[n]) for n in vary}, objective=float(f), nmv=per,
        gradient={n: float(gi) for n, gi in zip(vary, g)}, projected_gradient=float(pg),
        at_bound=at, point=point, speeds_kmh=sp, weights=w, success=bool(res.success),
        message=str(res.message), nit=int(getattr(res, "nit", 0)), nfev=len(cache))
