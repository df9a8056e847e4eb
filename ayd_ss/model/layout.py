"""The paper's vehicle layout as a :class:`~ayd_ss.model.elements.VehicleDescription`.

Seven coordinates ``q = [zc, thc, Tc, zb1, thb1, zb2, thb2]``, ten elements (four
primary and two secondary Kelvin-Voigt suspensions, four anti-yaw dampers), four
wheelset inputs and three carbody reference points (docs/model.md (#model-coordinates,
#model-bending, #model-elements, #model-outputs)).

The carbody can also be rigid (no ``Tc``) or carry up to four bending modes
(``Tc, Tc2, Tc3, Tc4``, :class:`~ayd_ss.model.bending.Carbody`): each mode's shape
``X_n`` and slope ``X_n'`` enter the secondary-suspension, anti-yaw-damper and
output-point rows exactly as ``X`` does for the first mode, and the carbody's
displacement is ``w(xi) = zc + xi thc + sum_n X_n(xi) Tc_n``. Output points can be
any positions on the carbody (:class:`Point`).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import Protocol

from .._lazy import control as ct
from .._validation import as_float
from ..dampers import DamperModel, KelvinVoigt
from .bending import Carbody, bending_modes
from .elements import Coordinate, Element, OutputPoint, VehicleDescription
from .parameters import VehicleParameters

__all__ = ["reference_description", "ANTI_YAW_LAYOUT", "POINTS", "Point", "default_points",
           "check_points"]

ANTI_YAW_LAYOUT = (
    # name, bogie index, bracket side (+1: ac+b, -1: ac-b) times bogie sign, axis sign sg
    ("ayd_front_outer", 1, +1, +1),
    ("ayd_front_inner", 1, -1, -1),
    ("ayd_rear_inner", 2, -1, +1),
    ("ayd_rear_outer", 2, +1, -1),
)
"""The four anti-yaw dampers of docs/model.md#model-elements: (name, bogie, outer/inner, sg)."""

POINTS = {"C": "center", "B1": "front", "B2": "rear"}
"""Default output point names and their user-facing labels."""

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_ORDINAL = {1: "first", 2: "second", 3: "third", 4: "fourth"}


@dataclass(frozen=True)
class Point:
    """A user-defined output point on the carbody (acceleration and displacement).

    Parameters
    ----------
    name : str
        Identifier-like (letters, digits, ``_``; not starting with a digit); the vehicle's
        outputs are ``a_<name>`` and ``w_<name>`` (vertical), ``ay_<name>`` and
        ``y_<name>`` (:class:`~ayd_ss.lateral.LateralVehicle`).
    x_m : float
        Position forward from the carbody centre (m), within ``[-Lc/2, Lc/2]`` (checked
        against the vehicle's parameters by :func:`check_points`).
    label : str
        Short display name (default: ``name``).

    Examples
    --------
    >>> from ayd_ss.model.layout import Point
    >>> Point("door", 11.0, "front door")
    Point(name='door', x_m=11.0, label='front door')
    """

    name: str
    x_m: float
    label: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise ValueError(
                f"name={self.name!r} is not allowed: expected an identifier (letters, digits "
                "and _, not starting with a digit), e.g. 'C' or 'seat_12'")
        object.__setattr__(self, "x_m", as_float("x_m", self.x_m))
        if not isinstance(self.label, str):
            raise ValueError(f"label={self.label!r} is not allowed: expected a string")


def default_points(params: VehicleParameters) -> tuple[Point, ...]:
    """``C`` (centre, ``x = 0``), ``B1`` (above the front pivot, ``+ac``) and ``B2`` (``-ac``)."""
    return (Point("C", 0.0, "center"), Point("B1", params.ac, "front"),
            Point("B2", -params.ac, "rear"))


class _CarbodyLength(Protocol):
    """Anything that gives the carbody length ``Lc`` (m)."""

    @property
    def Lc(self) -> float: ...  # noqa: N802 - the paper's symbol


