"""A side view of a :class:`~ayd_ss.Vehicle`, drawn from its own geometry.

:func:`plot_layout` draws the carbody (with its neutral fibre and output points), the two
bogies on their wheelsets, the primary and secondary suspensions and the anti-yaw dampers
at their mounting angle, with the carbody brackets at depth ``h`` below the neutral fibre.
Longitudinal positions (``Lc``, ``ac``, ``ab``, ``b``), the depth ``h`` and the angle
``alpha`` are to scale (equal axes), so the drawing follows a vehicle file; the heights of
the wheels, the bogie frames and the suspension gaps are schematic.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from .vehicle import Vehicle

__all__ = ["plot_layout"]

# Schematic heights (m above the rail) of the parts whose height the model does not use
_WHEEL_R = 0.45
_FRAME = (1.0, 1.3)  # bogie frame bottom, top
_POST = 0.25  # carbody bracket below the underframe
_GAP = 0.5  # largest vertical drop of an anti-yaw damper
_COLORS = {"carbody": "#4c72b0", "bogie": "#55a868", "primary": "#8172b2",
           "secondary": "#c44e52", "anti_yaw": "#dd8452", "track": "0.3"}


def _spring(ax, x, y0, y1, *, color, width=0.16, turns=4, lw=1.3):
    """A zigzag spring from (x, y0) up to (x, y1)."""
    n = 2 * turns
    ys = np.linspace(y0, y1, n + 3)
    xs = np.full_like(ys, x)
    xs[1:-1][1::2] += width / 2
    xs[1:-1][0::2] -= width / 2
    xs[1], xs[-2] = x, x  # straight ends
    ax.plot(xs, ys, color=color, lw=lw, solid_joinstyle="miter")


def _dashpot(ax, x, y0, y1, *, color, width=0.16, lw=1.3):
    """A dashpot (cylinder and piston) from (x, y0) up to (x, y1)."""
    ym = 0.5 * (y0 + y1)
    h = 0.22 * (y1 - y0)
    w = width / 2
    ax.plot([x, x], [y0, ym - h], color=color, lw=lw)
    ax.plot([x - w, x - w, x + w, x + w], [ym + h, ym - h, ym - h, ym + h], color=color, lw=lw)
    ax.plot([x - 0.7 * w, x + 0.7 * w], [ym, ym], color=color, lw=2 * lw)
    ax.plot([x, x], [ym, y1], color=color, lw=lw)


def _damper_along(ax, p0, p1, *, color, lw=2.2):
    """An anti-yaw damper from ``p0`` (bogie end) to ``p1`` (carbody bracket)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    body0, body1 = p0 + 0.3 * d, p0 + 0.62 * d
    ax.plot(*zip(p0, p1), color=color, lw=lw, solid_capstyle="round")
    ax.plot(*zip(body0, body1), color=color, lw=3 * lw, solid_capstyle="butt", alpha=0.9)
    ax.plot(*p0, "o", color=color, ms=3.5)
    ax.plot(*p1, "o", color=color, ms=3.5)


def _dimension(ax, x0, x1, y, text, *, color="0.25"):
    ax.annotate("", (x0, y), (x1, y),
                arrowprops={"arrowstyle": "<->", "color": color, "lw": 0.8,
                            "shrinkA": 0, "shrinkB": 0})
    ax.text(0.5 * (x0 + x1), y, text, ha="center", va="center", fontsize=8, color=color,
            bbox={"boxstyle": "square,pad=0.15", "fc": "white", "ec": "none"})


def plot_layout(vehicle: Vehicle | None = None, ax=None):
    """Draw the side view of a vehicle: carbody, bogies, suspensions, anti-yaw dampers.

    The front of the vehicle (the direction of travel, ``xi > 0``) is on the right.
    Each bogie carries two anti-yaw dampers at the mounting angle ``alpha`` to the
    horizontal, from the bogie frame to a carbody bracket at ``xi_a = +-(ac +- b)``, at
    depth ``h`` below the carbody's neutral fibre (docs/model.md, the anti-yaw damper
    geometry). The output points are marked on the carbody.

    Parameters
    ----------
    vehicle : Vehicle, optional
        Defaults to ``Vehicle()`` (the paper's coach, ``alpha = 10`` degrees).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new figure (12 x 4 in) by default.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> ax = Vehicle(alpha_deg=30).plot_layout()
    >>> ax.get_xlabel()
    'longitudinal position xi (m, front to the right)'
    """
    import matplotlib.pyplot as plt

    from .vehicle import Vehicle

    vehicle = Vehicle() if vehicle is None else vehicle
    if ax is not None:
        _draw(ax, vehicle, detail=False)
        return ax
    # the whole vehicle to scale is long and flat: a detail of the front bogie beneath it
    fig, (ax, detail) = plt.subplots(2, 1, figsize=(11, 9), height_ratios=(1.0, 1.7))
    # fixed margins: constrained layout gives up on equal-aspect axes with an outside legend
    fig.subplots_adjust(left=0.07, right=0.8, bottom=0.06, top=0.96, hspace=0.18)
    _draw(ax, vehicle, detail=False)
    _draw(detail, vehicle, detail=True)
    return ax


