"""The Jupyter explorer, driven from Python: set the widgets' values, read what it shows.

ipywidgets works without a browser or a kernel: setting a slider's ``.value`` runs the
explorer's update, which writes the comfort table (HTML), the critical speed (HTML) and the
figure (PNG). The numbers read back from the HTML must equal those of ``nmv``,
``ride_index``, ``modal_analysis`` and ``critical_speed`` called directly.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

pytest.importorskip("ipywidgets", reason="ipywidgets is in the test extra")  # noqa: E402

from ayd_ss import Maxwell, Vehicle, modal_analysis, nmv, ride_index  # noqa: E402
from ayd_ss.explorer import CRITICAL_SPEED_STEP_KMH, explore  # noqa: E402
from ayd_ss.lateral import LateralVehicle, critical_speed  # noqa: E402

_CELL = re.compile(r"<t[dh][^>]*>([^<]*)</t[dh]>")


def table_rows(html: str) -> dict[str, list[str]]:
    """point -> the cells of its row, from the explorer's comfort table."""
    rows = re.findall(r"<tr>(.*?)</tr>", html)
    out = {}
    for row in rows[1:]:  # the first row is the header
        cells = _CELL.findall(row)
        out[cells[0]] = cells[1:]
    return out


@pytest.fixture(scope="module")
def ex():
    return explore()


def _set(ex, **values):
    for name, value in values.items():
        getattr(ex, name).value = value


def test_table_equals_nmv_after_moving_the_sliders(ex):
    _set(ex, point="all", index="nmv", track="low")
    _set(ex, k=2e7, c=4e5, alpha=20.0, speed=200.0)
    k, c = ex.k.value, ex.c.value  # a log slider rounds to its step
    ref = nmv(200.0, k=k, c=c, alpha_deg=20.0, track="low")
    rows = table_rows(ex.table.value)
    assert set(rows) == {"C", "B1", "B2"}
    for name, cells in rows.items():
        assert float(cells[0]) == pytest.approx(ref[name].nmv, abs=5e-4)
        assert float(cells[1]) == pytest.approx(ref[name].rms, abs=5e-5)
        assert cells[2] == ref[name].comfort
    # the speed slider alone changes the numbers: comfort worsens with speed (paper Fig. 10)
    _set(ex, speed=300.0)
    faster = table_rows(ex.table.value)
    assert float(faster["C"][0]) > float(rows["C"][0])


def test_track_and_index_selectors(ex):
    _set(ex, k=1e7, c=5e5, alpha=10.0, speed=250.0, point="all")
    _set(ex, track="high")
    high = {n: float(v[0]) for n, v in table_rows(ex.table.value).items()}
    _set(ex, track="low")
    low = {n: float(v[0]) for n, v in table_rows(ex.table.value).items()}
    # NMV is proportional to the RMS, which scales with sqrt(A): the ratio of the presets
    from ayd_ss import TRACK_QUALITY

    ratio = np.sqrt(TRACK_QUALITY["low"] / TRACK_QUALITY["high"])
    for n in low:
        assert low[n] / high[n] == pytest.approx(ratio, rel=2e-3)
    _set(ex, index="wz")
    ref = ride_index(250.0, index="wz", vehicle=ex.vehicle(), track="low")
    assert "W_z" in ex.table.value
    for name, cells in table_rows(ex.table.value).items():
        assert float(cells[0]) == pytest.approx(ref.values[name], abs=5e-4)
    _set(ex, index="nmv")


def test_point_selector_shows_one_point(ex):
    _set(ex, point="B1")
    assert list(table_rows(ex.table.value)) == ["B1"]
    visible = [ln.get_label() for ln in ex._bode.lines if ln.get_visible()]
    assert visible == ["B1"]
    _set(ex, point="all")
    assert len(table_rows(ex.table.value)) == 3