def check_points(points, params: _CarbodyLength) -> tuple[Point, ...]:
    """Validate output points against the carbody: names unique, ``|x| <= Lc/2``.

    One rule for every model of the coach: the vertical
    :class:`~ayd_ss.model.vehicle.Vehicle` and the lateral
    :class:`~ayd_ss.lateral.LateralVehicle` both call it.

    Parameters
    ----------
    points : sequence of Point
    params : VehicleParameters or LateralParameters
        Any parameter set with the carbody length ``Lc`` (m).

    Returns
    -------
    tuple of Point

    Raises
    ------
    ValueError
        Naming the point (``points[i]``), its value and what is allowed.

    Examples
    --------
    >>> from ayd_ss.model.layout import Point, check_points
    >>> from ayd_ss.lateral import LateralParameters
    >>> [p.name for p in check_points([Point("seat", 12.0)], LateralParameters())]
    ['seat']
    >>> check_points([Point("end", 14.0)], LateralParameters())
    Traceback (most recent call last):
    ...
    ValueError: points[0].x_m=14 m is not allowed: expected a position on the carbody, ...
    """
    if isinstance(points, (str, bytes, Point)) or not hasattr(points, "__iter__"):
        raise ValueError(f"points={points!r} is not allowed: expected a sequence of Point")
    out = tuple(points)
    if not out:
        raise ValueError("points=[] is not allowed: expected at least one output point")
    half = params.Lc / 2.0
    seen: set[str] = set()
    for i, pt in enumerate(out):
        if not isinstance(pt, Point):
            raise ValueError(f"points[{i}]={pt!r} is not allowed: expected a Point")
        if pt.name in seen:
            raise ValueError(f"points[{i}].name={pt.name!r} is not allowed: point names must "
                             "be unique")
        seen.add(pt.name)
        if not -half <= pt.x_m <= half:
            raise ValueError(
                f"points[{i}].x_m={pt.x_m:g} m is not allowed: expected a position on the "
                f"carbody, in [-Lc/2, Lc/2] = [{-half:g}, {half:g}] m")
    return out


def reference_description(
    params: VehicleParameters | None = None,
    *,
    anti_yaw: DamperModel | ct.StateSpace | None,
    alpha: float = math.radians(10.0),
    carbody: Carbody | None = None,
    points: tuple[Point, ...] | None = None,
) -> VehicleDescription:
    """Describe the paper's vehicle layout (two bogies, four wheelsets).

    Parameters
    ----------
    params : VehicleParameters, optional
        Defaults to Table 2.
    anti_yaw : DamperModel, control.StateSpace or None
        Constitutive law of each of the four anti-yaw dampers; ``None`` leaves them out.
    alpha : float
        Mounting angle of the dampers to the horizontal (rad), in ``[0, pi/2]``.
    carbody : Carbody, optional
        Rigid or with 1 to 4 bending modes (default: one mode, the paper's model).
    points : tuple of Point, optional
        Output points (default :func:`default_points`); validated by the caller
        (:class:`~ayd_ss.Vehicle` runs :func:`check_points`).

    Returns
    -------
    VehicleDescription
    """
    p = params or VehicleParameters()
    coords, fixed, out_points, st = _fixed_parts(p, carbody or _PAPER_CARBODY, points)
    elements: list[Element] = list(fixed)
    wheelsets = ("w1", "w2", "w3", "w4")
    # Anti-yaw dampers: delta = sin(a) (w(xi_a) - zbi) + sg h cos(a) w'(xi_a).
    if anti_yaw is not None:
        sa, ca = math.sin(alpha), math.cos(alpha)
        for name, zb, xi_a, sgh, modes in st:
            lever = sgh * ca
            G = {"zc": sa, "thc": xi_a * sa + lever}
            for coord, X, dX in modes:
                G[coord] = X * sa + lever * dX
            G[zb] = -sa
            elements.append(Element(name, G, {}, anti_yaw, "anti_yaw"))
    # valid by construction (unique names, known coordinates and wheelsets, a law on every
    # element): skip the checks, which cost as much as the rest of this function
    return VehicleDescription._valid(coords, tuple(elements), wheelsets, out_points,
                                     p.wheelset_positions)


_PAPER_CARBODY = Carbody()  # one bending mode


