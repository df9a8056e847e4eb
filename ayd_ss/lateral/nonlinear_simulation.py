"""Free hunting motion of the lateral model with nonlinear anti-yaw dampers, in time.

The lateral model at a fixed speed (:meth:`~ayd_ss.lateral.model.LateralVehicle.matrices`,
each damper at its small-amplitude law) plus each dashpot's departure from it is
integrated by :class:`~ayd_ss.dampers.nonlinear_dynamics.PiecewiseLinearStepper` from an
initial perturbation, with no track input. It is the check of the describing function
(:mod:`ayd_ss.lateral.describing_function`):

* :func:`simulate_hunting`: the motion from a given state;
* :func:`perturbation_growth`: the ratio of the largest dashpot velocity amplitude over
  the last two cycles to that over the second and third (above 1: the motion grows);
* :func:`periodic_orbit_speed`: the speed at which a motion started on the
  describing-function cycle of a given dashpot amplitude neither grows nor decays
  (bisection on :func:`perturbation_growth`): the speed of the nonlinear periodic orbit of
  that size, and which bogies hunt on it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validation import ConvergenceError, positive
from ..dampers.blow_off import NonlinearDamper
from ..dampers.nonlinear_dynamics import PiecewiseLinearStepper, damper_channels
from .describing_function import HuntingPoint, neutral_cycle
from .model import COORDINATES, LateralVehicle

__all__ = ["HuntingSimulation", "simulate_hunting", "perturbation_growth",
           "periodic_orbit_speed", "OrbitSpeed"]


@dataclass(frozen=True, eq=False)
class HuntingSimulation:
    """Result of :func:`simulate_hunting`.

    Attributes
    ----------
    t : ndarray
        Times (s).
    dashpot_velocity : dict
        Per anti-yaw damper, its dashpot velocity (m/s) at ``t``.
    lateral : dict
        Per lateral coordinate (``y_w1`` ... ``y_c``), its displacement (m) at ``t``.
    speed_kmh : float
    """

    t: np.ndarray
    dashpot_velocity: dict = field(repr=False)
    lateral: dict = field(repr=False)
    speed_kmh: float = 0.0

    def bogie_amplitudes(self, cycles_s: float) -> dict:
        """Largest dashpot velocity amplitude (m/s) per bogie over the last ``cycles_s``."""
        keep = self.t >= self.t[-1] - cycles_s
        out = {}
        for b in ("b1", "b2"):
            out[b] = max(float(np.max(np.abs(v[keep])))
                         for n, v in self.dashpot_velocity.items() if f"_{b}_" in n)
        return out


def _check(vehicle) -> NonlinearDamper:
    if not isinstance(vehicle, LateralVehicle) or not isinstance(vehicle.damper,
                                                                 NonlinearDamper):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected a LateralVehicle with "
                         "a nonlinear damper (BlowOffDamper or TableDamper)")
    return vehicle.damper


def simulate_hunting(vehicle: LateralVehicle, speed_kmh: float, x0: np.ndarray, *,
                     duration_s: float = 3.0, fs: float = 2000.0) -> HuntingSimulation:
    """Integrate the free lateral motion of the coach with nonlinear dampers.

    Parameters
    ----------
    vehicle : LateralVehicle
        With a nonlinear damper law.
    speed_kmh : float
        km/h, > 0 (the lateral model, like :func:`~ayd_ss.lateral.critical_speed`, is not
        limited to 600 km/h).
    x0 : ndarray
        Initial state (the lateral model's states, e.g. ``HuntingPoint.mode.real``).
    duration_s, fs : float
        Simulated time (s) and step rate (Hz).

    Returns
    -------
    HuntingSimulation
    """
    law = _check(vehicle)
    V = positive("speed_kmh", speed_kmh, "km/h") / 3.6
    duration_s = positive("duration_s", duration_s, "s")
    fs = positive("fs", fs, "Hz")
    A = vehicle.matrices(V)[0]
    names = [e.name for e in vehicle.description.elements if e.group == "anti_yaw"]
    chans = damper_channels(vehicle.description, vehicle.state_names, A,
                            {n: law.small_amplitude_damping for n in names})
    x0 = np.asarray(x0, dtype=float).reshape(-1, 1)
    if x0.shape[0] != A.shape[0]:
        raise ValueError(f"x0 has {x0.shape[0]} states: expected {A.shape[0]}")
    lat = [i for i, c in enumerate(COORDINATES) if c.startswith("y_")]
    C = np.zeros((len(lat), A.shape[0]))
    for r, i in enumerate(lat):
        C[r, i] = 1.0
    stepper = PiecewiseLinearStepper(A, np.zeros((A.shape[0], 0)), chans,
                                     [law] * len(chans), 1.0 / fs)
    nsteps = int(round(duration_s * fs))
    _, Y, vel = stepper.run(x0, nsteps, outputs=C)
    if not (np.all(np.isfinite(Y)) and np.all(np.isfinite(vel))):
        raise ArithmeticError("the hunting simulation produced non-finite values")
    t = np.arange(nsteps + 1) / fs
    return HuntingSimulation(t, {ch.name: vel[k, 0] for k, ch in enumerate(chans)},
                             {COORDINATES[i]: Y[r, 0] for r, i in enumerate(lat)},
                             float(speed_kmh))


def perturbation_growth(vehicle: LateralVehicle, speed_kmh: float, x0: np.ndarray,
                        frequency_hz: float, *, cycles: int = 14, fs: float = 2000.0
                        ) -> tuple[float, HuntingSimulation]:
    """Growth of a perturbation over ``cycles`` hunting cycles.

    Returns
    -------
    (float, HuntingSimulation)
        The largest dashpot velocity amplitude over the last two cycles divided by that
        over cycles 2 and 3 (the first is left out: the start is not exactly on a cycle);
        above 1 the motion grows.
    """
    f = positive("frequency_hz", frequency_hz, "Hz")
    T = 1.0 / f
    sim = simulate_hunting(vehicle, speed_kmh, x0, duration_s=cycles * T, fs=fs)
    v = np.max(np.abs(np.array(list(sim.dashpot_velocity.values()))), axis=0)
    early = v[(sim.t >= T) & (sim.t < 3 * T)].max()
    late = v[sim.t >= sim.t[-1] - 2 * T].max()
    return float(late / early), sim


@dataclass(frozen=True)
class OrbitSpeed:
    """Result of :func:`periodic_orbit_speed`.

    Attributes
    ----------
    speed_kmh : float
        Speed of the nonlinear periodic orbit (km/h), to ``tol_kmh``.
    describing_function_kmh : float
        The describing-function speed at the orbit's measured dashpot amplitude.
    dashpot_amplitude : float
        The orbit's largest dashpot velocity amplitude (m/s, fundamental), measured on the
        simulated motion at the orbit speed, where it lingers near the orbit.
    cycle : str
        ``"one bogie"`` or ``"both bogies"``: the motion at the orbit speed, over its last
        two cycles (the quieter bogie's dashpots below a fifth of the other's).
    simulations : int
    start_amplitude, start_describing_function_kmh : float
        The describing-function cycle the motion was started on, and its speed.
    """

    speed_kmh: float
    describing_function_kmh: float
    dashpot_amplitude: float
    cycle: str
    simulations: int
    start_amplitude: float = float("nan")
    start_describing_function_kmh: float = float("nan")

    @property
    def relative_difference(self) -> float:
        """``describing_function_kmh / speed_kmh - 1``."""
        return self.describing_function_kmh / self.speed_kmh - 1.0


def periodic_orbit_speed(vehicle: LateralVehicle, dashpot_amplitude: float, *,
                         span: float = 0.15, tol_kmh: float = 0.25, cycles: int = 16,
                         fs: float = 2000.0, point: HuntingPoint | None = None) -> OrbitSpeed:
    """Speed of the nonlinear periodic orbit through the describing-function cycle.

    The motion is started on the describing-function cycle of the given dashpot
    amplitude (its neutral mode, scaled) and simulated at trial speeds; bisection on
    ``perturbation_growth = 1`` between ``(1 - span)`` and ``(1 + span)`` times the
    describing-function speed. The orbit is unstable (the branch is subcritical), so at
    that speed the motion stays near it for a few cycles only; its dashpot amplitude is
    measured there (cycles 1 to 4: the start, built from the linearised mode, is not
    exactly on the orbit, and the first cycle is left out) and the describing-function
    speed of that amplitude is what the orbit speed is compared with.

    Raises
    ------
    ConvergenceError
        If the growth does not change sign across the bracket.
    """
    _check(vehicle)
    p = point or neutral_cycle(vehicle, dashpot_amplitude=dashpot_amplitude)
    if p.speed_kmh is None or p.mode is None:
        raise ConvergenceError("no describing-function cycle of that amplitude")
    x0 = p.mode.real
    lo, hi = p.speed_kmh * (1 - span), p.speed_kmh * (1 + span)
    n = 0

    def growth(v):
        nonlocal n
        n += 1
        return perturbation_growth(vehicle, v, x0, p.frequency_hz, cycles=cycles, fs=fs)

    glo, _ = growth(lo)
    ghi, _ = growth(hi)
    if not (glo < 1.0 < ghi):
        raise ConvergenceError(
            f"the perturbation's growth does not cross 1 between {lo:.1f} and {hi:.1f} km/h "
            f"({glo:.3g}, {ghi:.3g}): no periodic orbit near the describing-function speed")
    while hi - lo > tol_kmh:
        mid = 0.5 * (lo + hi)
        g, _ = growth(mid)
        if g > 1.0:
            hi = mid
        else:
            lo = mid
    v = 0.5 * (lo + hi)
    _, sim = growth(v)
    # at the orbit speed the motion lingers near the orbit after the first cycle (the
    # start is not exactly on it): its amplitude is the fundamental (describing-function)
    # amplitude of each dashpot velocity over cycles 1 to 4
    T = 1.0 / p.frequency_hz
    win = (sim.t >= T) & (sim.t < 4 * T)
    ph = np.exp(-2j * np.pi * p.frequency_hz * sim.t[win])
    fund = {nm: float(2.0 * abs(np.mean(x[win] * ph))) for nm, x in sim.dashpot_velocity.items()}
    measured = max(fund.values())
    amp = {b: max(v for nm, v in fund.items() if f"_{b}_" in nm) for b in ("b1", "b2")}
    ratio = min(amp.values()) / max(amp.values())
    df = neutral_cycle(vehicle, dashpot_amplitude=measured, start=p.c_eq)
    return OrbitSpeed(v, float(df.speed_kmh), measured,
                      "one bogie" if ratio < 0.2 else "both bogies", n,
                      float(dashpot_amplitude), float(p.speed_kmh))