def test_pole_map_names_the_carbody_modes(ex):
    _set(ex, k=3e7, c=2e5, alpha=30.0)
    vehicle = Vehicle(damper=Maxwell(ex.k.value, ex.c.value), alpha_deg=30.0)
    modal = modal_analysis(vehicle)
    labels = [t.get_text() for t in ex._labels]
    assert len(labels) == len(modal.modes)
    for (name, mode), text in zip(modal.modes.items(), labels):
        assert text.startswith(f"{name} {mode.frequency_hz:.2f} Hz")
    # the markers sit on the eigenvalues: x = Re, y = Im / 2 pi
    x, y = ex._modes.get_data()
    ev = np.array([m.eigenvalue for m in modal.modes.values()])
    assert np.allclose(x, ev.real) and np.allclose(y, ev.imag / (2 * np.pi))
    assert ex.figure.value[:8] == b"\x89PNG\r\n\x1a\n"


def test_bode_is_the_weighted_psd_per_unit_track(ex):
    # |H Hw| squared times the track PSD is the weighted acceleration PSD (independently
    # from ComfortModel.psd): G_a = 2 G(omega) |H Hw|^2
    from ayd_ss import ComfortModel
    from ayd_ss.comfort.model import as_spectrum

    _set(ex, speed=160.0, point="all")
    res = ex.results
    model = ComfortModel(res.vehicle)
    V = 160.0 / 3.6
    psd = model.psd(res.f_hz, V, "low", weighted=True)
    G = 2.0 * as_spectrum("low").temporal_psd(2 * np.pi * res.f_hz, V)
    for i, n in enumerate(model.point_names):
        assert np.allclose(res.magnitude[n] ** 2 * G, psd[:, i], rtol=1e-9)
        line = next(ln for ln in ex._bode.lines if ln.get_label() == n)
        assert np.allclose(line.get_ydata(), res.magnitude[n])


def test_critical_speed_equals_the_lateral_model(ex):
    _set(ex, k=2e7, c=4e5, alpha=20.0)
    ref = critical_speed(LateralVehicle(damper=Maxwell(ex.k.value, ex.c.value), alpha_deg=20.0),
                         step_kmh=CRITICAL_SPEED_STEP_KMH)
    assert ref.critical_speed_kmh is not None
    assert ex.wait(timeout=60).critical == ref  # the scan runs in the background
    assert not ex.results.critical_pending
    shown = re.search(r"([\d.]+) km/h", ex.stability.value)
    assert float(shown.group(1)) == pytest.approx(ref.critical_speed_kmh, abs=0.05)
    # a speed change keeps the (speed-independent) critical speed
    before = ex.stability.value
    _set(ex, speed=180.0)
    assert ex.stability.value == before


def test_a_vehicle_without_lateral_data_has_no_critical_speed():
    e = explore(Vehicle(alpha_deg=15.0))
    assert "no lateral data" in e.stability.value
    assert e.alpha.value == 15.0


def test_a_vehicle_file_with_lateral_data(tmp_path):
    from ayd_ss.lateral import LateralParameters
    from ayd_ss.model.vehicle_file import data_path

    text = data_path("vehicles/reference.toml").read_text(encoding="utf-8")
    path = tmp_path / "car.toml"
    assert "\nconicity = 0.15 " in text  # the template's [lateral] table: change one value
    path.write_text(text.replace("\nconicity = 0.15 ", "\nconicity = 0.3 "), encoding="utf-8")
    e = explore(path)
    ref = critical_speed(LateralVehicle(LateralParameters(conicity=0.3),
                                        damper=Maxwell(e.k.value, e.c.value),
                                        alpha_deg=e.alpha.value),
                         step_kmh=CRITICAL_SPEED_STEP_KMH)
    assert e.wait(timeout=60).critical == ref
    # without a [lateral] table: the comfort parts only
    bare = tmp_path / "bare.toml"
    bare.write_text(text[:text.index("\n[lateral]")] + "\n", encoding="utf-8")
    assert "no lateral data" in explore(bare).stability.value


