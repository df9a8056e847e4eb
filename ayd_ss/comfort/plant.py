"""The plant: what every comfort method needs from a vehicle, frozen once.

A :class:`Plant` holds the delay-free vehicle ``x' = A x + B [z; z_dot]``,
``a = Ca x + Da [z; z_dot]`` (acceleration rows only, one per output point), the point and
wheelset names and each wheelset's distance behind the leading one. The variance methods
(:mod:`ayd_ss.comfort.methods`), the Padé chain (:mod:`ayd_ss.comfort.chain`), the PSDs
and the time simulation all derive from it, so a vehicle with any number of wheelsets and
output points runs through the same code.

Rate form
---------
A track whose displacement is not stationary (a spectrum with a pole at the origin, such
as FRA's ``S ~ 1/Omega^2``) has no finite displacement variance but a stationary rate
``eta_dot``. With ``S_j = -A^-1 B_zj`` (the static response to wheelset ``j``'s
displacement) the substitution ``x = x_r + sum_j S_j z_j`` gives::

    x_r' = A x_r + sum_j (B_zdj - S_j) z_dot_j,    a = Ca x_r + Da_zd z_dot,

because ``Ca S_j + Da_zj = 0`` for an acceleration output (a constant track displacement
gives no acceleration). :meth:`Plant.rate_form` checks that identity numerically and
refuses the plant if it fails.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from .._lazy import control as ct
from .._validation import UnstableSystemError
from ..model.assembly import StateSpaceMatrices, assemble
from ..model.elements import VehicleDescription
from ..model.vehicle import Vehicle

__all__ = ["REFERENCE_POINTS", "Plant", "RateForm", "as_plant", "PointMap"]

REFERENCE_POINTS = MappingProxyType({"center": "C", "front": "B1", "rear": "B2"})
"""User-facing aliases of the reference vehicle's points C, B1, B2."""

REFERENCE_LABELS = MappingProxyType({v: k for k, v in REFERENCE_POINTS.items()})
"""The alias of each reference point (C -> center, B1 -> front, B2 -> rear), for tables."""

RATE_FORM_RTOL = 1e-9
"""Largest relative residual of ``Ca S_j + Da_zj = 0`` accepted by :meth:`Plant.rate_form`."""


@lru_cache(maxsize=64)
def _distances(positions: tuple[float, ...]) -> np.ndarray:
    """Distances behind the leading wheelset, read-only (descriptions of a sweep share
    their positions)."""
    x = np.array(positions, dtype=float)
    d = x.max() - x
    d.flags.writeable = False
    return d


