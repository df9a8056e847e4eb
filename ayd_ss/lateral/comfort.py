"""Lateral ride comfort: ORE B176 alignment, Wd-weighted carbody acceleration, mean comfort.

Track: the ORE B176 lateral-alignment spectrum has the vertical spectrum's form with its
own coefficient (ORE B176 / ERRI B176 report, "Bogies with steered or steering
wheelsets", Utrecht 1989; as used throughout the vehicle-dynamics literature)::

    S_a(Omega) = A_a Omc^2 / ((Omega^2 + Omr^2)(Omega^2 + Omc^2)),
    Omc = 0.8246 rad/m, Omr = 0.0206 rad/m,
    A_a = 6.125e-7 rad m ("low" quality: high irregularity level, paired with the vertical
          A_v = 1.080e-6), 2.119e-7 rad m ("high" quality, paired with A_v = 4.032e-7).

All four wheelsets see the same alignment, delayed by ``tau_j``. The variance of the
Wd-weighted lateral carbody acceleration ``a_y`` at a point follows docs/model.md
(#model-track, #model-delays)
(``var = (1/pi) int_0^inf G |H|^2 d omega``): the lateral plant goes through the vertical
model's variance methods (:data:`ayd_ss.comfort.methods.METHODS`), exactly with the delays
(``method="exact"``, the closed-form kernel, Gramian + ``expm`` where it is refused),
through the Padé delays of :mod:`ayd_ss.excitation.delays` (``"pade"``), or by frequency
integration (``"frequency"``).

Mean comfort, EN 12299 simplified method::

    NMV = 6 sqrt((a_XP95^Wd)^2 + (a_YP95^Wd)^2 + (a_ZP95^Wb)^2)

The longitudinal term ``a_XP95`` is left out: neither model has longitudinal carbody
motion. As for the vertical index of the paper, each 95th percentile is taken in the
Gaussian form ``a_P95 = Phi^-1(0.95) a_w`` (``a_w`` the weighted RMS), so
``NMV_yz = 6 Phi^-1(0.95) sqrt(a_yw^2 + a_zw^2)``; ``a_zw`` comes from the vertical model
(:func:`ayd_ss.nmv`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._units import speed_ms
from .._validation import UnstableSystemError, check_stable, one_of, positive
from ..comfort.operating_point import OperatingPoint
from ..comfort.plant import REFERENCE_POINTS, Plant, PointMap
from ..excitation.delays import PadeSettings
from ..excitation.track import TrackSpectrum
from ..weighting.wd import wd_matrices
from .model import POINTS, LateralVehicle
from .parameters import LateralParameters

__all__ = ["LATERAL_TRACK_QUALITY", "lateral_spectrum", "lateral_plant", "lateral_variances",
           "lateral_variances_at", "LateralComfort", "lateral_comfort", "Z95"]

LATERAL_TRACK_QUALITY = {"low": 6.125e-7, "high": 2.119e-7}
"""ORE B176 alignment coefficients ``A_a`` (rad m) by track quality."""
Z95 = 1.6448536269514722
"""``Phi^-1(0.95)``: the Gaussian 95th percentile in units of the RMS."""


def lateral_spectrum(track: str | float | TrackSpectrum = "low") -> TrackSpectrum:
    """The ORE B176 alignment spectrum: ``"low"``, ``"high"``, a coefficient ``A_a`` (rad m)
    or a ready :class:`~ayd_ss.TrackSpectrum`.

    Examples
    --------
    >>> lateral_spectrum("low").A
    6.125e-07
    """
    if isinstance(track, TrackSpectrum):
        return track
    if isinstance(track, str):
        one_of("track", track, LATERAL_TRACK_QUALITY)
        return TrackSpectrum(A=LATERAL_TRACK_QUALITY[track], name=f"alignment {track}")
    return TrackSpectrum(A=positive("track", track, "rad m"), name="alignment")


def lateral_plant(vehicle: LateralVehicle, speed: float) -> Plant:
    """The lateral model at ``speed`` as a :class:`~ayd_ss.comfort.plant.Plant`.

    Its inputs are the alignments ``y_j`` of the wheelsets (in the plant's ``z_j`` slots; the
    model has no rate input, so the ``z_dot_j`` columns are zero) and its outputs the
    lateral carbody accelerations at the vehicle's output points
    (:attr:`LateralVehicle.point_names`, default C, B1, B2). Any number of wheelsets.

    Parameters
    ----------
    vehicle : LateralVehicle
    speed : float
        m/s (the creep forces depend on it).

    Returns
    -------
    Plant
    """
    A, B, C, D = vehicle.matrices(speed)
    names = vehicle.point_names
    npt, nw = len(names), B.shape[1]
    if np.any(D[:npt]):
        raise AssertionError("carbody acceleration has a direct feed-through")  # by design
    Bz = np.zeros((A.shape[0], 2 * nw))
    Bz[:, :nw] = B
    return Plant.of(A, Bz, C[:npt], np.zeros((npt, 2 * nw)), names,
                    (f"w{j + 1}" for j in range(nw)), vehicle.params.wheelset_positions,
                    vehicle.state_names)


def lateral_variances(vehicle: LateralVehicle, speed: float,
                      track: str | float | TrackSpectrum = "low", *, method: str = "exact",
                      pade: PadeSettings | None = None) -> dict[str, tuple[float, float]]:
    """Variances of the lateral carbody acceleration at the vehicle's output points.

    The lateral plant (:func:`lateral_plant`) with the ``Wd`` weighting goes through the
    variance methods of the vertical model (:data:`ayd_ss.comfort.methods.METHODS`): the
    exact delays by the closed-form kernel (Gramian + ``expm`` where it is refused), Padé
    delays, or frequency integration.

    Parameters
    ----------
    vehicle : LateralVehicle
    speed : float
        m/s, in (0, 600 km/h].
    track : str, float or TrackSpectrum
        Alignment spectrum (:func:`lateral_spectrum`).
    method : {"exact", "pade", "frequency"}
    pade : PadeSettings, optional
        For ``method="pade"``.

    Returns
    -------
    PointMap
        ``{point: (var_weighted, var_unweighted)}`` in (m/s^2)^2, weighting Wd, keyed by
        the vehicle's point names (:attr:`LateralVehicle.point_names`; by default ``C``,
        ``B1``, ``B2``, which ``"center"``, ``"front"``, ``"rear"`` also find).

    Raises
    ------
    UnstableSystemError
        Above the critical speed (the variance is infinite).
    """
    # the one conversion: the speed by the check of the public edge, the alignment spectrum
    point = OperatingPoint(np.array([speed_ms(speed, "speed")]), lateral_spectrum(track), "wd")
    return lateral_variances_at(vehicle, point, method=method, pade=pade)


def lateral_variances_at(vehicle: LateralVehicle, point: OperatingPoint, *,
                         method: str = "exact", pade: PadeSettings | None = None) -> PointMap:
    """:func:`lateral_variances` at a checked operating point of one speed (m/s) and
    alignment spectrum (its weighting is ``Wd``)."""
    from ..comfort.methods import METHODS
    from ..comfort.prepared import prepare
    from ..options import get_options

    method = one_of("method", method, METHODS)
    speed = float(point.speeds[0])
    plant = lateral_plant(vehicle, speed)
    check_stable(plant.A, f"the lateral model at {speed * 3.6:g} km/h")
    prepared = prepare(plant, ("wd", wd_matrices()), get_options())
    vw, vu = METHODS[method].function(prepared, point, pade=pade)
    if not np.all(np.isfinite(vw) & (vw > 0) & np.isfinite(vu) & (vu > 0)):
        raise UnstableSystemError(f"method {method!r} gave non-physical lateral variances "
                                  f"{vw.tolist()}, {vu.tolist()} at {speed * 3.6:g} km/h")
    return PointMap({name: (float(vw[0, p]), float(vu[0, p]))
                     for p, name in enumerate(plant.points)})


@dataclass(frozen=True)
class LateralComfort:
    """Result of :func:`lateral_comfort` at one point."""

    point: str
    speed_kmh: float
    a_yw: float
    """Wd-weighted RMS lateral carbody acceleration, m/s^2."""
    a_y: float
    """Unweighted RMS lateral acceleration, m/s^2."""
    a_zw: float
    """Wb-weighted RMS vertical acceleration (vertical model), m/s^2."""
    nmv_y: float
    """``6 Z95 a_yw``: the lateral part alone."""
    nmv_z: float
    """``6 Z95 a_zw``: the paper's NMV_z."""
    nmv: float
    """``6 sqrt((Z95 a_yw)^2 + (Z95 a_zw)^2)`` (EN 12299 simplified, longitudinal term
    left out)."""

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def lateral_comfort(
    speed_kmh: float,
    *,
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    anti_yaw: bool = True,
    point: str = "C",
    track: str | float | TrackSpectrum = "low",
    vertical_track: str | float = "low",
    params: LateralParameters | None = None,
    method: str = "exact",
) -> LateralComfort:
    """Lateral and combined mean comfort at one carbody point.

    Parameters
    ----------
    speed_kmh : float
        Running speed, km/h, in (0, 600]; must be below the critical speed.
    k, c, alpha_deg, anti_yaw
        Maxwell anti-yaw dampers (as in :func:`ayd_ss.nmv`).
    point : {"C", "B1", "B2"}
        Or its alias ``"center"``, ``"front"``, ``"rear"`` (the result names the point).
    track : str, float or TrackSpectrum
        Lateral alignment spectrum (:func:`lateral_spectrum`).
    vertical_track : str or float
        Vertical spectrum for ``a_zw`` (:func:`ayd_ss.nmv`).
    params : LateralParameters, optional
    method : {"exact", "pade", "frequency"}
        Lateral variance route.

    Returns
    -------
    LateralComfort

    Examples
    --------
    >>> from ayd_ss.lateral.comfort import lateral_comfort
    >>> r = lateral_comfort(200.0)
    >>> r.nmv > r.nmv_z > 0 and r.a_yw > 0
    True
    """
    from ..comfort.model import evaluate_at
    from ..model.vehicle import Vehicle

    point = one_of("point", REFERENCE_POINTS.get(point, point) if isinstance(point, str)
                   else point, POINTS)
    # the one conversion of the speed; the lateral point shares its checked speeds
    vertical = OperatingPoint.from_kmh(speed_kmh, vertical_track)
    lateral = OperatingPoint(vertical.speeds, lateral_spectrum(track), "wd")
    veh = LateralVehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw, params=params)
    vw, vu = lateral_variances_at(veh, lateral, method=method)[point]
    res = evaluate_at(Vehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw), vertical)
    azw = float(res.rms[point])
    ayw = math.sqrt(vw)
    return LateralComfort(point, float(speed_kmh), ayw, math.sqrt(vu), azw, 6 * Z95 * ayw,
                          6 * Z95 * azw, 6 * Z95 * math.hypot(ayw, azw))
