"""The built-in track inputs by name, and a plot of their spectra.

``low`` / ``high`` (ORE B176), a number (the ORE B176 coefficient ``A``, rad m) and
``fra1`` ... ``fra6`` (FRA classes, :mod:`ayd_ss.excitation.fra`). A ``--track`` value that
may also be a file (a PSD table or a measured profile) is read by
:func:`ayd_ss.io.track_files.parse_track`, which sits with the other user files.
"""

from __future__ import annotations

import math

import numpy as np

from .fra import FRA_AV, FRASpectrum, fra_spectrum
from .track import TRACK_QUALITY, track_spectrum

__all__ = ["TRACK_CHOICES", "BUILTIN_TRACKS", "builtin_track", "plot_track_spectra"]

TRACK_CHOICES = "low|high|A|fra1..fra6|FILE.csv"
"""What ``--track`` accepts (for help texts)."""

BUILTIN_TRACKS = "low, high, a value of A > 0 (rad m), fra1 ... fra6"
"""The track inputs that need no file."""


def builtin_track(text: str) -> str | float | FRASpectrum | None:
    """A built-in track by name, or ``None`` if ``text`` names none.

    Parameters
    ----------
    text : str
        ``low``, ``high``, a number ``A > 0`` (rad m) or ``fra1`` ... ``fra6``.

    Returns
    -------
    str, float, FRASpectrum or None
        ``"low"``/``"high"`` and ``A`` as they are (what :func:`ayd_ss.track_spectrum`
        takes), an FRA class as its spectrum; ``None`` for anything else.

    Examples
    --------
    >>> builtin_track("high"), builtin_track("2e-7"), builtin_track("FRA6").name
    ('high', 2e-07, 'fra6')
    """
    t = text.strip()
    if t in TRACK_QUALITY:
        return t
    low = t.lower()
    if low.startswith("fra") and low[3:].isdigit():
        k = int(low[3:])
        if k in FRA_AV:
            return fra_spectrum(k)
        return None
    try:
        value = float(t)
    except ValueError:
        return None
    if math.isfinite(value) and value > 0:
        return value
    return None


def plot_track_spectra(ax=None, tracks=("low", "high", *(f"fra{k}" for k in FRA_AV)),
                       Omega=None):
    """Draw ``S(Omega)`` (ORE convention, m^2/(rad/m)) of several tracks, log-log.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw (a new figure otherwise).
    tracks : sequence
        Built-in track names (:func:`builtin_track`), anything
        :func:`ayd_ss.track_spectrum` takes, or spectrum objects with ``spatial_psd``
        (a table or profile read with :func:`ayd_ss.io.track_files.parse_track`).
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
            spec = builtin_track(tr)
            if spec is None:
                raise ValueError(f"tracks entry {tr!r} is not allowed: expected "
                                 f"{BUILTIN_TRACKS}, or a spectrum object (read a file "
                                 "with ayd_ss.io.track_files.parse_track)")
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


def __getattr__(name: str):
    # parse_track reads files, so it lives with the other user files in ayd_ss.io;
    # looked up on first use so that the former import path keeps working.
    if name == "parse_track":
        from ..io.track_files import parse_track

        return parse_track
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
