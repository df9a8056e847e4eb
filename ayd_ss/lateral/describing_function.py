"""Hunting with nonlinear anti-yaw dampers by harmonic linearisation (describing function).

On a hunting limit cycle each damper's dashpot velocity is nearly harmonic, of amplitude
``A_d``; the dashpot then dissipates per cycle what the linear dashpot
``c_eq(A_d) = (1/(pi A_d)) int_0^{2 pi} f(A_d cos t) cos t dt`` dissipates
(:meth:`~ayd_ss.dampers.blow_off.NonlinearDamper.harmonic_damping`). A cycle of lateral
amplitude ``A`` can exist at the speed where the lateral model with these ``c_eq`` is
neutrally stable.

For each amplitude, :func:`hunting_amplitude_map` solves that problem as a fixed point:
the linear critical speed (:func:`ayd_ss.lateral.stability.critical_speed`) of the model
whose dampers carry ``c_eq,i``, its neutral mode ``q`` (normalised so that its largest
lateral displacement is 1), and each damper's dashpot velocity amplitude from that mode,
``A_d,i = A omega |G_i q| k_s / |k_s + j omega c_eq,i|`` (the Maxwell element's
dashpot takes the share ``k_s / (k_s + j omega c)`` of the elongation rate), until the
``c_eq,i`` agree to :data:`TOLERANCE`. Every damper gets its own ``c_eq``: on a cycle in
which one bogie hunts and the other barely moves, the quiet bogie's dampers keep their
steep small-amplitude slope.

The result is the bifurcation curve, speed against amplitude. Where the speed falls with
amplitude the branch is *subcritical* (an unstable cycle below the linear critical
speed: a perturbation larger than the cycle grows), where it rises, *supercritical*. The
nonlinear critical speed for a perturbation of size ``A_p`` is the lowest speed of the
curve over amplitudes up to ``A_p`` (the linear critical speed for ``A_p -> 0``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .._validation import ConvergenceError, positive
from ..dampers.blow_off import NonlinearDamper
from ..dampers.nonlinear_dynamics import Anderson
from .model import COORDINATES, LateralVehicle
from .parameters import LateralParameters
from .stability import critical_speed

__all__ = ["TOLERANCE", "HuntingPoint", "HuntingMap", "hunting_amplitude_map",
           "neutral_cycle", "lateral_vehicle_with_dampings", "plot_bifurcation"]

TOLERANCE = 1e-6
"""Relative tolerance on every damper's ``c_eq`` at the fixed point."""

MAX_ITERATIONS = 60


class _LateralWithLaws(LateralVehicle):
    """A lateral vehicle whose anti-yaw elements carry their own laws."""

    def __init__(self, base: LateralVehicle, laws: dict) -> None:
        super().__init__(base.params, base.damper, alpha_deg=base.alpha_deg)
        object.__setattr__(self, "_laws", dict(laws))

    @cached_property
    def description(self):
        from ..dampers.nonlinear_dynamics import with_laws

        return with_laws(LateralVehicle.description.func(self), self._laws)  # type: ignore


def _anti_yaw(veh: LateralVehicle):
    return [e for e in veh.description.elements if e.group == "anti_yaw"]


def lateral_vehicle_with_dampings(vehicle: LateralVehicle, c: dict) -> LateralVehicle:
    """The lateral vehicle with each named anti-yaw damper's dashpot linearised to
    ``c[name]`` (a Maxwell element ``(k_s, c)``)."""
    law = vehicle.damper
    return _LateralWithLaws(vehicle, {n: law.equivalent(float(v)) for n, v in c.items()})


def _check(vehicle: LateralVehicle) -> NonlinearDamper:
    if not isinstance(vehicle, LateralVehicle):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected a LateralVehicle")
    if not isinstance(vehicle.damper, NonlinearDamper):
        raise ValueError(f"damper={vehicle.damper!r} is not allowed: expected a nonlinear "
                         "damper (BlowOffDamper or TableDamper)")
    return vehicle.damper


