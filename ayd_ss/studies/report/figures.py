"""The report's figures: one function per figure, from its dataset(s) to a figure and its
caption. Nothing here computes a result; the datasets come from
:mod:`ayd_ss.studies.report.study`.

``ctx`` is the :class:`FigureContext` of the report: its points, the ride index's labels
and the caption texts of the grids.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import plots
from .settings import A_LOW, K3, LEGACY_POINTS


@dataclass(frozen=True)
class FigureContext:
    """What every figure of one report shares."""

    points: tuple[str, ...]
    lab: dict  # settings.index_labels(index)
    speeds: np.ndarray
    speed_step_kmh: float
    n_c: int

    @property
    def pts_txt(self) -> str:
        return ", ".join(self.points)

    @property
    def step_txt(self) -> str:
        return (f"{self.speeds[0]:g}-{self.speeds[-1]:g} km/h in "
                f"{self.speed_step_kmh:g} km/h steps")

    @property
    def track_txt(self) -> str:
        return f"low-quality track A = {A_LOW:.3e} rad m"


def new_figure(ncols=3):
    """A figure of ``ncols`` panels in a row, with a fixed layout."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    # a fixed layout: constrained layout doubles the drawing time
    fig, axes = plt.subplots(1, ncols, figsize=(5.2 * ncols, 4.4))
    fig.subplots_adjust(left=0.06, right=0.99, bottom=0.12, top=0.85, wspace=0.28)
    return fig, np.atleast_1d(axes)


def _pct(new, old):
    return 100.0 * (new - old) / old


def psd_at_point(grid, none, point: str, ctx: FigureContext):
    """Figs 3-5: the PSD at one point, a panel per k, a curve per c."""
    ref = none.psd.isel(speed_kmh=0, alpha_deg=0)
    fig, axes = new_figure()
    for ax, k in zip(axes, K3):
        plots.plot_psd(grid.psd.sel(k=k, point=point).isel(speed_kmh=0, alpha_deg=0),
                       "c", reference=ref.sel(point=point), ax=ax,
                       title=f"{plots.format_value('k', k)}")
    fig.suptitle(f"PSD of vertical acceleration, {plots.point_title(grid, point)}")
    return fig, (f"Acceleration PSD at {point}, 300 km/h, alpha = 10 deg, k = 5e6/1e7/5e7 N/m "
                 f"(panels) x c = 1e5/5e5/1e6 N s/m, dashed: without anti-yaw dampers; "
                 f"{ctx.track_txt}.")


PSD_BY = {"fig07_psd_k.png": ("psd_k", "k", "c = 5e5 N s/m, alpha = 10 deg, k = 1e6-1e8 N/m"),
          "fig08_psd_c.png": ("psd_c", "c", "k = 1e7 N/m, alpha = 10 deg, c = 1e5-5e6 N s/m"),
          "fig09_psd_alpha.png": ("psd_alpha", "alpha_deg",
                                  "k = 1e7 N/m, c = 5e5 N s/m, alpha = 0-20 deg")}
"""Figs 7-9: file -> (dataset name, the varied parameter, the caption's grid)."""


def psd_by_parameter(ds, none, hue: str, what: str, ctx: FigureContext):
    """Figs 7-9: the PSD at every point, a curve per value of ``hue``."""
    ref = none.psd.isel(speed_kmh=0, alpha_deg=0)
    fig, axes = new_figure(len(ctx.points))
    da = ds.psd.isel(speed_kmh=0).squeeze(drop=True)
    for ax, point in zip(axes, ctx.points):
        plots.plot_psd(da.sel(point=point), hue, reference=ref.sel(point=point), ax=ax,
                       title=plots.point_title(ds, point))
    fig.suptitle(f"PSD of vertical acceleration at 300 km/h, {what}")
    return fig, (f"Acceleration PSD at {ctx.pts_txt}, 300 km/h, {what}, dashed: without "
                 f"anti-yaw dampers; {ctx.track_txt}.")


