"""Nonlinear anti-yaw dampers: a series spring with a piecewise-linear dashpot.

A hydraulic damper in series with its bushings and oil compressibility is a spring
``k_s`` in series with a dashpot whose force-velocity law ``F = f(v)`` is steep up to
the blow-off (relief-valve) velocity and flatter above it. Two laws are offered:

* :class:`BlowOffDamper` (``"bilinear"``): slope ``c1`` for ``|v| <= v0``, ``c2`` above;
* :class:`TableDamper` (``"damper_table"``): a piecewise-linear table of forces ``f`` at
  velocities ``v`` (the first segment starts at the origin; beyond the last point the
  last slope continues).

Both are odd in the velocity (``f(-v) = -f(v)``) and strictly increasing: every slope is
finite and ``> 0``, so the dashpot only dissipates (``F v > 0`` for ``v != 0``) and the
law can be inverted, ``v = f^-1(F)``. Slopes may rise or fall from segment to segment
(a digressive valve, ``c2 < c1``, or a progressive one, ``c2 > c1``). A law with a zero or
negative slope, ``v0 <= 0``, or a table whose velocities or forces do not increase is
refused at construction with a one-line ``ValueError``.

As a linear law (:meth:`NonlinearDamper.matrices`, the dynamic stiffness, passivity and
the assembly) such a damper is its *small-amplitude tangent*, the Maxwell element
``(k_s, f'(0))``: the right law for linear stability, and the linear limit of every
nonlinear result. The nonlinear analyses use the dashpot law itself:

* :meth:`NonlinearDamper.gaussian_damping` ``E[f'(v)]`` for a zero-mean Gaussian dashpot
  velocity of standard deviation ``sigma`` (statistical linearisation,
  :mod:`ayd_ss.comfort.equivalent_linear`),
* :meth:`NonlinearDamper.harmonic_damping`, the describing function
  ``(1/(pi A)) int_0^{2 pi} f(A cos t) cos t dt`` for a harmonic dashpot velocity of
  amplitude ``A`` (:mod:`ayd_ss.lateral.describing_function`),
* :meth:`NonlinearDamper.force` and :meth:`NonlinearDamper.velocity` for the time-domain
  simulations.

Both equivalent dampings are closed forms: with the law written as a sum of ramps,
``f(v) = s_0 v + sum_k (s_k - s_{k-1}) sign(v) (|v| - v_k)_+``,

    E[f'(v)]  = s_0 + sum_k (s_k - s_{k-1}) erfc(v_k / (sigma sqrt 2)),
    c_eq(A)   = s_0 + sum_k (s_k - s_{k-1}) D(v_k / A),
    D(x)      = 1 - (2/pi) (asin x + x sqrt(1 - x^2))  (x < 1),  0  (x >= 1).

For the bilinear law the first is ``c2 + (c1 - c2) erf(v0 / (sigma sqrt 2))``. Written
with ``erfc`` and ``D``, both equal ``c1`` exactly when ``v0`` is far beyond the velocity
(the linear limit) or when ``c1 = c2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from scipy.special import erfc

from .._validation import as_float, positive
from ._base import DamperModel, LawMatrices
from .maxwell import Maxwell

__all__ = ["NonlinearDamper", "BlowOffDamper", "TableDamper", "is_nonlinear",
           "describing_factor"]


def describing_factor(x: np.ndarray | float) -> np.ndarray:
    """``D(x)``: describing function of a unit-slope dead zone of half-width ``x A``.

    ``D(x) = 1 - (2/pi)(asin x + x sqrt(1 - x^2))`` for ``0 <= x < 1`` and 0 for
    ``x >= 1`` (the amplitude does not reach the knee).
    """
    x = np.asarray(x, dtype=float)
    xc = np.clip(x, 0.0, 1.0)
    out = 1.0 - (2.0 / math.pi) * (np.arcsin(xc) + xc * np.sqrt(1.0 - xc * xc))
    return np.where(x >= 1.0, 0.0, out)


@dataclass(frozen=True)
class NonlinearDamper(DamperModel):
    """Base of the piecewise-linear dashpot in series with a spring ``k_s``.

    A subclass defines :attr:`knots` (the knee velocities ``v_1 < v_2 < ...``, m/s) and
    :attr:`slopes` (``s_0`` on ``[0, v_1]``, ..., the last beyond the last knee, N s/m).
    """

    nonlinear: ClassVar[bool] = True
    passive_by_construction: ClassVar[bool] = True  # tangent: a spring and a dashpot > 0

    k_s: float  # overridden by the subclasses' fields; declared for type checkers

    # -- the law ---------------------------------------------------------------------
    @property
    def knots(self) -> tuple[float, ...]:
        raise NotImplementedError

    @property
    def slopes(self) -> tuple[float, ...]:
        raise NotImplementedError

    @property
    def small_amplitude_damping(self) -> float:
        """``f'(0)`` (N s/m), the slope of the first segment."""
        return self.slopes[0]

    @property
    def is_linear(self) -> bool:
        """All slopes equal: the law is the Maxwell element ``(k_s, c1)``."""
        s = self.slopes
        return all(x == s[0] for x in s)

    def _knot_forces(self) -> np.ndarray:
        v = np.array((0.0,) + self.knots)
        s = np.array(self.slopes[:-1])
        return np.concatenate([[0.0], np.cumsum(s * np.diff(v))])

    def force(self, v: np.ndarray | float) -> np.ndarray:
        """Dashpot force ``f(v)`` (N) at dashpot velocities ``v`` (m/s); odd in ``v``."""
        v = np.asarray(v, dtype=float)
        a = np.abs(v)
        s = self.slopes
        out = s[0] * a
        for k, vk in enumerate(self.knots, 1):
            out = out + (s[k] - s[k - 1]) * np.maximum(a - vk, 0.0)
        return np.sign(v) * out

    def velocity(self, F: np.ndarray | float) -> np.ndarray:
        """Inverse law ``v = f^-1(F)`` (m/s) at forces ``F`` (N); odd in ``F``."""
        F = np.asarray(F, dtype=float)
        a = np.abs(F)
        s = self.slopes
        fk = self._knot_forces()
        out = a / s[0]
        for k in range(1, len(s)):
            out = out + (1.0 / s[k] - 1.0 / s[k - 1]) * np.maximum(a - fk[k], 0.0)
        return np.sign(F) * out

    def gaussian_damping(self, sigma: np.ndarray | float) -> np.ndarray:
        """``E[f'(v)]`` (N s/m) for a zero-mean Gaussian ``v`` of std ``sigma`` (m/s).

        ``sigma = 0`` gives ``f'(0)``. Equals ``c1`` exactly in the linear limit.
        """
        sig = np.asarray(sigma, dtype=float)
        s = self.slopes
        out = np.full(sig.shape, s[0])
        with np.errstate(divide="ignore"):
            for k, vk in enumerate(self.knots, 1):
                d = s[k] - s[k - 1]
                if d != 0.0:
                    out = out + d * erfc(vk / (sig * math.sqrt(2.0)))
        return out

    def harmonic_damping(self, amplitude: np.ndarray | float) -> np.ndarray:
        """Describing function ``c_eq(A)`` (N s/m) of the dashpot for a harmonic velocity
        of amplitude ``A`` (m/s): the damping that dissipates the same energy per cycle.
        """
        A = np.asarray(amplitude, dtype=float)
        s = self.slopes
        out = np.full(A.shape, s[0])
        with np.errstate(divide="ignore", invalid="ignore"):
            for k, vk in enumerate(self.knots, 1):
                d = s[k] - s[k - 1]
                if d != 0.0:
                    out = out + d * describing_factor(np.where(A > 0, vk / A, np.inf))
        return out

    def with_damping(self, c: float) -> NonlinearDamper:
        """The same valve at another damping level: the law whose small-amplitude damping
        ``f'(0)`` is ``c`` (N s/m, > 0), every slope scaled by the same factor, at the same
        knee velocities and ``k_s``."""
        raise NotImplementedError

    def equivalent(self, c: float) -> Maxwell:
        """The Maxwell element ``(k_s, c)``: the law with its dashpot linearised to ``c``."""
        return Maxwell(k=self.k_s, c=c)

    # -- the linear protocol: the small-amplitude tangent -------------------------------
    def matrices(self) -> LawMatrices:
        return self.equivalent(self.small_amplitude_damping).matrices()

    def dynamic_stiffness(self, omega):
        """``Z(j omega)`` of the small-amplitude tangent, the Maxwell ``(k_s, f'(0))``."""
        return self.equivalent(self.small_amplitude_damping).dynamic_stiffness(omega)


