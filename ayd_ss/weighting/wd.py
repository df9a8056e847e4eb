"""Horizontal (lateral and longitudinal) weighting ``Wd`` of EN 12299 / ISO 2631-1.

``Wd = Ha Hd``: the band limitation ``Ha`` of :mod:`ayd_ss.weighting.filters` (0.4 and
100 Hz; ``Q1 = 0.71`` in EN 12299, the default, exactly ``1/sqrt(2)`` in ISO 8041-1 / ISO
2631-1, ``standard="iso2631"``) times the acceleration-velocity transition

    Hd(s) = (w4^2 / w3) (s + w3) / (s^2 + (w4 / Q4) s + w4^2),
    f3 = f4 = 2 Hz,  Q4 = 0.63,  no upward step (f5, f6 infinite),  gain K = 1,

(EN 12299:2009 Annex A; ISO 2631-1:1997 Table A.2, the same constants). Realised as a
cascade of the second-order sections of :mod:`ayd_ss.weighting.filters` (6 states), never
as one companion form.
"""

from __future__ import annotations

import math

import numpy as np

from .._lazy import control as ct
from .._validation import one_of
from .filters import EN12299_WA, ISO_WA, WaConstants, _biquad, _series, _wa_sections

__all__ = ["WD_F3", "WD_F4", "WD_Q4", "WD_STANDARDS", "wd_matrices", "wd", "wd_response"]

WD_STANDARDS: dict[str, WaConstants] = {"en12299": EN12299_WA, "iso2631": ISO_WA,
                                        "iso8041": ISO_WA}
"""The band limitation of ``Wd`` by standard (EN 12299's rounded ``Q1`` or ISO's exact one)."""

WD_F3 = 2.0
"""Transition zero of ``Wd``, Hz."""
WD_F4 = 2.0
"""Transition pole pair of ``Wd``, Hz."""
WD_Q4 = 0.63
"""Quality factor of the transition pole pair."""


def _band(standard: str) -> WaConstants:
    return WD_STANDARDS[one_of("standard", standard, WD_STANDARDS)]


def wd_matrices(standard: str = "en12299"):
    """Numpy ``(A, B, C, D)`` of ``Wd`` (6 states, strictly proper).

    Parameters
    ----------
    standard : {"en12299", "iso2631", "iso8041"}
        Whose band limitation (:data:`WD_STANDARDS`).

    Examples
    --------
    >>> A, B, C, D = wd_matrices()
    >>> A.shape, float(D[0, 0])
    ((6, 6), 0.0)
    """
    w3, w4 = 2 * math.pi * WD_F3, 2 * math.pi * WD_F4
    transition = _biquad(0.0, w4**2 / w3, w4**2, w4, WD_Q4)
    return _series(_wa_sections(_band(standard)) + [transition], 1.0)


def wd(*, input: str = "a", output: str = "a_wd", prefix: str = "wd",
       standard: str = "en12299") -> ct.StateSpace:
    """``Wd`` as a named StateSpace (6 states); ``standard`` as in :func:`wd_matrices`.

    Examples
    --------
    >>> G = wd()
    >>> G.nstates, G.input_labels, G.output_labels
    (6, ['a'], ['a_wd'])
    """
    A, B, C, D = wd_matrices(standard)
    return ct.ss(A, B, C, D, inputs=[input], outputs=[output],
                 states=[f"{prefix}_x{i}" for i in range(A.shape[0])], name=prefix)


def wd_response(f_hz, standard: str = "en12299") -> np.ndarray:
    """Closed-form complex ``Wd(j 2 pi f)`` (product of the factors, no state space);
    ``standard`` as in :func:`wd_matrices`.

    Examples
    --------
    >>> round(float(abs(wd_response(4.0))), 3)
    0.512
    """
    s = 2j * math.pi * np.asarray(f_hz, dtype=float)
    band = _band(standard)
    w1, w2 = 2 * math.pi * band.f1, 2 * math.pi * band.f2
    q1 = band.Q1
    w3, w4 = 2 * math.pi * WD_F3, 2 * math.pi * WD_F4
    ha = (s**2 / (s**2 + w1 / q1 * s + w1**2)) * (w2**2 / (s**2 + w2 / q1 * s + w2**2))
    hd = (w4**2 / w3) * (s + w3) / (s**2 + w4 / WD_Q4 * s + w4**2)
    return ha * hd
