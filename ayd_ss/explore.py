"""An interactive explorer of a vehicle's ride comfort in Jupyter (ipywidgets).

``explore()`` shows sliders for the anti-yaw damper's stiffness ``k``, damping ``c``,
mounting angle ``alpha`` and the speed, and selectors for the track, the ride index and
the output point. Every change updates

* the Bode magnitude of the weighted carbody acceleration per unit track irregularity
  (exact wheelset delays) at the points,
* the map of the eigenvalues, with the carbody modes (bounce, pitch, bending) named,
* the comfort table (the chosen ride index at every point, :func:`ayd_ss.ride_index`),
* where the vehicle has lateral data, the critical (hunting) speed.

The numbers shown are those of :func:`ayd_ss.ride_index`, :func:`ayd_ss.modal_analysis`
and :func:`ayd_ss.lateral.critical_speed` for the same vehicle; the explorer keeps them in
:attr:`Explorer.results`. It needs ``ipywidgets`` (``pip install -e ".[notebook]"``).
"""

from __future__ import annotations

import io
import math
import os
import time
from dataclasses import dataclass

import numpy as np

from .comfort.indices import RIDE_INDICES, ride_index
from .comfort.model import ComfortModel
from .dampers import DamperModel, Maxwell
from .excitation.track import TRACK_QUALITY
from .model.modal import modal_analysis
from .model.vehicle import Vehicle

__all__ = ["Explorer", "ExplorerResults", "explore"]

# The critical-speed scan of the explorer: 20 km/h steps, then bisection to 1e-4 m/s
# (ayd-ss stability scans in 2.5 km/h steps; an unstable window narrower than 20 km/h,
# unusual for hunting, would be missed here and not there).
CRITICAL_SPEED_STEP_KMH = 20.0
# Frequencies of the Bode plot: 0.1 to 40 Hz
_F_HZ = np.logspace(-1.0, math.log10(40.0), 120)


@dataclass(frozen=True)
class ExplorerResults:
    """What the explorer shows after an update.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle with the sliders' damper, angle and the original points.
    speed_kmh : float
    track : str
    index : IndexResult
        :func:`ayd_ss.ride_index` at every point.
    modal : ModalResult
        :func:`ayd_ss.modal_analysis` of the vehicle.
    critical : CriticalSpeed or None
        The lateral model's critical speed, or None without lateral data.
    f_hz : ndarray
        Frequencies of the Bode plot (Hz).
    magnitude : dict of str to ndarray
        ``|H_w(j 2 pi f)|`` per point, (m/s^2)/m.
    seconds : float
        Wall time of the update (computation and drawing).
    """

    vehicle: Vehicle
    speed_kmh: float
    track: str
    index: object
    modal: object
    critical: object
    f_hz: np.ndarray
    magnitude: dict
    seconds: float


def _with_damper(base, k: float, c: float) -> DamperModel:
    """The vehicle's damper law with stiffness ``k`` and damping ``c``; Maxwell otherwise."""
    if isinstance(base, DamperModel):
        params = base.parameters()
        if {"k", "c"} <= set(params):
            return type(base)(**{**params, "k": k, "c": c})
    return Maxwell(k, c)


