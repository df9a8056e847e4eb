"""Comfort results: the NMV_z, RMS and comfort class at each output point of a vehicle.

:class:`NMVResult` is what :func:`~ayd_ss.nmv`, :func:`~ayd_ss.evaluate` and
:meth:`~ayd_ss.ComfortModel.nmv` return: a :class:`PointComfort` per point name of the
vehicle's description, keyed canonically by those names (``C``, ``B1``, ``B2`` for the
reference car; ``center``, ``front``, ``rear`` are accepted on lookup), with its text,
JSON and HTML forms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .._frozen import unchecked
from .formulas import nmv_from_rms
from .operating_point import OperatingPoint
from .plant import REFERENCE_LABELS as _LABEL
from .plant import REFERENCE_POINTS, PointMap

__all__ = ["COMFORT_SCALE", "comfort_class", "PointComfort", "NMVResult",
           "linearisation_lines"]


COMFORT_SCALE = (
    (1.0, "very comfortable"),
    (2.0, "comfortable"),
    (4.0, "medium"),
    (5.0, "uncomfortable"),
    (math.inf, "very uncomfortable"),
)
"""UIC 513 / EN 12299 comfort scale: (upper bound of NMV, meaning)."""


def comfort_class(value: float) -> str:
    """The UIC 513 / EN 12299 class of an NMV value (``< 1`` very comfortable ...)."""
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"nmv={value!r} is not allowed: expected a finite value >= 0")
    for bound, label in COMFORT_SCALE:
        if value < bound:
            return label
    return COMFORT_SCALE[-1][1]  # pragma: no cover


@dataclass(frozen=True)
class PointComfort:
    """Comfort at one carbody point.

    Attributes
    ----------
    rms : float
        Weighted RMS acceleration ``a_w`` (m/s^2, EN 12299 ``Wab``).
    rms_unweighted : float
        Unweighted RMS vertical acceleration (m/s^2).
    nmv : float
        ``6 Phi^-1(0.95) a_w``.
    comfort : str
        Class on the UIC 513 / EN 12299 scale.
    """

    rms: float
    rms_unweighted: float
    nmv: float
    comfort: str

    def to_dict(self) -> dict:
        return {"nmv": self.nmv, "rms": self.rms, "rms_unweighted": self.rms_unweighted,
                "comfort": self.comfort}




@dataclass(frozen=True)
class NMVResult:
    """NMV_z at every output point of the vehicle.

    Indexable by point name (``res["C"]``, or the aliases ``res["center"]``,
    ``res["front"]``, ``res["rear"]`` of the reference points C, B1, B2).

    Attributes
    ----------
    points : PointMap
        :class:`PointComfort` per point name of the description, in row order.
    speed_kmh, track_A, method, weighting : ...
        What was computed (``track_A`` is None for a spectrum without a coefficient ``A``).
    center, front, rear : float
        NMV_z at C, B1 and B2 (properties; AttributeError if the vehicle lacks the point).
    rms, rms_unweighted : PointMap
        Weighted and unweighted RMS (m/s^2) keyed by the description's point names (C,
        B1, B2 for the reference), in row order; the aliases ``center``, ``front``,
        ``rear`` are accepted on lookup.
    info : dict
        For ``method="equivalent-linear"`` (a vehicle with nonlinear dampers):
        ``info["equivalent_linear"]``, each damper's ``c_eq`` and ``sigma_v``
        (:meth:`ayd_ss.comfort.equivalent_linear.Linearisation.to_dict`), and
        ``info["warning"]`` when the estimated error is large.
    """

    points: PointMap
    speed_kmh: float
    track_A: float | None
    method: str
    weighting: str = "en12299"
    info: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> PointComfort:
        return self.points[name]

    def _ref(self, alias: str) -> float:
        name = REFERENCE_POINTS[alias]
        if name not in self.points:
            raise AttributeError(f"this vehicle has no point {name!r} ({alias}); its points "
                                 f"are {list(self.points)}")
        return self.points[name].nmv

    @property
    def center(self) -> float:
        return self._ref("center")

    @property
    def front(self) -> float:
        return self._ref("front")

    @property
    def rear(self) -> float:
        return self._ref("rear")

    @property
    def rms(self) -> PointMap:
        return PointMap((n, p.rms) for n, p in self.points.items())

    @property
    def rms_unweighted(self) -> PointMap:
        return PointMap((n, p.rms_unweighted) for n, p in self.points.items())

    def to_dict(self) -> dict:
        """JSON form used by ``ayd-ss nmv --json``.

        ``points``: ``{name: {nmv, rms, rms_unweighted, comfort}}`` for every point; the
        keys ``center``, ``front``, ``rear`` (NMV), ``rms``, ``rms_unweighted`` and
        ``comfort`` keep their earlier meaning for the reference points.
        """
        out: dict = {a: self.points[n].nmv for a, n in REFERENCE_POINTS.items()
                     if n in self.points}
        out.update({
            "rms": {_LABEL.get(n, n): p.rms for n, p in self.points.items()},
            "rms_unweighted": {_LABEL.get(n, n): p.rms_unweighted
                               for n, p in self.points.items()},
            "comfort": {_LABEL.get(n, n): p.comfort for n, p in self.points.items()},
            "points": {n: p.to_dict() for n, p in self.points.items()},
            "speed_kmh": self.speed_kmh, "track_A": self.track_A, "method": self.method,
            "weighting": self.weighting,
        })
        out.update(_linearisation_dict(self.info))
        return out

    def table(self) -> str:
        """Plain-text table of the points (and, for an equivalent-linear result, of each
        damper's ``c_eq`` and ``sigma_v``)."""
        lines = [f"{'point':<8}{'NMV_z':>8}{'a_w (m/s2)':>12}{'a_rms (m/s2)':>14}  comfort"]
        for name, p in self.points.items():
            lines.append(f"{_LABEL.get(name, name):<8}{p.nmv:>8.3f}{p.rms:>12.4f}"
                         f"{p.rms_unweighted:>14.4f}  {p.comfort}")
        return "\n".join(lines + linearisation_lines(self.info))

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{_LABEL.get(n, n)}</td><td>{p.nmv:.3f}</td><td>{p.rms:.4f}</td>"
            f"<td>{p.rms_unweighted:.4f}</td><td>{p.comfort}</td></tr>"
            for n, p in self.points.items())
        track = "" if self.track_A is None else f", track A={self.track_A:.4g} rad m"
        return (f"<p>NMV<sub>z</sub> at {self.speed_kmh:g} km/h{track}, "
                f"method {self.method!r}, weighting {self.weighting}</p>"
                "<table><tr><th>point</th><th>NMV<sub>z</sub></th><th>a<sub>w</sub> (m/s²)"
                "</th><th>a<sub>rms</sub> (m/s²)</th><th>comfort</th></tr>"
                f"{rows}</table>{_linearisation_html(self.info)}")