@dataclass(frozen=True)
class HuntingPoint:
    """The describing-function cycle at one amplitude.

    Attributes
    ----------
    amplitude_m : float
        Lateral amplitude of the mode's largest lateral displacement (m).
    speed_kmh : float or None
        Speed of neutral stability (km/h); None: none up to ``max_speed_kmh``.
    frequency_hz : float or None
    reference : str or None
        The coordinate whose amplitude is ``amplitude_m`` (e.g. ``y_w1``).
    c_eq, dashpot_amplitude : dict
        Per anti-yaw damper: equivalent damping (N s/m), dashpot velocity amplitude (m/s).
    iterations : int
    cycle : str
        ``"both bogies"`` or ``"one bogie"`` (the quieter bogie's dampers move at less
        than a fifth of the other's dashpot velocity).
    mode : ndarray, optional
        The neutral eigenvector (states of the lateral model with these ``c_eq``),
        scaled to ``amplitude_m``.
    """

    amplitude_m: float
    speed_kmh: float | None
    frequency_hz: float | None
    reference: str | None
    c_eq: dict
    dashpot_amplitude: dict
    iterations: int
    cycle: str = ""
    mode: np.ndarray | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        return {"amplitude_mm": 1e3 * self.amplitude_m, "speed_kmh": self.speed_kmh,
                "frequency_hz": self.frequency_hz, "reference": self.reference,
                "c_eq": self.c_eq, "dashpot_amplitude_m_per_s": self.dashpot_amplitude,
                "cycle": self.cycle, "iterations": self.iterations}


def _bogie_ratio(amp: dict) -> float:
    b1 = max((v for k, v in amp.items() if "_b1_" in k), default=0.0)
    b2 = max((v for k, v in amp.items() if "_b2_" in k), default=0.0)
    hi = max(b1, b2)
    return min(b1, b2) / hi if hi > 0 else 1.0


def neutral_cycle(
    vehicle: LateralVehicle,
    *,
    amplitude_m: float | None = None,
    dashpot_amplitude: float | None = None,
    max_speed_kmh: float = 1000.0,
    step_kmh: float = 5.0,
    tol: float = TOLERANCE,
    start: dict | None = None,
    _searches: dict | None = None,
) -> HuntingPoint:
    """The describing-function cycle of a given size.

    Parameters
    ----------
    vehicle : LateralVehicle
        With a nonlinear anti-yaw damper law.
    amplitude_m : float, optional
        Lateral amplitude (m) of the mode's largest lateral displacement, or
    dashpot_amplitude : float, optional
        the largest dashpot velocity amplitude (m/s) over the dampers (one of the two).
    max_speed_kmh, step_kmh : float
        Search range and grid of :func:`~ayd_ss.lateral.stability.critical_speed`.
    tol : float
    start : dict, optional
        Initial ``c_eq`` per damper (default the small-amplitude slope).

    Returns
    -------
    HuntingPoint

    Raises
    ------
    ConvergenceError
        If the ``c_eq`` do not settle in :data:`MAX_ITERATIONS` iterations.
    """
    law = _check(vehicle)
    if (amplitude_m is None) == (dashpot_amplitude is None):
        raise ValueError("neutral_cycle needs exactly one of amplitude_m and "
                         "dashpot_amplitude")
    size = positive("amplitude_m" if amplitude_m is not None else "dashpot_amplitude",
                    amplitude_m if amplitude_m is not None else dashpot_amplitude)
    names = [e.name for e in _anti_yaw(vehicle)]
    c = dict(start) if start else {n: law.small_amplitude_damping for n in names}
    k_s = law.k_s
    vmin = 10.0
    acc = Anderson(3)
    searches = {} if _searches is None else _searches

    def search(veh, vmin):
        # the same dampings give the same search: a map's amplitudes below the knee all
        # search the small-amplitude vehicle (about 1 s each)
        key = (tuple(c[n] for n in names), vmin, float(max_speed_kmh), float(step_kmh))
        if key not in searches:
            searches[key] = critical_speed(veh, max_speed_kmh=max_speed_kmh,
                                           min_speed_kmh=vmin, step_kmh=step_kmh)
        return searches[key]

    for it in range(1, MAX_ITERATIONS + 1):
        veh = lateral_vehicle_with_dampings(vehicle, c)
        res = search(veh, vmin)
        if res.unstable_at_min_speed and vmin > 10.0:
            vmin = 10.0
            res = search(veh, vmin)
        if res.critical_speed_kmh is None:
            return HuntingPoint(amplitude_m or math.nan, None, None, None, c, {}, it,
                                "", None)
        lam, vecs = np.linalg.eig(veh.matrices(res.critical_speed_kmh / 3.6)[0])
        i = int(np.argmin(np.abs(lam - res.eigenvalue)))
        vec = vecs[:, i]
        lat = [j for j, nm in enumerate(COORDINATES) if nm.startswith("y_")]
        ref = max(lat, key=lambda j: abs(vec[j]))
        vec = vec / vec[ref]
        w = abs(lam[i].imag)
        els = {e.name: e for e in _anti_yaw(veh)}
        unit = {}
        for n in names:
            g = els[n].G
            delta = sum(g[k] * vec[COORDINATES.index(k)] for k in g)
            unit[n] = w * abs(delta) * k_s / abs(k_s + 1j * w * c[n])
        A = size if amplitude_m is not None else size / max(unit.values())
        amp = {n: A * unit[n] for n in names}
        new = {n: float(law.harmonic_damping(amp[n])) for n in names}
        err = max(abs(new[n] - c[n]) / c[n] for n in names)
        if err <= tol:
            cyc = "one bogie" if _bogie_ratio(amp) < 0.2 else "both bogies"
            return HuntingPoint(A, float(res.critical_speed_kmh),
                                float(res.hunting_frequency_hz), COORDINATES[ref], c, amp, it,
                                cyc, A * vec)
        xn = acc.step(np.log([c[n] for n in names]), np.log([new[n] for n in names]))
        c = {n: float(math.exp(v)) for n, v in zip(names, xn)}
        vmin = max(10.0, 0.8 * float(res.critical_speed_kmh))
    raise ConvergenceError(f"the describing-function cycle did not converge in "
                           f"{MAX_ITERATIONS} iterations (amplitude {size:g}): relative "
                           f"change of c_eq {err:.2e} > tol={tol:g}")


