"""Maxwell element: a spring in series with a viscous damper (the anti-yaw damper)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import control as ct
import numpy as np

from .._validation import positive
from ._base import DamperModel, _named

__all__ = ["Maxwell"]


@dataclass(frozen=True)
class Maxwell(DamperModel):
    """Spring ``k`` (N/m) in series with damper ``c`` (N s/m).

    ``Z(s) = k c s / (c s + k)``. State ``e``: elongation of the damper piston,
    ``c e' = k (delta - e)``, ``F = k (delta - e)``.

    Examples
    --------
    >>> from ayd_ss.dampers import Maxwell
    >>> law = Maxwell(k=1e7, c=5e5).statespace()
    >>> law.input_labels, law.output_labels, law.state_labels
    (['delta', 'delta_dot'], ['F'], ['e'])
    """

    k: float
    c: float
    kind: ClassVar[str] = "maxwell"
    passive_by_construction: ClassVar[bool] = True  # springs, dampers, inerters >= 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", positive("k", self.k, "N/m"))
        object.__setattr__(self, "c", positive("c", self.c, "N s/m"))

    @property
    def relaxation_rate(self) -> float:
        """``k/c`` (1/s), the corner of the dynamic stiffness."""
        return self.k / self.c

    def statespace(self) -> ct.StateSpace:
        r = self.relaxation_rate
        return _named([[-r]], [[r, 0.0]], [[-self.k]], [[self.k, 0.0]], states=["e"])

    def dynamic_stiffness(self, omega):
        s = 1j * np.atleast_1d(np.asarray(omega, dtype=float))
        return self.k * self.c * s / (self.c * s + self.k)
