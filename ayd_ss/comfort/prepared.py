"""The prepared plant: a vehicle's plant, its comfort weighting and their modal form, frozen.

:func:`prepare` does, once per vehicle and weighting, everything of the variance that does
not depend on the speed or the track: the stability check, the eigendecomposition and the
reduction of the paths track -> vehicle -> weighting to their pole-residue form
(:func:`ayd_ss.comfort.kernel.plant_modal`, a stack of one for the one kernel), under one
:class:`~ayd_ss.options.Policy`. The variance methods (:mod:`ayd_ss.comfort.methods`) take
a :class:`PreparedPlant`; :class:`~ayd_ss.comfort.model.ComfortModel` is the façade that
builds one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._frozen import unchecked
from .._validation import check_stable, one_of
from ..options import Policy
from ..weighting.filters import WEIGHTINGS, wab_matrices
from .eigen import plant_eig
from .kernel import ModalStack, plant_modal, weighting_poles
from .plant import Plant

__all__ = ["PreparedPlant", "prepare", "weighting_modal", "refuse_nonlinear",
           "NONLINEAR_INSTEAD", "BATCH_INSTEAD"]

NONLINEAR_INSTEAD = ("ayd_ss.evaluate(vehicle, speed_kmh, track=...) (Gaussian equivalent "
                     "linearisation), or ayd_ss.comfort.equivalent_linear.linearise(vehicle, "
                     "speed_kmh, track).description for the linear vehicle at one speed and track")
"""What the refusals of :func:`refuse_nonlinear` point to by default."""


BATCH_INSTEAD = ("Maxwell (k, c) configurations on a linear base vehicle (its damper is "
                 "replaced by theirs); for the nonlinear damper itself, ayd_ss.evaluate("
                 "vehicle, speed_kmh) per speed (Gaussian equivalent linearisation)")
"""What the refusals of the batched Maxwell functions (``nmv_many``, the grid, the
gradients) point to."""


def refuse_nonlinear(vehicle, where: str, instead: str = NONLINEAR_INSTEAD) -> None:
    """Refuse, in one line, a vehicle with a nonlinear law where only linear laws apply.

    A nonlinear damper (:class:`~ayd_ss.dampers.blow_off.NonlinearDamper`) assembles as
    its small-amplitude tangent; a comfort result of that tangent would be a plausible
    but wrong number, since the damper's linear model depends on the speed and the track.

    Parameters
    ----------
    vehicle : object
        A Vehicle or VehicleDescription (anything else passes: a Plant is linear).
    where : str
        The function or class that refuses, e.g. ``"ComfortModel"``.
    instead : str
        What to use instead.

    Raises
    ------
    ValueError
        Naming the nonlinear damper, if ``vehicle`` has one.

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.dampers import BlowOffDamper
    >>> refuse_nonlinear(Vehicle(), "ComfortModel")  # a Maxwell damper: nothing to refuse
    >>> refuse_nonlinear(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.01)), "f", "g")
    Traceback (most recent call last):
    ...
    ValueError: vehicle with the nonlinear damper bilinear k_s=1e+07, ... is not allowed in f: ...
    """
    if isinstance(vehicle, Plant):  # linear by construction (and the hot path)
        return
    from . import equivalent_linear  # (it builds on this module)

    if not equivalent_linear.has_nonlinear(vehicle):
        return
    from ..dampers.nonlinear_dynamics import nonlinear_elements
    from ..dampers.registry import damper_label

    if hasattr(vehicle, "damper"):
        what = f"the nonlinear damper {damper_label(vehicle.damper)}"
    else:
        name, law = next(iter(nonlinear_elements(vehicle).items()))
        what = f"the nonlinear law {damper_label(law)} (element {name})"
    raise ValueError(f"vehicle with {what} is not allowed in {where}: its linear model "
                     f"depends on the speed and the track; use {instead}")


@lru_cache(maxsize=8)
def weighting_modal(weighting: str):
    """The comfort filter ``(A, B, C, D)`` of ``weighting`` and its pole-residue form
    (:class:`~ayd_ss.comfort.kernel.WeightingPoles`, None if ill-conditioned); shared by
    every model, read-only."""
    return weighting_form(wab_matrices(weighting))


def weighting_form(matrices):
    """``(A, B, C, D)`` of a strictly proper single-input weighting filter (read-only
    copies) and its pole-residue form (None if its eigenvector matrix is ill-conditioned).

    Parameters
    ----------
    matrices : tuple of array_like
        ``(A, B, C, D)``.

    Returns
    -------
    (tuple of ndarray, WeightingPoles or None)
    """
    Aw, Bw, Cw, Dw = (np.array(x, dtype=float) for x in matrices)
    if np.any(Dw != 0):
        raise ValueError("the comfort weighting must be strictly proper")
    mu, Vw = np.linalg.eig(Aw)
    modal = None
    if np.linalg.cond(Vw) <= 1e8:
        rw = (Cw @ Vw)[0] * np.linalg.solve(Vw, Bw)[:, 0]  # residues of Wab at mu
        modal = weighting_poles(mu, rw)
    for a in (Aw, Bw, Cw, Dw):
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
    modal : ModalStack or None
        The closed form's modal form (:func:`~ayd_ss.comfort.kernel.plant_modal`, a stack of
        one plant); None where the closed form cannot apply, ``modal.accepted[0]`` False
        where the policy refuses it (every speed then takes the Gramian + ``expm`` route).
    policy : Policy
        The thresholds the modal form was accepted under and the speeds are checked by.
    """

    plant: Plant
    weighting: str
    wab: tuple
    modal: ModalStack | None
    policy: Policy

    @property
    def closed_form(self) -> bool:
        """Whether the exact method's closed form is available (else Gramian + expm)."""
        return self.modal is not None and bool(self.modal.accepted[0])


