"""A measured longitudinal profile: its PSD by Welch's method, then the rational fit.

CSV columns ``distance_m`` (uniformly spaced, m) and ``irregularity_m`` (vertical, m).
``scipy.signal.welch`` (Hann window, linear detrend per segment) gives the one-sided PSD
``P(f)`` in m^2/(cycle/m) with ``var = int_0^inf P df``; the ORE convention
(``var = (1/pi) int_0^inf S dOmega``, ``Omega = 2 pi f``) needs

    S(Omega) = P(Omega / (2 pi)) / 2.

The raw estimate is averaged in logarithmic wavenumber bands (its variance at high
wavenumber would otherwise dominate a log fit) and fitted by
(bins below 2 cycles per Welch segment, biased low by the per-segment linear detrend and
the window, are left out)
:func:`ayd_ss.excitation.tabulated.fit_track_psd`.
"""

from __future__ import annotations

import math

import numpy as np

from ..io.track_files import PROFILE_COLUMNS, read_profile_csv  # the file format: ayd_ss.io
from .tabulated import TabulatedSpectrum, fit_track_psd

__all__ = ["PROFILE_COLUMNS", "profile_psd", "measured_spectrum", "read_profile_csv"]


def profile_psd(distance, irregularity, *, nperseg: int | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD of a profile in the ORE convention.

    Parameters
    ----------
    distance : array_like
        Positions (m), uniformly spaced, increasing (at least 64 samples).
    irregularity : array_like
        Vertical irregularity (m) at those positions.
    nperseg : int, optional
        Welch segment length (samples); default the largest power of two giving at least
        8 segments (and at least 64).

    Returns
    -------
    Omega : numpy.ndarray
        Wavenumbers (rad/m), without 0.
    S : numpy.ndarray
        PSD (m^2/(rad/m)), ``var = (1/pi) int_0^inf S dOmega``.
    """
    x = np.asarray(distance, dtype=float)
    z = np.asarray(irregularity, dtype=float)
    if x.ndim != 1 or z.shape != x.shape or x.size < 64:
        raise ValueError(f"distance/irregularity of shapes {x.shape}/{z.shape} are not "
                         "allowed: expected two 1-D arrays of the same length >= 64")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
        raise ValueError("distance/irregularity are not allowed: expected finite values")
    dx = np.diff(x)
    step = float(np.mean(dx))
    if not step > 0 or np.max(np.abs(dx - step)) > 1e-6 * step:
        raise ValueError(f"distance is not allowed: expected uniform increasing spacing "
                         f"(steps {dx.min():g} ... {dx.max():g} m)")
    if nperseg is None:
        nperseg = max(64, 2 ** int(math.floor(math.log2(x.size / 8))) if x.size >= 512 else 64)
    if isinstance(nperseg, bool) or not 16 <= int(nperseg) <= x.size:
        raise ValueError(f"nperseg={nperseg!r} is not allowed: expected 16 ... {x.size}")
    from scipy.signal import welch  # imported here: scipy.signal takes ~1 s to import

    f, P = welch(z, fs=1.0 / step, window="hann", nperseg=int(nperseg), detrend="linear",
                 scaling="density")
    # bins below 2 cycles per segment are biased low by the per-segment detrend and window
    keep = f >= 2.0 / (int(nperseg) * step) * (1 - 1e-12)
    return 2 * math.pi * f[keep], P[keep] / 2.0


def measured_spectrum(distance, irregularity, *, nperseg: int | None = None,
                      bands_per_decade: int = 10, order: int | None = None,
                      name: str = "") -> TabulatedSpectrum:
    """Welch PSD of a measured profile, band-averaged and fitted (module docstring).

    Parameters
    ----------
    distance, irregularity : array_like
        See :func:`profile_psd`.
    nperseg : int, optional
        Welch segment length.
    bands_per_decade : int
        Logarithmic bands of the averaged estimate (default 10).
    order : int, optional
        Fit order (:func:`ayd_ss.excitation.tabulated.fit_track_psd`).
    name : str

    Returns
    -------
    TabulatedSpectrum
        ``omega``/``psd`` hold the band-averaged Welch estimate.
    """
    Om, S = profile_psd(distance, irregularity, nperseg=nperseg)
    if isinstance(bands_per_decade, bool) or not 1 <= int(bands_per_decade) <= 100:
        raise ValueError(f"bands_per_decade={bands_per_decade!r} is not allowed: expected "
                         "1 ... 100")
    lo, hi = math.log10(Om[0]), math.log10(Om[-1])
    nb = max(int(math.ceil((hi - lo) * bands_per_decade)), 1)
    edges = np.linspace(lo, hi + 1e-12, nb + 1)
    idx = np.digitize(np.log10(Om), edges) - 1
    om_b, s_b = [], []
    for b in range(nb):
        sel = idx == b
        if np.any(sel):
            om_b.append(float(np.exp(np.mean(np.log(Om[sel])))))
            s_b.append(float(np.mean(S[sel])))
    return fit_track_psd(np.array(om_b), np.array(s_b), order=order, name=name)
