"""Linear stability of the lateral model: eigenvalues against speed, the critical speed.

The critical speed is the lowest speed at which the least-damped eigenvalue of ``A(V)``
reaches zero damping (``Re lambda = 0``). It is found by bracketing and root finding:
``g(V) = max Re lambda(V)`` is evaluated on a grid from ``min_speed_kmh`` upward in steps
of ``step_kmh``; the first grid interval where ``g`` changes sign from negative to
non-negative is refined with :func:`scipy.optimize.brentq` (to ``xtol`` = 1e-4 m/s).
``g`` is continuous in ``V`` (eigenvalues depend continuously on the matrix), so brentq
converges even where the least-damped mode changes identity.

Windows narrower than a step. An instability window can lie between two stable grid
points. The eigenvalues are therefore followed from one grid point to the next (each matched
to its nearest successor) together with their exact derivatives: ``A(V) = A0 + E / V``, so
``d lambda / dV = -(w^H E v) / (V^2 w^H v)`` with the right and left eigenvectors ``v, w``.
A mode whose real part rises at one grid point and falls at the next has a maximum in
between; if its tangents do not rule out that the maximum reaches zero, the maximum of ``g``
on that interval is located by a bounded search (:func:`scipy.optimize.minimize_scalar`, to
:data:`PEAK_XTOL_KMH`) and, when it is ``>= 0``, the window's start is refined by brentq.
With a maximum located to 0.01 km/h, a window wider than :data:`WINDOW_TOL_KMH` (0.1 km/h)
is found whatever the step, provided no mode's real part has more than one maximum within
one step (the step bounds that, not the window width).

The search range is not an operating speed: it may go beyond the 600 km/h of
:func:`ayd_ss._units.kmh_to_ms` (a critical speed above the operating range states the
margin), up to :data:`SCAN_MAX_KMH`. :func:`eigen_sweep` takes operating speeds, checked by
:func:`ayd_ss._units.speeds_kmh_to_ms`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._units import speeds_kmh_to_ms
from .._validation import ConvergenceError
from .model import COORDINATES, LateralVehicle
from .parameters import LateralParameters

__all__ = ["CriticalSpeed", "critical_speed", "eigen_sweep", "least_damped", "SCAN_MAX_KMH",
           "WINDOW_TOL_KMH", "PEAK_XTOL_KMH"]

SCAN_MAX_KMH = 1500.0
"""Highest speed (km/h) a critical-speed search may reach (beyond: a typo or a unit error)."""

WINDOW_TOL_KMH = 0.1
"""Narrowest instability window (km/h) the search is designed to find between grid points."""

PEAK_XTOL_KMH = 0.01
"""Resolution (km/h) of the bounded search for a maximum of ``max Re lambda`` in a step."""


def least_damped(lam: np.ndarray) -> int:
    """Index of the eigenvalue with the largest real part (ties: the oscillatory one)."""
    return int(np.lexsort((np.abs(lam.imag), lam.real))[-1])


def _growth(veh: LateralVehicle, v: float) -> float:
    lam = veh._eigenvalues(v)
    if not np.all(np.isfinite(lam)):
        raise ConvergenceError(f"non-finite eigenvalues of the lateral model at {v * 3.6:g} km/h")
    return float(np.max(lam.real))


def _speed_part(veh: LateralVehicle) -> np.ndarray:
    """``E`` of ``A(V) = A0 + E / V``: ``A(V) - A(2V) = E / (2V)`` (at V = 1 m/s)."""
    return 2.0 * (veh.matrices(1.0)[0] - veh.matrices(2.0)[0])


def _modes(veh: LateralVehicle, v: float, E: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues at ``v`` (m/s) and the exact derivatives of their real parts (1/s per m/s)."""
    import scipy.linalg as sla

    lam, wl, vr = sla.eig(veh.matrices(v)[0], left=True, right=True)
    if not np.all(np.isfinite(lam)):
        raise ConvergenceError(f"non-finite eigenvalues of the lateral model at {v * 3.6:g} km/h")
    wc = wl.conj()
    num = np.sum(wc * (E @ vr), axis=0)
    den = np.sum(wc * vr, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = (-num / (v * v * den)).real
    return lam, np.where(np.isfinite(d), d, 0.0)


def _match(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Order of ``new`` that follows each eigenvalue of ``prev`` (nearest assignment)."""
    from scipy.optimize import linear_sum_assignment

    _, cols = linear_sum_assignment(np.abs(prev[:, None] - new[None, :]))
    return cols


def _peak_possible(re0, d0, re1, d1, dv) -> bool:
    """Whether a mode rising at ``v0`` and falling at ``v1`` may reach ``Re = 0`` in between:
    the two tangents meet at or above zero (a concave peak lies below them)."""
    if not (d0 > 0 > d1):
        return False
    x = (re1 - re0 - d1 * dv) / (d0 - d1)  # where the tangents cross, from v0
    return re0 + d0 * min(max(x, 0.0), dv) >= 0.0


@dataclass(frozen=True)
class CriticalSpeed:
    """Result of :func:`critical_speed`.

    Attributes
    ----------
    critical_speed_kmh : float or None
        Lowest speed (km/h) at which the least-damped mode has zero damping; ``None`` when
        the model is stable at every speed searched (up to ``max_speed_kmh``).
    hunting_frequency_hz : float or None
        ``|Im lambda| / 2 pi`` of that mode at the critical speed.
    mode : dict or None
        Mode shape at the critical speed over the 14 coordinates: ``{name: (amplitude,
        phase_deg)}``, normalised so the largest lateral-displacement amplitude is 1 (yaw
        in rad per m of that displacement), phase relative to that coordinate.
    dominant_body : str or None
        Body with the largest kinetic energy in the mode (``"bogie1"``, ``"carbody"``, ...):
        ``sum m |q|^2`` over its lateral and yaw coordinates (mass and yaw inertia), so a
        carbody yawing about its centre is named although its centre hardly moves.
    max_speed_kmh, min_speed_kmh, step_kmh : float
        The search range and grid step.
    unstable_at_min_speed : bool
        The model was already unstable at ``min_speed_kmh`` (then no critical speed above
        it is meaningful and ``critical_speed_kmh`` is ``None``).
    """

    critical_speed_kmh: float | None
    hunting_frequency_hz: float | None
    mode: dict | None
    dominant_body: str | None
    max_speed_kmh: float
    min_speed_kmh: float
    step_kmh: float
    unstable_at_min_speed: bool = False
    eigenvalue: complex | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        """JSON-ready form (the ``ayd-ss stability --json`` output)."""
        out = {"critical_speed_kmh": self.critical_speed_kmh,
               "hunting_frequency_hz": self.hunting_frequency_hz,
               "mode": None if self.mode is None else {
                   "dominant_body": self.dominant_body,
                   "shape": {k: {"amplitude": a, "phase_deg": p}
                             for k, (a, p) in self.mode.items()}},
               "max_speed_kmh": self.max_speed_kmh, "min_speed_kmh": self.min_speed_kmh,
               "step_kmh": self.step_kmh}
        if self.critical_speed_kmh is None:
            out["message"] = self.message
        return out

    @property
    def message(self) -> str:
        """One sentence stating the result."""
        if self.unstable_at_min_speed:
            return (f"unstable already at the lowest speed searched, {self.min_speed_kmh:g} "
                    "km/h: no critical speed above it")
        if self.critical_speed_kmh is None:
            return (f"no instability below {self.max_speed_kmh:g} km/h (searched "
                    f"{self.min_speed_kmh:g}-{self.max_speed_kmh:g} km/h in steps of "
                    f"{self.step_kmh:g} km/h, maxima between the steps followed: no window "
                    f"wider than {WINDOW_TOL_KMH:g} km/h)")
        return (f"critical speed {self.critical_speed_kmh:.1f} km/h, hunting frequency "
                f"{self.hunting_frequency_hz:.3f} Hz ({self.dominant_body} mode)")


def _body(name: str) -> str:
    tail = name.split("_", 1)[1]
    return "carbody" if tail == "c" else (f"bogie{tail[-1]}" if tail[0] == "b"
                                          else f"wheelset{tail[-1]}")


def _mode_shape(vec: np.ndarray, masses: np.ndarray) -> tuple[dict, str]:
    q = vec[:len(COORDINATES)]
    lat = [i for i, n in enumerate(COORDINATES) if n.startswith("y_")]
    ref = max(lat, key=lambda i: abs(q[i]))
    q = q / q[ref]
    shape = {n: (float(abs(q[i])), float(math.degrees(np.angle(q[i]))))
             for i, n in enumerate(COORDINATES)}
    # kinetic energy of each body in the mode (velocities are lambda q: a common factor)
    energy: dict[str, float] = {}
    for i, n in enumerate(COORDINATES):
        energy[_body(n)] = energy.get(_body(n), 0.0) + float(masses[i] * abs(q[i]) ** 2)
    return shape, max(energy, key=energy.get)


def critical_speed(
    vehicle: LateralVehicle | None = None,
    *,
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    anti_yaw: bool = True,
    params: LateralParameters | None = None,
    max_speed_kmh: float = 600.0,
    min_speed_kmh: float = 10.0,
    step_kmh: float = 2.5,
) -> CriticalSpeed:
    """Linear critical (hunting) speed of the coach.

    Parameters
    ----------
    vehicle : LateralVehicle, optional
        A fully specified lateral vehicle (any damper law); if given, ``k``, ``c``,
        ``alpha_deg``, ``anti_yaw`` and ``params`` are ignored.
    k, c : float
        Maxwell anti-yaw damper stiffness (N/m) and damping (N s/m).
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]``.
    anti_yaw : bool
        ``False``: without anti-yaw dampers.
    params : LateralParameters, optional
    max_speed_kmh, min_speed_kmh : float
        Search range (km/h), in ``(0, SCAN_MAX_KMH]``.
    step_kmh : float
        Bracketing grid step (km/h); windows narrower than a step are found between the grid
        points (module docstring).

    Returns
    -------
    CriticalSpeed

    Examples
    --------
    >>> from ayd_ss import critical_speed
    >>> res = critical_speed(anti_yaw=False)
    >>> 100 < res.critical_speed_kmh < 300
    True
    """
    veh = vehicle if vehicle is not None else LateralVehicle.from_paper(
        k, c, alpha_deg, anti_yaw=anti_yaw, params=params)
    vmax = _scan_speed("max_speed_kmh", max_speed_kmh)
    vmin = _scan_speed("min_speed_kmh", min_speed_kmh)
    step = _scan_speed("step_kmh", step_kmh)
    if vmin >= vmax:
        raise ValueError(f"min_speed_kmh={vmin:g} is not allowed: expected a value below "
                         f"max_speed_kmh={vmax:g}")
    if step > vmax - vmin:
        raise ValueError(f"step_kmh={step_kmh!r} km/h is not allowed: expected at most the "
                         f"search range {vmax - vmin:g} km/h")
    from scipy.optimize import brentq, minimize_scalar  # here: keeps `import ayd_ss` light

    grid = np.append(np.arange(vmin, vmax, step), vmax) / 3.6
    grid = grid[np.append(np.diff(grid) > 1e-9, True)]

    def found(vc: float) -> CriticalSpeed:
        lam, vecs = np.linalg.eig(veh.matrices(vc)[0])
        i = least_damped(lam)
        masses = np.array([c.mass for c in veh.description.coordinates])
        shape, body = _mode_shape(vecs[:, i], masses)
        return CriticalSpeed(vc * 3.6, abs(lam[i].imag) / (2 * math.pi), shape, body,
                             vmax, vmin, step, False, complex(lam[i]))

    E = _speed_part(veh)
    lam0, d0 = _modes(veh, grid[0], E)
    if np.max(lam0.real) >= 0.0:
        return CriticalSpeed(None, None, None, None, vmax, vmin, step, True)
    lo = grid[0]
    for v in grid[1:]:
        lam1, d1 = _modes(veh, v, E)
        order = _match(lam0, lam1)
        lam1, d1 = lam1[order], d1[order]
        if np.max(lam1.real) >= 0.0:
            return found(brentq(lambda x: _growth(veh, x), lo, v, xtol=1e-4, rtol=1e-10))
        if any(_peak_possible(a, b, c, e, v - lo)
               for a, b, c, e in zip(lam0.real, d0, lam1.real, d1)):
            peak = minimize_scalar(lambda x: -_growth(veh, x), bounds=(lo, v), method="bounded",
                                   options={"xatol": PEAK_XTOL_KMH / 3.6})
            if -peak.fun >= 0.0:  # an instability window inside the step
                return found(brentq(lambda x: _growth(veh, x), lo, peak.x, xtol=1e-4,
                                    rtol=1e-10))
        lo, lam0, d0 = v, lam1, d1
    return CriticalSpeed(None, None, None, None, vmax, vmin, step, False)


def _scan_speed(name: str, value: object) -> float:
    """A speed of the search range (km/h): finite, in ``(0, SCAN_MAX_KMH]``."""
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(value, bool) or not (math.isfinite(v) and 0.0 < v <= SCAN_MAX_KMH):
        raise ValueError(f"{name}={value!r} km/h is not allowed: expected a speed in "
                         f"(0, {SCAN_MAX_KMH:g}] km/h (a search range, not an operating speed)")
    return v


def eigen_sweep(vehicle: LateralVehicle | None = None, speeds_kmh=None, **kwargs):
    """Eigenvalues of ``A(V)`` at each speed, as an xarray DataArray.

    Parameters
    ----------
    vehicle : LateralVehicle, optional
        Default: ``LateralVehicle.from_paper(**kwargs)``.
    speeds_kmh : array_like, optional
        Speeds (km/h), each in (0, 600]; default 10 to 500 km/h in 10 km/h steps.

    Returns
    -------
    xarray.DataArray
        Complex eigenvalues (rad/s), dims ``(speed_kmh, mode)``, each row sorted by
        decreasing real part.

    Examples
    --------
    >>> from ayd_ss.lateral import eigen_sweep
    >>> eigen_sweep(speeds_kmh=[50, 100], anti_yaw=False).shape
    (2, 28)
    """
    import xarray as xr

    veh = vehicle if vehicle is not None else LateralVehicle.from_paper(**kwargs)
    sp = np.arange(10.0, 501.0, 10.0) if speeds_kmh is None else np.asarray(speeds_kmh, float)
    rows = []
    for s in speeds_kmh_to_ms(sp, "speeds_kmh"):
        lam = veh._eigenvalues(s)
        rows.append(lam[np.argsort(-lam.real, kind="stable")])
    return xr.DataArray(np.array(rows), dims=("speed_kmh", "mode"),
                        coords={"speed_kmh": sp}, name="eigenvalue",
                        attrs={"units": "rad/s"})
