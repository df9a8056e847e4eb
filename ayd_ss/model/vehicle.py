"""The vehicle as a python-control StateSpace: one configuration object, two builds."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

from .._html import html_table
from .._lazy import control as ct
from .._units import mounting_angle_deg
from .._validation import in_range, nonnegative
from ..dampers import DamperModel, Maxwell
from ..dampers._base import law_matrices
from ..dampers.passivity import warn_if_not_passive
from .assembly import StateSpaceMatrices, assemble, build_interconnect, to_statespace
from .bending import Carbody
from .elements import VehicleDescription
from .layout import Point, check_points, reference_description
from .parameters import VehicleParameters

__all__ = ["Vehicle", "vehicle_system"]


@lru_cache(maxsize=1)
def _table2() -> VehicleParameters:
    # Table 2 is immutable (frozen): validate it once, not for every vehicle of a sweep
    return VehicleParameters()


_PAPER_CARBODY = Carbody()


class _PaperDamper:
    """The default of ``damper=``: no damper given, so the paper's Maxwell(1e7, 5e5)."""

    __slots__ = ()

    def __repr__(self) -> str:  # what the signature shows in help() and the API pages
        return "Maxwell(1e7, 5e5)"

    def __reduce__(self):  # one instance, also after pickling (worker processes)
        return "_DEFAULT"


_DEFAULT = _PaperDamper()


