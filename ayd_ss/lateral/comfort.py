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
(``var = (1/pi) int_0^inf G |H|^2 d omega``), computed exactly with the delays (Gramian
route, ``method="exact"``), through the Padé delays of :mod:`ayd_ss.excitation.delays`
(``"pade"``), or by frequency integration (``"frequency"``).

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
from scipy.linalg import solve_continuous_lyapunov

from .._validation import check_stable, one_of, positive
from ..comfort.plant import REFERENCE_POINTS, PointMap
from ..comfort.robust import WeightedChain
from ..excitation.delays import PadeSettings
from ..excitation.track import TrackSpectrum
from ..weighting.wd import wd_matrices, wd_response
from .model import POINTS, LateralVehicle
from .parameters import LateralParameters

__all__ = ["LATERAL_TRACK_QUALITY", "lateral_spectrum", "lateral_variances",
           "LateralComfort", "lateral_comfort", "Z95"]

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


def _chain(veh: LateralVehicle, speed: float, spec: TrackSpectrum) -> WeightedChain:
    """The robust chain (one shaping-filter copy per wheelset, any number of wheelsets)
    driven by the alignment ``eta`` only (the rate is not an input of the lateral model),
    Wd per point."""
    Av, Bv, Cv, Dv = veh.matrices(speed)
    if np.any(Dv[:len(POINTS)]):
        raise AssertionError("carbody acceleration has a direct feed-through")  # by design
    Af, Bf, Cf, _ = spec.shaping_matrices(speed)
    Aw, Bw, Cw, _ = wd_matrices()
    return WeightedChain(Av, Bv, Cv, Dv, (Af, Bf, np.atleast_2d(Cf)[0:1]), (Aw, Bw, Cw),
                         veh.params.delays(speed))


def lateral_variances(vehicle: LateralVehicle, speed: float,
                      track: str | float | TrackSpectrum = "low", *, method: str = "exact",
                      pade: PadeSettings | None = None) -> dict[str, tuple[float, float]]:
    """Variances of the lateral carbody acceleration at C, B1, B2.

    Parameters
    ----------
    vehicle : LateralVehicle
    speed : float
        m/s, > 0.
    track : str, float or TrackSpectrum
        Alignment spectrum (:func:`lateral_spectrum`).
    method : {"exact", "pade", "frequency"}
    pade : PadeSettings, optional
        For ``method="pade"``.

    Returns
    -------
    PointMap
        ``{point: (var_weighted, var_unweighted)}`` in (m/s^2)^2, weighting Wd, keyed
        ``C``, ``B1``, ``B2`` (``"center"``, ``"front"``, ``"rear"`` also find them).

    Raises
    ------
    UnstableSystemError
        Above the critical speed (the variance is infinite).
    """
    speed = positive("speed", speed, "m/s")
    method = one_of("method", method, ("exact", "pade", "frequency"))
    spec = lateral_spectrum(track)
    check_stable(vehicle.matrices(speed)[0], f"the lateral model at {speed * 3.6:g} km/h")
    taus = vehicle.params.delays(speed)
    if method == "exact":
        ch = _chain(vehicle, speed, spec)
        out = {name: (ch.weighted(p), ch.unweighted(p)) for p, name in enumerate(POINTS)}
    elif method == "pade":
        out = _pade_variances(vehicle, speed, spec, pade or PadeSettings())
    else:
        out = _frequency_variances(vehicle, speed, spec, taus)
    return PointMap(out)


def _pade_variances(vehicle, speed, spec, pade):
    sys = vehicle._track_system(speed, pade)
    At, Bt, Ct = (np.asarray(m) for m in (sys.A, sys.B, sys.C))
    Af, Bf, Cf, _ = spec.shaping_matrices(speed)
    Aw, Bw, Cw, _ = wd_matrices()
    nt, nf, nw = At.shape[0], Af.shape[0], Aw.shape[0]
    out = {}
    for p, name in enumerate(POINTS):
        n = nt + nf + nw
        A = np.zeros((n, n))
        A[:nt, :nt] = At
        A[:nt, nt:nt + nf] = Bt @ Cf  # eta, eta_dot from the filter
        A[nt:nt + nf, nt:nt + nf] = Af
        A[nt + nf:, :nt] = Bw @ Ct[p:p + 1]
        A[nt + nf:, nt + nf:] = Aw
        B = np.zeros(n)
        B[nt:nt + nf] = Bf[:, 0]
        cw = np.zeros(n)
        cw[nt + nf:] = Cw[0]
        cu = np.zeros(n)
        cu[:nt] = Ct[p]
        res = []
        for c in (cw, cu):
            P = solve_continuous_lyapunov(A, -np.outer(B, B))
            res.append(float(c @ (0.5 * (P + P.T)) @ c))
        out[name] = tuple(res)
    return out


def _frequency_variances(vehicle, speed, spec, taus, n: int = 8000):
    A, B, C, _ = vehicle.matrices(speed)
    lam = np.linalg.eigvals(A)
    wmax = max(2 * math.pi * 200.0, 20 * float(np.max(np.abs(lam.imag))))
    w = np.concatenate([np.linspace(1e-4, 2 * math.pi * 30, n), np.linspace(
        2 * math.pi * 30, wmax, n // 4)[1:]])
    G = spec.temporal_psd(w, speed)
    wd2 = np.abs(wd_response(w / (2 * math.pi))) ** 2
    phase = np.exp(-1j * np.outer(w, taus))  # (nw, 4)
    I = np.eye(A.shape[0])
    H = np.empty((w.size, len(POINTS)), complex)
    for i, wi in enumerate(w):
        X = np.linalg.solve(1j * wi * I - A, B)  # (nx, 4)
        H[i] = (C[:len(POINTS)] @ X) @ phase[i]
    out = {}
    for p, name in enumerate(POINTS):
        h2 = np.abs(H[:, p]) ** 2 * G
        out[name] = (float(np.trapezoid(h2 * wd2, w) / math.pi),
                     float(np.trapezoid(h2, w) / math.pi))
    return out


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
        Running speed, km/h; must be below the critical speed.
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
    from ..comfort.model import nmv

    point = one_of("point", REFERENCE_POINTS.get(point, point) if isinstance(point, str)
                   else point, POINTS)
    v = positive("speed_kmh", speed_kmh, "km/h") / 3.6
    veh = LateralVehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw, params=params)
    vw, vu = lateral_variances(veh, v, track, method=method)[point]
    res = nmv(speed_kmh, k=k, c=c, alpha_deg=alpha_deg, anti_yaw=anti_yaw,
              track=vertical_track)
    azw = float(res.rms[point])
    ayw = math.sqrt(vw)
    return LateralComfort(point, float(speed_kmh), ayw, math.sqrt(vu), azw, 6 * Z95 * ayw,
                          6 * Z95 * azw, 6 * Z95 * math.hypot(ayw, azw))
