"""Carbody acceleration variance and the comfort index NMV_z, by the registered methods.

The methods live one per module in :mod:`ayd_ss.comfort.methods` and are listed in
:data:`METHODS` (name -> description and function):

``method="exact"`` (default)
    Exact wheelset delays through the pole-residue closed form of the delayed
    cross-correlations, batched over speeds, falling back to the observability-Gramian
    formula with ``expm`` (docs/model.md#model-variance) where the closed form would be inaccurate.
``method="pade"``
    The H2 norm, by one Lyapunov equation, of the Padé state-space chain.
``method="frequency"``
    The paper's route, ``(1/pi) int_0^inf G(omega) |H(j omega)|^2 d omega`` with exact
    ``e^{-j omega tau}``, on refined Gauss-Legendre panels.

All give the weighted RMS ``a_w`` (EN 12299 ``Wab``), ``NMV_z = 6 Phi^-1(0.95) a_w``
(:func:`nmv_from_rms`) and the unweighted RMS at every output point of the vehicle's
description. :class:`ComfortModel` is the facade: it holds the :class:`~ayd_ss.comfort.plant.Plant`
and the factorisations that the methods share.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from .._validation import (
    UnstableSystemError,
    all_positive_finite,
    one_of,
    positive,
)
from ..excitation.delays import PadeSettings
from ..model.elements import VehicleDescription
from ..model.vehicle import Vehicle
from ..options import Policy, get_options
from ..weighting.filters import WEIGHTINGS
from .formulas import Z95 as Z95
from .formulas import nmv_from_rms as nmv_from_rms
from .methods import METHODS
from .methods.frequency import temporal_psd
from .methods.frequency import track_response as _track_response
from .operating_point import OperatingPoint, user_point
from .operating_point import _preset_spectrum as _preset_spectrum
from .operating_point import as_spectrum as as_spectrum
from .plant import REFERENCE_POINTS, Plant, as_plant
from .prepared import prepare, refuse_nonlinear, weighting_modal
from .results import COMFORT_SCALE as COMFORT_SCALE
from .results import NMVResult, PointComfort, _result
from .results import comfort_class as comfort_class
from .results import linearisation_lines as linearisation_lines

__all__ = [
    "Z95",
    "POINTS",
    "METHODS",
    "COMFORT_SCALE",
    "comfort_class",
    "nmv_from_rms",
    "as_spectrum",
    "OperatingPoint",
    "PointComfort",
    "NMVResult",
    "ComfortModel",
    "nmv",
    "evaluate",
    "evaluate_at",
]


POINTS = REFERENCE_POINTS
"""User-facing names of the reference points and the description's point names."""

def _has_shaping(spectrum) -> bool:
    return hasattr(spectrum, "shaping_matrices") or hasattr(spectrum, "rate_shaping_matrices")


_wab_modal = weighting_modal  # the earlier private name, used across the package


