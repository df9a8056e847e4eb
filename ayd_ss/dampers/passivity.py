"""Passivity of constitutive laws, checked exactly (not on a grid).

A law ``F = Z(s) delta`` is passive when it can never deliver net energy: the mechanical
admittance ``Y(s) = Z(s)/s`` (force over elongation rate) is positive real. For a stable
law that means

* the loss stiffness is non-negative, ``Im Z(j omega) >= 0`` for every ``omega >= 0``
  (each harmonic cycle dissipates ``pi |delta|^2 Im Z``), and
* the static stiffness is non-negative, ``Z(0) >= 0`` (the residue of ``Y`` at ``s = 0``).

The storage stiffness ``Re Z`` need not be positive: a passive spring-inerter-damper
network has ``Re Z < 0`` in a band (see :class:`~ayd_ss.dampers.InerterSpringDamper`).
``criterion="storage"`` checks ``Re Z(j omega) >= 0`` instead, with the same method.

Method. With ``Z(s) = C (sI - A)^-1 (B0 + s B1) + D0 + s D1`` write the proper part
``Bp = B0 + A B1``, ``Dp = D0 + C B1``; then, with ``lam = omega^2`` and ``M = -A^2``,

    Im Z(j omega) / omega = D1 - C (lam I - M)^-1 Bp          =: g(lam)
    Re Z(j omega)         = Dp - C A (lam I - M)^-1 Bp        =: h(lam)

are rational functions of ``lam``, continuous on ``[0, inf)`` because ``A`` is stable
(``M`` has no eigenvalue on the non-negative real axis). Their minimum over
``[0, inf)`` is attained at ``lam = 0``, at a stationary point, or approached as
``lam -> inf`` (the limit is the feed-through). The stationary points are the zeros of
``C (lam I - M)^-2 Bp``, i.e. finite generalised eigenvalues of a Rosenbrock pencil;
the function is evaluated exactly at each candidate (every evaluation is a true value,
so extra candidates can never cause a false alarm), and a log grid whose local minima are
refined by a bounded scalar search guards against ill-conditioned (non-minimal)
realisations.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields
from functools import lru_cache

import numpy as np
import scipy.linalg
import scipy.optimize

from .._lazy import control as ct
from .._validation import one_of
from ._base import DamperModel, law_matrices, value_keyed

__all__ = ["is_passive", "check_passivity", "PassivityCheck", "PassivityWarning",
           "warn_if_not_passive"]


class PassivityWarning(UserWarning):
    """A damper model used in the vehicle is not passive (it can deliver net energy).

    See :func:`ayd_ss.dampers.is_passive` for the criterion.
    """


@dataclass(frozen=True)
class PassivityCheck:
    """Result of :func:`check_passivity`.

    Attributes
    ----------
    passive : bool
        Loss stiffness ``>= 0`` at every frequency and static stiffness ``>= 0``.
    storage_nonnegative : bool
        ``Re Z(j omega) >= 0`` at every frequency.
    static_stiffness : float
        ``Z(0)`` (N/m).
    min_loss_per_omega : float
        ``min_omega Im Z(j omega) / omega`` (N s/m), the smallest equivalent damping.
    omega_min_loss : float
        Where it is attained (rad/s; ``inf`` for the high-frequency limit).
    min_storage : float
        ``min_omega Re Z(j omega)`` (N/m).
    omega_min_storage : float
        Where it is attained (rad/s).
    """

    passive: bool
    storage_nonnegative: bool
    static_stiffness: float
    min_loss_per_omega: float
    omega_min_loss: float
    min_storage: float
    omega_min_storage: float


def _zeros(A, b, c, d) -> np.ndarray:
    """Finite zeros of the SISO system ``d + c (lam I - A)^-1 b`` (Rosenbrock pencil)."""
    n = A.shape[0]
    if n == 0:
        return np.zeros(0)
    pen = np.block([[A, b[:, None]], [c[None, :], np.array([[d]])]])
    E = np.zeros((n + 1, n + 1))
    E[:n, :n] = np.eye(n)
    with np.errstate(all="ignore"):
        lam = scipy.linalg.eigvals(pen, E)
    return lam[np.isfinite(lam)]


def _minimum(M, b, c, d, lam_scale: float) -> tuple[float, float, float]:
    """``(min, argmin, max|f|)`` of ``f(lam) = d + c (lam I - M)^-1 b`` over ``[0, inf)``."""
    n = M.shape[0]

    def f(lam):
        lam = np.atleast_1d(np.asarray(lam, dtype=float))
        if n == 0:
            return np.full(lam.shape, d)
        lhs = lam[:, None, None] * np.eye(n)[None] - M[None]
        x = np.linalg.solve(lhs, np.broadcast_to(b, (lam.size, n))[:, :, None])[:, :, 0]
        return d + x @ c

    if n == 0:
        return float(d), 0.0, abs(float(d))
    # Stationary points: zeros of c (lam I - M)^-2 b, realised as a cascade.
    At = np.block([[M, np.eye(n)], [np.zeros((n, n)), M]])
    bt = np.concatenate([np.zeros(n), b])
    ct_ = np.concatenate([c, np.zeros(n)])
    cand = [_zeros(At, bt, ct_, 0.0), _zeros(M, b, c, d)]
    pts = np.concatenate([np.real(z) for z in cand])
    pts = pts[np.isfinite(pts) & (pts > 0)]
    grid = lam_scale * np.logspace(-8, 8, 801)
    lam = np.unique(np.concatenate([[0.0], pts, grid]))
    val = f(lam)
    # Refine interior local minima of the sampled values (belt and braces).
    idx = np.flatnonzero((val[1:-1] <= val[:-2]) & (val[1:-1] <= val[2:])) + 1
    extra = []
    for i in idx[:50]:
        res = scipy.optimize.minimize_scalar(
            lambda t: float(f(np.exp(t))[0]), bounds=(np.log(max(lam[i - 1], 1e-300)),
                                                      np.log(lam[i + 1])),
            method="bounded", options={"xatol": 1e-10})
        extra.append(np.exp(res.x))
    if extra:
        lam = np.concatenate([lam, extra])
        val = np.concatenate([val, f(np.array(extra))])
    i = int(np.argmin(val))
    vmin, lmin = float(val[i]), float(lam[i])
    if d < vmin:  # the high-frequency limit
        vmin, lmin = float(d), np.inf
    return vmin, lmin, float(max(np.max(np.abs(val)), abs(d)))


def check_passivity(law: DamperModel | ct.StateSpace, *, rtol: float = 1e-9) -> PassivityCheck:
    """Minimum loss and storage stiffness of a law over all frequencies, found exactly.

    Parameters
    ----------
    law : DamperModel or control.StateSpace
        Any law following the :mod:`ayd_ss.dampers` convention.
    rtol : float
        A minimum counts as non-negative when it is ``>= -rtol`` times the largest
        magnitude of the same function (round-off of a function that touches zero).

    Returns
    -------
    PassivityCheck

    Examples
    --------
    >>> from ayd_ss.dampers import Maxwell, check_passivity
    >>> chk = check_passivity(Maxwell(k=1e7, c=5e5))
    >>> chk.passive, chk.static_stiffness
    (True, 0.0)
    """
    m = law_matrices(law, what="law")
    A, B, C, D = m.A, m.B, m.C[0], m.D[0]
    n = A.shape[0]
    bp = B[:, 0] + A @ B[:, 1] if n else np.zeros(0)
    dp = D[0] + (C @ B[:, 1] if n else 0.0)
    d1 = D[1]
    M = -A @ A
    if n:
        lam_scale = float(np.max(np.abs(np.linalg.eigvals(A)))) ** 2
        static = float(dp - C @ np.linalg.solve(A, bp))
    else:
        lam_scale, static = 1.0, float(dp)
    gmin, glam, gmax = _minimum(M, bp, -C, d1, lam_scale)
    hmin, hlam, hmax = _minimum(M, bp, -C @ A if n else C, dp, lam_scale)
    tiny = np.finfo(float).tiny
    static_ok = static >= -rtol * max(hmax, abs(static), tiny)
    return PassivityCheck(
        passive=bool(gmin >= -rtol * max(gmax, tiny) and static_ok),
        storage_nonnegative=bool(hmin >= -rtol * max(hmax, tiny)),
        static_stiffness=static,
        min_loss_per_omega=gmin,
        omega_min_loss=float(np.sqrt(glam)),
        min_storage=hmin,
        omega_min_storage=float(np.sqrt(hlam)),
    )


def is_passive(
    law: DamperModel | ct.StateSpace, *, rtol: float = 1e-9, criterion: str = "energy"
) -> bool:
    """Whether a law is passive, checked over all frequencies (not on a grid).

    Parameters
    ----------
    law : DamperModel or control.StateSpace
    rtol : float
        Relative round-off tolerance, see :func:`check_passivity`.
    criterion : {"energy", "storage"}
        ``"energy"`` (default): the law cannot deliver net energy, i.e. the loss stiffness
        ``Im Z(j omega) >= 0`` at every frequency and ``Z(0) >= 0``. ``"storage"``:
        ``Re Z(j omega) >= 0`` at every frequency.

    Returns
    -------
    bool

    Examples
    --------
    >>> from ayd_ss.dampers import Zener, is_passive
    >>> is_passive(Zener(k0=1e6, k=1e7, c=5e5))
    True
    """
    one_of("criterion", criterion, ("energy", "storage"))
    chk = check_passivity(law, rtol=rtol)
    return chk.passive if criterion == "energy" else chk.storage_nonnegative


def warn_if_not_passive(law: DamperModel | ct.StateSpace, what: str = "damper") -> None:
    """Warn with :class:`PassivityWarning` if the law is not passive.

    Library models whose class declares
    :attr:`~ayd_ss.dampers.DamperModel.passive_by_construction` and whose numeric
    parameters are all non-negative are passive without a check; any other law gets the
    exact check of :func:`is_passive` (cached per parameter set for hashable models).
    """
    if _passive_by_construction(law):
        return
    if not _is_passive(law):
        warnings.warn(
            f"{what} is not passive (negative loss stiffness Im Z(j omega) at some frequency, "
            "or negative static stiffness): it can inject energy into the vehicle",
            PassivityWarning,
            stacklevel=3,
        )


def _passive_by_construction(law) -> bool:
    if not isinstance(law, DamperModel) or not type(law).__dict__.get(
            "passive_by_construction", False):
        return False
    values = []
    for name in _field_names(type(law)):
        v = getattr(law, name)
        values.extend(v if isinstance(v, (list, tuple)) else [v])
    return all(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0 for v in values)


@lru_cache(maxsize=64)
def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in fields(cls))  # fields() is slow; a class's are fixed


@lru_cache(maxsize=512)
def _cached_is_passive(law: DamperModel) -> bool:
    return is_passive(law)


def _is_passive(law) -> bool:
    if isinstance(law, DamperModel) and value_keyed(law):
        try:
            hash(law)
        except TypeError:
            return is_passive(law)
        return _cached_is_passive(law)
    return is_passive(law)
