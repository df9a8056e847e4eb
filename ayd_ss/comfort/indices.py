"""Ride indices from the weighted RMS acceleration: a registry and ``ride_index``.

Every index here is a function of one weighted RMS vertical acceleration ``a_w`` (m/s^2)
computed by the comfort model (all three methods) with the index's own weighting:

========== ============ ======================================= ========================
index      weighting    formula                                 scale
========== ============ ======================================= ========================
``nmv``    ``en12299``  ``NMV_z = 6 Phi^-1(0.95) a_w``           UIC 513 / EN 12299
``wz``     ``sperling`` ``W_z = (2e4 a_w^2)^0.15``               Sperling (1 ... 4)
``iso2631`` ``iso2631`` ``a_wz = a_w`` (m/s^2)                   ISO 2631-1 Annex C
========== ============ ======================================= ========================

Hook for sweeps, ``optimal_damping`` and the report: :func:`index_values` turns the
``rms`` dict of any result computed with ``weighting=RIDE_INDICES[index].weighting`` into
index values, so a caller only has to pass that weighting down and map the RMS values.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .._validation import one_of
from ..weighting.iso2631 import ISO2631_COMFORT_SCALE
from ..weighting.scales import NMV_SCALE, ComfortScale
from ..weighting.sperling import SPERLING_SCALE, wz_from_rms
from .formulas import nmv_from_rms

__all__ = ["RideIndex", "RIDE_INDICES", "IndexResult", "index_values", "ride_index",
           "plot_weightings"]


@dataclass(frozen=True)
class RideIndex:
    """One ride index: its weighting, formula, scale and unit.

    Parameters
    ----------
    name : str
        Registry key.
    symbol : str
        E.g. ``"W_z"``.
    weighting : str
        Name in :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
    from_rms : callable
        ``value = from_rms(a_w)``, ``a_w`` the weighted RMS (m/s^2).
    scale : ComfortScale
    unit : str
        ``"-"`` for a dimensionless index.
    description : str
        Formula, convention and source.
    """

    name: str
    symbol: str
    weighting: str
    from_rms: Callable[[float], float] = field(repr=False)
    scale: ComfortScale = field(repr=False)
    unit: str
    description: str

    def value(self, a_w: float) -> float:
        """The index of a weighted RMS ``a_w`` (m/s^2, finite >= 0)."""
        a = float(a_w)
        if not math.isfinite(a) or a < 0:
            raise ValueError(f"a_w={a_w!r} is not allowed: expected a finite RMS >= 0 m/s^2")
        return float(self.from_rms(a))


RIDE_INDICES: dict[str, RideIndex] = {
    "nmv": RideIndex(
        "nmv", "NMV_z", "en12299", nmv_from_rms, NMV_SCALE, "-",
        "EN 12299 mean comfort, vertical partial index in the paper's Gaussian form "
        "NMV_z = 6 Phi^-1(0.95) a_w, Wab weighting (docs/model.md#model-filters)."),
    "wz": RideIndex(
        "wz", "W_z", "sperling", wz_from_rms, SPERLING_SCALE, "-",
        "Sperling ride index (vertical ride comfort), W_z = (2e4 a_B^2)^0.15 with a_B the "
        "B_s-weighted RMS (m/s^2): the peak-amplitude convention in cm/s^2, full band "
        "(ayd_ss.weighting.sperling)."),
    "iso2631": RideIndex(
        "iso2631", "a_wz", "iso2631", lambda a: a, ISO2631_COMFORT_SCALE, "m/s^2",
        "ISO 2631-1:1997 overall Wk-weighted RMS vertical acceleration a_wz (k_z = 1), "
        "judged on the comfort-reaction scale of Annex C."),
}
"""Ride indices by name."""


def index_values(index: str, rms: dict[str, float]) -> dict[str, float]:
    """Index values per point from weighted RMS values per point (the sweep/report hook).

    Parameters
    ----------
    index : {"nmv", "wz", "iso2631"}
    rms : dict
        Point name -> weighted RMS (m/s^2), computed with the index's weighting.

    Returns
    -------
    dict

    Examples
    --------
    >>> round(index_values("wz", {"center": 0.1})["center"], 4)
    2.2139
    """
    ix = RIDE_INDICES[one_of("index", index, RIDE_INDICES)]
    return {k: ix.value(v) for k, v in rms.items()}


@dataclass(frozen=True)
class IndexResult:
    """A ride index at every output point.

    Attributes
    ----------
    index : str
    values : dict
        Point name -> index value.
    rms : dict
        Point name -> weighted RMS (m/s^2) with the index's weighting.
    comfort : dict
        Point name -> meaning on the index's scale.
    unit, weighting, symbol : str
    speed_kmh : float
    method : str
        ``"equivalent-linear"`` for a vehicle with nonlinear dampers.
    track : str
        Label of the track.
    info : dict
        For an equivalent-linear result, ``info["equivalent_linear"]``: each damper's
        ``c_eq`` and ``sigma_v`` (see :attr:`ayd_ss.comfort.results.NMVResult.info`).
    """

    index: str
    values: dict
    rms: dict
    comfort: dict
    unit: str
    weighting: str
    symbol: str
    speed_kmh: float
    method: str
    track: str
    info: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON form (``ayd-ss comfort --json``); an equivalent-linear result adds
        ``equivalent_linear`` (and ``warnings``)."""
        from .results import _linearisation_dict

        return {"index": self.index, "symbol": self.symbol, "values": dict(self.values),
                "rms": dict(self.rms), "comfort": dict(self.comfort), "unit": self.unit,
                "weighting": self.weighting, "speed_kmh": self.speed_kmh,
                "method": self.method, "track": self.track,
                **_linearisation_dict(self.info)}

    def table(self) -> str:
        """Plain-text table (and, for an equivalent-linear result, each damper's ``c_eq``
        and ``sigma_v``)."""
        from .results import linearisation_lines

        lines = [f"{'point':<8}{self.symbol:>10}{'a_w (m/s2)':>12}  comfort"]
        for k, v in self.values.items():
            lines.append(f"{k:<8}{v:>10.4g}{self.rms[k]:>12.4f}  {self.comfort[k]}")
        return "\n".join(lines + linearisation_lines(self.info))