class ComfortModel:
    """The speed-independent part of the comfort chain of one vehicle, factorised once.

    Holding one of these and calling :meth:`variances` or :meth:`variances_batch` for many
    speeds and tracks is how sweeps stay fast: the plant is eigendecomposed once, the
    weighting filter's modal form is shared by all models, and the delay-free paths
    track -> vehicle -> ``Wab`` are reduced once to their values at the mirrored poles;
    per speed only the track filter's two poles and the delays change.

    Parameters
    ----------
    vehicle : Vehicle, VehicleDescription or Plant
        Any number of wheelsets and output points, linear laws only: a nonlinear damper
        (:class:`~ayd_ss.dampers.BlowOffDamper`, ...) is refused, since its linear model
        depends on the speed and the track (:func:`evaluate` linearises it;
        ``ComfortModel(linearise(vehicle, speed_kmh, track).description)`` is the model at
        one speed and track, :func:`ayd_ss.comfort.equivalent_linear.linearise`).
    weighting : str
        A parameter set of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (EN 12299 by
        default).
    cond_limit : float, optional
        Largest accepted condition number (1-norm) of the vehicle's eigenvector matrix
        for the closed-form path; above it, every speed uses the Gramian + ``expm`` path.
        By default ``policy.cond_limit``.
    policy : Policy, optional
        The numerical thresholds (:mod:`ayd_ss.options`); by default the one in force
        (:func:`ayd_ss.options.get_options`) when the model is built.

    Attributes
    ----------
    plant : Plant
    policy : Policy
    prepared : PreparedPlant
        The frozen plant, weighting and modal form the methods are given.
    point_names : list of str
    wab : tuple of ndarray
        ``(A, B, C, D)`` of the weighting filter.

    Raises
    ------
    UnstableSystemError
        If the vehicle is not asymptotically stable (no variance exists).
    ValueError
        For a vehicle with a nonlinear law.
    """

    def __init__(self, vehicle: Vehicle | VehicleDescription | Plant, *,
                 weighting: str = "en12299", cond_limit: float | None = None,
                 policy: Policy | None = None) -> None:
        refuse_nonlinear(vehicle, "ComfortModel")
        self.plant = plant = as_plant(vehicle)
        self.vehicle = vehicle if isinstance(vehicle, Vehicle) else None
        policy = get_options() if policy is None else policy
        if cond_limit is not None:
            policy = dataclasses.replace(policy, cond_limit=positive("cond_limit", cond_limit))
        self.policy = policy
        self.cond_limit = policy.cond_limit
        self.weighting = one_of("weighting", weighting, WEIGHTINGS)
        self.point_names = list(plant.points)
        self.prepared = prepare(plant, self.weighting, policy)
        self.wab = self.prepared.wab

    @property
    def modal(self):
        """The prepared plant's modal form (:attr:`PreparedPlant.modal
        <ayd_ss.comfort.prepared.PreparedPlant.modal>`)."""
        return self.prepared.modal

    _modal = modal  # the earlier name

    # the plant's parts, by their earlier names
    A = property(lambda self: self.plant.A)
    B = property(lambda self: self.plant.B)
    Ca = property(lambda self: self.plant.Ca)
    Da = property(lambda self: self.plant.Da)
    nw = property(lambda self: self.plant.nw)

    @property
    def closed_form(self) -> bool:
        """Whether the exact method's closed form is available (else Gramian + expm)."""
        return self.prepared.closed_form

    def track_response(self, omega: np.ndarray, taus: np.ndarray):
        """Acceleration per unit track irregularity, with exact delays.

        See :func:`ayd_ss.comfort.methods.frequency.track_response`.

        Returns
        -------
        H : ndarray (len(omega), npoints)
        Hw : ndarray (len(omega),)
        """
        return _track_response(self.prepared, omega, taus)

    def _point(self, speed, track, name: str, *, kmh: bool = False, one: bool = True):
        """The one conversion of a method's speed and track, or the point given instead
        (of the model's weighting)."""
        given = isinstance(speed, OperatingPoint)
        point = user_point(speed, track, None if given else self.weighting, "ComfortModel",
                           kmh=kmh, one=one, name=name)
        if point.weighting != self.weighting:
            raise ValueError(f"{name}={point!r} is not allowed: expected an OperatingPoint "
                             f"of weighting {self.weighting!r} (the model's)")
        return point

    def psd(self, f_hz: np.ndarray, speed: float | OperatingPoint, track=None, *,
            weighted: bool = False) -> np.ndarray:
        """One-sided PSD of the carbody vertical acceleration, (m/s^2)^2/Hz.

        ``G_a(f) = 2 G(2 pi f) |H(j 2 pi f)|^2`` so that ``int_0^inf G_a(f) df`` is the
        variance (docs/model.md#model-track convention).

        Parameters
        ----------
        f_hz : array_like
            Frequencies, Hz, >= 0.
        speed : float or OperatingPoint
            m/s, in (0, 600 km/h]; or an :class:`OperatingPoint` of one speed (its track).
        track : str, float or spectrum, optional
            ``"low"`` when None.
        weighted : bool
            Apply the comfort weighting ``Wab``.

        Returns
        -------
        ndarray (len(f_hz), npoints)
            Columns in the order of :attr:`point_names`.
        """
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        if not np.all(np.isfinite(f)) or np.any(f < 0):
            raise ValueError("f_hz is not allowed: expected finite frequencies >= 0 Hz")
        return self.psd_at(f, self._point(speed, track, "speed"), weighted=weighted)

    def psd_at(self, f_hz: np.ndarray, point: OperatingPoint, *,
               weighted: bool = False) -> np.ndarray:
        """:meth:`psd` at the one speed of ``point`` and frequencies ``f_hz`` (a 1-D
        float array, Hz >= 0), both checked by the caller."""
        speed = float(point.speeds[0])
        spec = point.spectrum
        omega = 2 * np.pi * f_hz
        H, Hw = self.track_response(omega, self.plant.delays(speed))
        with np.errstate(invalid="ignore", divide="ignore"):  # f = 0 of a rate spectrum
            G = 2.0 * temporal_psd(spec, omega, speed)[:, None] * np.abs(H) ** 2
        G[(omega == 0)[:, None] & ~np.isfinite(G)] = 0.0  # S ~ 1/Omega^2 times |H|^2 ~ 0
        if weighted:
            G = G * (np.abs(Hw) ** 2)[:, None]
        return G

    def variances_batch(
        self, speeds_m_s, track=None, *, method: str = "exact",
        pade: PadeSettings | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Variances for many speeds at once (for ``"exact"``, the vectorised fast path).

        Parameters
        ----------
        speeds_m_s : array_like or OperatingPoint
            Speeds (m/s), each finite and in (0, 600 km/h]; or an :class:`OperatingPoint`
            (with its track; its weighting must be the model's).
        track : str, float or spectrum, optional
            ``"low"`` when None.
        method : str
            A name of :data:`METHODS`.
        pade : PadeSettings, optional

        Returns
        -------
        (ndarray, ndarray)
            Weighted and unweighted variances (m^2/s^4), each of shape
            ``(len(speeds_m_s), npoints)``, equal to :meth:`variances` speed by speed.

        Examples
        --------
        >>> from ayd_ss import Vehicle
        >>> from ayd_ss.comfort.model import ComfortModel
        >>> vw, vu = ComfortModel(Vehicle()).variances_batch([50.0, 60.0, 70.0])
        >>> vw.shape, vu.shape
        ((3, 3), (3, 3))
        """
        return self.variances_at(self._point(speeds_m_s, track, "speeds_m_s", one=False),
                                 method, pade)

    def variances_at(self, point: OperatingPoint, method: str = "exact",
                     pade: PadeSettings | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The registered method at a checked operating point (no speed or track checks);
        refuses non-physical variances.

        Returns
        -------
        (ndarray, ndarray)
            Weighted and unweighted variances, each ``(len(point), npoints)``.
        """
        entry = METHODS.get(method) if type(method) is str else None
        entry = entry or METHODS[one_of("method", method, METHODS)]  # (refuses the others)
        # a bare PSD (e.g. a table) has no shaping filter: only frequency integration applies
        if method != "frequency" and not _has_shaping(point.spectrum):
            raise ValueError(
                f"track={point.spectrum!r} is not allowed with method={method!r}: a spectrum "
                "without shaping_matrices(speed) or rate_shaping_matrices(speed) (a PSD "
                "table) works only with method='frequency'; fit it first "
                "(ayd_ss.fit_track_psd)")
        vw, vu = entry.function(self.prepared, point, pade=pade)
        if not _physical(vw, vu):
            raise UnstableSystemError(
                f"method {method!r} gave non-physical variances {vw.tolist()}, {vu.tolist()}")
        return vw, vu

    def variances(self, speed: float | OperatingPoint, track=None, *, method: str = "exact",
                  pade: PadeSettings | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Weighted and unweighted acceleration variances at the output points.

        Parameters
        ----------
        speed : float or OperatingPoint
            m/s, in (0, 600 km/h]; or an :class:`OperatingPoint` of one speed (its track,
            the model's weighting).
        track : str, float or spectrum, optional
            ``"low"`` (when None), ``"high"``, a value of ``A`` (rad m) or any spectrum
            (:func:`as_spectrum`).
        method : str
            A name of :data:`METHODS`: ``"exact"`` (default), ``"pade"``, ``"frequency"``.
        pade : PadeSettings, optional
            Only for ``method="pade"``.

        Returns
        -------
        (ndarray, ndarray)
            Variances (m^2/s^4) of the weighted and unweighted accelerations, in the
            order of :attr:`point_names`.
        """
        vw, vu = self.variances_at(self._point(speed, track, "speed"), method, pade)
        return vw[0], vu[0]

    def nmv(self, speed_kmh: float | OperatingPoint, track=None, *, method: str = "exact",
            pade: PadeSettings | None = None) -> NMVResult:
        """NMV_z and RMS values at every output point at ``speed_kmh`` (km/h).

        ``speed_kmh`` may be an :class:`OperatingPoint` of one speed (with its track; its
        weighting must be the model's); ``track`` is ``"low"`` when None.
        """
        return self.result_at(self._point(speed_kmh, track, "speed_kmh", kmh=True), method,
                              pade)

    def result_at(self, point: OperatingPoint, method: str = "exact",
                  pade: PadeSettings | None = None) -> NMVResult:
        """:meth:`nmv` at a checked operating point of one speed."""
        vw, vu = self.variances_at(point, method, pade)
        return _result(self.plant.points, vw[0], vu[0], point, method)


def _physical(vw: np.ndarray, vu: np.ndarray) -> bool:
    """Every variance finite and > 0 (NaN fails)."""
    return all_positive_finite(vw, vu)


def __getattr__(name: str):
    # the former module constant: now a field of ayd_ss.options.Policy
    if name == "STIFF_RATE":
        warnings.warn("ayd_ss.comfort.model.STIFF_RATE is deprecated and no longer used: "
                      "the exact method's error estimate decides (ayd_ss.options."
                      "get_options().accuracy_limit)", DeprecationWarning, stacklevel=2)
        return 2e9
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def evaluate(
    vehicle: Vehicle | VehicleDescription | Plant,
    speed_kmh: float | OperatingPoint,
    *,
    track=None,
    method: str = "exact",
    weighting: str | None = None,
    pade: PadeSettings | None = None,
) -> NMVResult:
    """NMV_z of a fully specified vehicle (any damper model, any wheelsets and points).

    A vehicle with nonlinear dampers (:class:`~ayd_ss.dampers.BlowOffDamper`,
    :class:`~ayd_ss.dampers.TableDamper`) is evaluated by Gaussian equivalent
    linearisation (:func:`ayd_ss.comfort.equivalent_linear.equivalent_linear_nmv`): the
    result has ``method="equivalent-linear"`` and each damper's ``c_eq`` and ``sigma_v``
    in ``info["equivalent_linear"]``.

    Parameters
    ----------
    vehicle : Vehicle, VehicleDescription or Plant
        For example ``Vehicle(damper=Zener(...), alpha_deg=10)`` or
        ``Vehicle(damper=BlowOffDamper(k_s=1e7, c1=5e5, c2=5e4, v0=0.01))``.
    speed_kmh : float or OperatingPoint
        Running speed, km/h, in (0, 600]; or an :class:`OperatingPoint` of one speed
        (then its track and weighting are used, and neither is given here).
    track : str, float or spectrum, optional
        ``"low"`` (when None), ``"high"``, a value of the ORE B176 coefficient ``A``, or
        any object of the track protocol.
    method : str
        A name of :data:`METHODS`; with nonlinear dampers only ``"exact"`` (the
        linearisation iterates on exact variances).
    weighting : str, optional
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (``"en12299"`` when None).
    pade : PadeSettings, optional

    Returns
    -------
    NMVResult

    Raises
    ------
    ValueError
        For a nonlinear damper with a method other than ``"exact"`` or with ``pade``.
    ConvergenceError
        If the equivalent linearisation does not converge.

    Warns
    -----
    EquivalentLinearWarning
        For an equivalent-linear result whose estimated error exceeds 2 %
        (:data:`ayd_ss.comfort.equivalent_linear.WARN_ERROR`).

    Examples
    --------
    >>> from ayd_ss import Vehicle, evaluate
    >>> res = evaluate(Vehicle(damper=None), 200.0)
    >>> res.center > 0 and res["center"].comfort in ("very comfortable", "comfortable")
    True
    >>> list(res.points)
    ['C', 'B1', 'B2']
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> res = evaluate(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.01)), 250.0)
    >>> res.method, 5e4 < res.info["equivalent_linear"]["dampers"]["ayd_rear_outer"]["c_eq"] < 5e5
    ('equivalent-linear', True)
    """
    return evaluate_at(vehicle, user_point(speed_kmh, track, weighting, "evaluate"),
                       method=method, pade=pade)


def evaluate_at(
    vehicle: Vehicle | VehicleDescription | Plant,
    point: OperatingPoint,
    *,
    method: str = "exact",
    pade: PadeSettings | None = None,
) -> NMVResult:
    """:func:`evaluate` at a checked operating point of one speed (no input checks of the
    point; the vehicle and method are checked as there)."""
    if not isinstance(vehicle, Plant):
        from . import equivalent_linear  # (it builds on this module)

        if equivalent_linear.has_nonlinear(vehicle):
            if method != "exact" or pade is not None:
                what = f"method={method!r}" if method != "exact" else f"pade={pade!r}"
                label = getattr(getattr(vehicle, "damper", None), "kind", "nonlinear")
                raise ValueError(
                    f"{what} is not allowed with a nonlinear damper ({label}): its Gaussian "
                    "equivalent linearisation iterates on exact variances; expected "
                    "method='exact'")
            return equivalent_linear.equivalent_linear_at(vehicle, point)
    return ComfortModel(vehicle, weighting=point.weighting).result_at(point, method, pade)


def nmv(
    speed_kmh: float | OperatingPoint,
    *,
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    anti_yaw: bool = True,
    track=None,
    method: str = "exact",
    weighting: str | None = None,
    pade: PadeSettings | None = None,
) -> NMVResult:
    """Comfort index NMV_z of the paper's vehicle with Maxwell anti-yaw dampers.

    Any other law, nonlinear ones included, goes through :func:`evaluate`:
    ``evaluate(Vehicle(damper=BlowOffDamper(...), alpha_deg=...), speed_kmh)`` (Gaussian
    equivalent linearisation).

    Parameters
    ----------
    speed_kmh : float or OperatingPoint
        Running speed, km/h, in (0, 600]; or an :class:`OperatingPoint` of one speed
        (then its track and weighting are used, and neither is given here).
    k, c : float
        Anti-yaw damper stiffness (N/m) and damping (N s/m).
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]``.
    anti_yaw : bool
        ``False``: the vehicle without anti-yaw dampers.
    track : str, float or spectrum, optional
        ``"low"`` (A = 1.080e-6 rad m, when None), ``"high"`` (4.032e-7) or any ``A``.
    method : str
        A name of :data:`METHODS` (see the module docstring).
    weighting : str, optional
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (``"en12299"`` when None).
    pade : PadeSettings, optional

    Returns
    -------
    NMVResult
        ``.center``, ``.front``, ``.rear`` (NMV), ``.rms``, ``.rms_unweighted``,
        ``.points``.

    Examples
    --------
    >>> from ayd_ss import nmv
    >>> res = nmv(300.0, k=1e7, c=5e5)
    >>> list(res.rms)
    ['C', 'B1', 'B2']
    >>> res.rms["center"] == res.rms["C"]
    True
    """
    point = user_point(speed_kmh, track, weighting, "nmv")
    veh = Vehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw)
    return evaluate_at(veh, point, method=method, pade=pade)