class Explorer:
    """The widgets of :func:`explore` and the numbers they show.

    Attributes
    ----------
    k, c, alpha, speed : ipywidgets slider
        Damper stiffness (N/m), damping (N s/m), mounting angle (deg) and speed (km/h).
    track, index, point : ipywidgets.Dropdown
        Track quality, ride index (:data:`ayd_ss.RIDE_INDICES`) and point (or ``"all"``).
    figure : ipywidgets.Image
        The Bode magnitude and the pole map (PNG).
    table, stability, status : ipywidgets.HTML
        The comfort table, the critical speed and the update's timing.
    results : ExplorerResults
        The numbers of the last update.
    widget : ipywidgets.VBox
        The whole explorer (what a notebook displays).
    """

    def __init__(self, vehicle: Vehicle, lateral=None, *, speed_kmh: float = 300.0,
                 track: str = "low", index: str = "nmv"):
        import ipywidgets as w

        self._base = vehicle
        self._lateral = lateral
        d = vehicle.damper
        params = d.parameters() if isinstance(d, DamperModel) else {}
        k0, c0 = float(params.get("k", 1e7)), float(params.get("c", 5e5))
        style = {"description_width": "6em"}
        layout = w.Layout(width="26em")

        def log_slider(value, lo, hi, label):
            return w.FloatLogSlider(value=value, base=10, min=lo, max=hi, step=0.02,
                                    description=label, readout_format=".3g",
                                    continuous_update=False, style=style, layout=layout)

        self.k = log_slider(k0, 5, 8.5, "k (N/m)")
        self.c = log_slider(c0, 3.5, 7, "c (N s/m)")
        self.alpha = w.FloatSlider(value=vehicle.alpha_deg, min=0.0, max=90.0, step=0.5,
                                   description="α (deg)", continuous_update=False,
                                   style=style, layout=layout)
        self.speed = w.FloatSlider(value=speed_kmh, min=10.0, max=600.0, step=5.0,
                                   description="V (km/h)", continuous_update=False,
                                   style=style, layout=layout)
        self.track = w.Dropdown(options=list(TRACK_QUALITY), value=track,
                                description="track", style=style)
        self.index = w.Dropdown(options=list(RIDE_INDICES), value=index,
                                description="index", style=style)
        names = [p.name for p in vehicle.description.points]
        self.point = w.Dropdown(options=["all", *names], value="all", description="point",
                                style=style)
        self.figure = w.Image(format="png")
        self.table = w.HTML()
        self.stability = w.HTML()
        self.status = w.HTML()
        self._setup_figure(names)
        self._critical_cache: dict = {}
        self.results: ExplorerResults | None = None
        controls = (self.k, self.c, self.alpha, self.speed, self.track, self.index,
                    self.point)
        for ctl in controls:
            ctl.observe(self._changed, names="value")
        self.widget = w.VBox([
            w.HBox([w.VBox([self.k, self.c, self.alpha, self.speed]),
                    w.VBox([self.track, self.index, self.point, self.stability])]),
            self.figure, self.table, self.status])
        self.update()

    # -- display -----------------------------------------------------------------------
    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def _changed(self, _change) -> None:
        self.update()

    # -- the numbers ---------------------------------------------------------------------
    def vehicle(self) -> Vehicle:
        """The vehicle at the sliders' ``k``, ``c`` and ``alpha``."""
        damper = _with_damper(self._base.damper, self.k.value, self.c.value)
        return replace_vehicle(self._base, damper, self.alpha.value)

    def _critical(self, damper, alpha_deg: float):
        if self._lateral is None:
            return None
        key = (repr(damper), float(alpha_deg))
        if key not in self._critical_cache:  # a speed, track or index change reuses it
            from .lateral import LateralVehicle, critical_speed

            lv = LateralVehicle(self._lateral, damper, alpha_deg=alpha_deg)
            self._critical_cache = {key: critical_speed(lv, step_kmh=CRITICAL_SPEED_STEP_KMH)}
        return self._critical_cache[key]

    def update(self) -> ExplorerResults:
        """Recompute and redraw for the widgets' current values."""
        t0 = time.perf_counter()
        vehicle = self.vehicle()
        speed, track = float(self.speed.value), self.track.value
        ix = RIDE_INDICES[self.index.value]
        res = ride_index(speed, index=ix.name, vehicle=vehicle, track=track)
        modal = modal_analysis(vehicle)
        critical = self._critical(vehicle.damper, vehicle.alpha_deg)
        model = ComfortModel(vehicle, weighting=ix.weighting)
        H, Hw = model.track_response(2 * np.pi * _F_HZ, model.plant.delays(speed / 3.6))
        names = list(model.point_names)
        magnitude = {n: np.abs(H[:, i] * Hw) for i, n in enumerate(names)}
        self._draw(vehicle, magnitude, modal, ix)
        self.table.value = self._table_html(res, ix)
        self.stability.value = self._stability_html(critical)
        seconds = time.perf_counter() - t0
        self.status.value = (f"<small>updated in {1e3 * seconds:.0f} ms "
                             f"({len(modal.eigenvalues)} eigenvalues)</small>")
        self.results = ExplorerResults(vehicle, speed, track, res, modal, critical, _F_HZ,
                                       magnitude, seconds)
        return self.results

    # -- drawing ---------------------------------------------------------------------------
    def _setup_figure(self, names) -> None:
        """Axes, labels and one line per point, made once: an update only moves data."""
        from matplotlib.figure import Figure  # no pyplot: the figure is drawn to PNG only
        from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

        fig = Figure(figsize=(10, 3.6), dpi=72)
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.14, top=0.9, wspace=0.22)
        ax, px = fig.subplots(1, 2, width_ratios=(1.2, 1.0))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(_F_HZ[0], _F_HZ[-1])
        # plain tick labels: the default log labels are mathtext, slow to lay out
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.0e}"))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_major_locator(LogLocator(numticks=6))
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("frequency (Hz)")
        ax.grid(True, which="major", lw=0.3)
        self._lines = {n: ax.plot(_F_HZ, np.ones_like(_F_HZ), label=n)[0] for n in names}
        ax.legend(fontsize=8, loc="lower left")
        (self._eig,) = px.plot([], [], "x", color="0.45", ms=5)
        (self._modes,) = px.plot([], [], "o", color="C3", ms=7, mfc="none", mew=1.6)
        px.axvline(0.0, color="0.6", lw=0.8)
        px.set_xlabel("Re λ (1/s)")
        px.set_ylabel("Im λ / 2π (Hz)")
        self._labels: list = []
        self._fig, self._bode, self._poles = fig, ax, px

    def _draw(self, vehicle, magnitude, modal, ix) -> None:
        ax, px = self._bode, self._poles
        shown = [n for n in magnitude if self.point.value in ("all", n)]
        for n, line in self._lines.items():
            line.set_ydata(magnitude[n])
            line.set_visible(n in shown)
        peak = max(magnitude[n].max() for n in shown)
        floor = min(magnitude[n].min() for n in shown)
        ax.set_ylim(max(floor, peak * 1e-4) / 1.5, peak * 1.5)
        ax.set_ylabel(f"|{ix.weighting}-weighted accel. / track| ((m/s²)/m)", fontsize=9)
        ax.set_title(f"weighted acceleration at {self.speed.value:g} km/h", fontsize=10)
        lam = np.asarray(modal.eigenvalues)
        up = lam[(lam.imag >= 0) & (np.abs(lam) < 2 * np.pi * 40.0)]
        self._eig.set_data(up.real, up.imag / (2 * np.pi))
        modes = list(modal.modes.items())
        ev = np.array([m.eigenvalue for _, m in modes])
        self._modes.set_data(ev.real, ev.imag / (2 * np.pi))
        for t in self._labels:
            t.remove()
        self._labels = [
            px.annotate(f"{name} {m.frequency_hz:.2f} Hz, ζ={m.damping_ratio:.3f}",
                        (m.eigenvalue.real, m.eigenvalue.imag / (2 * np.pi)),
                        xytext=(-6, 4 if i % 2 == 0 else -12),  # neighbours: above, below
                        textcoords="offset points", fontsize=8, ha="right")
            for i, (name, m) in enumerate(modes)]
        re_min = min(float(up.real.min()), float(ev.real.min()))
        px.set_xlim(1.15 * re_min, -0.12 * re_min)
        px.set_ylim(0.0, 1.15 * float(up.imag.max()) / (2 * np.pi))
        px.set_title(f"poles, k={self.k.value:.3g} N/m, c={self.c.value:.3g} N s/m, "
                     f"α={vehicle.alpha_deg:g}°", fontsize=10)
        buf = io.BytesIO()
        self._fig.savefig(buf, format="png")
        self.figure.value = buf.getvalue()

    def _table_html(self, res, ix) -> str:
        from ._html import html_table

        unit = "" if ix.unit == "-" else f" ({ix.unit})"
        rows = [(n, f"{res.values[n]:.3f}", f"{res.rms[n]:.4f}", res.comfort[n])
                for n in res.values if self.point.value in ("all", n)]
        return (f"<b>{ix.symbol}</b> at {res.speed_kmh:g} km/h, track {res.track}: "
                + html_table(["point", f"{ix.symbol}{unit}", "weighted RMS (m/s²)",
                              "comfort"], rows))

    @staticmethod
    def _stability_html(critical) -> str:
        if critical is None:
            return "<i>no lateral data: no critical speed</i>"
        if critical.critical_speed_kmh is None:
            return (f"critical speed: <b>stable up to {critical.max_speed_kmh:g} km/h</b>")
        return (f"critical speed: <b>{critical.critical_speed_kmh:.1f} km/h</b> "
                f"(hunting at {critical.hunting_frequency_hz:.2f} Hz)")