def _linearisation_dict(info: dict) -> dict:
    """The JSON keys of an equivalent-linear result: ``equivalent_linear`` (and
    ``warnings``); nothing for a linear one."""
    out: dict = {}
    if "equivalent_linear" in info:
        out["equivalent_linear"] = info["equivalent_linear"]
    if "warning" in info:
        out["warnings"] = [info["warning"]]
    return out


def _linearisation_html(info: dict) -> str:
    lin = info.get("equivalent_linear")
    if not lin:
        return ""
    rows = "".join(f"<tr><td>{n}</td><td>{d['c_eq']:.5g}</td><td>{d['sigma_v']:.4g}</td>"
                   f"<td>{d['sigma_v_over_v0']:.3g}</td></tr>" for n, d in lin["dampers"].items())
    return ("<p>equivalent-linear dampers (Gaussian linearisation)</p><table><tr><th>damper"
            "</th><th>c<sub>eq</sub> (N s/m)</th><th>σ<sub>v</sub> (m/s)</th>"
            f"<th>σ<sub>v</sub>/v<sub>0</sub></th></tr>{rows}</table>")


def linearisation_lines(info: dict) -> list[str]:
    """Text lines of an equivalent-linear result's dampers (none for a linear result):
    each damper's ``c_eq``, ``sigma_v``, ``sigma_v / v0`` and estimated error."""
    lin = info.get("equivalent_linear")
    if not lin:
        return []
    lines = [f"equivalent-linear dampers (Gaussian linearisation, {lin['iterations']} "
             f"iterations, tol {lin['tolerance']:g}):",
             f"  {'damper':<18}{'c_eq (N s/m)':>14}{'sigma_v (m/s)':>15}{'sigma_v/v0':>12}"
             f"{'est. error':>12}"]
    for name, d in lin["dampers"].items():
        lines.append(f"  {name:<18}{d['c_eq']:>14.5g}{d['sigma_v']:>15.4g}"
                     f"{d['sigma_v_over_v0']:>12.3g}{100 * d['estimated_error']:>11.1f}%")
    return lines


def _result(names, vw, vu, point: OperatingPoint, method) -> NMVResult:
    rms = [math.sqrt(x) for x in vw.tolist()]  # correctly rounded, as np.sqrt
    rmsu = [math.sqrt(x) for x in vu.tolist()]
    pts = PointMap()
    for name, r, ru in zip(names, rms, rmsu):
        v = nmv_from_rms(r)
        pts[name] = unchecked(PointComfort, r, ru, v, comfort_class(v))
    return unchecked(NMVResult, pts, point.speed_kmh or float(point.speeds_kmh[0]), point.A,
                     method, point.weighting, {})
