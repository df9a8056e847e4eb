"""Vehicle layouts: what the plant families of :mod:`ayd_ss.comfort.template` are built from.

:func:`as_layout` turns a ``vehicle`` argument of the batched functions into a layout: a
:class:`VehicleLayout` (the paper's layout, hashable by value) or a :class:`DescribedLayout`
(any vehicle given as ``describe(law, alpha)``). The layout it returns owns the templates
built from it: there is one :class:`VehicleLayout` object per value (so equal vehicles
share them), and a callable keeps its :class:`DescribedLayout` (so its templates are built
once per callable and go with it).
"""

from __future__ import annotations

import math
import types
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

from ..model.assembly import assemble
from ..model.bending import Carbody
from ..model.elements import VehicleDescription
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle

__all__ = ["VehicleLayout", "DescribedLayout", "as_layout"]

TEMPLATES = "_templates"
"""The attribute of a layout that holds the templates it owns."""


def _without_templates(layout) -> dict:
    # pickled (worker processes) without the templates it owns: rebuilt where needed
    state = dict(layout.__dict__)
    state.pop(TEMPLATES, None)
    return state


@dataclass(frozen=True)
class VehicleLayout:
    """A vehicle of the paper's layout without its anti-yaw damper law (hashable by value).

    What :func:`as_layout` makes of a :class:`~ayd_ss.Vehicle` or a
    :class:`~ayd_ss.VehicleParameters`: the parameters, the carbody (rigid or 1 to 4
    bending modes) and the output points. The Vehicle's own damper and mounting angle are
    not part of it: every configuration of a batch puts its own Maxwell ``(k, c, alpha)``
    in the four anti-yaw positions. The layout :func:`as_layout` returns (one object per
    value) owns its templates (:func:`~ayd_ss.comfort.template.maxwell_batch`,
    :func:`~ayd_ss.comfort.template.reduced_batch`).
    """

    params: VehicleParameters
    carbody: Carbody
    points: tuple | None = None

    mirror = True  # the front-rear mirror pairs of the layout apply (reduced_batch)

    def __getstate__(self) -> dict:
        return _without_templates(self)

    def model(self, law, alpha: float) -> Vehicle:
        """The vehicle with ``law`` in every anti-yaw position at ``alpha`` (rad)."""
        return Vehicle(self.params, law, alpha_deg=math.degrees(alpha), carbody=self.carbody,
                       points=self.points)

    def description(self, law, alpha: float) -> VehicleDescription:
        return self.model(law, alpha).description

    def matrices(self, law, alpha: float):
        return self.model(law, alpha).matrices


@dataclass(frozen=True)
class DescribedLayout:
    """Any vehicle given as ``describe(law, alpha) -> VehicleDescription``.

    ``describe`` must place ``law`` (the object passed, possibly ``None`` for "no anti-yaw
    dampers") in every anti-yaw element, with kinematic rows of the form
    ``sin(alpha) U_e + cos(alpha) W_e`` and no wheelset entries, and leave every other
    element, coordinate, wheelset and point unchanged; the template builder checks all of
    this against the assembly. Equal layouts have the same ``describe``. The layout owns
    its templates, and :func:`as_layout` keeps it on the callable (on the object of a
    bound method), so the templates of a callable are built once per callable, not once
    per call, and go with it.
    """

    describe: Callable

    mirror = False

    def __getstate__(self) -> dict:
        return _without_templates(self)

    def description(self, law, alpha: float) -> VehicleDescription:
        d = self.describe(law, alpha)
        if not isinstance(d, VehicleDescription):
            raise ValueError(f"vehicle={self.describe!r} returned {d!r}: expected a "
                             "VehicleDescription from describe(law, alpha)")
        return d

    model = description

    def matrices(self, law, alpha: float):
        return assemble(self.description(law, alpha))


@lru_cache(maxsize=16)
def _interned(layout: VehicleLayout) -> VehicleLayout:
    """The one layout object of each layout value: it owns the templates, so every equal
    vehicle (a sweep builds one per configuration, each with its own damper) shares them.
    Keyed by value (frozen parameters, carbody and points)."""
    return _owner(layout)


def _owner(layout):
    # the store of its templates marks a layout that owns them (see as_layout)
    layout.__dict__.setdefault(TEMPLATES, OrderedDict())
    return layout


_OWN = "_ayd_ss_layout"
"""The attribute of a callable in which it keeps its :class:`DescribedLayout`."""


def _described(describe, layout: DescribedLayout | None = None) -> DescribedLayout:
    """The :class:`DescribedLayout` of ``describe``, kept by the callable itself (a bound
    method: by its object), so its templates are built once per callable and go with it.

    A callable has no value to key a module-level cache by, only its identity; one that
    cannot hold an attribute (``__slots__``, a builtin) owns nothing, and its layout (with
    its templates) is rebuilt per call unless the same :class:`DescribedLayout` is passed.
    """
    owner, name = describe, _OWN
    if isinstance(describe, types.MethodType):  # bound methods are made per access
        owner, name = describe.__self__, f"{_OWN}_{describe.__func__.__name__}"
    d = getattr(owner, "__dict__", None)
    if not isinstance(d, dict):
        return _owner(layout if layout is not None else DescribedLayout(describe))
    mine = d.get(name)
    # the stored layout must be this callable's (functools.wraps copies attributes)
    if isinstance(mine, DescribedLayout) and mine.describe == describe:
        return mine
    mine = _owner(layout if layout is not None else DescribedLayout(describe))
    d[name] = mine
    return mine


def as_layout(vehicle=None) -> VehicleLayout | DescribedLayout:
    """The layout of a ``vehicle`` argument of the batched functions.

    Parameters
    ----------
    vehicle : None, VehicleParameters, Vehicle, layout or callable
        ``None``: the reference vehicle (Table 2). A VehicleParameters: the reference
        layout with these parameters. A :class:`~ayd_ss.Vehicle` (e.g.
        ``ayd_ss.load_vehicle("manchester")``): its parameters, carbody and points; its
        own damper and angle are replaced by each configuration's Maxwell ``(k, c,
        alpha)``. A callable ``describe(law, alpha) -> VehicleDescription``: any other
        layout (e.g. three bogies), see :class:`DescribedLayout`.

    Returns
    -------
    VehicleLayout or DescribedLayout
        The layout that owns the templates built from it: the one object of its value (a
        VehicleLayout), or the one the callable keeps (a DescribedLayout).

    Raises
    ------
    ValueError
        For anything else.

    Examples
    --------
    >>> from ayd_ss import load_vehicle
    >>> as_layout(load_vehicle("manchester")).carbody.bending_modes
    0
    """
    if isinstance(vehicle, (VehicleLayout, DescribedLayout)):
        if TEMPLATES in vehicle.__dict__:  # already the owner of its templates
            return vehicle
        if isinstance(vehicle, VehicleLayout):
            return _interned(vehicle)
        return _described(vehicle.describe, vehicle)
    if vehicle is None:
        return _interned(VehicleLayout(VehicleParameters(), Carbody()))
    if isinstance(vehicle, VehicleParameters):
        return _interned(VehicleLayout(vehicle, Carbody()))
    if isinstance(vehicle, Vehicle):
        return _interned(VehicleLayout(vehicle.params, vehicle.carbody, vehicle.points))
    if callable(vehicle) and not isinstance(vehicle, type):
        return _described(vehicle)
    raise ValueError(f"vehicle={vehicle!r} is not allowed: expected None, a Vehicle, a "
                     "VehicleParameters or a callable describe(law, alpha) -> "
                     "VehicleDescription")
