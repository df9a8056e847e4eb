"""The variance methods, one module each, registered in :data:`METHODS`.

Every method has the same signature::

    function(prepared: PreparedPlant, point: OperatingPoint, *, pade=None)
        -> (weighted, unweighted)   # each (len(point.speeds), npoints), m^2/s^4

``point`` is the checked :class:`~ayd_ss.comfort.operating_point.OperatingPoint`:
``point.speeds`` in m/s, ``point.spectrum`` any object of the track protocol
(:class:`ayd_ss.excitation.track.TrackSpectrumProtocol`); the methods check neither. The
weighting is the prepared plant's. The CLI's ``--method`` choices,
:meth:`ayd_ss.ComfortModel.variances`, :func:`ayd_ss.optimal_damping` and the sweeps read
this table; a new method is a new module and one line here.

Examples
--------
>>> from ayd_ss.comfort.methods import METHODS
>>> list(METHODS)
['exact', 'pade', 'frequency']
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from types import MappingProxyType

from . import exact, frequency, pade

__all__ = ["Method", "METHODS", "method_help"]


@dataclass(frozen=True)
class Method:
    """One registered variance method.

    Attributes
    ----------
    name : str
    description : str
        One line, shown by ``ayd-ss nmv --help``.
    function : callable
        ``function(prepared, point, *, pade=None) -> (weighted, unweighted)`` with a
        :class:`~ayd_ss.comfort.prepared.PreparedPlant` and a checked
        :class:`~ayd_ss.comfort.operating_point.OperatingPoint`.
    """

    name: str
    description: str
    function: Callable


METHODS = MappingProxyType({m.name: m for m in (
    Method("exact", exact.DESCRIPTION, exact.exact_variances),
    Method("pade", pade.DESCRIPTION, pade.pade_method),
    Method("frequency", frequency.DESCRIPTION, frequency.frequency_method),
)})
"""Method name -> :class:`Method` (read-only)."""


def method_help() -> str:
    """``name: description; ...`` for help texts."""
    return "; ".join(f"{m.name}: {m.description}" for m in METHODS.values())
