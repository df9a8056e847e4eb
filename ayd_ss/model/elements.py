"""Generic description of a vehicle: generalised coordinates, connection elements, outputs.

A :class:`VehicleDescription` is data, not code. The assembly in
:mod:`ayd_ss.model.assembly` turns any description into a state-space model, so more bending
modes, a third bogie or another damper layout is a new description, not new code.

Each :class:`Element` is two things (docs/model.md#model-elements):

1. a kinematic row: its elongation ``delta = G q - E z_w``;
2. a constitutive law: a causal LTI map ``F(s) = Z(s) delta(s)``, tension positive,
   following the signal convention of :mod:`ayd_ss.dampers` (inputs ``delta``,
   ``delta_dot``; output ``F``).

By virtual work an element adds ``-G^T F`` to the generalised forces.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .._frozen import unchecked
from .._lazy import control as ct
from .._validation import positive
from ..dampers import DamperModel

__all__ = ["Coordinate", "Element", "OutputPoint", "VehicleDescription"]


@dataclass(frozen=True, eq=False)
class Coordinate:
    """One generalised coordinate with its diagonal mass and own stiffness/damping.

    Parameters
    ----------
    name : str
        Signal name, e.g. ``"zc"``.
    mass : float
        Diagonal entry of the mass matrix (kg, or kg m^2 for rotations).
    stiffness, damping : float
        The body's own diagonal stiffness and damping on this coordinate (e.g. the
        bending modal ``km`` and ``cm``); zero for rigid-body coordinates.
    body : str
        Body the coordinate belongs to (``"carbody"``, ``"bogie1"``, ...).
    description : str
        Human-readable meaning.
    """

    name: str
    mass: float
    stiffness: float = 0.0
    damping: float = 0.0
    body: str = ""
    description: str = ""


@dataclass(frozen=True, eq=False)
class Element:
    """A connection element: kinematic row plus constitutive law.

    Parameters
    ----------
    name : str
        Unique name; used as prefix of the element's signals and states.
    G : mapping of str to float
        Non-zero entries of the kinematic row over the generalised coordinates.
    E : mapping of str to float
        Non-zero entries over the wheelset (track) inputs.
    law : DamperModel or control.StateSpace
        The constitutive law.
    group : str
        ``"primary"``, ``"secondary"``, ``"anti_yaw"``, ... (for reporting).
    """

    name: str
    G: Mapping[str, float]
    E: Mapping[str, float] = field(default_factory=dict)
    law: DamperModel | ct.StateSpace | None = None
    group: str = ""


@dataclass(frozen=True, eq=False)
class OutputPoint:
    """A carbody reference point: vertical displacement ``w = row @ q``.

    The acceleration output uses the same row on ``q''``. ``row`` is stored as a
    read-only mapping.

    Parameters
    ----------
    name : str
        Short identifier; the outputs are ``a_<name>`` and ``w_<name>``.
    row : mapping of str to float
        Non-zero entries over the generalised coordinates.
    xi : float
        Longitudinal position on the carbody (m, forward from the centre).
    description : str
        Human-readable title, e.g. ``"carbody front (xi=+9.5 m)"``.
    label : str
        Short display name for tables and plots (e.g. ``"front"``); defaults to ``name``.
    """

    name: str
    row: Mapping[str, float]
    xi: float = 0.0
    description: str = ""
    label: str = ""

    def __post_init__(self) -> None:
        # a read-only copy: assembly caches the point rows per (immutable) point
        if not isinstance(self.row, MappingProxyType):
            object.__setattr__(self, "row", MappingProxyType(dict(self.row)))
        if not self.label:
            object.__setattr__(self, "label", self.name)

    @property
    def title(self) -> str:
        """Display title: the description, or the label when there is none."""
        return self.description or self.label


@dataclass(frozen=True, eq=False)
class VehicleDescription:
    """Bodies, elements, track inputs and output points of a vehicle model.

    ``wheelset_positions`` gives each wheelset's longitudinal coordinate ``xi`` (m, forward
    positive, same order as ``wheelsets``); the track delays follow from it
    (:meth:`delays`), so a description with any number of wheelsets drives the whole
    comfort pipeline.
    """

    coordinates: tuple[Coordinate, ...]
    elements: tuple[Element, ...]
    wheelsets: tuple[str, ...]
    points: tuple[OutputPoint, ...]
    wheelset_positions: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        names = [c.name for c in self.coordinates]
        if len(set(names)) != len(names):
            raise ValueError(f"coordinates={names} is not allowed: names must be unique")
        enames = [e.name for e in self.elements]
        if len(set(enames)) != len(enames):
            raise ValueError(f"elements={enames} is not allowed: names must be unique")
        known, wheels = set(names), set(self.wheelsets)
        for e in self.elements:  # issuperset first: the details only when something is wrong
            if not known.issuperset(e.G):
                raise ValueError(f"element {e.name!r} G refers to unknown coordinates "
                                 f"{sorted(set(e.G) - known)}")
            if not wheels.issuperset(e.E):
                raise ValueError(f"element {e.name!r} E refers to unknown wheelsets "
                                 f"{sorted(set(e.E) - wheels)}")
            if e.law is None:
                raise ValueError(f"element {e.name!r} has law=None: expected a constitutive law")
        if self.wheelset_positions and len(self.wheelset_positions) != len(self.wheelsets):
            raise ValueError(
                f"wheelset_positions={self.wheelset_positions} is not allowed: expected one "
                f"position per wheelset {list(self.wheelsets)}")
        for p in self.points:
            if not known.issuperset(p.row):
                raise ValueError(
                    f"point {p.name!r} refers to unknown coordinates {sorted(set(p.row) - known)}")

    @classmethod
    def _valid(cls, coordinates, elements, wheelsets, points,
               wheelset_positions=()) -> VehicleDescription:
        """The description without the checks of ``__post_init__``, for a builder whose
        output satisfies them by construction (the reference layout, which builds one per
        vehicle of a sweep); a test holds its descriptions to the checks."""
        return unchecked(cls, coordinates, elements, wheelsets, points, wheelset_positions)

    @property
    def wheelset_distances(self) -> tuple[float, ...]:
        """Distance (m) of each wheelset behind the leading one: ``max(xi_w) - xi_w``."""
        if not self.wheelset_positions:
            raise ValueError("this description has no wheelset_positions: delays are undefined")
        lead = max(self.wheelset_positions)
        return tuple(lead - x for x in self.wheelset_positions)

    def delays(self, speed: float) -> tuple[float, ...]:
        """Track delays ``tau_j`` (s) of each wheelset behind the leading one at ``speed``
        (m/s)."""
        v = positive("speed", speed, "m/s")
        return tuple(d / v for d in self.wheelset_distances)

    @property
    def coordinate_names(self) -> list[str]:
        return [c.name for c in self.coordinates]

    def element(self, name: str) -> Element:
        """Deprecated: the element called ``name`` (``KeyError`` if there is none)."""
        from .._validation import warn_deprecated

        warn_deprecated("VehicleDescription.element", "search VehicleDescription.elements")
        for e in self.elements:
            if e.name == name:
                return e
        raise KeyError(name)

    # Signal names, shared by both assembly paths -----------------------------------------
    @property
    def input_names(self) -> list[str]:
        return [f"z_{w}" for w in self.wheelsets] + [f"zdot_{w}" for w in self.wheelsets]

    @property
    def output_names(self) -> list[str]:
        return [f"a_{p.name}" for p in self.points] + [f"w_{p.name}" for p in self.points]
