"""Vertical track irregularity: the ORE B176 spectrum and its shaping filter
(docs/model.md#model-track).

Spatial PSD (``Omega`` in rad/m)::

    S(Omega) = A Omc^2 / ((Omega^2 + Omr^2)(Omega^2 + Omc^2))

and, at speed ``V`` (m/s), the temporal PSD ``G(omega) = S(omega/V)/V``. The variance
convention is the paper's, ``var = (1/pi) int_0^inf G d omega``, which is the squared H2
norm of the shaping filter::

    W(s) = sqrt(A Omc^2 V^3) / ((s + V Omc)(s + V Omr)),   |W(j omega)|^2 = G(omega),

driven by unit-intensity white noise. ``W`` is realised as two first-order lags in
cascade (never a companion form); the filter's second output is ``eta'``.

Track protocol
--------------
The comfort methods accept any spectrum object, not only :class:`TrackSpectrum`
(see :class:`TrackSpectrumProtocol` and :class:`RateSpectrumProtocol`):

* ``spatial_psd(Omega)`` (m^2/(rad/m)), used by ``method="frequency"`` and the PSDs;
* ``shaping_matrices(speed)`` -> ``(A, B, C, D)`` from unit white noise to
  ``[eta, eta_dot]`` (stable, ``D = 0``), used by ``"exact"`` (Gramian + ``expm``
  route) and ``"pade"``;
* optionally ``shaping_coefficients(speed)`` -> ``(gain, a1, a2)`` of
  ``gain/((s + a1)(s + a2))``: then ``"exact"`` uses the fast closed form;
* a spectrum whose displacement is not stationary (a pole at the origin, e.g.
  ``S ~ 1/Omega^2`` at low wavenumber) provides ``rate_shaping_matrices(speed)`` instead:
  a stable filter from white noise to ``eta_dot`` alone. The methods then drive the
  vehicle's rate form (:meth:`ayd_ss.comfort.plant.Plant.rate_form`), exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from .._lazy import control as ct
from .._validation import positive

__all__ = ["TRACK_QUALITY", "TrackSpectrum", "track_spectrum", "TrackSpectrumProtocol",
           "RateSpectrumProtocol"]

Matrices4 = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


@runtime_checkable
class TrackSpectrumProtocol(Protocol):
    """A stationary vertical-irregularity spectrum the comfort methods accept.

    ``shaping_coefficients(speed) -> (gain, a1, a2)`` is optional (the fast closed form
    of ``method="exact"`` when present).
    """

    def spatial_psd(self, Omega: np.ndarray) -> np.ndarray:
        """``S(Omega)``, m^2/(rad/m), one-sided, ``var = (1/pi) int_0^inf S dOmega``
        (the convention of :class:`TrackSpectrum`)."""
        ...

    def shaping_matrices(self, speed: float) -> Matrices4:
        """``(A, B, C, D)``: unit white noise -> ``[eta, eta_dot]`` at ``speed`` (m/s);
        stable, ``D = 0``, ``|C_eta (j omega - A)^-1 B|^2 = S(omega/V)/V``."""
        ...


@runtime_checkable
class RateSpectrumProtocol(Protocol):
    """A spectrum whose displacement is not stationary but whose rate is.

    ``rate_shaping_matrices(speed)`` is a stable filter from unit white noise to
    ``eta_dot`` alone, ``|C (j omega - A)^-1 B|^2 = omega^2 S(omega/V)/V``.
    """

    def spatial_psd(self, Omega: np.ndarray) -> np.ndarray:
        """``S(Omega)``, m^2/(rad/m) (may grow without bound as ``Omega -> 0``)."""
        ...

    def rate_shaping_matrices(self, speed: float) -> Matrices4:
        """``(A, B, C, D)``: unit white noise -> ``[eta_dot]`` at ``speed`` (m/s)."""
        ...

TRACK_QUALITY: dict[str, float] = {"low": 1.080e-6, "high": 4.032e-7}
"""ORE B176 roughness coefficient ``A`` (rad m) of the two track qualities used by the paper."""


@dataclass(frozen=True)
class TrackSpectrum:
    """ORE B176 vertical-irregularity spectrum (ORE B176 report, as used by the paper).

    ``S(Omega) = A Omc^2 / ((Omega^2 + Omr^2)(Omega^2 + Omc^2))`` (docs/model.md#model-track).

    Parameters
    ----------
    A : float
        Roughness coefficient (rad m): 1.080e-6 low quality, 4.032e-7 high quality.
    omega_c : float
        Cut-off wavenumber ``Omc`` (rad/m), 0.8246 in ORE B176.
    omega_r : float
        Cut-off wavenumber ``Omr`` (rad/m), 0.0206 in ORE B176; must be below ``omega_c``.
    name : str
        Label (e.g. ``"low"``).

    Examples
    --------
    >>> spec = TrackSpectrum(A=1.080e-6, name="low")
    >>> W = spec.shaping_filter(300 / 3.6)
    >>> W.output_labels
    ['eta', 'eta_dot']
    """

    A: float
    omega_c: float = 0.8246
    omega_r: float = 0.0206
    name: str = ""

    def __post_init__(self) -> None:
        for field in ("A", "omega_c", "omega_r"):
            object.__setattr__(self, field, positive(field, getattr(self, field)))
        if not self.omega_r < self.omega_c:
            raise ValueError(
                f"omega_r={self.omega_r:g} rad/m is not allowed: expected a value below "
                f"omega_c={self.omega_c:g} rad/m"
            )
        if not isinstance(self.name, str):
            raise ValueError(f"name={self.name!r} is not allowed: expected a string")

    def spatial_psd(self, Omega: np.ndarray | float) -> np.ndarray:
        """Spatial PSD ``S(Omega)`` (m^2 / (rad/m)) at wavenumber ``Omega`` (rad/m).

        Parameters
        ----------
        Omega : array_like
            Wavenumber (rad/m).

        Returns
        -------
        numpy.ndarray
            ``A Omc^2 / ((Omega^2 + Omr^2)(Omega^2 + Omc^2))``.
        """
        O2 = np.asarray(Omega, dtype=float) ** 2
        return self.A * self.omega_c**2 / ((O2 + self.omega_r**2) * (O2 + self.omega_c**2))

    def temporal_psd(self, omega: np.ndarray | float, speed: float) -> np.ndarray:
        """Temporal PSD ``G(omega) = S(omega/V)/V`` (m^2 / (rad/s)).

        Parameters
        ----------
        omega : array_like
            Angular frequency (rad/s).
        speed : float
            Vehicle speed ``V`` (m/s), > 0.

        Returns
        -------
        numpy.ndarray
            ``G(omega)``; ``var = (1/pi) int_0^inf G d omega``.
        """
        V = positive("speed", speed, "m/s")
        return self.spatial_psd(np.asarray(omega, dtype=float) / V) / V

    def shaping_coefficients(self, speed: float) -> tuple[float, float, float]:
        """``(gain, a1, a2)`` of ``W(s) = gain / ((s + a1)(s + a2))``.

        Parameters
        ----------
        speed : float
            Vehicle speed ``V`` (m/s), > 0.

        Returns
        -------
        tuple of float
            ``gain = sqrt(A Omc^2 V^3)``, ``a1 = V Omc``, ``a2 = V Omr`` (rad/s).
        """
        V = positive("speed", speed, "m/s")
        return math.sqrt(self.A * self.omega_c**2 * V**3), V * self.omega_c, V * self.omega_r

    def shaping_matrices(
        self, speed: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """State-space matrices ``(A, B, C, D)`` of the shaping filter.

        Cascade of two first-order lags: ``x1' = -a1 x1 + gain w``, ``x2' = -a2 x2 + x1``;
        outputs ``eta = x2`` and ``eta' = x1 - a2 x2``.

        Parameters
        ----------
        speed : float
            Vehicle speed ``V`` (m/s), > 0.

        Returns
        -------
        tuple of numpy.ndarray
            ``A`` (2x2), ``B`` (2x1), ``C`` (2x2), ``D`` (2x1, zero).
        """
        gain, a1, a2 = self.shaping_coefficients(speed)
        A = np.array([[-a1, 0.0], [1.0, -a2]])
        B = np.array([[gain], [0.0]])
        C = np.array([[0.0, 1.0], [1.0, -a2]])
        D = np.zeros((2, 1))
        return A, B, C, D

    def shaping_filter(self, speed: float) -> ct.StateSpace:
        """The shaping filter as a named :class:`control.StateSpace`.

        Parameters
        ----------
        speed : float
            Vehicle speed ``V`` (m/s), > 0.

        Returns
        -------
        control.StateSpace
            Input ``w`` (unit-intensity white noise), outputs ``eta``, ``eta_dot``,
            states ``track_x1``, ``track_x2``, name ``track``.

        Examples
        --------
        >>> W = track_spectrum("high").shaping_filter(50.0)
        >>> W.nstates
        2
        """
        A, B, C, D = self.shaping_matrices(speed)
        return ct.ss(
            A, B, C, D,
            inputs=["w"], outputs=["eta", "eta_dot"], states=["track_x1", "track_x2"],
            name="track",
        )

    def variance(self, speed: float) -> float:
        """Closed-form variance of ``eta`` (m^2): ``gain^2 / (2 a1 a2 (a1 + a2))``.

        Parameters
        ----------
        speed : float
            Vehicle speed ``V`` (m/s), > 0.

        Returns
        -------
        float
            ``(1/pi) int_0^inf G d omega``.
        """
        gain, a1, a2 = self.shaping_coefficients(speed)
        return gain**2 / (2.0 * a1 * a2 * (a1 + a2))


def track_spectrum(track: object) -> TrackSpectrum:
    """Turn a track description into a :class:`TrackSpectrum`.

    Parameters
    ----------
    track : {"low", "high"}, float or TrackSpectrum
        A preset name of :data:`TRACK_QUALITY`, a roughness coefficient ``A`` (rad m, finite
        > 0) with the ORE B176 cut-offs, or a ready spectrum (returned unchanged).

    Returns
    -------
    TrackSpectrum

    Examples
    --------
    >>> track_spectrum("low").A
    1.08e-06
    >>> track_spectrum(2e-7).A
    2e-07
    """
    if isinstance(track, TrackSpectrum):
        return track
    if isinstance(track, str):
        if track not in TRACK_QUALITY:
            raise ValueError(
                f"track={track!r} is not allowed: expected one of "
                f"{', '.join(map(repr, TRACK_QUALITY))}, a finite A > 0 (rad m) "
                "or a TrackSpectrum"
            )
        return TrackSpectrum(A=TRACK_QUALITY[track], name=track)
    if isinstance(track, (int, float, np.floating, np.integer)) and not isinstance(track, bool):
        A = float(track)
        if math.isfinite(A) and A > 0.0:
            return TrackSpectrum(A=A, name=f"A={A:g}")
    raise ValueError(
        f"track={track!r} is not allowed: expected 'low', 'high', a finite A > 0 (rad m) "
        "or a TrackSpectrum"
    )
