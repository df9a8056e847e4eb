"""Lateral parameters of a passenger coach with anti-yaw dampers (SI units).

The default set combines two published sources:

* Dumitriu & Stanica (2020), *Appl. Sci.* 10, 8167, Table 2 (the paper the vertical model
  follows): carbody mass ``mc = 34000 kg``, bogie mass ``mb = 3200 kg``, pivot spacing
  ``2 ac = 19 m`` and wheelbase ``2 ab = 2.56 m``. The paper gives the carbody pitch inertia
  only (1 963 840 kg m^2); the yaw inertia is taken equal to it (slender carbody: the two
  inertias differ by the width term, a few per cent).
* Iwnicki, S. (1998), "Manchester benchmarks for rail vehicle simulation", *Vehicle System
  Dynamics* 30(3-4), 295-313, doi:10.1080/00423119808969454, vehicle 1 (a passenger coach
  with the same 19 m / 2.56 m geometry): wheelset mass 1813 kg and yaw inertia 1120 kg m^2,
  bogie-frame yaw inertia 3067 kg m^2, primary longitudinal / lateral stiffness 31.391 /
  3.884 MN/m per axlebox at 1.0 m lateral semi-spacing, secondary longitudinal and lateral
  stiffness 160 kN/m per side at 1.0 m semi-spacing, wheel radius 0.46 m. (The benchmark's
  vertical data, 32000 kg / 1.97e6 kg m^2 / 2615 kg / 1813 kg / 1.2 MN/m per axlebox, are
  reproduced in the TTB-2D toolbox, github.com/DanielCanteroNTNU/TTB-2D,
  ``TrainProp_Manchester_BenchMark.m``, which cites the paper. The paper itself could not
  be read; every lateral value above (1813 kg, 1120 and 3067 kg m^2, 31.391 and
  3.884 MN/m per axlebox at 1.0 m, 0.16 MN/m per side at 1.0 m, 0.46 m) appears, with the
  same masses and pitch inertias, in the 3-D model of github.com/wangjianbin123/OpenVSD,
  ``openvsdDlg.cpp``, which does not name its source; that model has 1.22 MN/m vertically.)

Values that neither source gives, chosen and stated here:

* equivalent conicity ``lam = 0.15`` (a moderate in-service value for a worn-in profile);
  half the contact-point distance ``l0 = 0.75 m`` (1.5 m contact-point spacing on standard
  gauge);
* Kalker coefficients ``f11 = 11.9 MN``, ``f22 = 10.6 MN`` per wheel: ``f_ij = G a b C_ij``
  with ``G = 80 GPa``, a Hertzian contact area ``a b = 3.6e-5 m^2`` (about 55 kN wheel load,
  0.46 m wheel, 0.3 m rail crown) and Kalker's ``C11 = 4.12``, ``C22 = 3.67`` for
  ``a/b = 1``, ``nu = 0.25`` (Kalker 1967, table of creep coefficients); spin ``f23 = f33 =
  0`` (off unless given);
* secondary lateral damping 32 kN s/m per bogie (one lateral damper); primary longitudinal
  and lateral damping and secondary yaw damping zero. These are choices, not the
  benchmark's: the OpenVSD model above, otherwise matching it, has 15 and 2 kN s/m per
  axlebox (primary longitudinal, lateral) and 25 and 32 kN s/m per side (secondary
  longitudinal, lateral), unverified against the paper;
* anti-yaw dampers: lateral offset ``d_a = 1.3 m`` from the vehicle centre line (a typical
  bracket position outside the bogie frame).

The carbody length ``Lc = 26.4 m`` is the vertical model's (Table 2): one coach, one
length. It does not enter the lateral dynamics; it bounds where output points may lie
(:func:`~ayd_ss.model.layout.check_points`), as for the vertical model.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

from .._validation import in_range, nonnegative, positive
from ..model.parameters import (
    PARAMETER_RANGES,
    VehicleParameters,
    delays_behind_leading,
    two_bogie_wheelsets,
)

__all__ = ["LateralParameters", "lateral_parameters_from_mapping", "GRAVITY", "SHARED_FIELDS"]

GRAVITY = 9.81
"""Standard gravity for the (optional) gravitational stiffness, m/s^2."""

SHARED_FIELDS = ("mc", "mb", "ac", "ab", "Lc")
"""Fields the lateral model shares with :class:`~ayd_ss.VehicleParameters`: one vehicle has
one set of masses and one geometry, so a vehicle file gives them once, in ``[parameters]``."""

_BOOL_FIELDS = ("gravitational_stiffness",)
_NONNEG_FIELDS = ("f23", "f33", "kpx", "cpx", "kpy", "cpy", "ksy", "csy", "kspsi", "cspsi")


@dataclass(frozen=True)
class LateralParameters:
    """Inertia, contact, suspension and geometry of the lateral model (SI units).

    Parameters
    ----------
    mw, Iwz : float
        Wheelset mass (kg) and yaw inertia (kg m^2).
    mb, Ibz : float
        Bogie-frame mass (kg) and yaw inertia (kg m^2).
    mc, Icz : float
        Carbody mass (kg) and yaw inertia (kg m^2).
    ac, ab : float
        Half the bogie pivot spacing and half the bogie wheelbase (m).
    r0 : float
        Nominal wheel rolling radius (m).
    l0 : float
        Half the distance between the two wheel-rail contact points (m).
    conicity : float
        Equivalent conicity ``lam`` (-), > 0.
    f11, f22 : float
        Kalker longitudinal and lateral creep coefficients per wheel (N).
    f23, f33 : float
        Kalker lateral/spin (N m) and spin (N m^2) coefficients per wheel; 0 (default)
        leaves the spin creepage out.
    gravitational_stiffness : bool
        ``True`` adds the lateral gravitational stiffness ``W lam / l0`` per wheelset
        (``W`` its axle load, :attr:`axle_load`); ``False`` (default) leaves it out.
    kpx, cpx : float
        Primary longitudinal stiffness (N/m) and damping (N s/m) per axlebox.
    kpy, cpy : float
        Primary lateral stiffness and damping per axlebox.
    dp : float
        Lateral semi-spacing of the primary axleboxes (m).
    ksy, csy : float
        Secondary lateral stiffness (N/m) and damping (N s/m) per bogie (both sides).
    kspsi, cspsi : float
        Secondary yaw stiffness (N m/rad) and damping (N m s/rad) per bogie, bogie to
        carbody (``2 kx ds^2`` of longitudinal springs ``kx`` at semi-spacing ``ds``).
    d_a : float
        Lateral offset of each anti-yaw damper from the centre line (m).
    Lc : float
        Carbody length (m), in the vertical model's range (5 to 50 m), with the outer
        wheelsets under the carbody (``ac + ab <= Lc/2``). It bounds the output points
        (:class:`~ayd_ss.lateral.LateralVehicle` ``points=``); default 26.4, the vertical
        model's (Table 2).

    Examples
    --------
    >>> from ayd_ss.lateral import LateralParameters
    >>> p = LateralParameters()
    >>> round(p.klingel_wavelength, 2)
    9.53
    """

    mw: float = 1813.0
    Iwz: float = 1120.0
    mb: float = 3200.0
    Ibz: float = 3067.0
    mc: float = 34000.0
    Icz: float = 1963840.0
    ac: float = 9.5
    ab: float = 1.28
    r0: float = 0.46
    l0: float = 0.75
    conicity: float = 0.15
    f11: float = 11.9e6
    f22: float = 10.6e6
    f23: float = 0.0
    f33: float = 0.0
    gravitational_stiffness: bool = False
    kpx: float = 31.391e6
    cpx: float = 0.0
    kpy: float = 3.884e6
    cpy: float = 0.0
    dp: float = 1.0
    ksy: float = 0.32e6
    csy: float = 32e3
    kspsi: float = 0.32e6
    cspsi: float = 0.0
    d_a: float = 1.3
    Lc: float = 26.4

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in _BOOL_FIELDS:
                if not isinstance(v, bool):
                    raise ValueError(f"{f.name}={v!r} is not allowed: expected true or false")
                continue
            if f.name == "Lc":  # the vertical model's range: one coach, one rule
                lo, hi, unit = PARAMETER_RANGES["Lc"]
                object.__setattr__(self, "Lc", in_range("Lc", v, lo, hi, unit))
                continue
            check = nonnegative if f.name in _NONNEG_FIELDS else positive
            object.__setattr__(self, f.name, check(f.name, v))
        if self.ab >= self.ac:
            raise ValueError(f"ab={self.ab:g} is not allowed: expected a value < ac={self.ac:g}")
        if self.ac + self.ab > self.Lc / 2.0:
            raise ValueError(
                f"ac+ab={self.ac + self.ab:g} m is not allowed: the outer wheelsets must lie "
                f"within the carbody, ac+ab <= Lc/2={self.Lc / 2.0:g} m")

    @property
    def axle_load(self) -> float:
        """Static load of one wheelset on the rails, N (carbody/4 + bogie/2 + wheelset)."""
        return GRAVITY * (self.mc / 4.0 + self.mb / 2.0 + self.mw)

    @property
    def k_gravity(self) -> float:
        """Lateral gravitational stiffness per wheelset, N/m (0 unless switched on)."""
        if not self.gravitational_stiffness:
            return 0.0
        return self.axle_load * self.conicity / self.l0

    @property
    def klingel_wavelength(self) -> float:
        """Free-wheelset kinematic wavelength ``2 pi sqrt(r0 l0 / lam)``, m."""
        return 2.0 * math.pi * math.sqrt(self.r0 * self.l0 / self.conicity)

    @property
    def bogie_wavelength(self) -> float:
        """Rigid-bogie kinematic wavelength ``L_w sqrt(1 + (f22/f11)(ab/l0)^2)``, m."""
        return self.klingel_wavelength * math.sqrt(
            1.0 + (self.f22 / self.f11) * (self.ab / self.l0) ** 2)

    @property
    def wheelset_positions(self) -> tuple[float, float, float, float]:
        """Longitudinal coordinates of wheelsets 1..4 (m, forward positive)."""
        return two_bogie_wheelsets(self.ac, self.ab)

    def delays(self, speed: float) -> tuple[float, float, float, float]:
        """Track delays ``(0, 2ab, 2ac, 2ac+2ab)/V`` of each wheelset (s) at ``speed`` m/s."""
        return delays_behind_leading(self.wheelset_positions, speed)  # type: ignore[return-value]

    def with_(self, **changes) -> LateralParameters:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)


def lateral_parameters_from_mapping(mapping: Mapping, source: str = "vehicle file", *,
                                    vertical: VehicleParameters | None = None
                                    ) -> LateralParameters:
    """Build :class:`LateralParameters` from a ``[lateral]`` table (missing keys: defaults).

    Parameters
    ----------
    mapping : mapping of str to number or bool
        Keys are the field names of :class:`LateralParameters`, values in SI units.
    source : str
        Named in error messages (e.g. the file path).
    vertical : VehicleParameters, optional
        The same vehicle's ``[parameters]``. The shared quantities (:data:`SHARED_FIELDS`:
        ``mc``, ``mb``, ``ac``, ``ab``, ``Lc``) are then taken from it; a table value that
        differs from it is refused.

    Returns
    -------
    LateralParameters

    Raises
    ------
    ValueError
        One line naming the source, the key, its value and what is allowed.

    Examples
    --------
    >>> p = lateral_parameters_from_mapping({"conicity": 0.2, "d_a": 1.2}, "coach.toml")
    >>> p.conicity, p.d_a
    (0.2, 1.2)
    >>> from ayd_ss import VehicleParameters
    >>> lateral_parameters_from_mapping({}, vertical=VehicleParameters(mc=45000.0)).mc
    45000.0
    >>> lateral_parameters_from_mapping({"lambda": 0.2}, "coach.toml")
    Traceback (most recent call last):
    ...
    ValueError: coach.toml: [lateral] key 'lambda' is not allowed: expected one of mw, Iwz, ...
    """
    if not isinstance(mapping, Mapping):
        raise ValueError(f"{source}: [lateral]={mapping!r} is not allowed: expected a table")
    names = [f.name for f in fields(LateralParameters)]
    for key in mapping:
        if key not in names:
            raise ValueError(f"{source}: [lateral] key {key!r} is not allowed: expected one of "
                             f"{', '.join(names)}")
    values = {}
    for key, value in mapping.items():
        if key not in _BOOL_FIELDS and (isinstance(value, bool)
                                         or not isinstance(value, (int, float))):
            raise ValueError(f"{source}: [lateral] {key}={value!r} is not allowed: expected a "
                             "number (SI units)")
        values[key] = float(value) if key not in _BOOL_FIELDS else value
    if vertical is not None:
        for key in SHARED_FIELDS:
            shared = float(getattr(vertical, key))
            if key in values and values[key] != shared:
                raise ValueError(
                    f"{source}: lateral.{key}={mapping[key]!r} is not allowed: it contradicts "
                    f"the vehicle's {key}={shared!r} ([parameters], Table 2 where omitted); "
                    f"expected {', '.join(SHARED_FIELDS)} once, in [parameters]")
            values[key] = shared
    try:
        return LateralParameters(**values)
    except ValueError as exc:
        raise ValueError(f"{source}: [lateral] {exc}") from None
