"""Passivity of constitutive laws: ``Re Z(j omega) >= 0`` for all ``omega``."""

from __future__ import annotations

import control as ct
import numpy as np

from ._base import DamperModel, law_dynamic_stiffness

__all__ = ["is_passive"]


def is_passive(law: DamperModel | ct.StateSpace, *, rtol: float = 1e-9) -> bool:
    """Whether ``Re Z(j omega) >= 0`` at every frequency (dense log grid).

    Parameters
    ----------
    law : DamperModel or control.StateSpace
    rtol : float
        Tolerance relative to ``max |Z|`` on the grid.
    """
    w = np.concatenate([[0.0], np.logspace(-6, 8, 4001)])
    z = law_dynamic_stiffness(law, w)
    scale = max(float(np.max(np.abs(z))), 1e-300)
    return bool(np.min(z.real) >= -rtol * scale)