def _draw(ax, vehicle: Vehicle, *, detail: bool) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    p = vehicle.params
    alpha = math.radians(vehicle.alpha_deg)
    c = _COLORS
    fs = 9 if detail else 8

    # heights: carbody bracket, underframe, neutral fibre, roof
    y_bracket = _FRAME[1] + 0.15 + _GAP
    y_floor = y_bracket + _POST
    y_fibre = y_bracket + p.h
    y_roof = max(y_fibre + (y_fibre - y_floor), y_floor + 2.0)
    half = p.Lc / 2

    # track and wheelsets
    ax.axhline(0.0, color=c["track"], lw=2)
    for xw in p.wheelset_positions:
        ax.add_patch(Circle((xw, _WHEEL_R), _WHEEL_R, fc="white", ec=c["track"], lw=1.5))
        ax.plot(xw, _WHEEL_R, "o", color=c["track"], ms=3)

    # bogie frames, primary suspensions (one spring-damper pair per wheelset)
    frame_half = p.ab + 0.45
    for i, xb in enumerate((p.ac, -p.ac), start=1):
        ax.add_patch(Rectangle((xb - frame_half, _FRAME[0]), 2 * frame_half,
                               _FRAME[1] - _FRAME[0], fc="#e5f2e8", ec=c["bogie"], lw=1.5))
        ax.text(xb - frame_half + 0.1, 0.5 * sum(_FRAME), f"bogie {i}", ha="left",
                va="center", fontsize=fs, color=c["bogie"])
    for xw in p.wheelset_positions:
        _spring(ax, xw - 0.12, _WHEEL_R, _FRAME[0], color=c["primary"], width=0.14, turns=2)
        _dashpot(ax, xw + 0.12, _WHEEL_R, _FRAME[0], color=c["primary"], width=0.12)

    # secondary suspension at each bogie pivot
    for xb in (p.ac, -p.ac):
        _spring(ax, xb - 0.18, _FRAME[1], y_floor, color=c["secondary"], width=0.2)
        _dashpot(ax, xb + 0.18, _FRAME[1], y_floor, color=c["secondary"], width=0.18)

    # carbody and its neutral fibre
    ax.add_patch(Rectangle((-half, y_floor), p.Lc, y_roof - y_floor, fc="#eef2f9",
                           ec=c["carbody"], lw=1.8, zorder=0))
    ax.plot([-half, half], [y_fibre, y_fibre], ls="--", lw=0.9, color=c["carbody"])
    ax.text(-half + 0.3, y_fibre + 0.08, "neutral fibre", fontsize=8, color=c["carbody"],
            va="bottom")
    ax.text(0.0, y_roof - 0.15, "carbody", ha="center", va="top", fontsize=10,
            color=c["carbody"])

    # anti-yaw dampers: bracket at xi_a, drawn at alpha toward its bogie's centre
    brackets = ((p.ac + p.b, +1), (p.ac - p.b, -1), (-(p.ac - p.b), +1), (-(p.ac + p.b), -1))
    drop = _GAP if alpha >= math.radians(89.9) else min(_GAP, 0.6 * p.b * math.tan(alpha))
    reach = 0.6 * p.b if alpha == 0 else drop / math.tan(alpha)
    first = None
    if vehicle.damper is not None:
        for xi_a, sg in brackets:
            top = (xi_a, y_bracket)
            low = (xi_a - sg * reach, y_bracket - drop)
            ax.plot([xi_a, xi_a], [y_bracket, y_floor], color=c["anti_yaw"], lw=2.5)  # bracket
            ax.plot([low[0], low[0]], [_FRAME[1], low[1]], color=c["anti_yaw"], lw=2.5)
            _damper_along(ax, low, top, color=c["anti_yaw"])
            first = first or (low, sg)
        if detail:
            _angle_and_depth(ax, vehicle, first, reach, y_bracket, y_fibre)
    else:
        ax.text(p.ac, y_bracket - 0.1, "no anti-yaw dampers", ha="center", va="top",
                fontsize=fs, color=c["anti_yaw"])

    # output points on the carbody floor
    for pt in vehicle.description.points:
        ax.plot(pt.xi, y_floor + 0.12, marker="v", color="k", ms=7)
        ax.text(pt.xi, y_floor + 0.3, pt.name, ha="center", va="bottom", fontsize=fs + 1)

    for artist in (*ax.lines, *ax.patches, *ax.texts):
        # the detail shows part of the drawing: what lies outside its axes is clipped,
        # and no drawn part widens the figure's tight bounding box (notebooks, the docs)
        artist.set_clip_on(True)
        artist.set_in_layout(False)
    if detail:  # the front bogie, its suspensions and dampers
        _dimension(ax, p.ac - p.ab, p.ac + p.ab, -0.3, f"2 ab = {2 * p.ab:.3g} m")
        _dimension(ax, p.ac, p.ac + p.b, y_floor + 0.9, f"b = {p.b:.3g} m")
        _dimension(ax, p.ac - p.b, p.ac, y_floor + 0.9, f"b = {p.b:.3g} m")
        ax.plot([p.ac, p.ac], [y_floor, y_floor + 1.1], color="0.5", lw=0.6, ls=":")
        ax.text(p.ac, y_floor + 1.15, "pivot", ha="center", va="bottom", fontsize=8,
                color="0.4")
        span = p.b + p.ab + 1.6
        ax.set_xlim(p.ac - span, p.ac + span)
        ax.set_ylim(-0.7, y_fibre + 0.6)
        ax.set_aspect("equal")
        ax.set_xlabel("longitudinal position xi (m)")
        ax.set_ylabel("height (m, schematic)")
        ax.set_title("front bogie: primary and secondary suspension, anti-yaw dampers",
                     fontsize=10)
        handles = [Line2D([], [], color=c[k], lw=2, label=t) for k, t in (
            ("carbody", "carbody"), ("bogie", "bogie frame"), ("primary", "primary suspension"),
            ("secondary", "secondary suspension"), ("anti_yaw", "anti-yaw dampers"))]
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8,
                  frameon=False)
        return

    # dimensions: carbody length, pivot spacing
    _dimension(ax, -half, half, y_roof + 0.35, f"Lc = {p.Lc:.4g} m")
    _dimension(ax, -p.ac, p.ac, -0.35, f"2 ac = {2 * p.ac:.4g} m")
    ax.set_aspect("equal")
    ax.set_xlim(-half - 0.6, half + 0.6)
    ax.set_ylim(-0.8, y_roof + 0.8)
    ax.set_xlabel("longitudinal position xi (m, front to the right)")
    ax.set_ylabel("height (m, schematic)")
    ax.set_title(f"Vehicle model: {_damper_name(vehicle)}, alpha = {vehicle.alpha_deg:.3g} deg",
                 fontsize=10)