def prepare(plant: Plant, weighting: str, policy: Policy) -> PreparedPlant:
    """Check, eigendecompose and reduce ``plant`` with ``weighting`` under ``policy``.

    Parameters
    ----------
    plant : Plant
        A linear plant. A Vehicle or VehicleDescription is refused (with a nonlinear
        damper, one line naming it: its linear model depends on the speed and the track,
        see :func:`refuse_nonlinear`); a Plant built from a nonlinear vehicle is the
        small-amplitude tangent of its dampers.
    weighting : str or (str, tuple)
        A name of :data:`~ayd_ss.weighting.filters.WEIGHTINGS`, or ``(name, (A, B, C, D))``
        for another strictly proper weighting filter (e.g. the lateral ``Wd``).
    policy : Policy

    Returns
    -------
    PreparedPlant

    Raises
    ------
    UnstableSystemError
        If the vehicle is not asymptotically stable (no variance exists).
    ValueError
        If ``plant`` is not a Plant.

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.comfort.plant import Plant
    >>> from ayd_ss.options import get_options
    >>> p = prepare(Plant.from_vehicle(Vehicle()), "en12299", get_options())
    >>> p.closed_form, p.plant.points
    (True, ('C', 'B1', 'B2'))
    """
    if not isinstance(plant, Plant):
        refuse_nonlinear(plant, "prepare")
        raise ValueError(f"plant={plant!r} is not allowed: expected a Plant "
                         "(ayd_ss.comfort.plant.as_plant(vehicle))")
    if isinstance(weighting, tuple):  # (name, (A, B, C, D)): a weighting outside the registry
        name, matrices = weighting
        wab, wab_modal = weighting_form(matrices)
    else:
        name = one_of("weighting", weighting, WEIGHTINGS)
        wab, wab_modal = weighting_modal(name)
    lam, V = plant_eig(plant.A)
    check_stable(plant.A, "the vehicle", eigenvalues=lam)
    return unchecked(PreparedPlant, plant, name, wab,
                     plant_modal(plant, lam, V, wab_modal, policy), policy)
