"""``method="pade"``: the H2 norm of the Padé state-space chain, by one Lyapunov equation.

The chain is :func:`ayd_ss.comfort.chain.chain_matrices` (track shaping filter, the chained
Padé wheelset delays, the plant, one ``Wab`` per point); settings in
:class:`ayd_ss.excitation.delays.PadeSettings`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...excitation.delays import PadeSettings
from ..h2 import lyapunov_variance

if TYPE_CHECKING:  # pragma: no cover
    from ..operating_point import OperatingPoint
    from ..prepared import PreparedPlant

__all__ = ["pade_variances", "pade_method", "DESCRIPTION"]

DESCRIPTION = "H2 norm (one Lyapunov equation) of the chain with Padé wheelset delays"


def pade_variances(prepared: PreparedPlant, speed: float, spectrum,
                   pade: PadeSettings | None = None):
    """Weighted and unweighted variances per point at one speed (m/s)."""
    from ..chain import chain_matrices

    A, B, C, D, _ = chain_matrices(prepared, speed, spectrum, pade or PadeSettings())
    var = lyapunov_variance(A, B, C, D, what="the Padé comfort chain")
    npt = prepared.plant.Ca.shape[0]
    return var[:npt], var[npt:2 * npt]


def pade_method(prepared: PreparedPlant, point: OperatingPoint, *,
                pade: PadeSettings | None = None):
    """The registered ``"pade"`` method: :func:`pade_variances` per speed of ``point``."""
    spectrum = point.spectrum
    out = [pade_variances(prepared, v, spectrum, pade) for v in point.speeds.tolist()]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])
