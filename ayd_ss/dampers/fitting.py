"""Least-squares fits of damper models to rig data.

:func:`fit_damper` fits any registered model with parameters (Kelvin-Voigt, Maxwell,
Zener, Maxwell with bushing, N-branch generalised Maxwell, inerter network) to the
dynamic stiffness of a :class:`~ayd_ss.dampers.rig_data.DamperData`, and says when a fit
cannot be right (:attr:`FitResult.warnings`). Rig-data and fit files are read and written
by :mod:`ayd_ss.io.damper_files`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.optimize

from .._validation import ConvergenceError, positive_int
from ._base import DamperModel
from .registry import ALIASES, damper_from_params
from .rig_data import DamperData as DamperData
from .rig_data import synthetic_damper_data as synthetic_damper_data

__all__ = ["DamperData", "FitResult", "fit_damper", "synthetic_damper_data", "FIT_MODELS",
           "MAX_RESIDUAL"]

FIT_MODELS = ("kelvin_voigt", "maxwell", "zener", "maxwell_bushing", "generalized_maxwell",
              "inerter_spring_damper")
"""Models :func:`fit_damper` fits (every registered one; aliases as
:data:`ayd_ss.dampers.registry.ALIASES`)."""
MAX_RESIDUAL = 0.1
"""Default largest acceptable RMS relative residual of a fit (10 %)."""
_BOUND = 1e8  # parameters are fitted within a factor 1e8 of their natural scale


@dataclass(frozen=True, eq=False)
class FitResult:
    """Result of :func:`fit_damper`.

    Attributes
    ----------
    kind : str
        Registry name of the fitted model.
    names : tuple of str
        Parameter names (``k0, k1, c1, ...`` for the generalised Maxwell model).
    values, stderr : array
        Fitted values and their standard errors (SI units), from the Jacobian:
        ``cov = (J^T J)^-1 s^2`` in log-parameters, ``s^2`` the residual variance.
    covariance : array
        Covariance of the parameters (SI units), by the delta method.
    residual_norm : float
        ``||r||`` of the relative residuals ``r = (Z_model - Z_meas)/|Z_meas|`` (real
        and imaginary parts stacked).
    rms_relative_residual : float
        ``||r|| / sqrt(2 n)``, comparable to the relative measurement noise.
    n_points, dof : int
        Test frequencies, and degrees of freedom ``2 n - p``.
    source : str
        The data's source.
    nfev : int
        Residual evaluations of the optimiser.
    warnings : tuple of str
        Why the fit cannot be right, if it cannot: a large residual, measured loss
        stiffness below zero, a parameter at its bound, parameters not identifiable.
    fixed : dict
        Parameters held at given values (not fitted).
    """

    kind: str
    names: tuple[str, ...]
    values: np.ndarray
    stderr: np.ndarray
    covariance: np.ndarray
    residual_norm: float
    rms_relative_residual: float
    n_points: int
    dof: int
    source: str = ""
    nfev: int = field(default=0)
    warnings: tuple[str, ...] = ()
    fixed: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """Whether the fit raised no :attr:`warnings`."""
        return not self.warnings

    @property
    def params(self) -> dict[str, float]:
        return {**dict(zip(self.names, map(float, self.values))), **self.fixed}

    @property
    def stderrs(self) -> dict[str, float]:
        """Standard errors; ``inf`` where a parameter is not identifiable."""
        return dict(zip(self.names, map(float, self.stderr)))

    @property
    def model(self) -> DamperModel:
        """The fitted :class:`DamperModel`."""
        return damper_from_params(self.kind, **self.params)

    def to_dict(self) -> dict[str, Any]:
        """Strict-JSON form: ``{"model", "params", "fit": {...}}`` (read by ``load_damper_file``).

        A standard error that is infinite or undefined (parameter not identifiable) is
        ``None`` (JSON ``null``), never ``Infinity``.
        """
        def fin(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        return {
            "model": self.kind,
            "params": self.model.parameters(),
            "fit": {
                "stderr": {n: fin(v) for n, v in self.stderrs.items()},
                "relative_stderr": {n: fin(s / v) if v else None for n, v, s in
                                    zip(self.names, self.values, self.stderr)},
                "fixed": dict(self.fixed),
                "residual_norm": fin(self.residual_norm),
                "rms_relative_residual": fin(self.rms_relative_residual),
                "n_points": self.n_points,
                "dof": self.dof,
                "source": self.source,
                "warnings": list(self.warnings),
            },
        }

    def table(self) -> str:
        """Plain-text table of the parameters and their standard errors."""
        lines = [f"{'parameter':<10} {'value':>14} {'std error':>12} {'rel':>8}"]
        for n, v, s in zip(self.names, self.values, self.stderr):
            if math.isfinite(s):
                lines.append(f"{n:<10} {v:>14.6g} {s:>12.4g} {s / v:>8.2%}")
            else:
                lines.append(f"{n:<10} {v:>14.6g} {'undefined':>12} {'':>8}")
        for n, v in self.fixed.items():
            lines.append(f"{n:<10} {v:>14.6g} {'fixed':>12} {'':>8}")
        lines.append(f"rms relative residual {self.rms_relative_residual:.4g} "
                     f"({self.n_points} points, {self.dof} dof)")
        return "\n".join(lines)


def _layout(kind: str, branches: int) -> tuple[tuple[str, ...], bool]:
    """Parameter names and whether a parallel spring k0 is fitted."""
    if kind == "maxwell":
        return ("k", "c"), False
    if kind == "zener":
        return ("k0", "k", "c"), True
    names = ["k0"] + [f"{p}{i}" for i in range(1, branches + 1) for p in ("k", "c")]
    return tuple(names), True


def _z_and_jac(theta: np.ndarray, s: np.ndarray, has_k0: bool):
    """``Z`` and ``dZ/dtheta`` for log-parameters ``theta = log([k0,] k1, c1, ...)``."""
    p = np.exp(theta)
    z = np.zeros(s.shape, dtype=complex)
    jac = np.empty((s.size, p.size), dtype=complex)
    i0 = 0
    if has_k0:
        z += p[0]
        jac[:, 0] = p[0]
        i0 = 1
    for j in range(i0, p.size, 2):
        k, c = p[j], p[j + 1]
        den = c * s + k
        z += k * c * s / den
        jac[:, j] = k * (c * s) ** 2 / den**2
        jac[:, j + 1] = c * k**2 * s / den**2
    return z, jac


def _initial(data: DamperData, branches: int, has_k0: bool) -> np.ndarray:
    """Initial guess: non-negative linear least squares on a grid of relaxation rates."""
    w, z = data.omega, data.z
    weight = 1.0 / np.abs(z)
    grid = np.logspace(np.log10(w.min()) - 1, np.log10(w.max()) + 1, 25)
    best = (np.inf, None)
    sets = ([(i,) for i in range(grid.size)] if branches == 1 else
            [tuple(range(i, i + step * branches, step))
             for step in range(1, grid.size) for i in range(grid.size - step * (branches - 1))])
    for idx in sets:
        rates = grid[list(idx)]
        cols = [np.ones_like(z)] if has_k0 else []
        cols += [1j * w / (1j * w + r) for r in rates]  # branch k: k s / (s + k/c)
        Am = np.column_stack(cols) * weight[:, None]
        Ar = np.vstack([Am.real, Am.imag])
        br = np.concatenate([(z * weight).real, (z * weight).imag])
        x, rnorm = scipy.optimize.nnls(Ar, br)
        if rnorm < best[0]:
            best = (rnorm, (x, rates))
    x, rates = best[1]
    floor = 1e-3 * float(np.max(np.abs(z)))
    x = np.maximum(x, floor)
    theta = [np.log(x[0])] if has_k0 else []
    for k, r in zip(x[int(has_k0):], rates):
        theta += [np.log(k), np.log(k / r)]
    return np.array(theta)


def _scale_of(name: str, zmax: float, wmin: float) -> float:
    """Natural scale of a parameter from its kind: stiffness, damping or inertance."""
    if name.startswith("c"):
        return zmax / wmin
    if name == "b":
        return zmax / wmin**2
    return zmax


def _generic_starts(names, zmax, w) -> list[np.ndarray]:
    starts = []
    for wc in np.logspace(np.log10(w.min() / 3), np.log10(w.max() * 3), 9):
        th = []
        for n in names:
            v = {"c": zmax / wc, "b": zmax / wc**2}.get(n[0], zmax)
            th.append(np.log(0.05 * zmax if n in ("k_p", "k0") else v))
        starts.append(np.array(th))
    return starts


def fit_damper(data: DamperData, model: str = "maxwell", *, branches: int | None = None,
               fixed: dict[str, float] | None = None,
               max_residual: float = MAX_RESIDUAL) -> FitResult:
    """Fit a damper model to rig data by nonlinear least squares.

    Minimises the relative complex error ``(Z_model - Z_meas)/|Z_meas|`` over all test
    frequencies with :func:`scipy.optimize.least_squares`, in log-parameters (so every
    stiffness, damping and inertance stays > 0) within a factor ``1e8`` of each
    parameter's natural scale (``max|Z|``, ``max|Z|/omega_min``, ``max|Z|/omega_min^2``).
    Maxwell, Zener and generalised Maxwell start from a non-negative linear least-squares
    fit on a grid of relaxation rates and use the analytic Jacobian; the other models
    start from several corner frequencies across the data and keep the best.

    A fit that cannot be right is returned with :attr:`FitResult.warnings`: RMS relative
    residual above ``max_residual``, measured loss stiffness below zero (no passive model
    has it), a parameter at its bound, or parameters that are not identifiable.

    Parameters
    ----------
    data : DamperData
        For instance from :func:`read_damper_csv`.
    model : str
        One of :data:`FIT_MODELS` or an alias (``kv``, ``sls``, ``gmaxwell``, ``inerter``).
    branches : int, optional
        Number of Maxwell branches of the generalised Maxwell model (default 2); only
        for that model.
    fixed : dict, optional
        Parameters held at given values, e.g. ``{"k_s": 2e7}``. ``maxwell_bushing`` needs
        ``k`` or ``k_s`` fixed: rig data determine only ``k k_s / (k + k_s)``.
    max_residual : float
        Largest acceptable RMS relative residual (default 0.1).

    Returns
    -------
    FitResult

    Raises
    ------
    ValueError
        Unknown model, ``branches`` for a model without branches, unknown or
        non-positive ``fixed`` parameters, or fewer data than parameters.
    ConvergenceError
        If the optimiser does not converge.

    Examples
    --------
    >>> from ayd_ss.dampers import Maxwell, fit_damper, synthetic_damper_data
    >>> data = synthetic_damper_data(Maxwell(1e7, 5e5), [0.5, 1, 2, 5, 10, 20], noise=0)
    >>> fit = fit_damper(data, "maxwell")
    >>> round(fit.params["k"] / 1e7, 6), round(fit.params["c"] / 5e5, 6), fit.ok
    (1.0, 1.0, True)
    """
    from dataclasses import fields

    from .registry import damper_class

    if not isinstance(data, DamperData):
        raise ValueError(f"data={data!r} is not allowed: expected a DamperData "
                         "(see read_damper_csv)")
    kind = ALIASES.get(model, model) if isinstance(model, str) else model
    if kind not in FIT_MODELS:
        raise ValueError(f"model={model!r} is not allowed: expected one of "
                         f"{', '.join(map(repr, FIT_MODELS))} (or an alias: "
                         f"{', '.join(map(repr, ALIASES))})")
    if not (isinstance(max_residual, (int, float)) and math.isfinite(max_residual)
            and max_residual > 0):
        raise ValueError(f"max_residual={max_residual!r} is not allowed: expected a finite "
                         "value > 0")
    fixed = dict(fixed or {})
    if kind != "generalized_maxwell":
        if branches not in (None, 1):
            raise ValueError(f"branches={branches!r} is not allowed for model={model!r}: "
                             "expected it only with generalized_maxwell")
        branches = 1
    else:
        branches = positive_int("branches", 2 if branches is None else branches, maximum=10)
    analytic = kind in ("maxwell", "zener", "generalized_maxwell") and not fixed
    if analytic:
        names, has_k0 = _layout(kind, branches)
    else:
        if kind == "generalized_maxwell":
            raise ValueError(f"fixed={fixed!r} is not allowed for generalized_maxwell: "
                             "expected no fixed parameters")
        all_names = [f.name for f in fields(damper_class(kind))]
        for key, val in fixed.items():
            if key not in all_names:
                raise ValueError(f"fixed parameter {key!r} is not allowed for {kind}: "
                                 f"expected one of {', '.join(all_names)}")
            if not (isinstance(val, (int, float)) and math.isfinite(val) and val >= 0):
                raise ValueError(f"fixed {key}={val!r} is not allowed: expected a finite "
                                 "value >= 0")
        if kind == "maxwell_bushing" and "k" not in fixed and "k_s" not in fixed:
            raise ValueError("fixed=None is not allowed for maxwell_bushing: rig data "
                             "determine only the series stiffness k k_s/(k + k_s); fix k_s "
                             "(or k), e.g. fixed={'k_s': 2e7} (--fix k_s=2e7)")
        names = tuple(n for n in all_names if n not in fixed)
        has_k0 = False
    m, p = len(data), len(names)
    if p == 0:
        raise ValueError(f"fixed={fixed!r} is not allowed: it leaves nothing to fit")
    if 2 * m <= p:
        raise ValueError(f"data has {m} test frequencies: {kind} with {p} parameters needs "
                         f"at least {p // 2 + 1}")
    s = 1j * data.omega
    zm = data.z
    scale = np.abs(zm)
    if np.any(scale == 0):
        i = int(np.flatnonzero(scale == 0)[0])
        raise ValueError(f"data row {i} has |Z| = 0 at {data.frequency_hz[i]:g} Hz: a relative "
                         "fit needs |Z| > 0")
    zmax, wmin = float(scale.max()), float(data.omega.min())
    centre = np.log([_scale_of(n, zmax, wmin) for n in names])
    lb, ub = centre - np.log(_BOUND), centre + np.log(_BOUND)

    if analytic:
        def model_z(theta):
            return _z_and_jac(theta, s, has_k0)[0]

        def jac(theta):
            _, jz = _z_and_jac(theta, s, has_k0)
            jz = jz / scale[:, None]
            return np.vstack([jz.real, jz.imag])
        starts = [_initial(data, branches, has_k0)]
    else:
        def model_z(theta):
            par = dict(zip(names, np.exp(theta)), **fixed)
            return damper_from_params(kind, **par).dynamic_stiffness(data.omega)

        def jac(theta):
            cols = []
            for j in range(theta.size):
                h = np.zeros_like(theta)
                h[j] = 1e-6
                dz = (model_z(theta + h) - model_z(theta - h)) / 2e-6 / scale
                cols.append(np.concatenate([dz.real, dz.imag]))
            return np.column_stack(cols)
        starts = _generic_starts(names, zmax, data.omega)

    def resid(theta):
        r = (model_z(theta) - zm) / scale
        return np.concatenate([r.real, r.imag])

    best, capped = None, None
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for theta0 in starts:
            theta0 = np.clip(theta0, lb + 1e-9, ub - 1e-9)
            sol = scipy.optimize.least_squares(
                resid, theta0, jac=jac if analytic else "3-point", bounds=(lb, ub),
                method="trf", xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=2000)
            if sol.status > 0 and np.all(np.isfinite(sol.x)) and np.isfinite(sol.cost) and (
                    best is None or sol.cost < best.cost):
                best = sol
            elif sol.status == 0 and np.all(np.isfinite(sol.x)) and (
                    capped is None or sol.cost < capped.cost):
                capped = sol  # stopped at the evaluation limit: kept, with a warning
    notes = []
    if best is None and capped is None:
        raise ConvergenceError(f"fit of {kind} did not converge: {sol.message}")
    if best is None:
        best = capped
        notes.append(f"the optimiser stopped at its evaluation limit ({best.nfev}) without "
                     "converging")
    sol = best
    theta = sol.x
    if analytic and branches > 1:  # canonical order: branches by increasing rate k/c
        b = theta[1:].reshape(-1, 2)
        order = np.argsort(b[:, 0] - b[:, 1])
        theta = np.concatenate([theta[:1], b[order].ravel()])
        lb = np.concatenate([lb[:1], lb[1:].reshape(-1, 2)[order].ravel()])
        ub = np.concatenate([ub[:1], ub[1:].reshape(-1, 2)[order].ravel()])
    r = resid(theta)
    J = jac(theta)
    dof = 2 * m - p
    s2 = float(r @ r) / dof
    sv = np.linalg.svd(J, compute_uv=False)
    identifiable = bool(np.all(np.isfinite(sv)) and
                        sv[-1] > np.finfo(float).eps * sv[0] * max(J.shape) * 1e3)
    if identifiable:
        cov_t = np.linalg.inv(J.T @ J) * s2
    else:
        cov_t = np.full((p, p), np.inf)  # parameters not identifiable from these data
    vals = np.exp(theta)
    with np.errstate(invalid="ignore"):
        cov = cov_t * np.outer(vals, vals)
    se = np.sqrt(np.abs(np.diag(cov)))
    rms = float(np.sqrt((r @ r) / (2 * m)))
    if not math.isfinite(rms) or rms > max_residual:
        notes.append(f"rms relative residual {rms:.3g} exceeds {max_residual:g}: {kind} does "
                     "not describe these data")
    neg = np.flatnonzero(data.loss < 0)
    if neg.size:
        notes.append(f"measured loss stiffness is negative at {neg.size} of {m} frequencies "
                     f"(first {data.frequency_hz[neg[0]]:g} Hz): a passive damper has "
                     "K'' >= 0 (check the sign convention or the phase of the rig)")
    for n, t, lo, hi in zip(names, theta, lb, ub):
        if t - lo < 1e-3 or hi - t < 1e-3:
            side = "lower" if t - lo < 1e-3 else "upper"
            notes.append(f"parameter {n}={math.exp(t):.4g} is at its {side} bound "
                         f"(a factor {_BOUND:g} from its natural scale): the data do not "
                         "determine it")
    if not identifiable:
        notes.append("the parameters are not identifiable from these data (singular "
                     "Jacobian): standard errors undefined")
    return FitResult(kind, names, vals, se, cov, float(np.sqrt(r @ r)), rms, m, dof,
                     data.source, int(sol.nfev), tuple(notes), fixed)


def __getattr__(name: str):
    # The file readers and writers that lived here (read_damper_csv, write_damper_csv,
    # save_fit, sample_data_path, SAMPLES) are in ayd_ss.io.damper_files, which sits above
    # the dampers; looked up on first use so that the old import path keeps working.
    from ..io import damper_files

    try:
        return getattr(damper_files, name)
    except AttributeError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
