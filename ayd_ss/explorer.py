"""An interactive explorer of a vehicle's ride comfort in Jupyter (ipywidgets).

``explore()`` shows sliders for the anti-yaw damper's stiffness ``k``, damping ``c``,
mounting angle ``alpha`` and the speed, and selectors for the track, the ride index and
the output point. Every change updates

* the Bode magnitude of the weighted carbody acceleration per unit track irregularity
  (exact wheelset delays) at the points,
* the map of the eigenvalues, with the carbody modes (bounce, pitch, bending) named,
* the comfort table (the chosen ride index at every point, :func:`ayd_ss.ride_index`),
* where the vehicle has lateral data, the critical (hunting) speed.

The figure keeps its artists: an update moves their data and draws them over the kept
pixels of the axes, which are redrawn only when an axis range has to change (a range is
kept while the data fit it). The critical speed, a scan over the speed, is computed in a
background thread when ``k``, ``c`` or ``alpha`` change, so that the sliders answer at
once; it is shown when ready (:meth:`Explorer.wait` waits for it).

The numbers shown are those of :func:`ayd_ss.ride_index`, :func:`ayd_ss.modal_analysis`
and :func:`ayd_ss.lateral.critical_speed` for the same vehicle; the explorer keeps them in
:attr:`Explorer.results`. It needs ``ipywidgets`` (``pip install -e ".[notebook]"``).
"""

from __future__ import annotations

import html
import io
import math
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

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
# Critical speeds kept per (damper, angle), so that going back to a setting is immediate
_CRITICAL_CACHE_SIZE = 64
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
        The lateral model's critical speed; None without lateral data, while its scan runs
        (see ``critical_pending``) or if the scan failed (the reason is shown).
    f_hz : ndarray
        Frequencies of the Bode plot (Hz).
    magnitude : dict of str to ndarray
        ``|H_w(j 2 pi f)|`` per point, (m/s^2)/m.
    seconds : float
        Wall time of the update (computation and drawing).
    critical_pending : bool
        Whether the critical speed is being computed in the background: a change of ``k``,
        ``c`` or ``alpha`` starts its scan, which does not hold up the update; the result is
        shown (and put here) when ready, see :meth:`Explorer.wait`.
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
    critical_pending: bool = False