def _angle_and_depth(ax, vehicle, first, reach, y_bracket, y_fibre) -> None:
    from matplotlib.patches import Arc

    p, c = vehicle.params, _COLORS
    low, sg = first
    r = max(0.6 * reach, 0.5)
    # the damper rises from its bogie end toward the bracket, sg * cos(alpha) along xi
    theta = (0.0, vehicle.alpha_deg) if sg > 0 else (180 - vehicle.alpha_deg, 180.0)
    ax.add_patch(Arc(low, 2 * r, 2 * r, theta1=theta[0], theta2=theta[1],
                     color=c["anti_yaw"], lw=0.9))
    ax.plot([low[0], low[0] + sg * 1.15 * r], [low[1], low[1]], color=c["anti_yaw"],
            lw=0.6, ls=":")
    ax.text(low[0] + sg * 1.2 * r, low[1] - 0.03, f"α = {vehicle.alpha_deg:.3g}°",
            ha="left" if sg > 0 else "right", va="top", fontsize=10,
            color=c["anti_yaw"])
    # h: from the neutral fibre down to the front outer bracket
    xh = p.ac + p.b + 0.5
    ax.annotate("", (xh, y_bracket), (xh, y_fibre),
                arrowprops={"arrowstyle": "<->", "color": "0.25", "lw": 0.8,
                            "shrinkA": 0, "shrinkB": 0})
    ax.text(xh + 0.12, 0.5 * (y_bracket + y_fibre), f"h = {p.h:.3g} m", fontsize=8,
            va="center", color="0.25")


def _damper_name(vehicle: Vehicle) -> str:
    d = vehicle.damper
    if d is None:
        return "no anti-yaw dampers"
    return f"{type(d).__name__} anti-yaw dampers"
