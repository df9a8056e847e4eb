"""The variance methods, one module each, registered in :data:`METHODS`.

Every method has the same signature::

    function(prepared: PreparedPlant, speeds: ndarray, spectrum, *, pade=None)
        -> (weighted, unweighted)   # each (len(speeds), npoints), m^2/s^4

``speeds`` in m/s (already checked), ``spectrum`` any object of the track protocol
(:class:`ayd_ss.excitation.track.TrackSpectrumProtocol`). The CLI's ``--method`` choices,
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
        ``function(prepared, speeds, spectrum, *, pade=None) -> (weighted, unweighted)``
        with a :class:`~ayd_ss.comfort.prepared.PreparedPlant`.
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
