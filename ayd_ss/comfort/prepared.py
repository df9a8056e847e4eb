"""The prepared plant: a vehicle's plant, its comfort weighting and their modal form, frozen.

:func:`prepare` does, once per vehicle and weighting, everything of the variance that does
not depend on the speed or the track: the stability check, the eigendecomposition and the
reduction of the paths track -> vehicle -> weighting to their pole-residue form
(:func:`ayd_ss.comfort.closed_form.modal_form`), under one
:class:`~ayd_ss.options.Policy`. The variance methods (:mod:`ayd_ss.comfort.methods`) take
a :class:`PreparedPlant`; :class:`~ayd_ss.comfort.model.ComfortModel` is the façade that
builds one.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from .._validation import check_stable, one_of
from ..options import Policy
from ..weighting.filters import WEIGHTINGS, wab_matrices
from .closed_form import modal_form
from .plant import Plant

__all__ = ["PreparedPlant", "prepare", "weighting_modal"]


@lru_cache(maxsize=8)
def weighting_modal(weighting: str):
    """The comfort filter ``(A, B, C, D)`` of ``weighting`` and its modal form ``(mu, rw)``
    (poles and residues, None if ill-conditioned); shared by every model, read-only."""
    Aw, Bw, Cw, Dw = (np.array(x, dtype=float) for x in wab_matrices(weighting))
    if np.any(Dw != 0):
        raise ValueError("the comfort weighting must be strictly proper")
    mu, Vw = np.linalg.eig(Aw)
    modal = None
    if np.linalg.cond(Vw) <= 1e8:
        rw = (Cw @ Vw)[0] * np.linalg.solve(Vw, Bw)[:, 0]  # residues of Wab at mu
        modal = (mu, rw)
    for a in (Aw, Bw, Cw, Dw, *(modal or ())):
        a.flags.writeable = False
    return (Aw, Bw, Cw, Dw), modal


@dataclass(frozen=True, eq=False)
class PreparedPlant:
    """What every variance method needs of one vehicle and weighting (build with
    :func:`prepare`).

    Attributes
    ----------
    plant : Plant
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
    wab : tuple of ndarray
        ``(A, B, C, D)`` of the weighting filter (read-only).
    modal : Mapping or None
        The closed form's modal form (:func:`~ayd_ss.comfort.closed_form.modal_form`), None
        where the policy refuses it (every speed then takes the Gramian + ``expm`` route).
    policy : Policy
        The thresholds the modal form was accepted under and the speeds are checked by.
    """

    plant: Plant
    weighting: str
    wab: tuple
    modal: Mapping | None
    policy: Policy

    @property
    def closed_form(self) -> bool:
        """Whether the exact method's closed form is available (else Gramian + expm)."""
        return self.modal is not None


def prepare(plant: Plant, weighting: str, policy: Policy) -> PreparedPlant:
    """Check, eigendecompose and reduce ``plant`` with ``weighting`` under ``policy``.

    Parameters
    ----------
    plant : Plant
    weighting : str
    policy : Policy

    Returns
    -------
    PreparedPlant

    Raises
    ------
    UnstableSystemError
        If the vehicle is not asymptotically stable (no variance exists).

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.comfort.plant import Plant
    >>> from ayd_ss.options import get_options
    >>> p = prepare(Plant.from_vehicle(Vehicle()), "en12299", get_options())
    >>> p.closed_form, p.plant.points
    (True, ('C', 'B1', 'B2'))
    """
    weighting = one_of("weighting", weighting, WEIGHTINGS)
    lam, V = np.linalg.eig(plant.A)
    check_stable(plant.A, "the vehicle", eigenvalues=lam)
    wab, wab_modal = weighting_modal(weighting)
    modal = modal_form(plant, lam, V, wab_modal, policy)
    return PreparedPlant(plant, weighting, wab,
                         None if modal is None else MappingProxyType(modal), policy)
