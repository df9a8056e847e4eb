"""The blow-off study: what a damper's blow-off velocity does to comfort and hunting.

For fixed ``k_s, c1, c2`` and a range of blow-off velocities ``v0``
(:class:`~ayd_ss.dampers.BlowOffDamper`), :func:`blow_off_study` gives

* NMV_z at C, B1 and B2 by Gaussian equivalent linearisation
  (:func:`ayd_ss.comfort.equivalent_linear.equivalent_linear_nmv`), with its estimated
  error;
* the hunting speed for a lateral perturbation of ``perturbation_mm`` by the describing
  function (:func:`ayd_ss.lateral.describing_function.hunting_amplitude_map`), and the
  linear (small-amplitude) critical speed, the same for every ``v0``;
* the blow-off force ``c1 v0``;
* the design range: the ``v0`` of the grid whose largest NMV_z stays below ``nmv_limit``,
  whose hunting speed reaches ``min_hunting_speed_kmh`` and (optionally) whose blow-off
  force stays below ``max_blow_off_force_N``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._validation import positive

__all__ = ["BlowOffStudy", "blow_off_study"]


@dataclass(frozen=True, eq=False)
class BlowOffStudy:
    """Result of :func:`blow_off_study` (arrays over ``v0``).

    Attributes
    ----------
    v0 : ndarray
        Blow-off velocities (m/s).
    nmv : dict
        ``{"C": ..., "B1": ..., "B2": ...}``: equivalent-linear NMV_z at each ``v0``.
    estimated_error : ndarray
        Largest estimated relative error of the equivalent-linear RMS.
    hunting_speed_kmh : ndarray
        Nonlinear critical speed for the perturbation (NaN: none up to the search limit).
    linear_critical_speed_kmh : float or None
    blow_off_force_N : ndarray
    feasible : ndarray of bool
    maps : tuple
        The :class:`~ayd_ss.lateral.describing_function.HuntingMap` of each ``v0``.
    settings : dict
    """

    v0: np.ndarray
    nmv: dict
    estimated_error: np.ndarray
    hunting_speed_kmh: np.ndarray
    linear_critical_speed_kmh: float | None
    blow_off_force_N: np.ndarray
    feasible: np.ndarray
    maps: tuple = field(repr=False)
    settings: dict = field(default_factory=dict)

    @property
    def design_range(self) -> tuple[float, float] | None:
        """``(lowest, highest)`` feasible ``v0`` of the grid (m/s), or None."""
        ok = self.v0[self.feasible]
        return (float(ok.min()), float(ok.max())) if ok.size else None

    def table(self) -> str:
        lines = [f"{'v0 m/s':>8} {'NMV C':>7} {'NMV B1':>7} {'NMV B2':>7} {'err %':>6} "
                 f"{'hunt km/h':>10} {'F0 kN':>7}  ok"]
        for i, v in enumerate(self.v0):
            h = self.hunting_speed_kmh[i]
            lines.append(
                f"{v:>8.4g} {self.nmv['C'][i]:>7.3f} {self.nmv['B1'][i]:>7.3f} "
                f"{self.nmv['B2'][i]:>7.3f} {100 * self.estimated_error[i]:>6.1f} "
                f"{'-' if not math.isfinite(h) else f'{h:.1f}':>10} "
                f"{1e-3 * self.blow_off_force_N[i]:>7.2f}  {'yes' if self.feasible[i] else 'no'}")
        rng = self.design_range
        lines.append("design range: " + ("none on this grid" if rng is None
                                         else f"v0 from {rng[0]:g} to {rng[1]:g} m/s"))
        return "\n".join(lines)

    def to_dict(self) -> dict:
        def f(x):
            return [None if not math.isfinite(v) else float(v) for v in x]

        return {"v0_m_per_s": f(self.v0), "nmv": {k: f(v) for k, v in self.nmv.items()},
                "estimated_error": f(self.estimated_error),
                "hunting_speed_kmh": f(self.hunting_speed_kmh),
                "linear_critical_speed_kmh": self.linear_critical_speed_kmh,
                "blow_off_force_N": f(self.blow_off_force_N),
                "feasible": [bool(x) for x in self.feasible],
                "design_range": self.design_range, "settings": self.settings}

    def plot(self, fig=None):
        """NMV_z against ``v0`` (left) and the hunting speed against ``v0`` (right)."""
        import matplotlib.pyplot as plt

        fig = fig or plt.figure(figsize=(10, 4))
        a1, a2 = fig.subplots(1, 2)
        for p in ("C", "B1", "B2"):
            a1.semilogx(self.v0, self.nmv[p], "o-", label=p)
        lim = self.settings.get("nmv_limit")
        if lim is not None:
            a1.axhline(lim, color="k", ls="--", lw=1, label="limit")
        a1.set_xlabel("blow-off velocity v0 (m/s)")
        a1.set_ylabel("NMV_z (equivalent linear)")
        a1.legend()
        a2.semilogx(self.v0, self.hunting_speed_kmh, "o-",
                    label=f"{self.settings.get('perturbation_mm')} mm perturbation")
        if self.linear_critical_speed_kmh is not None:
            a2.axhline(self.linear_critical_speed_kmh, color="C1", lw=1, label="linear")
        tgt = self.settings.get("min_hunting_speed_kmh")
        if tgt is not None:
            a2.axhline(tgt, color="k", ls="--", lw=1, label="target")
        a2.set_xlabel("blow-off velocity v0 (m/s)")
        a2.set_ylabel("hunting speed (km/h)")
        a2.legend()
        for a in (a1, a2):
            a.grid(True, alpha=0.3)
        fig.tight_layout()
        return fig


def blow_off_study(
    v0_values=None,
    *,
    k_s: float = 1e7,
    c1: float = 5e5,
    c2: float = 5e4,
    speed_kmh: float = 250.0,
    track="low",
    alpha_deg: float = 10.0,
    nmv_limit: float = 1.6,
    min_hunting_speed_kmh: float = 400.0,
    perturbation_mm: float = 3.0,
    max_blow_off_force_N: float | None = None,
    max_speed_kmh: float = 1000.0,
) -> BlowOffStudy:
    """Comfort and hunting of the paper's coach against the dampers' blow-off velocity.

    Parameters
    ----------
    v0_values : array_like, optional
        Blow-off velocities (m/s); default 2 mm/s to 10 cm/s (9 values, geometric).
    k_s, c1, c2 : float
        Series stiffness (N/m) and dashpot slopes below and above the knee (N s/m).
    speed_kmh, track : ...
        Running speed (km/h) and track of the comfort evaluation.
    alpha_deg : float
        Mounting angle (degrees), for both models.
    nmv_limit : float
        Largest acceptable NMV_z (at every point).
    min_hunting_speed_kmh : float
        Required hunting speed for the perturbation (km/h).
    perturbation_mm : float
        Lateral perturbation size (mm).
    max_blow_off_force_N : float, optional
        Largest acceptable blow-off force ``c1 v0`` (N).
    max_speed_kmh : float
        Upper end of the hunting search (km/h).

    Returns
    -------
    BlowOffStudy
    """
    from ..comfort.equivalent_linear import equivalent_linear_nmv
    from ..dampers import BlowOffDamper
    from ..lateral import LateralVehicle
    from ..lateral.describing_function import hunting_amplitude_map
    from ..model.vehicle import Vehicle

    v0s = (np.geomspace(0.002, 0.1, 9) if v0_values is None
           else np.sort(np.asarray(v0_values, dtype=float).ravel()))
    for v in v0s:
        positive("v0_values", v, "m/s")
    nmv_limit = positive("nmv_limit", nmv_limit)
    min_hunting_speed_kmh = positive("min_hunting_speed_kmh", min_hunting_speed_kmh, "km/h")
    perturbation_mm = positive("perturbation_mm", perturbation_mm, "mm")
    nmv = {p: np.empty(v0s.size) for p in ("C", "B1", "B2")}
    err = np.empty(v0s.size)
    hunt = np.full(v0s.size, np.nan)
    maps = []
    vlin = None
    amps = np.geomspace(0.25, perturbation_mm, 8)
    for i, v0 in enumerate(v0s):
        law = BlowOffDamper(k_s=k_s, c1=c1, c2=c2, v0=float(v0))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the estimate is kept in the result
            res = equivalent_linear_nmv(Vehicle(damper=law, alpha_deg=alpha_deg), speed_kmh,
                                        track)
        for p in nmv:
            nmv[p][i] = res[p].nmv
        err[i] = res.info["equivalent_linear"]["estimated_error"]
        m = hunting_amplitude_map(LateralVehicle(damper=law, alpha_deg=alpha_deg), amps,
                                  max_speed_kmh=max_speed_kmh)
        maps.append(m)
        vlin = m.linear_critical_speed_kmh
        v = m.nonlinear_critical_speed(perturbation_mm)
        hunt[i] = np.nan if v is None else v
    force = c1 * v0s
    worst = np.maximum.reduce([nmv[p] for p in nmv])
    ok = (worst <= nmv_limit) & (np.nan_to_num(hunt, nan=np.inf) >= min_hunting_speed_kmh)
    if max_blow_off_force_N is not None:
        ok &= force <= positive("max_blow_off_force_N", max_blow_off_force_N, "N")
    settings = {"k_s": k_s, "c1": c1, "c2": c2, "speed_kmh": float(speed_kmh),
                "track": track if isinstance(track, (str, float, int)) else repr(track),
                "alpha_deg": alpha_deg, "nmv_limit": nmv_limit,
                "min_hunting_speed_kmh": min_hunting_speed_kmh,
                "perturbation_mm": perturbation_mm,
                "max_blow_off_force_N": max_blow_off_force_N, "max_speed_kmh": max_speed_kmh}
    return BlowOffStudy(v0s, nmv, err, hunt, vlin, force, ok, tuple(maps), settings)