def eigenfrequencies_versus_c(modal, f0: dict, c_grid, ctx: FigureContext):
    """Fig. 6: bounce, pitch and bending frequencies versus c, a curve per k."""
    fig, axes = new_figure()
    for ax, mode in zip(axes, ("bounce", "pitch", "bending")):
        plots.plot_eigenfrequencies(modal.frequency_hz.sel(mode=mode).isel(alpha_deg=0),
                                    "k", reference=f0[mode], ax=ax, title=f"{mode} mode")
    fig.suptitle("Carbody eigenfrequencies (damped, Im(lambda)/2pi) versus anti-yaw "
                 "damping, alpha = 10 deg")
    return fig, (f"Bounce, pitch and bending frequencies versus c ({c_grid[0]:.0e}-"
                 f"{c_grid[-1]:.0e} N s/m, {ctx.n_c} log points), k = 1e6-1e8 N/m, "
                 "alpha = 10 deg; dashed: without anti-yaw dampers.")


def index_versus_speed(sp, sp0, point: str, ctx: FigureContext):
    """Figs 10-12: the ride index at one point versus speed, a panel per k, a curve per c."""
    lab, index = ctx.lab, ctx.lab["name"]
    nmv10 = sp[index].sel(alpha_deg=10.0)
    base = sp0[index].isel(alpha_deg=0)
    fig, axes = new_figure()
    for ax, k in zip(axes, K3):
        plots.plot_nmv_speed(nmv10.sel(k=k, point=point), "c", reference=base.sel(point=point),
                             ax=ax, title=plots.format_value("k", k))
        ax.set_ylabel(lab["axis"])
    fig.suptitle(f"Comfort index {lab['tex']}{lab['unit']} versus speed, "
                 f"{plots.point_title(sp, point)}, " r"$\alpha$ = 10°")
    return fig, (f"{lab['text']} at {point} versus speed, {ctx.step_txt}, alpha = 10 deg, "
                 "k = 5e6/1e7/5e7 N/m (panels) x c = 1e5/5e5/1e6 N s/m, dashed: without "
                 f"anti-yaw dampers; {ctx.track_txt}.")


def _short(ctx: FigureContext) -> str:
    return "NMV" if ctx.lab["name"] == "nmv" else ctx.lab["text"]  # the paper's captions


def index_reduction(sp, sp0, ctx: FigureContext):
    """Fig. 13: reduction of the ride index by the dampers (k = 5e7 N/m) versus speed."""
    lab, index, sh = ctx.lab, ctx.lab["name"], _short(ctx)
    red = -_pct(sp[index].sel(alpha_deg=10.0, k=5e7), sp0[index].isel(alpha_deg=0))
    fig, axes = new_figure(len(ctx.points))
    for ax, point in zip(axes, ctx.points):
        plots.plot_percent_change(red.sel(point=point), "c", ax=ax,
                                  title=plots.point_title(sp, point),
                                  ylabel=f"reduction of {lab['tex']} (%)")
    fig.suptitle(f"Reduction of {lab['tex']} by the anti-yaw dampers, "
                 r"$k = 5\cdot10^7$ N/m, $\alpha$ = 10°")
    return fig, (f"Percentage reduction of {lab['text']} against the vehicle without "
                 f"anti-yaw dampers, 100 ({sh}_0 - {sh})/{sh}_0, versus speed "
                 f"({ctx.step_txt}), k = 5e7 N/m, c = 1e5/5e5/1e6 N s/m, alpha = 10 deg.")


def alpha_effect(sp, ctx: FigureContext):
    """Fig. 15: change of the ride index when alpha goes from 0 to 10 deg (k = 1e7 N/m)."""
    lab, index, sh = ctx.lab, ctx.lab["name"], _short(ctx)
    chg = _pct(sp[index].sel(k=1e7, alpha_deg=10.0), sp[index].sel(k=1e7, alpha_deg=0.0))
    fig, axes = new_figure(len(ctx.points))
    for ax, point in zip(axes, ctx.points):
        plots.plot_percent_change(chg.sel(point=point), "c", ax=ax,
                                  title=plots.point_title(sp, point),
                                  ylabel=f"change of {lab['tex']} (%)")
    fig.suptitle(f"Change of {lab['tex']} when " r"$\alpha$ goes from 0° to 10°, "
                 r"$k = 10^7$ N/m")
    return fig, (f"Percentage change of {lab['text']} when alpha goes from 0 to 10 deg, "
                 f"100 ({sh}_10 - {sh}_0)/{sh}_0, versus speed ({ctx.step_txt}), "
                 "k = 1e7 N/m, c = 1e5/5e5/1e6 N s/m.")