def _slope(name: str, value: Any) -> float:
    out = as_float(name, value)
    if not out > 0.0:
        raise ValueError(f"{name}={out:g} N s/m is not allowed: expected a slope > 0 (a "
                         "passive, strictly increasing dashpot law)")
    return out


@dataclass(frozen=True)
class BlowOffDamper(NonlinearDamper):
    """Spring ``k_s`` (N/m) in series with a bilinear dashpot: ``c1`` (N s/m) up to the
    blow-off velocity ``v0`` (m/s), ``c2`` above it; odd in the velocity.

    ``c1, c2 > 0`` (either may be the larger), ``v0 > 0``, ``k_s > 0``, all finite.

    Examples
    --------
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> d = BlowOffDamper(k_s=1e7, c1=5e5, c2=5e4, v0=0.02)
    >>> round(float(d.force(0.05)), 6), round(float(d.velocity(11500.0)), 12)
    (11500.0, 0.05)
    >>> float(d.gaussian_damping(1e-9)), float(d.harmonic_damping(1e-9))
    (500000.0, 500000.0)
    """

    k_s: float
    c1: float
    c2: float
    v0: float
    kind: ClassVar[str] = "bilinear"
    passive_by_construction: ClassVar[bool] = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "k_s", positive("k_s", self.k_s, "N/m"))
        object.__setattr__(self, "c1", _slope("c1", self.c1))
        object.__setattr__(self, "c2", _slope("c2", self.c2))
        v0 = as_float("v0", self.v0)
        if not v0 > 0.0:
            raise ValueError(f"v0={v0:g} m/s is not allowed: expected a blow-off velocity > 0")
        object.__setattr__(self, "v0", v0)

    @property
    def knots(self) -> tuple[float, ...]:
        return (self.v0,)

    def with_damping(self, c: float) -> BlowOffDamper:
        """``c1 = c`` and ``c2 = c (c2 / c1)`` (``c1 = c2`` stays exactly so); ``k_s``
        and ``v0`` unchanged.

        Examples
        --------
        >>> from ayd_ss.dampers import BlowOffDamper
        >>> BlowOffDamper(1e7, 5e5, 5e4, 0.02).with_damping(1e6)
        BlowOffDamper(k_s=10000000.0, c1=1000000.0, c2=100000.0, v0=0.02)
        """
        c = _slope("c", c)
        return BlowOffDamper(self.k_s, c, c * (self.c2 / self.c1), self.v0)

    @property
    def slopes(self) -> tuple[float, ...]:
        return (self.c1, self.c2)


@dataclass(frozen=True)
class TableDamper(NonlinearDamper):
    """Spring ``k_s`` (N/m) in series with a piecewise-linear dashpot through the points
    ``(v[i], f[i])`` (m/s, N) and the origin; odd in the velocity. Beyond the last point
    the last slope continues, or ``c_end`` (N s/m) when given.

    ``v`` and ``f`` strictly increasing from ``v[0] > 0``, ``f[0] > 0`` (every slope
    finite and > 0): a non-monotone table is refused.

    Examples
    --------
    >>> from ayd_ss.dampers import TableDamper
    >>> d = TableDamper(k_s=1e7, v=(0.02, 0.1), f=(10000.0, 14000.0))
    >>> d.slopes
    (500000.0, 50000.0)
    >>> round(float(d.force(-0.2)), 6)
    -19000.0
    """

    k_s: float
    v: tuple[float, ...]
    f: tuple[float, ...]
    c_end: float | None = None
    kind: ClassVar[str] = "damper_table"
    passive_by_construction: ClassVar[bool] = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "k_s", positive("k_s", self.k_s, "N/m"))
        v = self._column("v", self.v)
        f = self._column("f", self.f)
        if len(v) != len(f):
            raise ValueError(f"f has {len(f)} values and v {len(v)}: expected one force per "
                             "velocity")
        vv, ff = (0.0,) + v, (0.0,) + f
        for i in range(len(v)):
            if not vv[i + 1] > vv[i]:
                raise ValueError(f"v[{i}]={vv[i + 1]:g} m/s is not allowed: expected "
                                 f"velocities increasing from 0 (after {vv[i]:g})")
            if not ff[i + 1] > ff[i]:
                raise ValueError(f"f[{i}]={ff[i + 1]:g} N is not allowed: expected forces "
                                 f"increasing with velocity from 0 (after {ff[i]:g}): a "
                                 "non-monotone table is not a passive dashpot")
        object.__setattr__(self, "v", v)
        object.__setattr__(self, "f", f)
        if self.c_end is not None:
            object.__setattr__(self, "c_end", _slope("c_end", self.c_end))

    @staticmethod
    def _column(name: str, value: Any) -> tuple[float, ...]:
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or not len(value):
            raise ValueError(f"{name}={value!r} is not allowed: expected a non-empty list of "
                             "numbers")
        return tuple(as_float(f"{name}[{i}]", x) for i, x in enumerate(value))

    @property
    def knots(self) -> tuple[float, ...]:
        return self.v if self.c_end is not None else self.v[:-1]

    def with_damping(self, c: float) -> TableDamper:
        """Every force (and ``c_end``) scaled by ``c / f'(0)``; velocities and ``k_s``
        unchanged."""
        s = _slope("c", c) / self.slopes[0]
        return TableDamper(self.k_s, self.v, tuple(s * x for x in self.f),
                           None if self.c_end is None else s * self.c_end)

    @property
    def slopes(self) -> tuple[float, ...]:
        vv, ff = (0.0,) + self.v, (0.0,) + self.f
        s = tuple((ff[i + 1] - ff[i]) / (vv[i + 1] - vv[i]) for i in range(len(self.v)))
        return s + (self.c_end,) if self.c_end is not None else s

    def parameters(self) -> dict[str, Any]:
        out: dict[str, Any] = {"k_s": self.k_s, "v": list(self.v), "f": list(self.f)}
        if self.c_end is not None:
            out["c_end"] = self.c_end
        return out


def is_nonlinear(law: Any) -> bool:
    """Whether ``law`` is a nonlinear damper (a :class:`NonlinearDamper`)."""
    return isinstance(law, NonlinearDamper)