def _ok(found):
    """A scan's result as :attr:`ExplorerResults.critical`: None for a failure."""
    return None if isinstance(found, Exception) else found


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
        The numbers of the last update (its critical speed filled in when its background
        scan is done, see :meth:`wait`).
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
        self._critical_cache: dict = {}  # (damper, angle) -> CriticalSpeed or exception
        self._critical_key = None  # what the widgets ask for
        self._pending_key, self._pending = None, None  # the last scan started
        self._lock = threading.Lock()
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="critical-speed")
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

    def _scan(self, key, damper, alpha_deg: float) -> None:
        """The critical-speed scan, run by the background thread: cache the result and show
        it if the widgets still ask for it."""
        from .lateral import LateralVehicle, critical_speed

        try:
            lv = LateralVehicle(self._lateral, damper, alpha_deg=alpha_deg)
            found = critical_speed(lv, step_kmh=CRITICAL_SPEED_STEP_KMH)
        except Exception as exc:  # shown in place of the speed, never a plausible number
            found = exc
        with self._lock:
            if len(self._critical_cache) >= _CRITICAL_CACHE_SIZE:
                self._critical_cache.pop(next(iter(self._critical_cache)))
            self._critical_cache[key] = found
            if key == self._critical_key and self.results is not None:
                self.stability.value = self._stability_html(found)
                self.results = replace(self.results, critical=_ok(found),
                                       critical_pending=False)

    def _critical(self, damper, alpha_deg: float):
        """The cached critical speed (or failure) for this damper and angle, or None after
        starting its scan in the background. Call with the lock held."""
        key = (repr(damper), float(alpha_deg))
        self._critical_key = key
        if key in self._critical_cache:  # a speed, track or index change reuses it
            return self._critical_cache[key]
        if self._pending_key != key:
            if self._pending is not None:
                self._pending.cancel()  # not started yet: no longer asked for
            self._pending_key = key
            self._pending = self._pool.submit(self._scan, key, damper, alpha_deg)
        return None

    def wait(self, timeout: float | None = None) -> ExplorerResults:
        """The results once the background critical-speed scan of the last update is done.

        Parameters
        ----------
        timeout : float, optional
            Seconds to wait at most (``concurrent.futures.TimeoutError`` after).

        Returns
        -------
        ExplorerResults
        """
        if self._pending is not None:
            self._pending.result(timeout)
        return self.results

    def update(self) -> ExplorerResults:
        """Recompute and redraw for the widgets' current values."""
        t0 = time.perf_counter()
        vehicle = self.vehicle()
        speed, track = float(self.speed.value), self.track.value
        ix = RIDE_INDICES[self.index.value]
        res = ride_index(speed, index=ix.name, vehicle=vehicle, track=track)
        modal = modal_analysis(vehicle)
        model = ComfortModel(vehicle, weighting=ix.weighting)
        H, Hw = model.track_response(2 * np.pi * _F_HZ, model.plant.delays(speed / 3.6))
        names = list(model.point_names)
        magnitude = {n: np.abs(H[:, i] * Hw) for i, n in enumerate(names)}
        self._draw(vehicle, magnitude, modal, ix)
        self.table.value = self._table_html(res, ix)
        seconds = time.perf_counter() - t0
        self.status.value = (f"<small>updated in {1e3 * seconds:.0f} ms "
                             f"({len(modal.eigenvalues)} eigenvalues)</small>")
        with self._lock:  # the scan may finish meanwhile: read its cache once, here
            found = (None if self._lateral is None
                     else self._critical(vehicle.damper, vehicle.alpha_deg))
            pending = self._lateral is not None and found is None
            self.stability.value = self._stability_html(found, pending)
            self.results = ExplorerResults(vehicle, speed, track, res, modal, _ok(found),
                                           _F_HZ, magnitude, seconds, pending)
        return self.results

    # -- drawing ---------------------------------------------------------------------------
    def _setup_figure(self, names) -> None:
        """Axes, labels, legend and one artist per shown thing, made once.

        An update moves the data of these artists and blits them onto a background (axes,
        ticks, labels, legend) that is rendered only when an axis range changes.
        """
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure  # no pyplot: the figure is drawn to PNG only
        from matplotlib.ticker import FuncFormatter, LogLocator, NullLocator

        fig = Figure(figsize=(10, 3.6), dpi=72)
        FigureCanvasAgg(fig)
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.14, top=0.9, wspace=0.22)
        ax, px = fig.subplots(1, 2, width_ratios=(1.2, 1.0))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(_F_HZ[0], _F_HZ[-1])
        # plain tick labels: the default log labels are mathtext, slow to lay out; no minor
        # ticks: dozens of tick artists per redraw for little reading help
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.0e}"))
        ax.yaxis.set_major_locator(LogLocator(numticks=6))
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_minor_locator(NullLocator())
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("|weighted accel. / track| ((m/s²)/m)", fontsize=9)
        ax.grid(True, which="major", lw=0.3)
        self._lines = {n: ax.plot(_F_HZ, np.ones_like(_F_HZ), label=n, animated=True)[0]
                       for n in names}
        # in the background, upper left: the weighted acceleration is small at low frequency
        legend = ax.legend(fontsize=8, loc="upper left")
        (self._eig,) = px.plot([], [], "x", color="0.45", ms=5, animated=True)
        (self._modes,) = px.plot([], [], "o", color="C3", ms=7, mfc="none", mew=1.6,
                                 animated=True)
        px.axvline(0.0, color="0.6", lw=0.8)
        px.set_xlabel("Re λ (1/s)")
        px.set_ylabel("Im λ / 2π (Hz)")
        for a in (ax, px):  # the titles change with the sliders: drawn with the data; a
            # fixed height spares the layout of every tick label at each redraw
            a.set_title(" ", fontsize=10, y=1.01).set_animated(True)
        self._fig, self._bode, self._poles, self._legend = fig, ax, px, legend
        self._label_pool: list = []  # one annotation per carbody mode, re-used
        self._labels: list = []  # those shown by the last update
        self._background = None  # per panel, the pixels of the axes, ticks and labels
        self._poles_key = None  # the damper and angle the pole map shows
        self._boxes = self._blank = None  # the panels' pixel boxes; their blank pixels

    def _mode_labels(self, n: int) -> list:
        """``n`` annotations of the pole map, made the first time they are needed."""
        while len(self._label_pool) < n:
            i = len(self._label_pool)
            self._label_pool.append(self._poles.annotate(
                "", (0.0, 0.0), xytext=(-6, 4 if i % 2 == 0 else -12),  # neighbours: above,
                textcoords="offset points", fontsize=8, ha="right",   # below
                animated=True, clip_on=True))
        for t in self._label_pool[n:]:
            t.set_visible(False)
        return self._label_pool[:n]

    def _draw(self, vehicle, magnitude, modal, ix) -> None:
        ax = self._bode
        shown = [n for n in magnitude if self.point.value in ("all", n)]
        for n, line in self._lines.items():
            line.set_ydata(magnitude[n])
            line.set_visible(n in shown)
        # the range covers every point, so that the point selector does not rescale; it is
        # kept while the peak stays within it by less than 30 times (no background redraw)
        peak = max(float(m.max()) for m in magnitude.values())
        floor = max(min(float(m.min()) for m in magnitude.values()), peak * 1e-4)
        hi = ax.get_ylim()[1]
        bode_range = self._background is None or not hi / 30.0 <= peak <= hi / 1.1
        if bode_range:
            ax.set_ylim(floor / 1.5, peak * 3.0)
        ax.set_title(f"{ix.weighting}-weighted acceleration at {self.speed.value:g} km/h",
                     fontsize=10)
        # the pole map depends on the damper and the angle only: redrawn when they change
        poles_key = (repr(vehicle.damper), vehicle.alpha_deg)
        poles = self._background is None or poles_key != self._poles_key
        poles_range = poles and self._set_poles(vehicle, modal)
        self._poles_key = poles_key
        self.figure.value = self._render(ranges=(bode_range, poles_range), poles=poles)

    def _set_poles(self, vehicle, modal) -> bool:
        """Move the pole map's markers and labels; True if its axis range had to change."""
        px = self._poles
        lam = np.asarray(modal.eigenvalues)
        up = lam[(lam.imag >= 0) & (np.abs(lam) < 2 * np.pi * 40.0)]
        self._eig.set_data(up.real, up.imag / (2 * np.pi))
        modes = list(modal.modes.items())
        ev = np.array([m.eigenvalue for _, m in modes], dtype=complex)
        self._modes.set_data(ev.real, ev.imag / (2 * np.pi))
        self._labels = self._mode_labels(len(modes))
        for t, (name, m) in zip(self._labels, modes):
            t.xy = (m.eigenvalue.real, m.eigenvalue.imag / (2 * np.pi))
            t.set_text(f"{name} {m.frequency_hz:.2f} Hz, ζ={m.damping_ratio:.3f}")
            t.set_visible(True)
        px.set_title(f"poles, k={self.k.value:.3g} N/m, c={self.c.value:.3g} N s/m, "
                     f"α={vehicle.alpha_deg:g}°", fontsize=10)
        re_min = min(float(up.real.min()), float(ev.real.min(initial=0.0)))
        im_max = float(up.imag.max()) / (2 * np.pi)
        (x0, x1), y1 = px.get_xlim(), px.get_ylim()[1]
        if (self._background is not None and self._keep(x1 - x0, -1.15 * re_min)
                and x0 <= 1.15 * re_min and self._keep(y1, 1.15 * im_max)):
            return False
        # with room: the damper's real pole (-k/c) moves far with the sliders
        px.set_xlim(2.0 * re_min, -0.12 * 2.0 * re_min)
        px.set_ylim(0.0, 1.6 * im_max)
        return True

    @staticmethod
    def _keep(width: float, needed: float) -> bool:
        """Whether an axis ``width`` shows the ``needed`` one, at most 6 times over: a range
        is kept while the data fit it, as its change redraws the background."""
        return needed <= width <= 6.0 * needed

    def _render(self, *, ranges=(False, False), poles: bool = True) -> bytes:
        """The figure as PNG.

        The background of each panel (its axes, ticks and labels: every artist not
        animated) is rendered when its axis range changed (``ranges``: Bode, pole map) and
        its pixels kept; an update restores them and draws the moving artists over them,
        on the pole map only if ``poles``, its data having changed.
        """
        from PIL import Image

        fig, canvas = self._fig, self._fig.canvas
        if self._background is None or (any(ranges) and self._boxes is None):
            self._first_render()
            poles = True
        else:
            for i, axes in enumerate((self._bode, self._poles)):
                if ranges[i]:  # this panel's background alone, over a blank one
                    canvas.restore_region(self._blank[i])
                    fig.draw_artist(axes)
                    self._background[i] = canvas.copy_from_bbox(self._boxes[i])
            poles |= ranges[1]
        canvas.restore_region(self._background[0])
        for line in self._lines.values():
            if line.get_visible():
                fig.draw_artist(line)
        fig.draw_artist(self._bode.title)
        if poles:
            canvas.restore_region(self._background[1])
            for artist in (self._eig, self._modes, *self._labels, self._poles.title):
                fig.draw_artist(artist)
        buf = io.BytesIO()
        # opaque figure: RGB, and a fast zlib level (the PNG is a few tens of kB either way)
        Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw",
                         "RGBA", 0, 1).convert("RGB").save(buf, format="png",
                                                           compress_level=1)
        return buf.getvalue()

    def _first_render(self) -> None:
        """Render the whole figure; keep each panel's pixels, blank and drawn."""
        fig, canvas = self._fig, self._fig.canvas
        for a in fig.axes:
            a.set_visible(False)
        canvas.draw()
        for a in fig.axes:
            a.set_visible(True)
        self._boxes = self._panel_boxes(canvas.get_renderer())
        boxes = self._boxes or [fig.bbox, fig.bbox]  # no split: both are the whole figure
        self._blank = [canvas.copy_from_bbox(b) for b in boxes]
        canvas.draw()
        self._background = [canvas.copy_from_bbox(b) for b in boxes]

    def _panel_boxes(self, renderer) -> list | None:
        """The pixel boxes of the two panels (each axes with its ticks and labels, up to the
        figure's top for its title), split between them; None if they do not separate."""
        from matplotlib.transforms import Bbox

        left = Bbox.union([self._bode.get_window_extent(),
                           self._bode.xaxis.get_tightbbox(renderer)])
        right = Bbox.union([self._poles.get_window_extent(),
                            self._poles.yaxis.get_tightbbox(renderer)])
        if left.x1 + 2 >= right.x0 - 2:
            return None
        mid = 0.5 * (left.x1 + right.x0)
        w, h = self._fig.bbox.x1, self._fig.bbox.y1
        return [Bbox([[0, 0], [mid, h]]), Bbox([[mid, 0], [w, h]])]

    def _table_html(self, res, ix) -> str:
        from ._html import html_table

        unit = "" if ix.unit == "-" else f" ({ix.unit})"
        rows = [(n, f"{res.values[n]:.3f}", f"{res.rms[n]:.4f}", res.comfort[n])
                for n in res.values if self.point.value in ("all", n)]
        return (f"<b>{ix.symbol}</b> at {res.speed_kmh:g} km/h, track {res.track}: "
                + html_table(["point", f"{ix.symbol}{unit}", "weighted RMS (m/s²)",
                              "comfort"], rows))

    @staticmethod
    def _stability_html(critical, pending: bool = False) -> str:
        if pending:
            return "<i>critical speed: computing…</i>"
        if critical is None:
            return "<i>no lateral data: no critical speed</i>"
        if isinstance(critical, Exception):
            return f"critical speed: <b>not found</b> ({html.escape(str(critical))})"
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

