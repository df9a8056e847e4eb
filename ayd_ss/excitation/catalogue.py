"""Every track input by name: ``parse_track`` for the CLI, and a plot of the spectra.

``low`` / ``high`` (ORE B176), a number (the ORE B176 coefficient ``A``, rad m),
``fra1`` ... ``fra6`` (FRA classes, :mod:`ayd_ss.excitation.fra`) or ``FILE.csv``: a PSD
table (``omega_rad_per_m,psd_m2_per_rad_per_m``, :mod:`ayd_ss.excitation.tabulated`) or a
measured profile (``distance_m,irregularity_m``, :mod:`ayd_ss.excitation.measured`),
told apart by the header.
"""

from __future__ import annotations

import math

import numpy as np

from ..io.track_files import (
    PROFILE_COLUMNS,
    PSD_COLUMNS,
    csv_header,
    read_profile_csv,
    read_psd_csv,
    track_csv_kind,
)
from .fra import FRA_AV, FRASpectrum, fra_spectrum
from .tabulated import TabulatedSpectrum
from .track import TRACK_QUALITY, track_spectrum

__all__ = ["TRACK_CHOICES", "parse_track", "plot_track_spectra"]

TRACK_CHOICES = "low|high|A|fra1..fra6|FILE.csv"
"""What ``--track`` accepts (for help texts)."""


def parse_track(text: str) -> str | float | FRASpectrum | TabulatedSpectrum:
    """Turn a ``--track`` value into a track description.

    Parameters
    ----------
    text : str
        ``low``, ``high``, a number ``A > 0`` (rad m), ``fra1`` ... ``fra6`` or a path
        ending in ``.csv``.

    Returns
    -------
    str, float, FRASpectrum or TabulatedSpectrum
        ``"low"``/``"high"`` and ``A`` are returned as they are (what
        :func:`ayd_ss.track_spectrum` takes); the others as spectrum objects.

    Raises
    ------
    ValueError
        For anything else, or a CSV with other columns.
    OSError
        If the CSV cannot be read.

    Examples
    --------
    >>> parse_track("high"), parse_track("2e-7"), parse_track("FRA6").name
    ('high', 2e-07, 'fra6')
    """
    if not isinstance(text, str):
        raise ValueError(f"track={text!r} is not allowed: expected a string "
                         f"({TRACK_CHOICES})")
    t = text.strip()
    if t in TRACK_QUALITY:
        return t
    low = t.lower()
    if low.startswith("fra") and low[3:].isdigit():
        k = int(low[3:])
        if k in FRA_AV:
            return fra_spectrum(k)
    if low.endswith(".csv"):
        kind = track_csv_kind(t)
        if kind == "psd":
            return read_psd_csv(t)
        if kind == "profile":
            return read_profile_csv(t)
        header = csv_header(t)
        raise ValueError(f"track={text!r} is not allowed: its columns {header} are neither "
                         f"{','.join(PSD_COLUMNS)} (a PSD table) nor "
                         f"{','.join(PROFILE_COLUMNS)} (a measured profile)")
    try:
        value = float(t)
    except ValueError:
        value = math.nan
    if math.isfinite(value) and value > 0:
        return value
    raise ValueError(f"track={text!r} is not allowed: expected low, high, a value of A > 0 "
                     "(rad m), fra1 ... fra6 or FILE.csv")


def plot_track_spectra(ax=None, tracks=("low", "high", *(f"fra{k}" for k in FRA_AV)),
                       Omega=None):
    """Draw ``S(Omega)`` (ORE convention, m^2/(rad/m)) of several tracks, log-log.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw (a new figure otherwise).
    tracks : sequence
        Anything :func:`parse_track` or :func:`ayd_ss.track_spectrum` takes, or spectrum
        objects with ``spatial_psd``.
    Omega : array_like, optional
        Wavenumbers (rad/m); default 0.01-10 rad/m (wavelengths 0.6-600 m).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    Om = np.geomspace(0.01, 10.0, 400) if Omega is None else np.asarray(Omega, dtype=float)
    for tr in tracks:
        spec = tr
        if isinstance(tr, str):
            spec = parse_track(tr)
        if not hasattr(spec, "spatial_psd"):
            spec = track_spectrum(spec)
        label = tr if isinstance(tr, str) else (getattr(spec, "name", "") or repr(tr))
        ax.loglog(Om, spec.spatial_psd(Om), label=label,
                  ls="--" if isinstance(spec, FRASpectrum) else "-")
    ax.set_xlabel("wavenumber Omega (rad/m)")
    ax.set_ylabel("S(Omega) (m^2/(rad/m)), var = (1/pi) int S")
    ax.set_title("Vertical track irregularity spectra")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return ax
