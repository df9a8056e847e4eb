"""ISO 2631-1:1997 whole-body vibration: the ``Wk`` weighting, ``a_wz`` and comfort reactions.

``Wk`` (vertical, seated, Annex A) has the structure of EN 12299's ``Wab``: the 0.4-100 Hz
band limitation (ISO's exact Q1 = 1/sqrt(2); EN 12299 rounds it to 0.71) times the
acceleration-velocity transition
``(s + w3) / (s^2 + w4/Q4 s + w4^2)`` (f3 = f4 = 12.5 Hz, Q4 = 0.63) and the upward step
``(s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2)`` (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz,
Q6 = 0.91) normalised to 1 at high frequency, ``K = 1``. Registered as
``WEIGHTINGS["iso2631"]`` (:data:`ayd_ss.weighting.filters.ISO2631_WK`); ``|Wk(1 Hz)| =
0.4825``, 0.482 in ISO 2631-1 Table 3.

``a_wz`` is the ``Wk``-weighted RMS vertical acceleration (m/s^2), the overall value used for
comfort (ISO 2631-1, 6.4 and Annex C, with the axis factor ``k = 1`` for the vertical axis
of a seated person).
"""

from __future__ import annotations

import math

from .filters import ISO2631_WK, weighting_response
from .scales import ComfortScale

__all__ = ["ISO2631_WK", "ISO2631_COMFORT_SCALE", "wk_response", "awz_from_rms"]

ISO2631_COMFORT_SCALE = ComfortScale(
    (
        (0.0, 0.315, "not uncomfortable"),
        (0.315, 0.63, "a little uncomfortable"),
        (0.5, 1.0, "fairly uncomfortable"),
        (0.8, 1.6, "uncomfortable"),
        (1.25, 2.5, "very uncomfortable"),
        (2.0, math.inf, "extremely uncomfortable"),
    ),
    name="ISO 2631-1 Annex C (comfort reactions, public transport)",
)
"""ISO 2631-1:1997 Annex C.2.3: likely reactions to the overall weighted RMS acceleration
(m/s^2) in public transport. The published ranges overlap (e.g. 0.5-0.63 m/s^2 is both "a
little" and "fairly uncomfortable"); :meth:`ComfortScale.classify` gives both labels."""


def wk_response(f_hz):
    """Complex ``Wk(j 2 pi f)`` (band limitation included), from the factored formula.

    Examples
    --------
    >>> round(abs(complex(wk_response(1.0))), 3)
    0.482
    """
    return weighting_response(f_hz, "wab", ISO2631_WK)


def awz_from_rms(a_rms: float) -> float:
    """``a_wz`` (m/s^2): the ``Wk``-weighted RMS itself (axis factor ``k_z = 1``).

    Parameters
    ----------
    a_rms : float
        ``Wk``-weighted RMS acceleration, m/s^2, finite >= 0.
    """
    a = float(a_rms)
    if not math.isfinite(a) or a < 0:
        raise ValueError(f"a_rms={a_rms!r} is not allowed: expected a finite value >= 0 m/s^2")
    return a