@dataclass(frozen=True, eq=False, init=False)
class Vehicle:
    """A fully specified vehicle: parameters, carbody model, anti-yaw dampers, output points.

    Parameters
    ----------
    params : VehicleParameters, optional
        Inertia, suspension and geometry (Table 2 by default).
    damper : DamperModel, control.StateSpace or None
        Constitutive law of each anti-yaw damper (default ``Maxwell(k=1e7, c=5e5)``);
        ``None`` means the vehicle has no anti-yaw dampers. Any StateSpace with inputs
        ``delta, delta_dot`` and output ``F`` is accepted (see :mod:`ayd_ss.dampers`).
    alpha : float, optional
        Deprecated: the mounting angle in radians. Use ``alpha_deg``.
    alpha_deg : float
        Mounting angle of the dampers to the horizontal, degrees in ``[0, 90]``
        (default 10). Keyword only.
    carbody : Carbody, optional
        Rigid, or with 1 (default, the paper's model) to 4 bending modes. Keyword only.
    points : sequence of Point, optional
        Output points on the carbody; default ``C`` (``x = 0``), ``B1`` (``+ac``) and
        ``B2`` (``-ac``), which follow ``params.ac``. Keyword only.

    Attributes
    ----------
    alpha : float
        The mounting angle in radians (read-only, from ``alpha_deg``).

    Notes
    -----
    ``dataclasses.replace(vehicle, damper=..., alpha_deg=...)`` keeps the parameters,
    carbody and points; sweeps that change only the damper reuse the cached parts of the
    description (:mod:`ayd_ss.model.layout`).

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> veh = Vehicle.from_paper(k=1e7, c=5e5, alpha_deg=10.0)
    >>> sys = veh.system()
    >>> sys.nstates, sys.input_labels[:2], sys.output_labels[:3]
    (18, ['z_w1', 'z_w2'], ['a_C', 'a_B1', 'a_B2'])
    >>> from ayd_ss import Carbody, Point
    >>> veh = Vehicle(damper=None, carbody=Carbody(bending_modes=2),
    ...               points=[Point("C", 0.0), Point("end", 13.2)])
    >>> veh.system().output_labels
    ['a_C', 'a_end', 'w_C', 'w_end']
    """

    params: VehicleParameters = field(default_factory=_table2)
    damper: DamperModel | ct.StateSpace | None = field(default_factory=lambda: Maxwell(1e7, 5e5))
    alpha_deg: float = 10.0
    carbody: Carbody = field(default_factory=lambda: _PAPER_CARBODY)
    points: tuple[Point, ...] | None = None

    def __init__(
        self,
        params: VehicleParameters | None = None,
        damper: DamperModel | ct.StateSpace | None = _DEFAULT,  # type: ignore[assignment]
        alpha: float | None = None,
        *,
        alpha_deg: float | None = None,
        carbody: Carbody | None = None,
        points=None,
    ) -> None:
        setattr_ = object.__setattr__
        if params is None:
            params = _table2()
        elif not isinstance(params, VehicleParameters):
            raise ValueError(
                f"params={params!r} is not allowed: expected a VehicleParameters")
        alpha_deg = mounting_angle_deg(alpha_deg, alpha, "Vehicle")  # degrees at the edge
        if carbody is None:
            carbody = _PAPER_CARBODY
        elif not isinstance(carbody, Carbody):
            raise ValueError(f"carbody={carbody!r} is not allowed: expected a Carbody, e.g. "
                             "Carbody(bending_modes=0) for a rigid carbody")
        if points is not None:
            points = check_points(points, params)
        if damper is _DEFAULT:
            damper = Maxwell(1e7, 5e5)
        elif damper is not None:
            law_matrices(damper, what="damper")  # signals and stability, fail early
            warn_if_not_passive(damper)
        setattr_(self, "params", params)
        setattr_(self, "damper", damper)
        setattr_(self, "alpha_deg", alpha_deg)
        setattr_(self, "carbody", carbody)
        setattr_(self, "points", points)

    def __getstate__(self) -> dict:
        # pickle (worker processes) without the cached builds: they hold read-only mappings
        state = dict(self.__dict__)
        state.pop("description", None)
        state.pop("matrices", None)
        return state

    @property
    def alpha(self) -> float:
        """Mounting angle of the anti-yaw dampers, rad (read-only; from ``alpha_deg``)."""
        return math.radians(self.alpha_deg)

    @classmethod
    def from_paper(
        cls,
        k: float | None = None,
        c: float | None = None,
        alpha_deg: float = 10.0,
        *,
        anti_yaw: bool = True,
        params: VehicleParameters | None = None,
        damper: DamperModel | ct.StateSpace | None = None,
        carbody: Carbody | None = None,
        points=None,
    ) -> Vehicle:
        """The paper's vehicle with its anti-yaw dampers (user units: degrees).

        Parameters
        ----------
        k, c : float
            Maxwell stiffness (N/m, default 1e7) and damping (N s/m, default 5e5) of each
            anti-yaw damper.
        alpha_deg : float
            Mounting angle, degrees, in ``[0, 90]``.
        anti_yaw : bool
            ``False`` leaves the dampers out (``k`` and ``c`` are then ignored, but
            still checked).
        params : VehicleParameters, optional
        damper : DamperModel or control.StateSpace, optional
            Any damper law instead of the Maxwell ``k``, ``c`` (not together with them).
        carbody : Carbody, optional
        points : sequence of Point, optional

        Examples
        --------
        >>> from ayd_ss import Vehicle, Zener
        >>> veh = Vehicle.from_paper(damper=Zener(k0=1e5, k=1e7, c=5e5), alpha_deg=12.0)
        >>> veh.system().nstates
        18
        """
        alpha_deg = in_range("alpha_deg", alpha_deg, 0.0, 90.0, "deg")
        return cls(params or _table2(), paper_damper(k, c, damper, anti_yaw),
                   alpha_deg=alpha_deg, carbody=carbody, points=points)

    @classmethod
    def from_file(cls, path) -> Vehicle:
        """Read a vehicle file (TOML); see :func:`ayd_ss.load_vehicle`."""
        from ..io.vehicle_file import load_vehicle

        return load_vehicle(path)

    def to_file(self, path) -> None:
        """Write the vehicle as a TOML vehicle file; see :func:`ayd_ss.save_vehicle`."""
        from ..io.vehicle_file import save_vehicle

        save_vehicle(self, path)

    def to_toml(self) -> str:
        """The vehicle file's text (what :meth:`to_file` writes)."""
        from ..io.vehicle_file import vehicle_to_toml

        return vehicle_to_toml(self)

    @property
    def has_anti_yaw(self) -> bool:
        """Deprecated: ``damper is not None``."""
        from .._validation import warn_deprecated

        warn_deprecated("Vehicle.has_anti_yaw", "use Vehicle.damper is not None")
        return self.damper is not None

    def summary(self) -> dict:
        """Parameters, carbody modes, points and damper as plain data (``ayd-ss vehicle show``).

        Each bending mode lists the modal mass, stiffness and damping the model uses, the
        free carbody's frequency ``sqrt(k/m)/2pi`` and damping ratio ``c/(2 sqrt(k m))``.

        Examples
        --------
        >>> from ayd_ss import Vehicle
        >>> mode = Vehicle().summary()["carbody"]["modes"][0]
        >>> mode["coordinate"], round(mode["frequency_hz"], 2), round(mode["damping_ratio"], 4)
        ('Tc', 8.0, 0.015)
        """
        from dataclasses import asdict

        desc = self.description
        coords = {c.name: c for c in desc.coordinates}
        modes = []
        for n, name in enumerate(self.carbody.coordinate_names, 1):
            c = coords[name]
            modes.append({
                "number": n, "coordinate": name, "modal_mass": c.mass,
                "modal_stiffness": c.stiffness, "modal_damping": c.damping,
                "frequency_hz": math.sqrt(c.stiffness / c.mass) / (2.0 * math.pi),
                "damping_ratio": c.damping / (2.0 * math.sqrt(c.stiffness * c.mass)),
                "symmetric": n % 2 == 1,
            })
        if self.damper is None:
            damper = None
        elif isinstance(self.damper, DamperModel):
            damper = {**self.damper.to_dict(), "alpha_deg": self.alpha_deg}
        else:
            damper = {"model": "user StateSpace", "params": {}, "alpha_deg": self.alpha_deg}
        return {
            "parameters": asdict(self.params),
            "carbody": {"bending_modes": self.carbody.bending_modes,
                        "damping_ratios": (list(self.carbody.damping_ratios)
                                           if self.carbody.damping_ratios is not None
                                           else None),
                        "modes": modes},
            "points": [{"name": p.name, "x_m": p.xi, "label": p.label}
                       for p in desc.points],
            "wheelset_positions_m": list(desc.wheelset_positions),
            "anti_yaw_damper": damper,
            "states": len(self.matrices.states),
        }

    @cached_property
    def description(self) -> VehicleDescription:
        """The generic description (coordinates, elements, wheelsets, points)."""
        return reference_description(self.params, anti_yaw=self.damper, alpha=self.alpha,
                                     carbody=self.carbody, points=self.points)

    @cached_property
    def matrices(self) -> StateSpaceMatrices:
        """The fast numpy assembly (cached)."""
        return assemble(self.description)

    def system(self) -> ct.StateSpace:
        """The vehicle as a named StateSpace (numpy build)."""
        return to_statespace(self.matrices)

    def interconnect(self) -> ct.InterconnectedSystem:
        """The vehicle built with :func:`control.interconnect` from element subsystems."""
        return build_interconnect(self.description)

    def plot_layout(self, ax=None):
        """Draw this vehicle's model (:func:`ayd_ss.model.drawing.plot_layout`); the axes."""
        from .drawing import plot_layout
        return plot_layout(self, ax=ax)

    def _repr_html_(self) -> str:
        m = self.matrices
        if self.damper is None:
            damper = "none"
        elif isinstance(self.damper, DamperModel):
            damper = type(self.damper).__name__ + " " + ", ".join(
                f"{k}={_fmt(v)}" for k, v in self.damper.parameters().items())
        else:
            damper = (f"user StateSpace, {self.damper.nstates} state(s): "
                      f"{', '.join(self.damper.state_labels) or '-'}")
        n = self.carbody.bending_modes
        carbody = "rigid" if n == 0 else f"{n} bending mode{'s' if n > 1 else ''}"
        points = ", ".join(f"{p.name} ({p.xi:+.4g} m)" for p in self.description.points)
        rows = [
            ("anti-yaw damper", damper),
            ("mounting angle", f"{self.alpha_deg:.4g} deg"),
            ("carbody", carbody),
            ("points", points),
            ("states", f"{len(m.states)}: {', '.join(m.states)}"),
            ("inputs", ", ".join(m.inputs)),
            ("outputs", ", ".join(m.outputs)),
        ]
        return f"<b>Vehicle</b>{html_table(None, rows, row_headers=True)}"


