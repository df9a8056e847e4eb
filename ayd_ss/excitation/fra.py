"""US FRA track classes 1-6, vertical profile: a spectrum on the track *rate* protocol.

Literature form (one-sided, ``Omega`` in rad/m, ``S`` in cm^2/(rad/m))::

    S_FRA(Omega) = k A_v Omc^2 / (Omega^2 (Omega^2 + Omc^2)),   k = 0.25, Omc = 0.8245 rad/m,

with ``A_v`` = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm^2 rad/m for classes 1-6
(class 6 the best). These are the SI values of the FRA spectra (Hamid & Yang, 1981; Fries &
Coffey, 1990) as tabulated by Zhai, *Vehicle-Track Coupled Dynamics* (Springer, 2020),
ch. 3, and widely used since; no primary text was available to check them against, so they
are taken from those secondary sources.

**The normalisation is not settled by any public source we could read.** The one public
implementation found (StemVibrations/vehicle_models, ``UVEC/uvec_ten_dof_vehicle_2D/
irregularities.py``, citing Zhang et al. 2001 and Podworna 2015) uses the same ``A_v`` numbers
(class 5, ``2.095e-5 m^2 rad/m``) with ``S = 2 pi A_v Omc^2 / (Omega^2 (Omega^2 + Omc^2))``,
``Omc = 0.8242 rad/m``, and synthesises amplitudes ``sqrt(4 S dOmega)`` (variance
``2 int_0^inf S dOmega``): ``16 pi`` (about 50) times the variance of the form used here, 7.1
times the RMS. ``2 pi`` is what a spectrum in cycles/m with ``k = 1`` becomes in rad/m
(``S_Omega = S_f / (2 pi)`` at ``f = Omega / (2 pi)``), so the two forms may stem from
different readings of the original English-unit (cycles/ft) definition. Until the primary
text is checked, treat absolute FRA levels (not trends between classes, which the ``A_v``
ratios fix) as uncertain by that factor.

Speed limits. Each class is maintained for a maximum operating speed (49 CFR 213.9(a), US
Track Safety Standards): passenger trains 15, 30, 60, 80, 90 and 110 mph on classes 1-6
(:data:`FRA_MAX_SPEED_MPH`; freight 10, 25, 40, 60, 80, 110 mph). A class's spectrum describes
track fit for those speeds; above them it is track nobody would run on at that speed, and a
comfort index computed there is an extrapolation. :meth:`FRASpectrum.speed_note` says so
(the command line prints it as a one-line warning).

Convention. ``S_FRA`` is a one-sided PSD over wavenumber in rad/m: ``var = int_0^inf S_FRA
dOmega``. This package uses the ORE B176 convention (docs/model.md#model-track),
``var = (1/pi) int_0^inf S dOmega`` in m^2/(rad/m), so::

    S(Omega) = pi * 1e-4 * S_FRA(Omega)        (cm^2 -> m^2, one-sided -> ORE),

which keeps every variance. At speed ``V`` the temporal PSD is ``G(omega) = S(omega/V)/V``.

The ``1/Omega^2`` at low wavenumber makes the displacement non-stationary (infinite
variance): no stable filter gives ``eta``. Its rate is stationary::

    omega^2 G(omega) = pi 1e-4 k A_v Omc^2 V^3 / (omega^2 + (V Omc)^2),

exactly ``|R(j omega)|^2`` of the first-order lag ``R(s) = g / (s + V Omc)``,
``g = sqrt(pi 1e-4 k A_v Omc^2 V^3)``, driven by unit-intensity white noise. The spectrum
therefore provides :meth:`FRASpectrum.rate_shaping_matrices` (white noise -> ``eta_dot``)
instead of ``shaping_matrices``; the vehicle's zero at ``s = 0`` (a rigid lift of the
whole vehicle produces no acceleration) cancels the pole at the origin exactly when the
plant is driven by ``eta_dot`` (the rate form of the plant).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import positive

__all__ = ["FRA_AV", "FRA_K", "FRA_OMEGA_C", "FRA_MAX_SPEED_MPH", "FRASpectrum", "fra_spectrum"]

FRA_AV: dict[int, float] = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}
"""FRA vertical-profile roughness ``A_v`` (cm^2 rad/m) by track class."""
FRA_MAX_SPEED_MPH: dict[int, float] = {1: 15.0, 2: 30.0, 3: 60.0, 4: 80.0, 5: 90.0, 6: 110.0}
"""Maximum operating speed of passenger trains (mph) by FRA track class, 49 CFR 213.9(a)."""

MPH = 1.609344
"""km/h per mph."""

FRA_K = 0.25
"""The constant ``k`` of the SI form."""
FRA_OMEGA_C = 0.8245
"""Cut-off wavenumber ``Omc`` (rad/m)."""
_CM2 = 1e-4


@dataclass(frozen=True)
class FRASpectrum:
    """FRA vertical-profile spectrum of one track class, in the ORE B176 convention.

    Parameters
    ----------
    A_v : float
        Roughness (cm^2 rad/m, as published), > 0; :data:`FRA_AV` by class.
    omega_c : float
        Cut-off wavenumber (rad/m), 0.8245.
    k : float
        Constant of the SI form, 0.25.
    name : str
        Label, e.g. ``"fra6"``.
    max_speed_kmh : float, optional
        The class's maximum passenger-train speed (km/h; :data:`FRA_MAX_SPEED_MPH`), set by
        :func:`fra_spectrum`; ``None``: no limit known.

    Examples
    --------
    >>> spec = fra_spectrum(6)
    >>> A, B, C, D = spec.rate_shaping_matrices(300 / 3.6)
    >>> A.shape, spec.name
    ((1, 1), 'fra6')
    """

    A_v: float
    omega_c: float = FRA_OMEGA_C
    k: float = FRA_K
    name: str = ""
    max_speed_kmh: float | None = None

    def __post_init__(self) -> None:
        for field in ("A_v", "omega_c", "k"):
            object.__setattr__(self, field, positive(field, getattr(self, field)))
        if self.max_speed_kmh is not None:
            object.__setattr__(self, "max_speed_kmh",
                               positive("max_speed_kmh", self.max_speed_kmh, "km/h"))

    def speed_note(self, speed_kmh: float) -> str | None:
        """A one-line warning when ``speed_kmh`` exceeds the class's permitted speed, else
        ``None``.

        Examples
        --------
        >>> fra_spectrum(4).speed_note(300.0)[:60]
        'track fra4 (FRA class 4) is maintained for passenger trains '
        >>> fra_spectrum(6).speed_note(160.0) is None
        True
        """
        v = positive("speed_kmh", speed_kmh, "km/h")
        vmax = self.max_speed_kmh
        if vmax is None or v <= vmax * (1 + 1e-9):
            return None
        label = self.name or "the FRA spectrum"
        cls = f" (FRA class {label[3:]})" if label.startswith("fra") else ""
        return (f"track {label}{cls} is maintained for passenger trains up to "
                f"{vmax / MPH:g} mph ({vmax:.0f} km/h, 49 CFR 213.9): at {v:g} km/h the "
                "result is an extrapolation to track nobody runs on at that speed")

    @property
    def level(self) -> float:
        """``pi 1e-4 k A_v Omc^2`` (m^2 (rad/m)^3): ``S = level / (Omega^2 (Omega^2 + Omc^2))``."""
        return math.pi * _CM2 * self.k * self.A_v * self.omega_c**2

    def spatial_psd_published(self, Omega: np.ndarray | float) -> np.ndarray:
        """The literature's one-sided ``S_FRA(Omega)`` in cm^2/(rad/m)."""
        O2 = np.asarray(Omega, dtype=float) ** 2
        return self.k * self.A_v * self.omega_c**2 / (O2 * (O2 + self.omega_c**2))

    def spatial_psd(self, Omega: np.ndarray | float) -> np.ndarray:
        """``S(Omega)`` in m^2/(rad/m), ORE convention (``var = (1/pi) int_0^inf S``).

        Parameters
        ----------
        Omega : array_like
            Wavenumber (rad/m), > 0 (``S`` is infinite at 0).

        Returns
        -------
        numpy.ndarray
        """
        O2 = np.asarray(Omega, dtype=float) ** 2
        return self.level / (O2 * (O2 + self.omega_c**2))

    def temporal_psd(self, omega: np.ndarray | float, speed: float) -> np.ndarray:
        """``G(omega) = S(omega/V)/V`` (m^2/(rad/s)) of the displacement."""
        V = positive("speed", speed, "m/s")
        return self.spatial_psd(np.asarray(omega, dtype=float) / V) / V

    def rate_temporal_psd(self, omega: np.ndarray | float, speed: float) -> np.ndarray:
        """``omega^2 G(omega)`` ((m/s)^2/(rad/s)), the PSD of ``eta_dot``; finite at 0."""
        V = positive("speed", speed, "m/s")
        w2 = np.asarray(omega, dtype=float) ** 2
        return self.level * V**3 / (w2 + (V * self.omega_c) ** 2)

    def rate_shaping_coefficients(self, speed: float) -> tuple[float, float]:
        """``(g, a)`` of ``R(s) = g / (s + a)``: ``g = sqrt(level V^3)``, ``a = V Omc``."""
        V = positive("speed", speed, "m/s")
        return math.sqrt(self.level * V**3), V * self.omega_c

    def rate_shaping_matrices(
        self, speed: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(A, B, C, D)`` from unit-intensity white noise to ``eta_dot`` (stable, 1 state).

        ``x' = -V Omc x + g w``, ``eta_dot = x``; ``|.|^2 = omega^2 S(omega/V)/V``.

        Parameters
        ----------
        speed : float
            Vehicle speed ``V`` (m/s), > 0.

        Returns
        -------
        tuple of numpy.ndarray
            ``A`` (1x1), ``B`` (1x1), ``C`` (1x1), ``D`` (1x1, zero).
        """
        g, a = self.rate_shaping_coefficients(speed)
        return (np.array([[-a]]), np.array([[g]]), np.array([[1.0]]), np.zeros((1, 1)))

    def rate_variance(self, speed: float) -> float:
        """Variance of ``eta_dot`` ((m/s)^2): ``g^2 / (2 a)``."""
        g, a = self.rate_shaping_coefficients(speed)
        return g**2 / (2.0 * a)


def fra_spectrum(track_class: int) -> FRASpectrum:
    """The FRA spectrum of class 1-6 (:data:`FRA_AV`).

    Parameters
    ----------
    track_class : int
        1 (worst) ... 6 (best).

    Returns
    -------
    FRASpectrum

    Examples
    --------
    >>> fra_spectrum(1).A_v
    1.2107
    """
    if isinstance(track_class, bool) or track_class not in FRA_AV:
        raise ValueError(f"track_class={track_class!r} is not allowed: expected an FRA class "
                         "1, 2, 3, 4, 5 or 6")
    k = int(track_class)
    return FRASpectrum(A_v=FRA_AV[k], name=f"fra{k}", max_speed_kmh=FRA_MAX_SPEED_MPH[k] * MPH)