def _track_label(track) -> str:
    if isinstance(track, str):
        return track
    name = getattr(track, "name", None)
    if name:
        return str(name)
    return f"A={float(track):g}" if isinstance(track, (int, float)) else repr(track)


def ride_index(speed_kmh: float, *, index: str = "nmv", vehicle=None, **kwargs) -> IndexResult:
    """A ride index at every output point, by the comfort model.

    Parameters
    ----------
    speed_kmh : float
        Running speed, km/h, > 0.
    index : {"nmv", "wz", "iso2631"}
        See :data:`RIDE_INDICES`; it fixes the weighting.
    vehicle : Vehicle, optional
        A full vehicle (:func:`ayd_ss.evaluate`); by default the paper's vehicle built from
        the keywords of :func:`ayd_ss.nmv` (``k``, ``c``, ``alpha_deg``, ``anti_yaw``). A
        vehicle with nonlinear dampers is linearised at this speed and track
        (:func:`ayd_ss.comfort.equivalent_linear.linearise`) and the index computed on
        that linear vehicle with the index's weighting: ``method="equivalent-linear"``,
        each damper's ``c_eq`` and ``sigma_v`` in ``info``.
    **kwargs
        The other keywords of :func:`ayd_ss.nmv` / :func:`ayd_ss.evaluate` (``track``,
        ``method``, ``pade``, ...), passed through. ``weighting`` is not allowed: the
        index chooses it.

    Returns
    -------
    IndexResult
        ``.values`` keyed by point.

    Examples
    --------
    >>> from ayd_ss import ride_index
    >>> res = ride_index(200.0, index="wz")
    >>> list(res.values), 1.0 < res.values["C"] < 4.0
    (['C', 'B1', 'B2'], True)
    """
    from . import model

    ix = RIDE_INDICES[one_of("index", index, RIDE_INDICES)]
    if "weighting" in kwargs:
        raise ValueError(f"weighting={kwargs['weighting']!r} is not allowed: index={index!r} "
                         f"fixes the weighting ({ix.weighting!r})")
    if vehicle is None:
        res = model.nmv(speed_kmh, weighting=ix.weighting, **kwargs)
    elif "vehicle" in inspect.signature(model.nmv).parameters:
        res = model.nmv(speed_kmh, vehicle=vehicle, weighting=ix.weighting, **kwargs)
    else:
        res = model.evaluate(vehicle, speed_kmh, weighting=ix.weighting, **kwargs)
    from .plant import PointMap

    # keyed by the description's point names (C, B1, ... or the user's); the reference
    # aliases center/front/rear still work on lookup
    rms = PointMap({name: pc.rms for name, pc in res.points.items()})
    values = PointMap(index_values(index, rms))
    return IndexResult(
        index=ix.name, values=values, rms=rms,
        comfort=PointMap({k: ix.scale.classify(v) for k, v in values.items()}), unit=ix.unit,
        weighting=ix.weighting, symbol=ix.symbol, speed_kmh=float(res.speed_kmh),
        method=res.method, track=_track_label(kwargs.get("track", "low")), info=res.info)


def plot_weightings(ax=None, names=None, f_hz=None):
    """Draw ``|W(f)|`` of registered weightings (log-log).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw (a new figure otherwise).
    names : sequence of str, optional
        Names of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (default all).
    f_hz : array_like, optional
        Frequencies (Hz), default 0.1-100 Hz.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..weighting.filters import WEIGHTINGS, weighting_response

    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    f = np.geomspace(0.1, 100.0, 500) if f_hz is None else np.asarray(f_hz, dtype=float)
    for name in names or list(WEIGHTINGS):
        w = WEIGHTINGS[one_of("names", name, WEIGHTINGS)]
        ax.loglog(f, np.abs(weighting_response(f, "wab", name)), label=f"{name} ({w.name})")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|W(f)|")
    ax.set_title("Vertical comfort weightings")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return ax
