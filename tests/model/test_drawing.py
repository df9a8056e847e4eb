"""The model drawing follows the vehicle's own geometry (Vehicle.plot_layout)."""

import math

import matplotlib
import numpy as np
import pytest

from ayd_ss import Vehicle, VehicleParameters

matplotlib.use("Agg")


def _damper_segments(ax, color="#dd8452"):
    """The anti-yaw dampers' axis lines: the two-point lines of their colour that slope."""
    out = []
    for line in ax.lines:
        if line.get_color() != color or len(line.get_xdata()) != 2:
            continue
        x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
        if abs(x[1] - x[0]) > 1e-9 and abs(y[1] - y[0]) > 1e-9:
            out.append((x, y))
    return out


@pytest.mark.parametrize("alpha_deg", [10.0, 35.0, 60.0])
def test_dampers_at_alpha_with_brackets_at_ac_pm_b(alpha_deg):
    import matplotlib.pyplot as plt

    p = VehicleParameters(ac=8.0, b=0.8, Lc=22.0)
    fig, ax = plt.subplots()
    Vehicle(p, alpha_deg=alpha_deg).plot_layout(ax=ax)
    segs = _damper_segments(ax)
    # each damper: its full axis and the damper body along it, all at the angle alpha
    assert len(segs) == 8
    for x, y in segs:
        angle = math.degrees(math.atan2(abs(y[1] - y[0]), abs(x[1] - x[0])))
        assert angle == pytest.approx(alpha_deg, abs=1e-9)
    # the upper end of each axis is a carbody bracket at xi_a = +-(ac +- b)
    tops = sorted(float(x[np.argmax(y)]) for x, y in segs
                  if abs(x[1] - x[0]) > 0.5 * max(abs(s[0][1] - s[0][0]) for s in segs))
    assert tops == pytest.approx(sorted([p.ac + p.b, p.ac - p.b, -p.ac + p.b, -p.ac - p.b]))
    plt.close(fig)


def test_no_dampers_drawn_without_dampers():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    Vehicle(damper=None).plot_layout(ax=ax)
    assert _damper_segments(ax) == []
    assert any("no anti-yaw dampers" in t.get_text() for t in ax.texts)
    plt.close(fig)


def test_default_figure_has_a_bogie_detail():
    ax = Vehicle().plot_layout()
    fig = ax.figure
    assert len(fig.axes) == 2
    lo, hi = fig.axes[1].get_xlim()
    p = VehicleParameters()
    assert lo < p.ac - p.b and hi > p.ac + p.b and hi - lo < p.Lc / 2
    import matplotlib.pyplot as plt

    plt.close(fig)
