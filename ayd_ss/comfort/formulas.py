"""The Gaussian NMV formula, once: ``Z95`` and :func:`nmv_from_rms`.

Used by the comfort model (which re-exports both names), the ride indices and the EN 12299
standard method (:mod:`ayd_ss.comfort.standard_method`).
"""

from __future__ import annotations

__all__ = ["Z95", "nmv_from_rms"]

# A literal (it is scipy.special.ndtri(0.95) to the last bit; a test checks it) so that
# importing the comfort formulas does not import scipy.stats.
Z95 = 1.6448536269514722
"""``Phi^-1(0.95) = 1.6448536...``, the Gaussian 95th-percentile factor."""


def nmv_from_rms(rms):
    """``NMV = 6 Phi^-1(0.95) a_w``: the Gaussian form of the EN 12299 mean comfort index
    from the weighted RMS (m/s^2); works on floats and arrays.

    Examples
    --------
    >>> round(nmv_from_rms(0.1), 6)
    0.986912
    """
    return 6.0 * Z95 * rms
