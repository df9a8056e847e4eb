"""Ride comfort with nonlinear dampers by statistical (Gaussian) equivalent linearisation.

Each nonlinear dashpot (:class:`~ayd_ss.dampers.blow_off.NonlinearDamper`) is replaced by
the linear dashpot ``c_eq = E[f'(v)]`` for a zero-mean Gaussian dashpot velocity ``v`` of
standard deviation ``sigma_v`` (``c2 + (c1 - c2) erf(v0 / (sigma_v sqrt 2))`` for the
bilinear law), and ``sigma_v`` of each damper is the H2 RMS of its own dashpot velocity in
the linear vehicle with the current ``c_eq`` (series spring ``k_s`` and dashpot ``c_eq``:
a Maxwell element). Every damper of the description (front and rear bogie, outer and
inner) gets its own ``c_eq``.

The dashpot velocity of a Maxwell element is ``F / c_eq = (k_s / c_eq) r``, a plain state
output of the vehicle, so its variance comes from the same exact-delay closed form as the
accelerations (:class:`~ayd_ss.comfort.model.ComfortModel` on a
:class:`~ayd_ss.comfort.plant.Plant` whose output rows are the accelerations and the
dashpot velocities): one factorisation per iteration gives both.

The fixed point ``c = g(c)`` is found by Anderson acceleration on ``log c`` (memory
:data:`ANDERSON_MEMORY`), to ``max |g(c) - c| / c <= tol`` (default :data:`TOLERANCE`);
otherwise :class:`~ayd_ss.ConvergenceError`.

How far the answer can be trusted: the Gaussian assumption fails when the dashpot
velocity spends much time beyond the knee, where the real response is not Gaussian (its
kurtosis rises). :func:`estimated_error` gives the expected relative error of the
weighted RMS, tabulated against ``sigma_v / v0`` and scaled with ``c2 / c1``
(:data:`KNEE_EXPONENT`) from the nonlinear simulation
(:func:`ayd_ss.comfort.simulate.simulate_nonlinear`); results whose estimate exceeds
:data:`WARN_ERROR` carry :class:`EquivalentLinearWarning`.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._validation import ConvergenceError, positive
from ..dampers.blow_off import NonlinearDamper
from ..dampers.nonlinear_dynamics import (
    Anderson,
    damper_channels,
    nonlinear_elements,
    with_laws,
)
from ..model.assembly import assemble
from ..model.elements import VehicleDescription
from ..model.vehicle import Vehicle
from .model import ComfortModel, nmv_from_rms
from .operating_point import OperatingPoint
from .plant import Plant, PointMap
from .results import NMVResult, PointComfort, comfort_class

__all__ = ["TOLERANCE", "ANDERSON_MEMORY", "WARN_ERROR", "ERROR_TABLE", "KNEE_EXPONENT",
           "EquivalentLinearWarning", "DamperLinearisation", "Linearisation", "linearise",
           "linearise_at", "equivalent_linear_nmv", "equivalent_linear_at", "estimated_error",
           "accuracy_warning", "has_nonlinear"]

TOLERANCE = 1e-5
"""Default relative tolerance on every ``c_eq`` at the fixed point."""

ANDERSON_MEMORY = 3
"""Number of previous iterates the Anderson update combines."""

MAX_ITERATIONS = 40

WARN_ERROR = 0.02
"""Estimated relative error of the weighted RMS above which a result carries a warning."""

ERROR_TABLE = (
    # sigma_v / v0 of the busiest damper, relative error of the equivalent-linear weighted
    # RMS at C (> 0: it reads low), for c2 / c1 = 0.1: the paper's coach at 250 km/h on the
    # low-quality track, k_s = 1e7, c1 = 5e5, c2 = 5e4, against simulate_nonlinear (8 x 100
    # s; benchmarks/bench_nonlinear.py --simulate --realisations 8 --duration 100). Below
    # 0.6 the measured differences (-0.8 %, -0.8 %, -0.2 % at 0.12, 0.30, 0.62) are within
    # 1.5 standard errors of zero and are tabulated as zero.
    (0.0, 0.0),
    (0.6, 0.0),
    (1.5, 0.030),
    (2.84, 0.053),
    (4.56, 0.053),
)
"""Tabulated error of the Gaussian linearisation against ``sigma_v / v0`` for a law with
``c2 / c1 = 0.1``; :func:`estimated_error` interpolates it and scales it to other laws by
:data:`KNEE_EXPONENT`."""

KNEE_EXPONENT = 6.0
"""How the error scales with the size of a digressive knee: by ``((1 - c2/c1) / 0.9) **
KNEE_EXPONENT``, fitted to the simulation of two more laws (same coach, speed, track and
record; ``benchmarks/bench_nonlinear.py --simulate --ratio R --realisations 8 --duration
100``): at ``c2/c1 = 0.3`` the linearisation reads low by 0.57 %, 1.19 % and 1.00 % at
``sigma_v/v0`` = 1.40, 2.55 and 4.01 (0.21, 0.25 and 0.19 times the table), at ``c2/c1 =
0.03`` by 4.71 %, 8.45 % and 8.68 % at 1.55, 2.98 and 4.82 (1.53, 1.59 and 1.64 times); the
factor is 0.22 and 1.57 there. A linear scaling (the size of the knee) reads the error at
0.3 about four times too high and at 0.03 a third too low."""


class EquivalentLinearWarning(UserWarning):
    """An equivalent-linear result whose estimated error exceeds :data:`WARN_ERROR`."""


def estimated_error(ratio: float, c1: float, c2: float) -> float:
    """Estimated relative error of the equivalent-linear weighted RMS.

    Parameters
    ----------
    ratio : float
        ``sigma_v / v0`` of the damper (the first knee for a table).
    c1, c2 : float
        Slopes below and above the knee (N s/m).

    Returns
    -------
    float
        Relative error (the linearisation reads low), from :data:`ERROR_TABLE`,
        constant beyond its last entry, scaled by ``((1 - c2/c1) / 0.9) **
        KNEE_EXPONENT`` for a digressive law (``c2 < c1``, measured from ``c2/c1`` = 0.03
        to 0.3). A progressive law (``c2 > c1``) has not been measured: its factor is the
        size of its knee, ``(c2/c1 - 1) / 0.9``, at most 1.5.

    Examples
    --------
    >>> round(estimated_error(3.0, 5e5, 5e4), 3), round(estimated_error(3.0, 5e5, 1.5e5), 4)
    (0.053, 0.0117)
    >>> estimated_error(3.0, 5e5, 5e5)  # a linear law
    0.0
    """
    x, y = np.array(ERROR_TABLE).T
    r = c2 / c1
    if r <= 1.0:
        knee = ((1.0 - r) / 0.9) ** KNEE_EXPONENT
    else:
        knee = min((r - 1.0) / 0.9, 1.5)
    return float(np.interp(ratio, x, y)) * knee


@dataclass(frozen=True)
class DamperLinearisation:
    """The equivalent linear dashpot of one damper.

    Attributes
    ----------
    name : str
        Element name (``ayd_front_outer``, ...).
    c_eq : float
        Equivalent damping (N s/m).
    sigma_v : float
        RMS dashpot velocity (m/s) in the equivalent linear vehicle.
    ratio : float
        ``sigma_v / v0`` (first knee).
    estimated_error : float
        :func:`estimated_error` of this damper.
    """

    name: str
    c_eq: float
    sigma_v: float
    ratio: float
    estimated_error: float

    def to_dict(self) -> dict:
        return {"c_eq": self.c_eq, "sigma_v": self.sigma_v, "sigma_v_over_v0": self.ratio,
                "estimated_error": self.estimated_error}


@dataclass(frozen=True, eq=False)
class Linearisation:
    """Result of :func:`linearise`.

    Attributes
    ----------
    description : VehicleDescription
        The linear vehicle: every nonlinear damper replaced by its Maxwell ``(k_s, c_eq)``.
    dampers : dict
        :class:`DamperLinearisation` per element name.
    iterations : int
        Fixed-point evaluations (each one factorisation of the vehicle).
    tolerance : float
    variances : tuple of ndarray
        Weighted and unweighted acceleration variances at the points at the fixed point.
    seconds : float
        Wall time.
    """

    description: VehicleDescription
    dampers: dict
    iterations: int
    tolerance: float
    variances: tuple = field(repr=False)
    seconds: float = 0.0

    @property
    def estimated_error(self) -> float:
        """Largest :attr:`DamperLinearisation.estimated_error` over the dampers."""
        return max((d.estimated_error for d in self.dampers.values()), default=0.0)

    def to_dict(self) -> dict:
        return {"model": "equivalent-linear (Gaussian statistical linearisation)",
                "dampers": {n: d.to_dict() for n, d in self.dampers.items()},
                "iterations": self.iterations, "tolerance": self.tolerance,
                "estimated_error": self.estimated_error}


def _gaussian(law: NonlinearDamper, sigma: float) -> float:
    """:meth:`NonlinearDamper.gaussian_damping` for one scalar ``sigma`` (the same sum,
    in plain floats: it runs once per damper and iteration)."""
    s = law.slopes
    out = s[0]
    for k, vk in enumerate(law.knots, 1):
        d = s[k] - s[k - 1]
        if d != 0.0:
            out += d * (math.erfc(vk / (sigma * math.sqrt(2.0))) if sigma > 0 else 0.0)
    return out


def has_nonlinear(vehicle) -> bool:
    """Whether a Vehicle or VehicleDescription has an element with a nonlinear law (the
    test that routes a comfort evaluation to :func:`equivalent_linear_nmv`)."""
    if isinstance(vehicle, Vehicle):
        return isinstance(vehicle.damper, NonlinearDamper)
    if isinstance(vehicle, VehicleDescription):
        return any(isinstance(e.law, NonlinearDamper) for e in vehicle.elements)
    return False


def _description(vehicle) -> VehicleDescription:
    if isinstance(vehicle, Vehicle):
        return vehicle.description
    if isinstance(vehicle, VehicleDescription):
        return vehicle
    raise ValueError(f"vehicle={vehicle!r} is not allowed: expected an ayd_ss.Vehicle or a "
                     "VehicleDescription")


class _VelocityPlant:
    """The vehicle's Plant with extra rows, each damper's dashpot velocity ``F / c``.

    Assembled once with the dampers' small-amplitude laws; a new set of dashpots ``c``
    changes only each damper state's own rate ``-k_s / c`` (its diagonal entry of ``A``:
    the assembly's state scaling depends on ``k_s`` alone) and the velocity rows.
    """

    def __init__(self, desc: VehicleDescription, names: list[str], laws: list) -> None:
        c0 = [law.small_amplitude_damping for law in laws]
        lin = with_laws(desc, {n: law.equivalent(c) for n, law, c in zip(names, laws, c0)})
        m = assemble(lin)
        self.base = Plant.from_matrices(m, lin)
        self.chans = damper_channels(lin, m.states, m.A, dict(zip(names, c0)))
        self.k_s = np.array([law.k_s for law in laws])
        self.c0 = np.array(c0)

    def plant(self, c: np.ndarray) -> Plant:
        b = self.base
        A = b.A
        if np.any(c != self.c0):
            A = np.array(b.A)
            for ch, k, ci in zip(self.chans, self.k_s, c):
                A[ch.index, ch.index] = -(k / ci)
        rows = np.zeros((len(self.chans), A.shape[0]))
        for r, (ch, ci) in enumerate(zip(self.chans, c)):
            rows[r, ch.index] = ch.force_scale / ci
        return Plant(A, b.B, np.vstack([b.Ca, rows]),
                     np.vstack([b.Da, np.zeros((len(self.chans), b.Da.shape[1]))]),
                     b.points + tuple(f"v_{ch.name}" for ch in self.chans), b.wheelsets,
                     b.distances, b.states)


def linearise(
    vehicle: Vehicle | VehicleDescription,
    speed_kmh: float,
    track="low",
    *,
    weighting: str = "en12299",
    tol: float = TOLERANCE,
    max_iterations: int = MAX_ITERATIONS,
) -> Linearisation:
    """Replace every nonlinear damper by its Gaussian equivalent linear Maxwell element.

    Parameters
    ----------
    vehicle : Vehicle or VehicleDescription
        A vehicle whose anti-yaw dampers (or any element) have nonlinear laws. Every
        element keeps its own law: a description may give each damper a different one.
    speed_kmh : float
        Running speed, km/h, in (0, 600].
    track : str, float or spectrum
        As :func:`ayd_ss.evaluate`.
    weighting : str
    tol : float
        Relative tolerance on each ``c_eq``.
    max_iterations : int

    Returns
    -------
    Linearisation
        The linear description, each damper's ``c_eq`` and ``sigma_v``.

    Raises
    ------
    ConvergenceError
        If the fixed point is not reached within ``max_iterations``.
    UnstableSystemError
        If an iterate is unstable.

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> lin = linearise(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.02)), 250.0)
    >>> sorted(lin.dampers)[:2]
    ['ayd_front_inner', 'ayd_front_outer']
    >>> 5e4 < lin.dampers["ayd_front_outer"].c_eq < 5e5
    True
    """
    return linearise_at(vehicle, OperatingPoint.from_kmh(speed_kmh, track, weighting),
                        tol=tol, max_iterations=max_iterations)


def linearise_at(
    vehicle: Vehicle | VehicleDescription,
    point: OperatingPoint,
    *,
    tol: float = TOLERANCE,
    max_iterations: int = MAX_ITERATIONS,
) -> Linearisation:
    """:func:`linearise` at a checked operating point of one speed (its track and
    weighting)."""
    t0 = time.perf_counter()
    tol = positive("tol", tol)
    weighting = point.weighting
    desc = _description(vehicle)
    laws = nonlinear_elements(desc)
    names = list(laws)
    if not names:
        vw, vu = ComfortModel(desc, weighting=weighting).variances_at(point)
        var = (vw[0], vu[0])
        return Linearisation(desc, {}, 1, tol, var, time.perf_counter() - t0)
    law_list = [laws[n] for n in names]
    npt = len(desc.points)

    vp = _VelocityPlant(desc, names, law_list)

    def evaluate(c: np.ndarray):
        vw, vu = ComfortModel(vp.plant(c), weighting=weighting).variances_at(point)
        vw, vu = vw[0], vu[0]
        sig = np.sqrt(vu[npt:])
        g = np.array([_gaussian(law, s) for law, s in zip(law_list, sig.tolist())])
        return g, sig, (vw[:npt], vu[:npt])

    c = np.array([law.small_amplitude_damping for law in law_list])
    acc = Anderson(ANDERSON_MEMORY)
    it = 0
    while True:
        it += 1
        g, sig, var = evaluate(c)
        err = float(np.max(np.abs(g - c) / c))
        if err <= tol:
            break
        if it >= max_iterations:
            raise ConvergenceError(
                f"equivalent linearisation did not converge in {max_iterations} iterations "
                f"(relative change of c_eq {err:.2e} > tol={tol:g}) at "
                f"{float(point.speeds_kmh[0]):g} km/h")
        xn = acc.step(np.log(c), np.log(g))
        c = np.exp(xn)
    lin = with_laws(desc, {n: law.equivalent(float(ci)) for n, law, ci in zip(names, law_list, c)})
    dampers = {}
    for n, law, ci, s in zip(names, law_list, c, sig):
        ratio = float(s / law.knots[0]) if law.knots else 0.0
        c1, c2 = law.slopes[0], law.slopes[-1]
        e = 0.0 if law.is_linear else estimated_error(ratio, c1, c2)
        dampers[n] = DamperLinearisation(n, float(ci), float(s), ratio, e)
    return Linearisation(lin, dampers, it, tol, var, time.perf_counter() - t0)


def accuracy_warning(lin: Linearisation) -> str | None:
    """The warning text of a linearisation whose estimated error exceeds
    :data:`WARN_ERROR` (naming ``sigma_v / v0`` of the worst damper), else None.

    Parameters
    ----------
    lin : Linearisation

    Returns
    -------
    str or None
    """
    worst = max(lin.dampers.values(), key=lambda d: d.estimated_error, default=None)
    if worst is None or not worst.estimated_error > WARN_ERROR:
        return None
    return (f"equivalent-linear result at sigma_v/v0 = {worst.ratio:.2g} ({worst.name}): "
            f"its weighted RMS may be about {100 * worst.estimated_error:.0f} % low; check "
            "it with the nonlinear simulation (ayd_ss.comfort.simulate.simulate_nonlinear)")


def equivalent_linear_nmv(
    vehicle: Vehicle | VehicleDescription,
    speed_kmh: float,
    track="low",
    *,
    weighting: str = "en12299",
    tol: float = TOLERANCE,
    warn: bool = True,
) -> NMVResult:
    """NMV_z of a vehicle with nonlinear dampers, by Gaussian equivalent linearisation.

    Parameters
    ----------
    vehicle : Vehicle or VehicleDescription
    speed_kmh : float
        km/h, in (0, 600].
    track : str, float or spectrum
    weighting : str
    tol : float
        See :func:`linearise`.
    warn : bool
        Issue :class:`EquivalentLinearWarning` when the estimated error exceeds
        :data:`WARN_ERROR` (the result's ``info`` says so either way).

    Returns
    -------
    NMVResult
        With ``method="equivalent-linear"`` and ``info["equivalent_linear"]``: each
        damper's ``c_eq``, ``sigma_v``, ``sigma_v / v0`` and estimated error, the
        iterations and the tolerance.

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> res = equivalent_linear_nmv(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.05)), 250.0)
    >>> res.method, "ayd_rear_outer" in res.info["equivalent_linear"]["dampers"]
    ('equivalent-linear', True)
    """
    return equivalent_linear_at(vehicle, OperatingPoint.from_kmh(speed_kmh, track, weighting),
                                tol=tol, warn=warn, stacklevel=3)


def equivalent_linear_at(
    vehicle: Vehicle | VehicleDescription,
    point: OperatingPoint,
    *,
    tol: float = TOLERANCE,
    warn: bool = True,
    stacklevel: int = 4,
) -> NMVResult:
    """:func:`equivalent_linear_nmv` at a checked operating point of one speed
    (``stacklevel`` of the warning: by default the caller of :func:`ayd_ss.evaluate`)."""
    lin = linearise_at(vehicle, point, tol=tol)
    vw, vu = lin.variances
    pts = PointMap()
    for p, w, u in zip(lin.description.points, vw.tolist(), vu.tolist()):
        r, ru = math.sqrt(w), math.sqrt(u)
        v = nmv_from_rms(r)
        pts[p.name] = PointComfort(r, ru, v, comfort_class(v))
    info = {"equivalent_linear": lin.to_dict()}
    msg = accuracy_warning(lin)
    if msg is not None:
        info["warning"] = msg
        if warn:
            warnings.warn(msg, EquivalentLinearWarning, stacklevel=stacklevel)
    return NMVResult(pts, float(point.speeds_kmh[0]), point.A, "equivalent-linear",
                     point.weighting, info)