def nmv_versus_c(vc, t3, c_grid, ctx: FigureContext):
    """Fig. 14: NMV_z versus c at 300 km/h, a curve per k, with the Table 3 optima."""
    fig, axes = new_figure(len(ctx.points))
    for ax, point in zip(axes, ctx.points):
        rows3 = [r for r in t3.rows if LEGACY_POINTS.get(r.point, r.point) == point]
        plots.plot_nmv_damping(
            vc.nmv.sel(point=point).isel(speed_kmh=0, alpha_deg=0), "k",
            optima=[(r.c, r.nmv) for r in rows3],
            reference=rows3[0].nmv_no_ayd if rows3 else None, ax=ax,
            title=plots.point_title(vc, point))
    fig.suptitle(r"NMV$_z$ versus anti-yaw damping at 300 km/h, $\alpha$ = 10°")
    return fig, (f"NMV_z at {ctx.pts_txt} versus c ({c_grid[0]:.0e}-{c_grid[-1]:.0e} N s/m, "
                 f"{ctx.n_c} log points) at 300 km/h, alpha = 10 deg, k = 5e6/1e7/5e7 N/m; "
                 "dots: Table 3 optima; dashed: without anti-yaw dampers.")


def linearisation_note(ds) -> str:
    """What a caption adds for a dataset of a nonlinear damper (its sweep's
    ``method="equivalent-linear"``); empty otherwise."""
    if ds.attrs.get("method") != "equivalent-linear":
        return ""
    return ("; the nonlinear damper by Gaussian equivalent linearisation at each speed "
            "(its c_eq, sigma_v and estimated_error are in the data file)")


def user_damper_index(user, sp, sp0, label: str, ctx: FigureContext):
    """Fig. 16: the user damper's ride index versus speed against the reference Maxwell."""
    lab, index = ctx.lab, ctx.lab["name"]
    base = sp0[index].isel(alpha_deg=0)
    maxwell = sp[index].sel(k=1e7, c=5e5, alpha_deg=10.0)
    fig, axes = new_figure(len(ctx.points))
    for ax, point in zip(axes, ctx.points):
        plots.plot_nmv_speed(user[index].sel(point=point).isel(alpha_deg=0), ax=ax,
                             reference=base.sel(point=point),
                             title=plots.point_title(user, point))
        ax.set_ylabel(lab["axis"])
        ax.lines[0].set_label(f"user damper: {label}")
        ax.plot(maxwell["speed_kmh"], maxwell.sel(point=point), ":", color="0.4",
                label="Maxwell k = 1e7 N/m, c = 5e5 N s/m")
        ax.legend(fontsize=7)
    fig.suptitle(f"{lab['tex']}{lab['unit']} versus speed with the user damper, "
                 r"$\alpha$ = 10°")
    return fig, (f"{lab['text']} at {ctx.pts_txt} versus speed ({ctx.step_txt}), user "
                 f"anti-yaw damper {label}, alpha = 10 deg; dotted: Maxwell k = 1e7 N/m, "
                 f"c = 5e5 N s/m; dashed: without anti-yaw dampers; {ctx.track_txt}"
                 f"{linearisation_note(user)}.")


def user_damper_psd(user_psd, none, label: str, ctx: FigureContext):
    """Fig. 17: the user damper's PSD at 300 km/h."""
    ref = none.psd.isel(speed_kmh=0, alpha_deg=0)
    fig, axes = new_figure(len(ctx.points))
    da = user_psd.psd.isel(speed_kmh=0, alpha_deg=0)
    for ax, point in zip(axes, ctx.points):
        plots.plot_psd(da.sel(point=point), reference=ref.sel(point=point), ax=ax,
                       title=plots.point_title(user_psd, point))
        ax.lines[0].set_label(f"user damper: {label}")
        ax.legend(fontsize=7)
    fig.suptitle("PSD of vertical acceleration at 300 km/h with the user damper, "
                 r"$\alpha$ = 10°")
    return fig, (f"Acceleration PSD at {ctx.pts_txt}, 300 km/h, user anti-yaw damper "
                 f"{label}, alpha = 10 deg; dashed: without anti-yaw dampers; "
                 f"{ctx.track_txt}{linearisation_note(user_psd)}.")