@pytest.mark.parametrize("kwargs, name", [({"track": "medium"}, "track"),
                                          ({"index": "comfort"}, "index"),
                                          ({"speed_kmh": 900.0}, "speed"),
                                          ({"vehicle": 3}, "vehicle")])
def test_bad_arguments_are_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        explore(**kwargs)


def _artists(fig) -> list:
    """The figure's axes and every line, text, legend and collection they hold."""
    out = []
    for ax in fig.axes:
        out += [ax, ax.title, ax.get_legend(), *ax.lines, *ax.texts, *ax.collections,
                *ax.patches]
    return out


def _pixels(png: bytes) -> np.ndarray:
    import io

    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def test_an_update_moves_the_same_artists():
    # every control, twice over: the figure keeps its axes, lines, texts and legend (an
    # update moves their data), and the pixels shown equal a full redraw of the figure
    e = explore(lateral=None)
    fig = e._fig
    before = [id(a) for a in _artists(fig)]
    moves = {"speed": [200.0, 350.0], "k": [5e6, 4e7], "c": [2e5, 1.5e6],
             "alpha": [5.0, 40.0], "track": ["high", "low"], "index": ["wz", "nmv"],
             "point": ["B1", "all"]}
    for _ in range(2):
        for name, values in moves.items():
            for v in values:
                getattr(e, name).value = v
                assert [id(a) for a in _artists(fig)] == before, name
                assert len(fig.axes) == 2
    labels = [t.get_text() for t in e._labels]
    assert len(labels) == len(e.results.modal.modes)
    shown = _pixels(e.figure.value)
    e._background = None  # forget the kept pixels: render everything anew
    full = _pixels(e._render())
    assert shown.shape == full.shape
    assert np.abs(shown - full).max() <= 8, "stale or missing pixels after the updates"


def test_a_speed_change_keeps_the_background():
    # the pole map and the axes do not depend on the speed: only the curves are redrawn
    e = explore(lateral=None)
    kept = list(e._background)
    calls = []
    draw = e._fig.canvas.draw
    e._fig.canvas.draw = lambda *a, **k: (calls.append(1), draw(*a, **k))
    e.speed.value = 280.0
    e.speed.value = 320.0
    assert calls == []
    assert all(a is b for a, b in zip(e._background, kept))


def test_the_critical_speed_does_not_hold_up_an_update(monkeypatch):
    # a scan that cannot finish until released: the update returns without it, says it is
    # being computed, and the result is shown (and kept in the results) once ready
    import threading

    import ayd_ss.lateral

    release, started = threading.Event(), threading.Event()
    real = ayd_ss.lateral.critical_speed

    def slow(vehicle, **kwargs):
        started.set()
        assert release.wait(timeout=60)
        return real(vehicle, **kwargs)

    e = explore()
    e.wait(timeout=60)
    monkeypatch.setattr(ayd_ss.lateral, "critical_speed", slow)
    e.alpha.value = 25.0
    assert started.wait(timeout=60)
    assert e.results.critical_pending and e.results.critical is None
    assert "computing" in e.stability.value
    e.speed.value = 220.0  # other updates go on meanwhile, the table with them
    assert e.results.critical_pending
    assert float(table_rows(e.table.value)["C"][0]) == pytest.approx(
        nmv(220.0, k=e.k.value, c=e.c.value, alpha_deg=25.0)["C"].nmv, abs=5e-4)
    release.set()
    ref = real(LateralVehicle(damper=Maxwell(e.k.value, e.c.value), alpha_deg=25.0),
               step_kmh=CRITICAL_SPEED_STEP_KMH)
    res = e.wait(timeout=60)
    assert not res.critical_pending and res.critical == ref
    assert res.speed_kmh == 220.0  # the results of the last update, completed
    assert "computing" not in e.stability.value