@dataclass(frozen=True, eq=False)
class HuntingMap:
    """Result of :func:`hunting_amplitude_map`: the bifurcation curve.

    Attributes
    ----------
    points : tuple of HuntingPoint
        One per amplitude, in increasing amplitude.
    linear_critical_speed_kmh : float or None
        The small-amplitude (linear) critical speed (the curve's limit ``A -> 0``).
    branch : str
        ``"subcritical"`` (speed falls with amplitude near 0), ``"supercritical"`` or
        ``"linear"`` (every amplitude below the knee) or ``"none"`` (no instability in
        the range).
    max_speed_kmh : float
    """

    points: tuple
    linear_critical_speed_kmh: float | None
    branch: str
    max_speed_kmh: float

    @property
    def amplitudes_mm(self) -> np.ndarray:
        return np.array([1e3 * p.amplitude_m for p in self.points])

    @property
    def speeds_kmh(self) -> np.ndarray:
        return np.array([np.nan if p.speed_kmh is None else p.speed_kmh for p in self.points])

    def nonlinear_critical_speed(self, amplitude_mm: float) -> float | None:
        """Lowest speed (km/h) at which a perturbation of ``amplitude_mm`` can grow: the
        minimum of the curve over amplitudes up to it (linear interpolation between the
        computed amplitudes), and the linear critical speed."""
        a = positive("amplitude_mm", amplitude_mm, "mm")
        x, y = self.amplitudes_mm, self.speeds_kmh
        ok = np.isfinite(y)
        if self.linear_critical_speed_kmh is not None:
            x = np.concatenate([[0.0], x[ok]])
            y = np.concatenate([[self.linear_critical_speed_kmh], y[ok]])
        else:
            x, y = x[ok], y[ok]
        if not x.size:
            return None
        if a > x[-1]:
            raise ValueError(f"amplitude_mm={a:g} is not allowed: the map reaches "
                             f"{x[-1]:g} mm; compute it to a larger amplitude")
        keep = x <= a
        return float(min(np.min(y[keep]), np.interp(a, x, y)))

    def to_dict(self) -> dict:
        return {"model": "describing function (harmonic linearisation)",
                "linear_critical_speed_kmh": self.linear_critical_speed_kmh,
                "branch": self.branch, "max_speed_kmh": self.max_speed_kmh,
                "points": [p.to_dict() for p in self.points]}


