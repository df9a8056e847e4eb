"""Input checks that raise one-line errors naming the parameter, its value and what is allowed."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return repr(value)


def as_float(name: str, value: object) -> float:
    """Convert ``value`` to a finite float or raise ``ValueError`` naming ``name``."""
    if isinstance(value, bool):
        raise ValueError(f"{name}={value!r} is not allowed: expected a finite number")
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name}={_fmt(value)} is not allowed: expected a finite number") from None
    if not math.isfinite(out):
        raise ValueError(f"{name}={_fmt(out)} is not allowed: expected a finite number")
    return out


def positive(name: str, value: object, unit: str = "") -> float:
    """Finite and > 0."""
    out = as_float(name, value)
    if out <= 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name}={_fmt(out)}{u} is not allowed: expected a finite value > 0")
    return out


def nonnegative(name: str, value: object, unit: str = "") -> float:
    """Finite and >= 0."""
    out = as_float(name, value)
    if out < 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name}={_fmt(out)}{u} is not allowed: expected a finite value >= 0")
    return out


def in_range(
    name: str, value: object, lo: float, hi: float, unit: str = "", *, closed: bool = True
) -> float:
    """Finite and in ``[lo, hi]`` (or ``(lo, hi)`` when ``closed`` is false)."""
    out = as_float(name, value)
    ok = lo <= out <= hi if closed else lo < out < hi
    if not ok:
        u = f" {unit}" if unit else ""
        br = ("[", "]") if closed else ("(", ")")
        raise ValueError(
            f"{name}={_fmt(out)}{u} is not allowed: expected a value in "
            f"{br[0]}{lo:g}, {hi:g}{br[1]}{u}"
        )
    return out


def one_of(name: str, value: object, allowed: Iterable[str]) -> str:
    """A string among ``allowed``."""
    allowed = list(allowed)
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(
            f"{name}={value!r} is not allowed: expected one of {', '.join(map(repr, allowed))}"
        )
    return value


def positive_int(name: str, value: object, *, maximum: int | None = None) -> int:
    """An integer >= 1 (and <= ``maximum``)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name}={value!r} is not allowed: expected an integer >= 1")
    out = int(value)
    if out < 1 or (maximum is not None and out > maximum):
        allowed = f"an integer in [1, {maximum}]" if maximum is not None else "an integer >= 1"
        raise ValueError(f"{name}={out} is not allowed: expected {allowed}")
    return out


class UnstableSystemError(ValueError):
    """The assembled system has an eigenvalue with a non-negative real part.

    A variance of an unstable system is infinite; this error is raised instead of
    returning a number.
    """


class NumericalAccuracyWarning(UserWarning):
    """A result was computed but its accuracy is limited by conditioning; the message says how
    much."""


class NumericalAccuracyError(ValueError):
    """A result's own error estimate exceeds the tolerance (``Policy.accuracy_limit``): it is
    refused rather than returned; the message names the estimate, the tolerance and a remedy.
    """


class ConvergenceError(RuntimeError):
    """A numerical procedure did not reach its accuracy target."""


def all_positive_finite(*arrays: np.ndarray) -> bool:
    """Every entry of every array finite and > 0 (NaN fails).

    Examples
    --------
    >>> all_positive_finite(np.array([1.0, 2.0])), all_positive_finite(np.array([1.0, np.nan]))
    (True, False)
    >>> all_positive_finite(np.ones(3), np.array([0.0]))
    False
    """
    if sum(x.size for x in arrays) <= 64:  # a few values: plain floats beat reductions
        return all(0.0 < v < math.inf for x in arrays for v in x.ravel().tolist())
    return all(bool(x.min() > 0 and x.max() < math.inf) for x in arrays if x.size)


def check_stable(A: np.ndarray, what: str, *, eigenvalues: np.ndarray | None = None) -> None:
    """Raise :class:`UnstableSystemError` unless every eigenvalue of ``A`` has Re < 0."""
    lam = np.linalg.eigvals(A) if eigenvalues is None else eigenvalues
    # the usual case at once (it runs once per call of nmv: a few values as plain floats);
    # the refusal below applies the same threshold with its guard against |lambda| = 0
    if lam.ndim == 1 and lam.size <= 64:
        if all(r < -1e-12 * m for r, m in zip(lam.real.tolist(), np.abs(lam).tolist())):
            return
    elif (lam.real < -1e-12 * np.abs(lam)).all():
        return
    # Relative to each eigenvalue's own magnitude: an undamped mode computes as
    # Re ~ +-1e-16 |lambda| and is refused, while a slow but genuinely stable pole in a
    # stiff system (-20 beside -5e14) is not.
    ratio = lam.real / np.maximum(np.abs(lam), 1e-300)
    i = int(np.argmax(ratio))
    worst = lam[i]
    if ratio[i] >= -1e-12 or not np.isfinite(worst):
        raise UnstableSystemError(
            f"{what} is not asymptotically stable: eigenvalue {worst.real:.6g}"
            f"{worst.imag:+.6g}j has a non-negative real part"
        )


def warn_deprecated(name: str, instead: str) -> None:
    """Warn that the public name ``name`` is deprecated (a ``DeprecationWarning`` pointing at
    the caller's line) and say what to use ``instead``."""
    import warnings

    warnings.warn(f"{name} is deprecated and will be removed: {instead}", DeprecationWarning,
                  stacklevel=3)
