"""Fit a blow-off damper's ``c1, c2, v0`` to a rig's force-velocity characteristic.

Damper test rigs (for example to EN 13802) report the characteristic as a table of peak
force against peak velocity from sinusoidal runs. At the low test frequencies of such a
run the series stiffness hardly matters, so the table is the dashpot's law ``F = f(v)``
and the series spring ``k_s`` is given separately (it is fixed, not fitted).

:func:`fit_blow_off` minimises the relative force error ``(f(v_i) - F_i) / F_i`` over
``log c1, log c2, log v0`` with :func:`scipy.optimize.least_squares` (every parameter
stays positive), from several starts (a knee at each measured velocity). It returns the
:class:`~ayd_ss.dampers.fitting.FitResult` of ``fit-damper`` and applies the same
suspect-fit rules: an RMS relative residual above
:data:`~ayd_ss.dampers.fitting.MAX_RESIDUAL`, a parameter at its bound (a factor 1e8 from
its natural scale), parameters that are not identifiable (singular Jacobian: e.g. a knee
beyond the fastest test point, so ``c2`` is not seen), an optimiser at its evaluation
limit, and measured forces that do not increase with velocity (no passive dashpot does
that) each add a warning.
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import positive
from .fitting import _BOUND, MAX_RESIDUAL, FitResult

__all__ = ["fit_blow_off"]

_NAMES = ("c1", "c2", "v0")


def _model(theta: np.ndarray, v: np.ndarray) -> np.ndarray:
    c1, c2, v0 = np.exp(theta)
    return c1 * np.minimum(v, v0) + c2 * np.maximum(v - v0, 0.0)


def _jac(theta: np.ndarray, v: np.ndarray, F: np.ndarray) -> np.ndarray:
    c1, c2, v0 = np.exp(theta)
    below = v <= v0
    J = np.empty((v.size, 3))
    J[:, 0] = c1 * np.minimum(v, v0)
    J[:, 1] = c2 * np.maximum(v - v0, 0.0)
    J[:, 2] = np.where(below, 0.0, (c1 - c2) * v0)
    return J / F[:, None]


def fit_blow_off(velocity, force, *, k_s: float, max_residual: float = MAX_RESIDUAL,
                 source: str = "") -> FitResult:
    """Fit the bilinear dashpot ``c1, c2, v0`` of a :class:`BlowOffDamper`.

    Parameters
    ----------
    velocity, force : array_like
        Peak velocities (m/s, > 0) and peak forces (N, > 0), at least four points.
    k_s : float
        Series stiffness (N/m) of the damper (held fixed).
    max_residual : float
        RMS relative residual above which the fit gets a warning.
    source : str
        Where the data came from (kept in the result).

    Returns
    -------
    FitResult
        ``kind="bilinear"``, ``names=("c1", "c2", "v0")``, ``fixed={"k_s": k_s}``;
        ``.model`` is the :class:`BlowOffDamper`, ``.warnings`` the reasons the fit cannot
        be trusted (empty when ``.ok``).

    Raises
    ------
    ValueError
        For fewer than four points, a velocity or force that is not finite and > 0, or
        arrays of different lengths.

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> from ayd_ss.dampers.blow_off_fit import fit_blow_off
    >>> true = BlowOffDamper(k_s=1e7, c1=5e5, c2=5e4, v0=0.02)
    >>> v = np.array([0.005, 0.01, 0.015, 0.03, 0.05, 0.1, 0.2, 0.3])
    >>> fit = fit_blow_off(v, true.force(v), k_s=1e7)
    >>> fit.ok, [round(float(x), 6) for x in fit.values]
    (True, [500000.0, 50000.0, 0.02])
    """
    from scipy.optimize import least_squares

    k_s = positive("k_s", k_s, "N/m")
    max_residual = positive("max_residual", max_residual)
    v = np.asarray(velocity, dtype=float).ravel()
    F = np.asarray(force, dtype=float).ravel()
    if v.size != F.size:
        raise ValueError(f"force has {F.size} values and velocity {v.size}: expected one "
                         "peak force per peak velocity")
    if v.size < 4:
        raise ValueError(f"velocity has {v.size} points: expected at least 4 to fit c1, c2 "
                         "and v0")
    for name, arr, unit in (("velocity", v, "m/s"), ("force", F, "N")):
        bad = np.flatnonzero(~(np.isfinite(arr) & (arr > 0)))
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"{name}[{i}]={arr[i]!r} {unit} is not allowed: expected a "
                             "finite value > 0")
    order = np.argsort(v, kind="stable")
    v, F = v[order], F[order]
    warnings_: list[str] = []
    if np.any(np.diff(F) <= 0):
        i = int(np.flatnonzero(np.diff(F) <= 0)[0]) + 1
        warnings_.append(f"measured force does not increase with velocity (at v={v[i]:g} "
                         "m/s): no passive dashpot has such a law")
    # natural scales: the secant slope and the velocity range
    c_scale = float(np.median(F / v))
    v_scale = float(np.sqrt(v[0] * v[-1]))
    scale = np.log([c_scale, c_scale, v_scale])
    lo, hi = scale - math.log(_BOUND), scale + math.log(_BOUND)

    def resid(theta):
        return _model(theta, v) / F - 1.0

    best = None
    for i in range(1, v.size - 1):  # a knee between measured points, slopes by secants
        v0 = 0.5 * (v[i - 1] + v[i]) if i > 0 else v[0]
        c1 = float(np.mean(F[:i] / v[:i]))
        c2 = (F[-1] - F[i]) / (v[-1] - v[i]) if v[-1] > v[i] else c1
        if not c2 > 0:
            c2 = 0.1 * c1
        x0 = np.clip(np.log([c1, c2, v0]), lo + 1e-9, hi - 1e-9)
        sol = least_squares(resid, x0, jac=lambda t: _jac(t, v, F), bounds=(lo, hi),
                            method="trf", x_scale="jac", max_nfev=2000)
        if best is None or sol.cost < best.cost:
            best = sol
    assert best is not None
    theta = best.x
    r = best.fun
    n, p = v.size, 3
    dof = n - p
    rnorm = float(np.linalg.norm(r))
    rms = rnorm / math.sqrt(n)
    J = _jac(theta, v, F)
    s2 = rnorm ** 2 / dof if dof > 0 else math.nan
    values = np.exp(theta)
    try:
        sv = np.linalg.svd(J, compute_uv=False)
        if sv[-1] <= 1e-10 * sv[0]:
            raise np.linalg.LinAlgError
        cov_log = np.linalg.inv(J.T @ J) * s2
        cov = cov_log * np.outer(values, values)
        stderr = np.sqrt(np.diag(cov))
    except np.linalg.LinAlgError:
        cov = np.full((p, p), math.nan)
        stderr = np.full(p, math.inf)
        warnings_.append("parameters are not identifiable (singular Jacobian): the data do "
                         "not show both sides of the knee")
    if rms > max_residual:
        warnings_.append(f"rms relative residual {rms:.3g} > {max_residual:g}: the bilinear "
                         "law does not describe these data")
    at_bound = [nm for nm, t, a, b in zip(_NAMES, theta, lo, hi)
                if t - a < 1e-6 or b - t < 1e-6]
    if at_bound:
        warnings_.append(f"parameter(s) {', '.join(at_bound)} at the bound of the fit "
                         f"(a factor {_BOUND:g} from the natural scale)")
    if best.status == 0:
        warnings_.append("the optimiser stopped at its evaluation limit")
    return FitResult("bilinear", _NAMES, values, stderr, cov, rnorm, rms, n, dof, source,
                     int(best.nfev), tuple(warnings_), {"k_s": k_s})