def design_map_figure(ds):
    """Fig. 18: the anti-yaw damper's design map (NMV_z at C and critical speed)."""
    import matplotlib.pyplot as plt

    from ...lateral.plots import plot_design_map

    n_k, n_c = ds.sizes["k"], ds.sizes["c"]
    fig, ax = plt.subplots(figsize=(7, 5.5))
    plot_design_map(ds, ax=ax, min_critical_speed_kmh=400.0,
                    title="Anti-yaw damper: NMV$_z$ at C (300 km/h) and critical speed")
    return fig, (f"Design map of the Maxwell anti-yaw damper (alpha = 10 deg) on a {n_k} x "
                 f"{n_c} log grid (k 1e6-1e8 N/m, c 1e5-5e6 N s/m): filled contours NMV_z at "
                 "C, 300 km/h, low-quality track (vertical model); lines: critical (hunting) "
                 "speed of the shipped coach's lateral model (docs/model.md, The lateral "
                 "model); hatched: critical speed below 400 km/h.")


def layout_figure(vehicle, label: str):
    """The model drawing of the report's own vehicle (:meth:`ayd_ss.Vehicle.plot_layout`)."""
    ax = vehicle.plot_layout()
    return ax.figure, (f"Side view of the model of {label}: carbody with its neutral fibre and "
                       "output points, bogies, primary and secondary suspensions and the "
                       "anti-yaw dampers at their mounting angle alpha = "
                       f"{vehicle.alpha_deg:g} deg. Lengths, the bracket depth h and alpha are "
                       "to scale; wheel, frame and suspension heights are schematic.")


def _blow_off_dampers(bo) -> str:
    s = bo.settings
    return (f"bilinear anti-yaw dampers k_s = {s['k_s']:.3g} N/m, c1 = {s['c1']:.3g} N s/m, "
            f"c2 = {s['c2']:.3g} N s/m, alpha = {s['alpha_deg']:g} deg")


def blow_off_figure(bo):
    """Fig. 19: NMV_z at C, B1, B2 and the hunting speed against the blow-off velocity."""
    fig = bo.plot()
    s = bo.settings
    rng = bo.design_range
    if rng is not None:  # shade it on both panels
        for ax in fig.axes:
            ax.axvspan(*rng, color="C2", alpha=0.12, lw=0)
    cap = ("" if s.get("max_blow_off_force_N") is None
           else f"; blow-off force cap {1e-3 * s['max_blow_off_force_N']:g} kN")
    return fig, (f"Left: NMV_z at C, B1, B2 (Gaussian equivalent linearisation, "
                 f"{s['speed_kmh']:g} km/h, low-quality track) against the blow-off velocity "
                 f"v0, dashed: the limit {s['nmv_limit']:g}. Right: hunting speed of the "
                 f"paper's coach for a {s['perturbation_mm']:g} mm lateral perturbation "
                 "(describing function), the linear critical speed and the target "
                 f"{s['min_hunting_speed_kmh']:g} km/h (dashed). Shaded: the design range "
                 f"(table of the section). Dampers: {_blow_off_dampers(bo)}{cap}.")


def bifurcation_figure(bo):
    """Fig. 20: the hunting bifurcation curve (speed against amplitude) of each ``v0``."""
    import matplotlib.pyplot as plt

    from ...lateral.describing_function import plot_bifurcation

    fig, ax = plt.subplots(figsize=(7.5, 5))
    mm = bo.settings["perturbation_mm"]
    for v0, m in zip(bo.v0, bo.maps):
        plot_bifurcation(m, ax)
        ax.lines[-1].set_label(f"v0 = {v0:.3g} m/s ({m.branch})")
    ax.axhline(mm, color="k", ls=":", lw=1, label=f"{mm:g} mm perturbation")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig, ("Hunting bifurcation curves of the paper's coach (describing function): "
                 "the speed at which a limit cycle of the given lateral amplitude is neutral, "
                 f"one curve per blow-off velocity v0 (at amplitude 0: the linear critical speed); "
                 f"{_blow_off_dampers(bo)}. The hunting speed of Fig. 19 is each curve's lowest "
                 f"speed at amplitudes up to {mm:g} mm (dotted line).")
