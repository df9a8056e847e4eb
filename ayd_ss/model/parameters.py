"""Vehicle parameters: the paper's Table 2, in SI units, validated at construction."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from .._validation import as_float, in_range, positive

__all__ = ["VehicleParameters", "GRAVITY", "PARAMETER_RANGES"]

GRAVITY = 9.81
"""Standard gravity used by the static-deflection helpers, m/s^2."""


def two_bogie_wheelsets(ac: float, ab: float) -> tuple[float, float, float, float]:
    """Wheelset coordinates (m, forward positive, front first) of two two-axle bogies at
    ``+-ac`` with half wheelbase ``ab`` (the vertical and the lateral model share them)."""
    return (ac + ab, ac - ab, -ac + ab, -ac - ab)


def delays_behind_leading(positions, speed: float) -> tuple[float, ...]:
    """Track delays (s) of wheelsets at ``positions`` (m, front first) behind the first one,
    at ``speed`` (m/s, > 0)."""
    v = positive("speed", speed, "m/s")
    return tuple((positions[0] - x) / v for x in positions)


PARAMETER_RANGES: dict[str, tuple[float, float, str]] = {
    "mc": (1e3, 2e5, "kg"), "Jc": (1e3, 1e8, "kg m^2"),
    "mb": (1e2, 5e4, "kg"), "Jb": (10.0, 1e5, "kg m^2"),
    "EI": (1e8, 1e17, "N m^2"), "Lc": (5.0, 50.0, "m"),
    "ac": (0.5, 25.0, "m"), "ab": (0.3, 3.0, "m"), "h": (0.0, 5.0, "m"), "b": (0.0, 10.0, "m"),
    "k_secondary_bogie": (1e4, 1e8, "N/m"), "c_secondary_bogie": (0.0, 1e6, "N s/m"),
    "k_primary_bogie": (1e5, 1e9, "N/m"), "c_primary_bogie": (0.0, 1e6, "N s/m"),
    "mm": (1e2, 1e6, "kg"), "km": (1e4, 1e15, "N/m"), "cm": (0.0, 1e7, "N s/m"),
}
"""Allowed closed range ``(lo, hi, unit)`` of each :class:`VehicleParameters` field, SI
(the table in its Notes says why each is as wide as it is)."""


@dataclass(frozen=True)
class VehicleParameters:
    """Inertial, suspension and geometric parameters of the reference vehicle.

    Defaults are Table 2 of Dumitriu & Stanica (2020), in SI units. The suspension
    values are stored as the table gives them (per bogie); the per-element values
    used by the model are derived properties (:attr:`k_primary`, :attr:`c_primary`,
    :attr:`k_secondary`, :attr:`c_secondary`).

    Parameters
    ----------
    mc, Jc : float
        Carbody mass (kg) and pitch inertia (kg m^2).
    mb, Jb : float
        Bogie suspended mass (kg) and pitch inertia (kg m^2).
    EI : float
        Carbody bending stiffness (N m^2).
    Lc : float
        Carbody length (m).
    ac, ab : float
        Half the bogie pivot spacing and half the bogie wheelbase (m).
    h : float
        Distance from the carbody neutral fibre down to the anti-yaw damper brackets (m).
    b : float
        Distance from a bracket to its bogie's secondary-suspension point (m).
    k_secondary_bogie, c_secondary_bogie : float
        Secondary suspension per bogie, ``2 kzc`` (N/m) and ``2 czc`` (N s/m).
    k_primary_bogie, c_primary_bogie : float
        Primary suspension per bogie, ``4 kzb`` (N/m) and ``4 czb`` (N s/m).
    mm, km : float or None
        Bending modal mass (kg) and stiffness (N/m). ``None`` (default) computes them
        from ``EI``, ``mc`` and ``Lc`` (see :mod:`ayd_ss.model.bending`).
    cm : float
        Bending modal damping (N s/m); structural damping, given.

    Notes
    -----
    Allowed ranges (:data:`PARAMETER_RANGES`), closed intervals, wide enough for any
    railway vehicle and narrow enough to refuse a typing error:

    =====================  ==================  ==============================================
    field                  range               why
    =====================  ==================  ==============================================
    ``mc``                 1e3 .. 2e5 kg       light rail module (a few t) to a heavy
                                               locomotive body (about 120 t)
    ``Jc``                 1e3 .. 1e8 kg m^2   ``mc Lc^2 / 12`` over those masses and lengths
    ``mb``                 1e2 .. 5e4 kg       tram bogie frame to a three-axle locomotive
                                               bogie with its motors
    ``Jb``                 10 .. 1e5 kg m^2    ``mb x`` (half wheelbase)^2 over those bogies
    ``EI``                 1e8 .. 1e17 N m^2   1e8: first bending mode of a 26 m, 34 t car at
                                               1.4 Hz (real cars: 7-12 Hz); 1e17: far into the
                                               rigid limit (1e15 puts mode 1 at 8 kHz)
    ``Lc``                 5 .. 50 m           short tram module to an articulated double deck
    ``ac``                 0.5 .. 25 m         (and ``ab < ac``, ``ac + ab <= Lc/2``)
    ``ab``                 0.3 .. 3 m          bogie wheelbases of 0.6 .. 6 m (real: 1.8-3.5)
    ``h``                  0 .. 5 m            (and ``h <= Lc``) below the carbody's fibre
    ``b``                  0 .. 10 m           exclusive of 0 (and ``b < ac``,
                                               ``ac + b <= Lc/2``)
    ``k_secondary_bogie``  1e4 .. 1e8 N/m      air springs (0.3 MN/m each) to stiff steel
                                               locomotive springs, with margin
    ``c_secondary_bogie``  0 .. 1e6 N s/m      undamped to ten times a stiff damper
    ``k_primary_bogie``    1e5 .. 1e9 N/m      soft passenger to stiff freight axleboxes
    ``c_primary_bogie``    0 .. 1e6 N s/m      undamped to ten times a stiff damper
    ``mm``                 1e2 .. 1e6 kg       when given: the order of ``mc``, either way
    ``km``                 1e4 .. 1e15 N/m     when given: mode 1 from 0.1 Hz to the rigid
                                               limit of ``EI``
    ``cm``                 0 .. 1e7 N s/m      structural damping, up to critical and more
    =====================  ==================  ==============================================

    Raises
    ------
    ValueError
        At construction, naming the field, when a value is non-finite or out of the
        physical range, or when the geometry is inconsistent.

    Examples
    --------
    >>> from ayd_ss import VehicleParameters
    >>> p = VehicleParameters()
    >>> p.k_primary          # per wheelset, from 4 kzb = 4.4 MN/m per bogie
    2200000.0
    >>> p.with_(cm=0.0).cm
    0.0
    """

    mc: float = 34_000.0
    Jc: float = 1_963_840.0
    mb: float = 3_200.0
    Jb: float = 2_048.0
    EI: float = 3.158e9
    Lc: float = 26.4
    ac: float = 9.5
    ab: float = 1.28
    h: float = 1.6
    b: float = 1.0
    k_secondary_bogie: float = 1.2e6
    c_secondary_bogie: float = 34.28e3
    k_primary_bogie: float = 4.4e6
    c_primary_bogie: float = 52.21e3
    mm: float | None = None
    km: float | None = None
    cm: float = 53.117e3

    def __post_init__(self) -> None:
        for name, (lo, hi, unit) in PARAMETER_RANGES.items():
            value = getattr(self, name)
            if value is None and name in ("mm", "km"):
                continue  # computed from EI, mc and Lc
            if name == "b":
                value = positive(name, value, unit)  # 0 is a bracket on the suspension point
            object.__setattr__(self, name, in_range(name, value, lo, hi, unit))

        half = self.Lc / 2.0
        if self.ab >= self.ac:
            raise ValueError(
                f"ab={self.ab:g} m is not allowed: expected 0 < ab < ac={self.ac:g} m "
                "(the bogies would overlap)"
            )
        if self.ac + self.ab > half:
            raise ValueError(
                f"ac+ab={self.ac + self.ab:g} m is not allowed: the outer wheelsets must lie "
                f"within the carbody, ac+ab <= Lc/2={half:g} m"
            )
        if self.b >= self.ac:
            raise ValueError(
                f"b={self.b:g} m is not allowed: expected 0 < b < ac={self.ac:g} m "
                "(the inner bracket must stay on its own half of the carbody)"
            )
        if self.ac + self.b > half:
            raise ValueError(
                f"ac+b={self.ac + self.b:g} m is not allowed: the outer bracket must lie on "
                f"the carbody, ac+b <= Lc/2={half:g} m"
            )
        if self.h > self.Lc:
            raise ValueError(f"h={self.h:g} m is not allowed: expected 0 <= h <= Lc={self.Lc:g} m")

    # -- per-element values, derived from the table ---------------------------------------
    @property
    def k_primary(self) -> float:
        """Primary stiffness per wheelset, ``2 kzb`` (N/m)."""
        return self.k_primary_bogie / 2.0

    @property
    def c_primary(self) -> float:
        """Primary damping per wheelset, ``2 czb`` (N s/m)."""
        return self.c_primary_bogie / 2.0

    @property
    def k_secondary(self) -> float:
        """Secondary stiffness per bogie, ``2 kzc`` (N/m)."""
        return self.k_secondary_bogie

    @property
    def c_secondary(self) -> float:
        """Secondary damping per bogie, ``2 czc`` (N s/m)."""
        return self.c_secondary_bogie

    @property
    def rho(self) -> float:
        """Carbody mass per unit length (kg/m)."""
        return self.mc / self.Lc

    @property
    def wheelset_positions(self) -> tuple[float, float, float, float]:
        """Longitudinal wheelset coordinates ``xi_w`` (m), front first."""
        return two_bogie_wheelsets(self.ac, self.ab)

    def delays(self, speed: float) -> tuple[float, float, float, float]:
        """Wheelset delays ``tau_j`` (s) behind wheelset 1 at ``speed`` (m/s)."""
        return delays_behind_leading(self.wheelset_positions, speed)  # type: ignore[return-value]

    def with_(self, **changes: float | None) -> VehicleParameters:
        """Return a copy with some fields changed (validated again)."""
        names = {f.name for f in fields(self)}
        for key in changes:
            if key not in names:
                raise ValueError(
                    f"{key}={changes[key]!r} is not allowed: unknown parameter; expected one "
                    f"of {', '.join(sorted(names))}"
                )
        return replace(self, **changes)

    def static_deflection(self, g: float = GRAVITY) -> float:
        """Hand-calculation static deflection of the carbody at the pivots under its weight (m).

        Each bogie carries half the carbody weight through its secondary suspension and
        then its primary suspension (two wheelsets); the springs are in series. (The
        carbody centre sits lower still, by the static bending ``X(ac) Tc``.)
        """
        g = as_float("g", g)
        load = self.mc * g / 2.0
        return load / self.k_secondary + load / self.k_primary_bogie

    @property
    def alpha_limits(self) -> tuple[float, float]:
        """Allowed anti-yaw damper mounting angles (rad): ``[0, pi/2]``."""
        return (0.0, math.pi / 2.0)