def _ro(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v


@dataclass(frozen=True, eq=False)
class RateForm:
    """The plant driven by the wheelset rates only (see the module docstring).

    Attributes
    ----------
    A : ndarray (n, n)
    B : ndarray (n, nw)
        ``B_zd - S`` (inputs ``z_dot_w1..``).
    C : ndarray (npoints, n)
    D : ndarray (npoints, nw)
        ``Da_zd``.
    residual : float
        ``max |Ca S + Da_z| / (|Ca| |S| + |Da_z|)`` (relative).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    residual: float


@dataclass(frozen=True, eq=False)
class Plant:
    """The delay-free vehicle with its acceleration outputs, names and wheelset distances.

    Build it with :meth:`from_vehicle`, :meth:`from_description` or :func:`as_plant`.
    Arrays are read-only.

    Attributes
    ----------
    A : ndarray (n, n)
    B : ndarray (n, 2 nw)
        Inputs ``z_w1..z_wN`` (m) then ``zdot_w1..zdot_wN`` (m/s).
    Ca : ndarray (npoints, n)
    Da : ndarray (npoints, 2 nw)
        Acceleration ``a_p`` (m/s^2) of each output point.
    points : tuple of str
        Output point names (the description's), in row order.
    wheelsets : tuple of str
        Wheelset names, in input order.
    distances : ndarray (nw,)
        Distance (m) of each wheelset behind the leading one (``tau_j = d_j / V``).
    states : tuple of str

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> p = Plant.from_vehicle(Vehicle())
    >>> p.points, p.wheelsets, p.distances.round(6).tolist()
    (('C', 'B1', 'B2'), ('w1', 'w2', 'w3', 'w4'), [0.0, 2.56, 19.0, 21.56])
    """

    A: np.ndarray
    B: np.ndarray
    Ca: np.ndarray
    Da: np.ndarray
    points: tuple[str, ...]
    wheelsets: tuple[str, ...]
    distances: np.ndarray
    states: tuple[str, ...]

    @classmethod
    def of(cls, A, B, Ca, Da, points, wheelsets, positions, states) -> Plant:
        """A plant of given matrices (read-only views), names and wheelset positions (m,
        front first; the distances behind the leading one follow)."""
        return cls(_ro(A), _ro(B), _ro(Ca), _ro(Da), tuple(points), tuple(wheelsets),
                   _distances(tuple(positions)), tuple(states))

    @classmethod
    def from_matrices(cls, m: StateSpaceMatrices, desc: VehicleDescription) -> Plant:
        """The plant of assembled matrices ``m`` of the description ``desc``."""
        npt = len(desc.points)
        if not desc.wheelset_positions:
            desc.wheelset_distances  # noqa: B018 - raises the description's own message
        return cls.of(m.A, m.B, m.C[:npt], m.D[:npt], (p.name for p in desc.points),
                      desc.wheelsets, desc.wheelset_positions, m.states)

    @classmethod
    def from_vehicle(cls, vehicle: Vehicle) -> Plant:
        """The plant of a :class:`~ayd_ss.Vehicle` (its cached matrices)."""
        return cls.from_matrices(vehicle.matrices, vehicle.description)

    @classmethod
    def from_description(cls, desc: VehicleDescription) -> Plant:
        """Assemble a :class:`~ayd_ss.VehicleDescription` (any wheelsets and points)."""
        if not isinstance(desc, VehicleDescription):
            raise ValueError(f"desc={desc!r} is not allowed: expected a VehicleDescription")
        return cls.from_matrices(assemble(desc), desc)

    @property
    def nw(self) -> int:
        """Number of wheelsets."""
        return len(self.wheelsets)

    @property
    def labels(self) -> tuple[str, ...]:
        """Result keys of the points: ``center/front/rear`` for C/B1/B2, else the name."""
        return tuple(REFERENCE_LABELS.get(p, p) for p in self.points)

    def delays(self, speed: float) -> np.ndarray:
        """Wheelset delays ``tau_j = d_j / speed`` (s); ``speed`` in m/s, already checked."""
        return self.distances / speed

    def system(self, name: str = "vehicle") -> ct.StateSpace:
        """The plant as a named StateSpace (inputs ``z_*, zdot_*``; outputs ``a_*``)."""
        return ct.ss(self.A, self.B, self.Ca, self.Da,
                     inputs=[f"z_{w}" for w in self.wheelsets]
                     + [f"zdot_{w}" for w in self.wheelsets],
                     outputs=[f"a_{p}" for p in self.points], states=list(self.states),
                     name=name)

    def rate_form(self, rtol: float = RATE_FORM_RTOL) -> RateForm:
        """The plant driven by the wheelset rates only (module docstring, "Rate form").

        Parameters
        ----------
        rtol : float
            Largest relative residual of ``Ca S_j + Da_zj = 0`` accepted.

        Returns
        -------
        RateForm

        Raises
        ------
        UnstableSystemError
            If ``A`` is singular (no static response) or the identity fails: the outputs
            are then not accelerations of a body that rides a constant track.
        """
        nw = self.nw
        Bz, Bzd = self.B[:, :nw], self.B[:, nw:]
        try:
            S = -np.linalg.solve(self.A, Bz)
        except np.linalg.LinAlgError:
            raise UnstableSystemError("the vehicle's A is singular: its static response to "
                                      "a track displacement, and so the rate form, is "
                                      "undefined") from None
        R = self.Ca @ S + self.Da[:, :nw]
        scale = np.abs(self.Ca) @ np.abs(S) + np.abs(self.Da[:, :nw])
        res = float(np.max(np.abs(R) / np.maximum(scale, np.finfo(float).tiny)))
        if not res <= rtol:
            raise UnstableSystemError(
                f"the rate form needs Ca S + Da_z = 0 (no acceleration on a constant track "
                f"displacement); relative residual {res:.2e} > {rtol:g}: the outputs are not "
                "accelerations of a vehicle that rides the track")
        return RateForm(self.A, Bzd - S, self.Ca, self.Da[:, nw:], res)


def as_plant(obj: Vehicle | VehicleDescription | Plant) -> Plant:
    """A :class:`Plant` from a Vehicle, a VehicleDescription or a Plant (returned as is)."""
    if isinstance(obj, Plant):
        return obj
    if isinstance(obj, Vehicle):
        return Plant.from_vehicle(obj)
    if isinstance(obj, VehicleDescription):
        return Plant.from_description(obj)
    raise ValueError(f"vehicle={obj!r} is not allowed: expected an ayd_ss.Vehicle, a "
                     "VehicleDescription or a Plant")


class PointMap(dict):
    """A dict keyed by the description's point names that also accepts the aliases
    ``center``, ``front``, ``rear`` for C, B1, B2 on lookup (iteration gives the names).

    Examples
    --------
    >>> m = PointMap({"C": 1.0, "P4": 2.0})
    >>> m["center"], m["C"], list(m)
    (1.0, 1.0, ['C', 'P4'])
    """

    def __missing__(self, key):
        name = REFERENCE_POINTS.get(key) if isinstance(key, str) else None
        if name is not None and dict.__contains__(self, name):
            return dict.__getitem__(self, name)
        raise KeyError(f"point {key!r} is not one of {list(self)}")

    def __contains__(self, key) -> bool:
        if dict.__contains__(self, key):
            return True
        return isinstance(key, str) and dict.__contains__(self, REFERENCE_POINTS.get(key, ""))

    def get(self, key, default=None):
        return self[key] if key in self else default