def _modal_coordinates(p: VehicleParameters, carbody: Carbody):
    """(coordinate name, mode, modal mass, stiffness, damping) of each bending mode."""
    modes = bending_modes(p, carbody.bending_modes)
    out = []
    zeta1 = None
    for mode in modes:
        n = mode.number
        if n == 1:  # Table 2's overrides apply to the first mode only
            mm = p.mm if p.mm is not None else mode.modal_mass
            km = p.km if p.km is not None else mode.modal_stiffness
        else:
            mm, km = mode.modal_mass, mode.modal_stiffness
        if carbody.damping_ratios is not None:
            cm = 2.0 * carbody.damping_ratios[n - 1] * math.sqrt(km * mm)
        elif n == 1:
            cm = p.cm  # Table 2's absolute value, exactly
            zeta1 = p.cm / (2.0 * math.sqrt(km * mm))
        else:
            cm = 2.0 * zeta1 * math.sqrt(km * mm)
        out.append((carbody.coordinate_names[n - 1], mode, mm, km, cm))
    return out


@lru_cache(maxsize=64)
def _fixed_parts(p: VehicleParameters, carbody: Carbody, points: tuple[Point, ...] | None):
    """Coordinates, primary and secondary elements, output points and the modes at the
    bracket stations: everything but the anti-yaw dampers (cached per parameter set,
    carbody and points, read-only, since sweeps rebuild the description for every damper)."""
    modal = _modal_coordinates(p, carbody)

    def at(xi: float) -> dict[str, float]:  # modal displacements at xi
        return {name: float(mode.shape(xi)) for name, mode, *_ in modal}

    ro = MappingProxyType

    coords = (
        Coordinate("zc", p.mc, body="carbody", description="carbody bounce (m)"),
        Coordinate("thc", p.Jc, body="carbody", description="carbody pitch (rad)"),
        *(Coordinate(name, mm, km, cm, body="carbody",
                     description=f"{_ORDINAL[mode.number]} bending mode (-)")
          for name, mode, mm, km, cm in modal),
        Coordinate("zb1", p.mb, body="bogie1", description="front bogie bounce (m)"),
        Coordinate("thb1", p.Jb, body="bogie1", description="front bogie pitch (rad)"),
        Coordinate("zb2", p.mb, body="bogie2", description="rear bogie bounce (m)"),
        Coordinate("thb2", p.Jb, body="bogie2", description="rear bogie pitch (rad)"),
    )
    primary_law = KelvinVoigt(k=p.k_primary, c=p.c_primary)
    secondary_law = KelvinVoigt(k=p.k_secondary, c=p.c_secondary)

    elements: list[Element] = []
    # Primary: wheelset j on bogie i at local offset +-ab.
    for j, (bogie, offset) in enumerate([(1, +p.ab), (1, -p.ab), (2, +p.ab), (2, -p.ab)], 1):
        elements.append(Element(
            f"primary_w{j}", ro({f"zb{bogie}": 1.0, f"thb{bogie}": offset}), ro({f"w{j}": 1.0}),
            primary_law, "primary"))
    # Secondary: bogie i at xi_i = +-ac; delta = zbi - w(xi_i).
    for bogie, xi in [(1, +p.ac), (2, -p.ac)]:
        row = {f"zb{bogie}": 1.0, "zc": -1.0, "thc": -xi}
        row.update({name: -X for name, X in at(xi).items()})
        elements.append(Element(f"secondary_b{bogie}", ro(row), ro({}), secondary_law,
                                "secondary"))
    pts = points if points is not None else default_points(p)
    out_points = tuple(
        OutputPoint(pt.name, ro({"zc": 1.0, "thc": pt.x_m, **at(pt.x_m)}), pt.x_m,
                    f"carbody {pt.label or pt.name} (xi={pt.x_m:+g} m)", pt.label)
        for pt in pts
    )
    # per anti-yaw damper: name, bogie coordinate, bracket station xi_a, sg h and the modes'
    # displacement and slope at xi_a (what the caller needs besides the angle)
    st = []
    for name, bogie, side, sg in ANTI_YAW_LAYOUT:
        xi_a = (1.0 if bogie == 1 else -1.0) * (p.ac + side * p.b)
        st.append((name, f"zb{bogie}", xi_a, sg * p.h,
                   tuple((c, float(mode.shape(xi_a)), float(mode.slope(xi_a)))
                         for c, mode, *_ in modal)))
    return coords, tuple(elements), out_points, tuple(st)