def paper_damper(k: float | None, c: float | None, damper, anti_yaw: bool):
    """The anti-yaw damper of ``from_paper(k, c, damper=..., anti_yaw=...)``: Maxwell
    ``(k, c)`` (defaults 1e7 N/m, 5e5 N s/m), the given law, or None (``anti_yaw=False``).

    Shared by :meth:`Vehicle.from_paper` and the lateral model's ``from_paper``.
    """
    if damper is not None:
        if k is not None or c is not None:
            raise ValueError(f"damper={damper!r} is not allowed together with k/c: "
                             "expected either a damper law or the Maxwell k and c")
        if not anti_yaw:
            raise ValueError(f"damper={damper!r} is not allowed with anti_yaw=False: "
                             "expected one of them")
        return damper
    k = nonnegative("k", 1e7 if k is None else k, "N/m")
    c = nonnegative("c", 5e5 if c is None else c, "N s/m")
    return Maxwell(k=k, c=c) if anti_yaw else None


def _fmt(value) -> str:
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(f"{v:.4g}" for v in value) + ")"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def vehicle_system(
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    *,
    anti_yaw: bool = True,
    params: VehicleParameters | None = None,
    build: str = "numpy",
) -> ct.StateSpace:
    """Build the reference vehicle as a named StateSpace.

    Parameters
    ----------
    k, c, alpha_deg, anti_yaw, params
        As :meth:`Vehicle.from_paper`.
    build : {"numpy", "interconnect"}
        Which of the two (equal) builds to use.

    Returns
    -------
    control.StateSpace
        Inputs ``z_w1..z_w4, zdot_w1..zdot_w4`` (m, m/s); outputs ``a_C, a_B1, a_B2``
        (m/s^2) and ``w_C, w_B1, w_B2`` (m).
    """
    veh = Vehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw, params=params)
    if build == "numpy":
        return veh.system()
    if build == "interconnect":
        return veh.interconnect()
    raise ValueError(f"build={build!r} is not allowed: expected 'numpy' or 'interconnect'")