def replace_vehicle(vehicle: Vehicle, damper, alpha_deg: float) -> Vehicle:
    """``vehicle`` with another anti-yaw damper and mounting angle (same points, carbody)."""
    return Vehicle(vehicle.params, damper, alpha_deg=alpha_deg, carbody=vehicle.carbody,
                   points=vehicle.points)


def explore(vehicle=None, *, lateral=None, speed_kmh: float = 300.0, track: str = "low",
            index: str = "nmv") -> Explorer:
    """Explore a vehicle's ride comfort with sliders and selectors (Jupyter).

    Parameters
    ----------
    vehicle : Vehicle, str or path-like, optional
        A :class:`~ayd_ss.Vehicle`, or a vehicle file (or packaged vehicle name) read with
        :func:`ayd_ss.load_vehicle`. Defaults to the paper's vehicle, with its lateral
        data. The sliders' ``k`` and ``c`` replace the damper's ``k`` and ``c`` (a
        damper with no such parameters, or none, becomes a Maxwell damper).
    lateral : LateralParameters, optional
        Lateral data for the critical speed; by default those of the vehicle file's
        ``[lateral]`` table, the paper's for ``vehicle=None``, and none otherwise.
    speed_kmh : float, optional
        The initial speed (km/h).
    track : {"low", "high"}, optional
    index : {"nmv", "wz", "iso2631"}, optional

    Returns
    -------
    Explorer
        Displayed as the widgets by a notebook; its :attr:`~Explorer.results` hold the
        numbers shown.

    Examples
    --------
    >>> ex = explore()  # doctest: +SKIP
    >>> ex.speed.value = 200  # doctest: +SKIP
    """
    from ._units import kmh_to_ms
    from .lateral import LateralParameters

    kmh_to_ms(speed_kmh)  # one check of the speed at the public edge
    if track not in TRACK_QUALITY:
        raise ValueError(f"track={track!r} is not allowed: expected one of "
                         f"{sorted(TRACK_QUALITY)}")
    if index not in RIDE_INDICES:
        raise ValueError(f"index={index!r} is not allowed: expected one of "
                         f"{sorted(RIDE_INDICES)}")
    if vehicle is None:
        vehicle = Vehicle()
        lateral = LateralParameters() if lateral is None else lateral
    elif isinstance(vehicle, (str, os.PathLike)):
        from .model.vehicle_file import load_lateral, load_vehicle

        path = vehicle
        vehicle = load_vehicle(path)
        if lateral is None:
            try:
                lateral = load_lateral(path)
            except ValueError:  # load_vehicle has validated the file: it has no [lateral]
                lateral = None
    elif not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected a Vehicle, a vehicle "
                         "file or None")
    if lateral is not None and not isinstance(lateral, LateralParameters):
        raise ValueError(f"lateral={lateral!r} is not allowed: expected LateralParameters")
    return Explorer(vehicle, lateral, speed_kmh=speed_kmh, track=track, index=index)

