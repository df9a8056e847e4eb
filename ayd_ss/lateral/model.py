"""Linear lateral model of the coach: bodies, kinematic rows, constitutive laws, creep.

Derivation and sign conventions: ``docs/model.md`` (the lateral model). In short (SI units):

* axes: ``x`` forward (direction of travel), ``y`` to the left, ``z`` up; yaw ``psi``
  positive anticlockwise seen from above. A point at ``(x, y)`` of a body with lateral
  displacement ``y_B`` and yaw ``psi_B`` moves laterally by ``y_B + x psi_B`` and
  longitudinally by ``-y psi_B``.
* 14 coordinates: ``y_wj, psi_wj`` (wheelsets j = 1..4, front to rear), ``y_bi, psi_bi``
  (bogies i = 1, 2), ``y_c, psi_c`` (carbody). Roll is not modelled.
* suspension: :class:`~ayd_ss.model.elements.Element` objects (kinematic row ``G``,
  constitutive law), assembled by :func:`ayd_ss.model.assembly.assemble`, each adding
  ``-G^T F``;
* wheel-rail contact (per wheelset, both wheels; linear Kalker): creepages
  ``xi = S q'/V + R q - T y_t`` and generalised forces ``Q = -S^T K xi`` (+ optional
  gravitational stiffness). ``R != S``: the contact is not an element (not reciprocal).
* input: the lateral alignment ``yt_wj`` under each wheelset (m); outputs: carbody lateral
  acceleration ``ay_<point>`` (m/s^2) and displacement ``y_<point>`` (m) at each output
  point (:class:`~ayd_ss.model.layout.Point`, default C, B1, B2). A point at ``x`` moves
  laterally by ``y_c + x psi_c`` (the carbody is rigid in the lateral plane).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .._deprecation import warn_renamed
from .._lazy import control as ct
from .._units import kmh_to_ms, mounting_angle_deg
from .._validation import positive
from ..dampers import DamperModel, KelvinVoigt, Maxwell
from ..dampers._base import law_matrices
from ..dampers.passivity import warn_if_not_passive
from ..excitation.delays import PadeSettings, wheelset_delay_matrices
from ..model.assembly import assemble
from ..model.elements import Coordinate, Element, OutputPoint, VehicleDescription
from ..model.layout import Point, check_points, default_points
from ..model.vehicle import _DEFAULT, paper_damper  # the vertical model's damper defaults
from .parameters import LateralParameters

__all__ = ["LateralVehicle", "lateral_description", "lateral_system", "COORDINATES",
           "POINTS"]

WHEELSETS = ("w1", "w2", "w3", "w4")
BOGIES = ("b1", "b2")
COORDINATES = tuple(
    [n for w in WHEELSETS for n in (f"y_{w}", f"psi_{w}")]
    + [n for b in BOGIES for n in (f"y_{b}", f"psi_{b}")] + ["y_c", "psi_c"])
"""Generalised coordinates, in state order (m and rad)."""
POINTS = ("C", "B1", "B2")
"""Names of the default output points: centre, above bogie 1 (front), above bogie 2 (rear)
(:func:`~ayd_ss.model.layout.default_points`, as for the vertical model)."""


def lateral_description(p: LateralParameters, damper: DamperModel | ct.StateSpace | None,
                        alpha: float, points: tuple[Point, ...] | None = None
                        ) -> VehicleDescription:
    """The suspension of the lateral model as a :class:`VehicleDescription`.

    The wheel-rail contact is not part of it (see :meth:`LateralVehicle.matrices`).

    Parameters
    ----------
    p : LateralParameters
    damper : DamperModel, control.StateSpace or None
        Law of each anti-yaw damper (``None``: no anti-yaw dampers).
    alpha : float
        Mounting angle to the horizontal in rad (SI, as the vertical model's layout builder;
        :class:`LateralVehicle` takes ``alpha_deg`` in degrees and converts once); the
        longitudinal component ``cos alpha`` acts in the lateral model.
    points : tuple of Point, optional
        Output points (default C, B1, B2 at ``0``, ``+ac``, ``-ac``); validated by the
        caller (:class:`LateralVehicle` runs :func:`~ayd_ss.model.layout.check_points`).
        Each point's row is ``y_c + x psi_c``.

    Returns
    -------
    VehicleDescription

    Examples
    --------
    >>> from ayd_ss.lateral import LateralParameters, lateral_description
    >>> from ayd_ss.model.layout import Point
    >>> d = lateral_description(LateralParameters(), None, 0.0, (Point("seat", 5.0),))
    >>> d.points[0].name, dict(d.points[0].row)
    ('seat', {'y_c': 1.0, 'psi_c': 5.0})
    """
    xw = p.wheelset_positions
    xb = (p.ac, -p.ac)
    coords = []
    for j, w in enumerate(WHEELSETS):
        coords += [Coordinate(f"y_{w}", p.mw, body=f"wheelset{j + 1}",
                              description="wheelset lateral displacement"),
                   Coordinate(f"psi_{w}", p.Iwz, body=f"wheelset{j + 1}",
                              description="wheelset yaw")]
    for i, b in enumerate(BOGIES):
        coords += [Coordinate(f"y_{b}", p.mb, body=f"bogie{i + 1}",
                              description="bogie lateral displacement"),
                   Coordinate(f"psi_{b}", p.Ibz, body=f"bogie{i + 1}", description="bogie yaw")]
    coords += [Coordinate("y_c", p.mc, body="carbody", description="carbody lateral"),
               Coordinate("psi_c", p.Icz, body="carbody", description="carbody yaw")]

    primary_y = KelvinVoigt(k=2.0 * p.kpy, c=2.0 * p.cpy)
    primary_x = KelvinVoigt(k=p.kpx, c=p.cpx)
    secondary_y = KelvinVoigt(k=p.ksy, c=p.csy)
    secondary_psi = KelvinVoigt(k=p.kspsi, c=p.cspsi)
    elements = []
    for j, w in enumerate(WHEELSETS):
        i = 0 if j < 2 else 1
        b = BOGIES[i]
        dx = xw[j] - xb[i]  # wheelset offset from its bogie centre, +-ab
        # lateral: wheelset centre relative to the bogie point above it (both axleboxes)
        elements.append(Element(f"prim_y_{w}", {f"y_{w}": 1.0, f"y_{b}": -1.0,
                                                f"psi_{b}": -dx}, law=primary_y, group="primary"))
        # longitudinal, left (y = +dp) and right (y = -dp) axlebox: u = -y psi
        for side, s in (("L", 1.0), ("R", -1.0)):
            elements.append(Element(f"prim_x_{w}_{side}", {f"psi_{w}": -s * p.dp,
                                                           f"psi_{b}": s * p.dp},
                                    law=primary_x, group="primary"))
    for i, b in enumerate(BOGIES):
        elements.append(Element(f"sec_y_{b}", {f"y_{b}": 1.0, "y_c": -1.0, "psi_c": -xb[i]},
                                law=secondary_y, group="secondary"))
        elements.append(Element(f"sec_psi_{b}", {f"psi_{b}": 1.0, "psi_c": -1.0},
                                law=secondary_psi, group="secondary"))
        if damper is not None:
            ca = math.cos(alpha)
            # elongation = cos(alpha) (u_bogie - u_carbody) at y = +-d_a, u = -y psi
            for side, s in (("L", 1.0), ("R", -1.0)):
                elements.append(Element(
                    f"ayd_{b}_{side}", {f"psi_{b}": -s * p.d_a * ca, "psi_c": s * p.d_a * ca},
                    law=damper, group="anti_yaw"))
    # a point at x on the (laterally rigid) carbody: y = y_c + x psi_c
    out_points = tuple(
        OutputPoint(pt.name, {"y_c": 1.0, "psi_c": pt.x_m} if pt.x_m else {"y_c": 1.0},
                    pt.x_m, f"carbody {pt.label or pt.name} (x={pt.x_m:+g} m)", pt.label)
        for pt in (points if points is not None else default_points(p)))
    return VehicleDescription(tuple(coords), tuple(elements), WHEELSETS, out_points, xw)


def _contact_matrices(p: LateralParameters):
    """Per-wheelset contact blocks over ``(y, psi)``: ``S``, ``Kc`` (creep), ``R``, ``T``.

    Creepages ``xi = (xi_y, xi_x, phi)``: lateral ``y'/V - psi``; antisymmetric
    longitudinal ``l0 psi'/V + lam (y - y_t)/r0`` (the right wheel's, the left wheel has
    the opposite sign); spin ``psi'/V``. Forces ``F = -Kc xi`` on both wheels together
    (``F_y``, the longitudinal force on the right wheel ``F_x`` with moment arm ``l0``,
    spin moment ``M_z``), doing virtual work through ``S``.
    """
    lam_r = p.conicity / p.r0
    S = np.array([[1.0, 0.0], [0.0, p.l0], [0.0, 1.0]])
    R = np.array([[0.0, -1.0], [lam_r, 0.0], [0.0, 0.0]])
    T = np.array([0.0, lam_r, 0.0])
    Kc = 2.0 * np.array([[p.f22, 0.0, p.f23], [0.0, p.f11, 0.0], [-p.f23, 0.0, p.f33]])
    return S, Kc, R, T




@dataclass(frozen=True, eq=False, init=False)
class LateralVehicle:
    """The coach's lateral model at any speed: parameters, anti-yaw damper law, angle.

    Parameters
    ----------
    params : LateralParameters, optional
        Default :class:`LateralParameters`.
    damper : DamperModel, control.StateSpace or None
        Law of each of the four anti-yaw dampers (default ``Maxwell(k=1e7, c=5e5)``, as in
        the vertical model); ``None``: no anti-yaw dampers.
    alpha : float, optional
        Deprecated: the mounting angle in radians. Use ``alpha_deg``.
    alpha_deg : float
        Mounting angle of the dampers to the horizontal, degrees in ``[0, 90]``
        (default 10), as for :class:`~ayd_ss.model.vehicle.Vehicle`. Keyword only.
    points : sequence of Point, optional
        Output points on the carbody (:class:`~ayd_ss.model.layout.Point`, the vertical
        model's), checked as there (:func:`~ayd_ss.model.layout.check_points`: unique
        names, positions within ``params.Lc``); default ``C`` (``x = 0``), ``B1``
        (``+ac``) and ``B2`` (``-ac``), which follow ``params.ac``. Keyword only.

    Attributes
    ----------
    alpha : float
        The mounting angle in radians (read-only, from ``alpha_deg``).

    Notes
    -----
    The conventions of :class:`~ayd_ss.model.vehicle.Vehicle`: the constructors
    :meth:`from_paper` (Maxwell ``k``, ``c`` at ``alpha_deg``, or any ``damper``) and
    :meth:`from_file`; the mounting angle in degrees; the output points
    (``points=``, the same :class:`~ayd_ss.model.layout.Point` objects and checks); outputs
    and results keyed by the point names (by default ``C``, ``B1``, ``B2``; ``center``,
    ``front``, ``rear`` are accepted where a point is looked up). The user-facing methods
    :meth:`system`, :meth:`track_system` and :meth:`eigenvalues` take the running speed as
    ``speed_kmh`` (km/h, in (0, 600]), as the top-level functions do; :meth:`matrices` is
    the numpy kernel, in SI (m/s).

    Examples
    --------
    >>> from ayd_ss.lateral import LateralVehicle
    >>> sys = LateralVehicle().system(speed_kmh=200.0)
    >>> sys.nstates, sys.input_labels[0], sys.output_labels[:3]
    (32, 'yt_w1', ['ay_C', 'ay_B1', 'ay_B2'])
    >>> LateralVehicle(damper=None, alpha_deg=0.0).system(speed_kmh=200.0).nstates
    28
    >>> LateralVehicle.from_paper(1e7, 5e5, 10.0).system(speed_kmh=200.0).nstates
    32
    >>> from ayd_ss import Point
    >>> seats = [Point("C", 0.0), Point("seat_front", 12.0, "front seat")]
    >>> LateralVehicle(points=seats).system(speed_kmh=200.0).output_labels
    ['ay_C', 'ay_seat_front', 'y_C', 'y_seat_front']
    """

    params: LateralParameters = field(default_factory=LateralParameters)
    damper: DamperModel | ct.StateSpace | None = field(default_factory=lambda: Maxwell(1e7, 5e5))
    alpha_deg: float = 10.0
    points: tuple[Point, ...] | None = None

    def __init__(
        self,
        params: LateralParameters | None = None,
        damper: DamperModel | ct.StateSpace | None = _DEFAULT,  # type: ignore[assignment]
        alpha: float | None = None,
        *,
        alpha_deg: float | None = None,
        points=None,
    ) -> None:
        if params is None:
            params = LateralParameters()
        elif not isinstance(params, LateralParameters):
            raise ValueError(f"params={params!r} is not allowed: expected a "
                             "LateralParameters")
        alpha_deg = mounting_angle_deg(alpha_deg, alpha, "LateralVehicle")  # degrees at the edge
        if points is not None:
            points = check_points(points, params)
        if damper is _DEFAULT:
            damper = Maxwell(1e7, 5e5)
        elif damper is not None:
            law_matrices(damper, what="damper")  # signals and stability: fail early
            warn_if_not_passive(damper)
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "damper", damper)
        object.__setattr__(self, "alpha_deg", alpha_deg)
        object.__setattr__(self, "points", points)

    def __getstate__(self) -> dict:
        # pickle (worker processes) without the cached builds: they hold read-only mappings
        state = dict(self.__dict__)
        state.pop("description", None)
        state.pop("_base", None)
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
        params: LateralParameters | None = None,
        damper: DamperModel | ct.StateSpace | None = None,
        points=None,
    ) -> LateralVehicle:
        """The coach with its anti-yaw dampers (user units: degrees), as
        :meth:`Vehicle.from_paper <ayd_ss.model.vehicle.Vehicle.from_paper>`.

        Parameters
        ----------
        k, c, alpha_deg, anti_yaw, damper
            As for :meth:`Vehicle.from_paper <ayd_ss.model.vehicle.Vehicle.from_paper>`:
            Maxwell ``k`` (N/m, default 1e7) and ``c`` (N s/m, default 5e5), the angle
            in degrees, ``anti_yaw=False`` for none, or any damper law instead of ``k, c``.
        params : LateralParameters, optional
        points : sequence of Point, optional
            Output points (see :class:`LateralVehicle`).

        Examples
        --------
        >>> from ayd_ss.lateral import LateralVehicle
        >>> LateralVehicle.from_paper(anti_yaw=False).damper is None
        True
        >>> from ayd_ss import Point
        >>> veh = LateralVehicle.from_paper(points=[Point("end", -13.0, "rear end")])
        >>> veh.system(speed_kmh=160.0).output_labels
        ['ay_end', 'y_end']
        """
        return cls(params, paper_damper(k, c, damper, anti_yaw), alpha_deg=alpha_deg,
                   points=points)

    @classmethod
    def from_kc(cls, *, k: float = 1e7, c: float = 5e5, alpha_deg: float = 10.0,
                anti_yaw: bool = True, params: LateralParameters | None = None
                ) -> LateralVehicle:
        """Deprecated: :meth:`from_paper` (the same keywords)."""
        from .._validation import warn_deprecated

        warn_deprecated("LateralVehicle.from_kc", "use LateralVehicle.from_paper (the same "
                        "keywords)")
        return cls.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw, params=params)

    @classmethod
    def from_file(cls, path) -> LateralVehicle:
        """The lateral model of a vehicle file: its ``[lateral]`` table
        (:func:`~ayd_ss.io.vehicle_file.load_lateral`) with the file's anti-yaw damper,
        mounting angle and output points (``[[points]]``, the same points as the vertical
        model's; :func:`ayd_ss.load_vehicle`).

        Examples
        --------
        >>> from ayd_ss.lateral import LateralVehicle
        >>> lv = LateralVehicle.from_file("reference")
        >>> lv.params.conicity, lv.alpha_deg, [p.name for p in lv.description.points]
        (0.15, 10.0, ['C', 'B1', 'B2'])
        """
        from ..io.vehicle_file import load_lateral, load_vehicle

        vehicle = load_vehicle(path)
        return cls(load_lateral(path), vehicle.damper, alpha_deg=vehicle.alpha_deg,
                   points=vehicle.points)

    @cached_property
    def description(self) -> VehicleDescription:
        """The suspension description (see :func:`lateral_description`)."""
        return lateral_description(self.params, self.damper, self.alpha, self.points)

    @cached_property
    def _base(self):
        """Speed-independent matrices: suspension assembly plus the contact stiffness."""
        m = assemble(self.description)
        n = len(COORDINATES)
        A = np.array(m.A)
        masses = np.array([c.mass for c in self.description.coordinates])
        S, Kc, R, T = _contact_matrices(self.params)
        kq = -S.T @ Kc @ R  # (2, 2) on (y, psi)
        kq[0, 0] -= self.params.k_gravity
        cq = -S.T @ Kc @ S  # times 1/V
        bt = S.T @ Kc @ T
        bt[0] += self.params.k_gravity
        Kq = np.zeros((n, n))
        Cq = np.zeros((n, n))
        Bt = np.zeros((n, len(WHEELSETS)))
        for j in range(len(WHEELSETS)):
            s = slice(2 * j, 2 * j + 2)
            Kq[s, s] = kq
            Cq[s, s] = cq
            Bt[s, j] = bt
        A[n:2 * n, :n] += Kq / masses[:, None]
        B = np.zeros((A.shape[0], len(WHEELSETS)))
        B[n:2 * n] = Bt / masses[:, None]
        return A, B, Cq / masses[:, None], m

    def matrices(self, speed: float):
        """``(A, B, C, D)`` at ``speed`` (m/s: the numpy kernel, in SI); see :meth:`system`
        for the signals."""
        v = positive("speed", speed, "m/s")
        A0, B, Cv, m = self._base
        n = len(COORDINATES)
        A = A0.copy()
        A[n:2 * n, n:2 * n] += Cv / v
        P = np.array([[1.0 if c == "y_c" else (pt.xi if c == "psi_c" else 0.0)
                       for c in COORDINATES] for pt in self.description.points])
        npnt = len(self.description.points)
        C = np.zeros((2 * npnt, A.shape[0]))
        D = np.zeros((2 * npnt, B.shape[1]))
        C[:npnt] = P @ A[n:2 * n]
        D[:npnt] = P @ B[n:2 * n]
        C[npnt:, :n] = P
        return A, B, C, D

    @property
    def state_names(self) -> list[str]:
        return list(self._base[3].states)

    @property
    def point_names(self) -> tuple[str, ...]:
        """Names of the output points, in output order (default ``C``, ``B1``, ``B2``)."""
        return tuple(pt.name for pt in self.description.points)

    def _output_names(self) -> list[str]:
        names = self.point_names
        return [f"ay_{p}" for p in names] + [f"y_{p}" for p in names]

    @staticmethod
    def _speed(method: str, speed, speed_kmh) -> float:
        """The speed in m/s from ``speed_kmh`` (km/h, checked once) or the deprecated
        ``speed`` (m/s, checked as before)."""
        if speed is None:
            if speed_kmh is None:
                raise TypeError(f"LateralVehicle.{method}() missing the running speed: "
                                "expected speed_kmh=... (km/h)")
            return kmh_to_ms(speed_kmh)
        if speed_kmh is not None:
            raise ValueError(f"speed={speed!r} is not allowed together with speed_kmh: "
                             "expected speed_kmh (km/h) only")
        # stacklevel 4: past this function and the method, at the method's caller
        warn_renamed(f"LateralVehicle.{method}", "speed", "speed_kmh",
                     note="(km/h instead of m/s)", stacklevel=4)
        return positive("speed", speed, "m/s")

    def system(self, speed: float | None = None, *,
               speed_kmh: float | None = None) -> ct.StateSpace:
        """The lateral model at ``speed_kmh`` as a named StateSpace.

        Parameters
        ----------
        speed_kmh : float
            Running speed, km/h, in (0, 600].
        speed : float, optional
            Deprecated: the speed in m/s (the former positional argument); use
            ``speed_kmh``.

        Returns
        -------
        control.StateSpace
            States: ``q``, ``q_dot``, then the anti-yaw dampers' internal states. Inputs
            ``yt_w1..yt_w4``: lateral alignment under each wheelset (m). Outputs
            ``ay_<point>`` (carbody lateral acceleration, m/s^2) then ``y_<point>``
            (lateral displacement, m) for each output point: by default
            ``ay_C, ay_B1, ay_B2, y_C, y_B1, y_B2``.
        """
        A, B, C, D = self.matrices(self._speed("system", speed, speed_kmh))
        return ct.ss(A, B, C, D, inputs=[f"yt_{w}" for w in WHEELSETS],
                     outputs=self._output_names(),
                     states=self.state_names, name="lateral")

    def eigenvalues(self, speed: float | None = None, *,
                    speed_kmh: float | None = None) -> np.ndarray:
        """Eigenvalues of ``A(V)`` at ``speed_kmh`` (km/h, in (0, 600]), rad/s.

        ``speed`` (m/s) is the deprecated former argument.
        """
        return self._eigenvalues(self._speed("eigenvalues", speed, speed_kmh))

    def _eigenvalues(self, speed: float) -> np.ndarray:
        """:meth:`eigenvalues` at ``speed`` (m/s, unchecked: a critical-speed search may
        scan above the operating range)."""
        return np.linalg.eigvals(self.matrices(speed)[0])

    def track_system(self, speed: float | None = None, pade: PadeSettings | None = None, *,
                     speed_kmh: float | None = None) -> ct.StateSpace:
        """The model driven by the alignment ``eta`` under wheelset 1 through the wheelset
        delays of :mod:`ayd_ss.excitation.delays` (Padé cascades).

        Parameters
        ----------
        speed_kmh : float
            Running speed, km/h, in (0, 600].
        pade : PadeSettings, optional
        speed : float, optional
            Deprecated: the speed in m/s; use ``speed_kmh``.

        Returns
        -------
        control.StateSpace
            Inputs ``eta, eta_dot`` (m, m/s); outputs as :meth:`system`.
        """
        return self._track_system(self._speed("track_system", speed, speed_kmh), pade)

    def _track_system(self, speed: float, pade: PadeSettings | None) -> ct.StateSpace:
        """:meth:`track_system` at ``speed`` (m/s, unchecked)."""
        A, B, C, D = self.matrices(speed)
        Ad, Bd, Cd, Dd = wheelset_delay_matrices(self.params.delays(speed),
                                                 pade or PadeSettings())
        Cd, Dd = Cd[:4], Dd[:4]  # the displacements z_w1..z_w4 (the rates are not needed)
        nv, nd = A.shape[0], Ad.shape[0]
        At = np.block([[A, B @ Cd], [np.zeros((nd, nv)), Ad]])
        Bt = np.vstack([B @ Dd, Bd])
        Ct = np.hstack([C, D @ Cd])
        Dt = D @ Dd
        states = self.state_names + [f"pade_x{i}" for i in range(nd)]
        return ct.ss(At, Bt, Ct, Dt, inputs=["eta", "eta_dot"],
                     outputs=self._output_names(),
                     states=states, name="lateral_track")


def lateral_system(speed_kmh: float, *, k: float = 1e7, c: float = 5e5, alpha_deg: float = 10.0,
                   anti_yaw: bool = True, params: LateralParameters | None = None
                   ) -> ct.StateSpace:
    """The lateral StateSpace ``A(V)`` of the coach with Maxwell anti-yaw dampers.

    Parameters
    ----------
    speed_kmh : float
        Running speed, km/h, in (0, 600].
    k, c : float
        Anti-yaw damper stiffness (N/m) and damping (N s/m).
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]``.
    anti_yaw : bool
        ``False``: without anti-yaw dampers.
    params : LateralParameters, optional

    Returns
    -------
    control.StateSpace
        See :meth:`LateralVehicle.system`.

    Examples
    --------
    >>> from ayd_ss.lateral import lateral_system
    >>> lateral_system(160.0, anti_yaw=False).nstates
    28
    """
    return LateralVehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw,
                                     params=params).system(speed_kmh=speed_kmh)