def hunting_amplitude_map(
    vehicle: LateralVehicle | None = None,
    amplitudes_mm=None,
    *,
    damper: NonlinearDamper | None = None,
    alpha_deg: float = 10.0,
    params: LateralParameters | None = None,
    max_speed_kmh: float = 1000.0,
    step_kmh: float = 5.0,
) -> HuntingMap:
    """The hunting bifurcation curve of a coach with nonlinear anti-yaw dampers.

    Parameters
    ----------
    vehicle : LateralVehicle, optional
        With a nonlinear damper law; default ``LateralVehicle(params, damper, alpha_deg)``.
    amplitudes_mm : array_like, optional
        Lateral amplitudes (mm) of the mode's largest lateral displacement; default
        0.25 ... 8 mm (12 values, geometric).
    damper : NonlinearDamper, optional
        When ``vehicle`` is not given (required then).
    alpha_deg : float
    params : LateralParameters, optional
    max_speed_kmh, step_kmh : float
        As :func:`~ayd_ss.lateral.stability.critical_speed`.

    Returns
    -------
    HuntingMap

    Examples
    --------
    >>> import ayd_ss
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> m = ayd_ss.lateral.describing_function.hunting_amplitude_map(
    ...     damper=BlowOffDamper(1e7, 5e5, 5e4, 0.01), amplitudes_mm=[1.0, 5.0])
    >>> m.branch, bool(m.speeds_kmh[1] < m.speeds_kmh[0] <= m.linear_critical_speed_kmh)
    ('subcritical', True)
    """
    if vehicle is None:
        if damper is None:
            raise ValueError("hunting_amplitude_map needs a vehicle or a damper law")
        vehicle = LateralVehicle(params, damper, alpha_deg=alpha_deg)
    law = _check(vehicle)
    amps = (np.geomspace(0.25, 8.0, 12) if amplitudes_mm is None
            else np.asarray(amplitudes_mm, dtype=float).ravel())
    for a in amps:
        positive("amplitudes_mm", a, "mm")
    amps = np.sort(amps)
    lin = critical_speed(replace_damper(vehicle, law), max_speed_kmh=max_speed_kmh,
                         step_kmh=step_kmh)
    vlin = lin.critical_speed_kmh
    pts = []
    start = None
    searches: dict = {}  # critical-speed searches by dampings, shared by the amplitudes
    for a in amps:
        p = neutral_cycle(vehicle, amplitude_m=1e-3 * float(a), max_speed_kmh=max_speed_kmh,
                          step_kmh=step_kmh, start=start, _searches=searches)
        if p.speed_kmh is not None:
            start = p.c_eq
        pts.append(p)
    # the first amplitude whose speed leaves the linear one decides the branch
    moved = [p.speed_kmh for p in pts if p.speed_kmh is not None and (
        vlin is None or abs(p.speed_kmh - vlin) > 1e-6 * vlin)]
    if vlin is None and not moved:
        branch = "none"
    elif not moved:
        branch = "linear"  # the amplitudes stay below the knee
    elif vlin is None or moved[0] < vlin:
        branch = "subcritical"
    else:
        branch = "supercritical"
    return HuntingMap(tuple(pts), vlin, branch, float(max_speed_kmh))


def replace_damper(vehicle: LateralVehicle, law: NonlinearDamper) -> LateralVehicle:
    """The lateral vehicle with the small-amplitude tangent of ``law`` (its linear
    stability is the amplitude-0 end of the curve)."""
    return LateralVehicle(vehicle.params, law.equivalent(law.small_amplitude_damping),
                          alpha_deg=vehicle.alpha_deg, points=vehicle.points)





def plot_bifurcation(m: HuntingMap, ax=None, *, amplitude_mm: float | None = None):
    """Plot the bifurcation curve, speed against lateral amplitude.

    Parameters
    ----------
    m : HuntingMap
    ax : matplotlib Axes, optional
    amplitude_mm : float, optional
        Mark the nonlinear critical speed for this perturbation size.

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    ax = ax or plt.gca()
    x, y = m.amplitudes_mm, m.speeds_kmh
    if m.linear_critical_speed_kmh is not None:
        x = np.concatenate([[0.0], x])
        y = np.concatenate([[m.linear_critical_speed_kmh], y])
    ax.plot(y, x, "o-", label=f"describing function ({m.branch})")
    if amplitude_mm is not None:
        v = m.nonlinear_critical_speed(amplitude_mm)
        if v is not None:
            ax.plot([v], [amplitude_mm], "s", color="C3",
                    label=f"{amplitude_mm:g} mm: {v:.0f} km/h")
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel("hunting amplitude (mm)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax
