"""The operating point: where a comfort result is computed (speeds, track, weighting).

A public function converts its user input once, with :meth:`OperatingPoint.from_kmh` or
:meth:`OperatingPoint.from_ms`: the speeds are checked by the one speed check of the
library (:func:`ayd_ss._units.kmh_to_ms`, :func:`~ayd_ss._units.speeds_kmh_to_ms`,
:func:`~ayd_ss._units.speeds_ms`: finite, in (0, 600] km/h), the track is resolved into
a spectrum (:func:`as_spectrum`) and the weighting is one of
:data:`ayd_ss.weighting.filters.WEIGHTINGS`. Everything below takes the frozen
:class:`OperatingPoint` (SI: speeds in m/s) and checks nothing again.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._units import kmh_to_ms, speed_ms, speeds_kmh_to_ms, speeds_ms
from .._validation import one_of
from ..excitation.track import TrackSpectrum, track_spectrum
from ..weighting.filters import WEIGHTINGS

__all__ = ["OperatingPoint", "as_spectrum", "given_point", "user_point"]


@lru_cache(maxsize=8)
def _preset_spectrum(name: str) -> TrackSpectrum:
    return track_spectrum(name)


def as_spectrum(track):
    """A track spectrum from ``"low"``, ``"high"``, a coefficient ``A`` (rad m), a
    :class:`TrackSpectrum`, or any object of the track protocol (``spatial_psd`` and
    ``shaping_matrices`` or ``rate_shaping_matrices``; :mod:`ayd_ss.excitation.track`).
    Named presets (immutable) are built once.

    Examples
    --------
    >>> as_spectrum("low") is as_spectrum("low")
    True
    >>> as_spectrum(2e-7).A
    2e-07
    """
    if isinstance(track, str):
        return _preset_spectrum(track)
    if isinstance(track, TrackSpectrum) or not hasattr(track, "spatial_psd"):
        return track_spectrum(track)
    return track


def _frozen(speeds: np.ndarray) -> np.ndarray:
    speeds.flags.writeable = False
    return speeds


_pack = struct.Struct("d").pack
_NUMBERS = (float, int, np.floating, np.integer)


def _one(v: float) -> np.ndarray:
    """``[v]`` as a read-only array: a view of immutable bytes (cheaper than a flag)."""
    return np.frombuffer(_pack(v))


def _weighting(weighting) -> str:
    if type(weighting) is str and weighting in WEIGHTINGS:  # the usual case, at once
        return weighting
    return one_of("weighting", weighting, WEIGHTINGS)


@dataclass(frozen=True, eq=False, slots=True)
class OperatingPoint:
    """Running speeds, track spectrum and comfort weighting, checked and in SI units.

    Build one with :meth:`from_kmh` or :meth:`from_ms`: they do the checks of user input.
    The plain constructor takes values that are already checked (it checks nothing: it
    is how the library derives points below its public edge).

    Parameters
    ----------
    speeds : ndarray (n,)
        Running speeds, m/s, read-only.
    spectrum : TrackSpectrum or track protocol object
        The resolved track (:func:`as_spectrum`).
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
    speed_kmh : float, optional
        The user's speed in km/h when one speed was given in km/h (reported as is).

    Examples
    --------
    >>> from ayd_ss import OperatingPoint
    >>> op = OperatingPoint.from_kmh(360.0, track="high")
    >>> op.speeds, op.A, op.weighting
    (array([100.]), 4.032e-07, 'en12299')
    >>> op.speeds_kmh
    array([360.])
    >>> OperatingPoint.from_ms([10.0, 50.0]).speeds
    array([10., 50.])
    >>> OperatingPoint.from_kmh(700.0)
    Traceback (most recent call last):
    ...
    ValueError: speed_kmh=700.0 is not allowed: expected a speed in (0, 600] km/h

    A point computes what its plain arguments compute:

    >>> from ayd_ss import nmv
    >>> nmv(op).center == nmv(360.0, track="high").center
    True
    """

    speeds: np.ndarray
    spectrum: object
    weighting: str = "en12299"
    speed_kmh: float | None = None

    @classmethod
    def from_kmh(cls, speed_kmh, track="low", weighting: str = "en12299", *,
                 name: str | None = None, one: bool = False) -> OperatingPoint:
        """The operating point of speeds in km/h (one speed or a 1-D sequence).

        Parameters
        ----------
        speed_kmh : float or array_like (n,)
            km/h, each finite and in (0, 600].
        track : str, float or spectrum
            ``"low"`` (default), ``"high"``, a coefficient ``A`` (rad m), a
            :class:`~ayd_ss.excitation.track.TrackSpectrum` or any object of the track
            protocol.
        weighting : str
            A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
        name : str, optional
            The parameter named in an error message (``"speed_kmh"`` for one speed,
            ``"speeds_kmh"`` for a sequence).
        one : bool
            Exactly one speed, a number (a sequence is refused).

        Returns
        -------
        OperatingPoint

        Raises
        ------
        ValueError
            One line naming the parameter, its value and what is allowed.

        Examples
        --------
        >>> OperatingPoint.from_kmh([36.0, 72.0]).speeds
        array([10., 20.])
        """
        if one or isinstance(speed_kmh, _NUMBERS) or np.ndim(speed_kmh) == 0:
            v = kmh_to_ms(speed_kmh, name or "speed_kmh")
            return cls(_one(v), as_spectrum(track), _weighting(weighting), float(speed_kmh))
        return cls(_frozen(speeds_kmh_to_ms(speed_kmh, name or "speeds_kmh")),
                   as_spectrum(track), _weighting(weighting))

    @classmethod
    def from_ms(cls, speeds_m_s, track="low", weighting: str = "en12299", *,
                name: str | None = None, one: bool = False) -> OperatingPoint:
        """The operating point of speeds in m/s (one speed or a 1-D sequence).

        Parameters
        ----------
        speeds_m_s : float or array_like (n,)
            m/s, each finite and in (0, 600 km/h].
        track, weighting, one
            As :meth:`from_kmh`.
        name : str, optional
            As :meth:`from_kmh`; by default ``"speed"`` or ``"speeds"``.

        Returns
        -------
        OperatingPoint

        Examples
        --------
        >>> OperatingPoint.from_ms(50.0, track=2e-7).A
        2e-07
        """
        if one or isinstance(speeds_m_s, _NUMBERS) or np.ndim(speeds_m_s) == 0:
            sp = _one(speed_ms(speeds_m_s, name or "speed"))
        else:
            sp = speeds_ms(speeds_m_s, name or "speeds")
            if sp is speeds_m_s or sp.base is not None:  # never freeze the caller's array
                sp = sp.copy()
            _frozen(sp)
        return cls(sp, as_spectrum(track), _weighting(weighting))

    @property
    def speeds_kmh(self) -> np.ndarray:
        """The speeds in km/h (the user's value when one speed was given in km/h)."""
        if self.speed_kmh is not None:
            return np.array([self.speed_kmh])
        return self.speeds * 3.6

    @property
    def A(self) -> float | None:
        """The track's ORE B176 coefficient ``A`` (rad m), None for a spectrum without one."""
        A = getattr(self.spectrum, "A", None)
        return None if A is None else float(A)

    def __len__(self) -> int:
        return len(self.speeds)

    def __getitem__(self, index) -> OperatingPoint:
        """The point at an index, a slice or an index array of the speeds (still checked,
        read-only)."""
        sp = _frozen(np.atleast_1d(self.speeds[index]))
        kmh = self.speed_kmh if len(sp) == len(self.speeds) else None
        return OperatingPoint(sp, self.spectrum, self.weighting, kmh)

    def with_weighting(self, weighting: str) -> OperatingPoint:
        """The same speeds and track with another weighting (checked)."""
        return OperatingPoint(self.speeds, self.spectrum, _weighting(weighting),
                              self.speed_kmh)

    def __repr__(self) -> str:
        track = getattr(self.spectrum, "name", "") or repr(self.spectrum)
        return (f"OperatingPoint(speeds={np.array2string(self.speeds, precision=6)} m/s, "
                f"track={track}, weighting={self.weighting!r})")


def given_point(point: OperatingPoint, track, weighting, where: str) -> OperatingPoint:
    """An operating point given in place of the speeds: it carries its own track and
    weighting, so neither may be given beside it (``None`` means not given)."""
    if track is not None or weighting is not None:
        what = f"track={track!r}" if track is not None else f"weighting={weighting!r}"
        raise ValueError(f"{what} is not allowed with an OperatingPoint in {where}: expected "
                         "the track and weighting of the point only")
    return point


def user_point(speed, track, weighting, where: str, *, kmh: bool = True, one: bool = True,
               name: str | None = None) -> OperatingPoint:
    """The one conversion of a public entry's speeds (km/h, or m/s with ``kmh=False``),
    track (``"low"`` when None) and weighting (``"en12299"`` when None); an
    :class:`OperatingPoint` given instead passes as it is (:func:`given_point`).

    Parameters
    ----------
    speed : float, array_like or OperatingPoint
    track, weighting : optional
        None when not given.
    where : str
        The public entry (for the message of a point with a track or weighting beside it).
    kmh : bool
        ``speed`` in km/h (else m/s).
    one : bool
        Exactly one speed.
    name : str, optional
        The parameter named in an error message.

    Examples
    --------
    >>> user_point(300.0, None, None, "nmv").A
    1.08e-06
    >>> len(user_point([10.0, 20.0], None, None, "grid", kmh=False, one=False))
    2
    """
    if isinstance(speed, OperatingPoint):
        if one and len(speed) != 1:
            raise ValueError(f"{name or 'speed_kmh'}={speed!r} is not allowed in {where}: "
                             "expected one speed")
        return given_point(speed, track, weighting, where)
    convert = OperatingPoint.from_kmh if kmh else OperatingPoint.from_ms
    return convert(speed, "low" if track is None else track,
                   "en12299" if weighting is None else weighting, name=name, one=one)
