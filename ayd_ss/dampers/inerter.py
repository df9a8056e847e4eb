"""Inerter-spring-damper layout: a spring in series with an inerter parallel to a damper."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import control as ct
import numpy as np

from .._validation import positive
from ._base import DamperModel, _named

__all__ = ["InerterSpringDamper"]


@dataclass(frozen=True)
class InerterSpringDamper(DamperModel):
    """Spring ``k`` (N/m) in series with an inerter ``b`` (kg) parallel to a damper
    ``c`` (N s/m)::

                      +---[ b ]---+
        o---/\\/\\/\\---+           +---o
              k       +---[=|-----+
                            c

    An inerter alone has ``Z = b s^2`` (improper); with the series spring the law is
    proper: ``Z(s) = k (b s^2 + c s) / (b s^2 + c s + k)``. States: the elongation ``e``
    of the inerter-damper pair and its rate ``e_dot``;
    ``b e'' + c e' = k (delta - e)``, ``F = k (delta - e)``.

    The network is passive for every ``k, b, c > 0`` (its loss stiffness is
    ``k^2 c omega / |k - b omega^2 + j c omega|^2``), yet its storage stiffness
    ``Re Z`` is negative below the resonance ``sqrt(k/b)`` when ``c^2 < b k``.

    Examples
    --------
    >>> from ayd_ss.dampers import InerterSpringDamper
    >>> InerterSpringDamper(k=1e7, b=100.0, c=5e4).statespace().state_labels
    ['e', 'e_dot']
    """

    k: float
    b: float
    c: float
    kind: ClassVar[str] = "inerter_spring_damper"
    passive_by_construction: ClassVar[bool] = True  # springs, dampers, inerters >= 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", positive("k", self.k, "N/m"))
        object.__setattr__(self, "b", positive("b", self.b, "kg"))
        object.__setattr__(self, "c", positive("c", self.c, "N s/m"))

    def statespace(self) -> ct.StateSpace:
        k, b, c = self.k, self.b, self.c
        return _named([[0.0, 1.0], [-k / b, -c / b]], [[0.0, 0.0], [k / b, 0.0]],
                      [[-k, 0.0]], [[k, 0.0]], states=["e", "e_dot"])

    def dynamic_stiffness(self, omega):
        s = 1j * np.atleast_1d(np.asarray(omega, dtype=float))
        y = self.b * s**2 + self.c * s
        return self.k * y / (y + self.k)
