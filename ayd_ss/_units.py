"""User-unit conversions at the edge of the library (SI inside).

Only km/h is converted here, and the anti-yaw damper's mounting angle is read in degrees
(:func:`mounting_angle_deg`); angles are turned into radians where they are used
(``math.radians``).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

__all__ = [
    "MAX_SPEED_KMH",
    "MAX_SPEED_MS",
    "kmh_to_ms",
    "speeds_kmh_to_ms",
    "speed_ms",
    "speeds_ms",
    "mounting_angle_deg",
]

MAX_SPEED_KMH = 600.0
"""Largest running speed accepted (km/h). The rail speed record is 574.8 km/h (TGV, 2007);
a larger value is a typo or a unit error, and speeds of 1e300 km/h would overflow the track
filter's ``V^3`` gain instead of failing with a message."""


def _real(value: object) -> float:
    """``float(value)`` for a real number (numpy scalars included), else nan."""
    if isinstance(value, (bool, str, bytes)):
        return math.nan
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        return math.nan


def kmh_to_ms(value: object, name: str = "speed_kmh") -> float:
    """A running speed in km/h, checked, as m/s.

    Parameters
    ----------
    value : float
        Speed (km/h), finite, ``0 < value <= MAX_SPEED_KMH``.
    name : str
        Parameter name used in the error message.

    Returns
    -------
    float
        ``value / 3.6`` (m/s).

    Raises
    ------
    ValueError
        ``speed_kmh=... is not allowed: expected a speed in (0, 600] km/h``.

    Examples
    --------
    >>> kmh_to_ms(360.0)
    100.0
    """
    v = _real(value)
    if not (math.isfinite(v) and 0.0 < v <= MAX_SPEED_KMH):
        raise ValueError(f"{name}={value!r} is not allowed: expected a speed in "
                         f"(0, {MAX_SPEED_KMH:g}] km/h")
    return v / 3.6


MAX_SPEED_MS = MAX_SPEED_KMH / 3.6
""":data:`MAX_SPEED_KMH` in m/s."""


def _speed_array(values: object, name: str, hi: float, unit: str) -> np.ndarray:
    """``values`` as a 1-D float array, every entry finite and in ``(0, hi]``."""
    try:
        arr = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name}={values!r} is not allowed: expected speeds in "
                         f"(0, {hi:.4g}] {unit}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} has shape {arr.shape}, which is not allowed: expected "
                         "a non-empty 1-D sequence of speeds")
    bad = ~(np.isfinite(arr) & (arr > 0.0) & (arr <= hi))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}[{i}]={float(arr[i])!r} is not allowed: expected a speed in "
                         f"(0, {hi:.4g}] {unit}")
    return arr


def speeds_kmh_to_ms(values: object, name: str = "speeds_kmh") -> np.ndarray:
    """Running speeds in km/h, checked like :func:`kmh_to_ms`, as a 1-D array in m/s.

    The one check of a speed array at the public edge: every entry finite and in
    ``(0, MAX_SPEED_KMH]``; the message names the first offending entry.

    Examples
    --------
    >>> speeds_kmh_to_ms([36.0, 360.0])
    array([ 10., 100.])
    """
    return _speed_array(values, name, MAX_SPEED_KMH, "km/h") / 3.6


def speeds_ms(values: object, name: str = "speeds") -> np.ndarray:
    """Running speeds in m/s, checked: a 1-D array, every entry in ``(0, MAX_SPEED_MS]``.

    Examples
    --------
    >>> speeds_ms([10.0, 50.0])
    array([10., 50.])
    """
    return _speed_array(values, name, MAX_SPEED_MS, f"m/s ({MAX_SPEED_KMH:g} km/h)")


def speed_ms(value: object, name: str = "speed") -> float:
    """A running speed in m/s, checked: finite, ``0 < value <= MAX_SPEED_MS``.

    Examples
    --------
    >>> speed_ms(50.0)
    50.0
    """
    v = _real(value)
    if not (math.isfinite(v) and 0.0 < v <= MAX_SPEED_MS):
        raise ValueError(f"{name}={value!r} is not allowed: expected a speed in "
                         f"(0, {MAX_SPEED_MS:.4g}] m/s ({MAX_SPEED_KMH:g} km/h)")
    return v


def mounting_angle_deg(alpha_deg: object, alpha: object, owner: str) -> float:
    """The mounting angle in degrees, from ``alpha_deg`` or the deprecated ``alpha`` (rad).

    The one deprecation path of ``Vehicle(alpha=...)`` and ``LateralVehicle(alpha=...)``:
    ``alpha`` (radians, in ``[0, pi/2]``) warns with a :class:`DeprecationWarning` naming
    ``alpha_deg``; neither given means 10 degrees (the paper's angle).

    Parameters
    ----------
    alpha_deg : float or None
        Degrees, in ``[0, 90]``.
    alpha : float or None
        Radians (deprecated); not together with ``alpha_deg``.
    owner : str
        The class whose constructor is called (for the warning).

    Returns
    -------
    float
        Degrees.

    Examples
    --------
    >>> mounting_angle_deg(15.0, None, "Vehicle")
    15.0
    """
    from ._validation import in_range

    if alpha is not None:
        if alpha_deg is not None:
            raise ValueError(f"alpha={alpha!r} is not allowed together with alpha_deg: "
                             "expected alpha_deg (degrees) only")
        # stacklevel 3: the caller of the constructor that called this
        warnings.warn(f"{owner}(alpha=...) in radians is deprecated: use alpha_deg=... "
                      "(degrees)", DeprecationWarning, stacklevel=3)
        alpha_deg = math.degrees(in_range("alpha", alpha, 0.0, math.pi / 2, "rad"))
    elif alpha_deg is None:
        alpha_deg = 10.0
    return in_range("alpha_deg", alpha_deg, 0.0, 90.0, "deg")
