"""``ayd-ss comfort-from-signal`` on synthetic signals with known answers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ayd_ss.cli import main


def wab_abs(f):
    """|Wab(j 2 pi f)| from model-spec §7 (EN 12299), independent of ayd_ss.weighting.filters."""
    s = 2j * math.pi * f
    w = lambda x: 2 * math.pi * x  # noqa: E731
    Ha = s**2 * w(100) ** 2 / ((s**2 + w(0.4) / 0.71 * s + w(0.4) ** 2)
                              * (s**2 + w(100) / 0.71 * s + w(100) ** 2))
    Hb = ((s + w(16)) * (s**2 + w(2.5) / 0.8 * s + w(2.5) ** 2)
          / ((s**2 + w(16) / 0.63 * s + w(16) ** 2) * (s**2 + w(4) / 0.8 * s + w(4) ** 2))
          * 2 * math.pi * 0.4 * 16**2 * 4**2 / (16 * 2.5**2))
    return abs(Ha * Hb)


def _csv(path, t, a, header="time_s,accel_z_m_per_s2"):
    cols = [a] if t is None else [t, a]
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="")
    return str(path)


def _run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("f", [1.0, 5.0])
def test_sinusoid_nmv_from_wab_magnitude(tmp_path, capsys, f):
    fs, amp = 400.0, 0.8
    t = np.arange(int(300 * fs)) / fs
    a = amp * np.sin(2 * math.pi * f * t) + 9.81  # gravity left in, as many sensors do
    out = _run_json(capsys, ["comfort-from-signal", _csv(tmp_path / "s.csv", t, a), "--json"])
    a_w = amp / math.sqrt(2) * wab_abs(f)
    # every 5-s block holds whole cycles; the first one holds the filter start-up, which
    # the 95th percentile ignores; hold error (pi f/fs)^2/3 <= 5e-4
    assert out["nmv"] == pytest.approx(6 * a_w, rel=2e-3)
    assert out["cc"]["p50"] == pytest.approx(a_w, rel=2e-3)
    assert out["fs_hz"] == pytest.approx(fs)


def test_two_tone_with_fs_option_rms_adds_in_quadrature(tmp_path, capsys):
    fs = 250.0
    t = np.arange(int(300 * fs)) / fs
    a = 0.5 * np.sin(2 * math.pi * 2.0 * t) + 0.3 * np.cos(2 * math.pi * 10.0 * t)
    path = _csv(tmp_path / "n.csv", None, a, header="accel_z [m/s^2]")
    out = _run_json(capsys, ["comfort-from-signal", path, "--fs", "250", "--json"])
    a_w = math.sqrt((0.5 * wab_abs(2.0)) ** 2 / 2 + (0.3 * wab_abs(10.0)) ** 2 / 2)
    tol = (math.pi * 10 / fs) ** 2 / 3 + 2e-3  # hold error at the upper tone
    assert out["rms_m_per_s2"] == pytest.approx(a_w, rel=tol)
    # 5-s blocks hold whole cycles of both tones: all blocks equal a_w (but the first)
    assert out["nmv"] == pytest.approx(6 * a_w, rel=tol)
    assert out["cc"]["max"] >= out["cc"]["p95"] >= out["cc"]["p50"] > 0


def test_amplitude_step_gives_known_percentile(tmp_path, capsys):
    # 4 Hz sinusoid of amplitude 0.2 for 4 min then 0.6 for 1 min: 48 blocks at a1, 12 at a2;
    # rank 56.05 of 60 sorted values lies in the upper group -> NMV = 6 a2
    fs, f = 200.0, 4.0
    t = np.arange(int(300 * fs)) / fs
    amp = np.where(t < 240.0, 0.2, 0.6)
    a = amp * np.sin(2 * math.pi * f * t)
    out = _run_json(capsys, ["comfort-from-signal", _csv(tmp_path / "j.csv", t, a), "--json"])
    a2 = 0.6 / math.sqrt(2) * wab_abs(f)
    assert out["nmv"] == pytest.approx(6 * a2, rel=3e-3)
    assert out["cc"]["max"] == pytest.approx(a2, rel=3e-3)


def test_text_output(tmp_path, capsys):
    fs = 200.0
    t = np.arange(int(300 * fs)) / fs
    assert main(["comfort-from-signal", _csv(tmp_path / "x.csv", t, np.sin(8 * t))]) == 0
    text = capsys.readouterr().out
    assert "EN 12299 standard method" in text and "Cc_z(t)" in text


@pytest.mark.parametrize("kind, match", [
    ("short", "needs at least 300 s"),
    ("nan", "line 12 of bad.csv, column 'accel_z_m_per_s2': 'nan' is not finite"),
    ("jitter", "non-uniform time base"),
    ("units_g", "has unit 'g': expected m/s^2"),
    ("units_mm", "has unit 'mm/s2': expected m/s^2"),
    ("no_fs", "fs=None is not allowed"),
])
def test_bad_files_one_line_exit_2(tmp_path, capsys, kind, match):
    fs = 200.0
    t = np.arange(int(300 * fs)) / fs
    a = np.sin(8 * t)
    header = "time_s,accel_z_m_per_s2"
    if kind == "short":
        t, a = t[:1000], a[:1000]
    elif kind == "nan":
        a[10] = np.nan
    elif kind == "jitter":
        t = t + np.where(np.arange(t.size) > 5000, 0.002, 0.0)
    elif kind == "units_g":
        header = "time_s,accel_z_g"
    elif kind == "units_mm":
        header = "time_s,accel_z [mm/s2]"
    path = _csv(tmp_path / "bad.csv", None if kind == "no_fs" else t, a,
                header="accel_z_m_per_s2" if kind == "no_fs" else header)
    assert main(["comfort-from-signal", path, "--json"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("ayd-ss comfort-from-signal: error: ")
    assert match in err


def test_bad_fs_option(tmp_path, capsys):
    path = _csv(tmp_path / "z.csv", None, np.zeros(100), header="accel_z_m_per_s2")
    assert main(["comfort-from-signal", path, "--fs", "-3"]) == 2
    assert "--fs=-3 is not allowed" in capsys.readouterr().err


def test_every_zone_with_times_headline_is_worst_and_spans_agree(tmp_path, capsys):
    # issue 13.4: three 5-minute zones of 4 Hz sinusoids with amplitudes 0.2, 0.6, 0.4 and
    # a 40-s tail of 2.0 that is no zone; the time column starts at 100 s.
    fs, f = 200.0, 4.0
    amps = [0.2, 0.6, 0.4]
    t = np.arange(int((900 + 40) * fs)) / fs
    amp = np.select([t < 300, t < 600, t < 900], amps, 2.0)
    path = _csv(tmp_path / "z.csv", t + 100.0, amp * np.sin(2 * math.pi * f * t))
    out = _run_json(capsys, ["comfort-from-signal", path, "--json"])
    a_w = [a / math.sqrt(2) * wab_abs(f) for a in amps]
    zones = out["zones"]
    assert [z["t_start_s"] for z in zones] == pytest.approx([100.0, 400.0, 700.0])
    assert [z["t_end_s"] for z in zones] == pytest.approx([400.0, 700.0, 1000.0])
    # block RMS within a zone = a_w of its amplitude, except blocks holding a step
    assert [z["nmv"] for z in zones] == pytest.approx([6 * a for a in a_w], rel=3e-3)
    assert out["nmv"] == pytest.approx(6 * a_w[1], rel=3e-3) and out["headline_zone"] == 1
    # EN 12299 scale: < 1 very comfortable, 1-2 comfortable, 2-4 medium, 4-5 uncomfortable
    bounds = [(1, "very comfortable"), (2, "comfortable"), (4, "medium"), (5, "uncomfortable")]
    expected_class = next((c for b, c in bounds if 6 * a_w[1] < b), "very uncomfortable")
    assert out["comfort"] == expected_class
    # RMS over the three zones only (the loud tail is left out), as the Cc statistics
    assert out["rms_m_per_s2"] == pytest.approx(math.sqrt(np.mean(np.square(a_w))), rel=3e-3)
    assert out["ignored_tail_s"] == pytest.approx(40.0)
    assert out["cc"]["t_end_s"] == pytest.approx(1000.0)
    assert out["cc"]["max"] < 1.5 * a_w[1]  # the tail (2.0) is not in Cc either
    assert zones[1]["rms_m_per_s2"] == pytest.approx(a_w[1], rel=3e-3)
    assert main(["comfort-from-signal", path]) == 0
    text = capsys.readouterr().out
    assert f"NMV_z = {out['nmv']:.3f} ({out['comfort']})" in text
    assert "largest of the zones (zone 1)" in text and "last 40 s" in text
    for z in zones:
        assert f"{z['t_start_s']:>10.6g} {z['t_end_s']:>10.6g} {z['nmv']:>7.3f}" in text


def test_unit_and_time_column_options(tmp_path, capsys):
    fs, f, amp = 200.0, 4.0, 0.05
    t = np.arange(int(300 * fs)) / fs
    path = tmp_path / "g.csv"
    rows = [f"{ti:.4f};{amp * np.sin(2 * math.pi * f * ti):.8f}".replace(".", ",")
            for ti in t]
    path.write_text("Zeit;Z\n" + "\n".join(rows) + "\n", encoding="utf-8")
    out = _run_json(capsys, ["comfort-from-signal", str(path), "--time-column", "Zeit",
                             "--column", "Z", "--unit", "g", "--json"])
    a_w = 9.80665 * amp / math.sqrt(2) * wab_abs(f)
    assert out["nmv"] == pytest.approx(6 * a_w, rel=3e-3) and out["unit_in_file"] == "g"
    assert main(["comfort-from-signal", str(path), "--time-column", "Zeit", "--column", "Z"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--unit" in err


@pytest.mark.parametrize("time_name", ["timestamp_s", "Zeit [s]", "elapsed [s]"])
def test_a_time_column_in_seconds_is_checked_against_fs(tmp_path, capsys, time_name):
    fs, f, amp = 200.0, 4.0, 0.05
    t = np.arange(int(300 * fs)) / fs
    a = amp * np.sin(2 * math.pi * f * t)
    path = _csv(tmp_path / "ts.csv", t, a, header=f"{time_name},accel_z_m_per_s2")
    for extra in ([], ["--column", "accel_z_m_per_s2"]):
        assert main(["comfort-from-signal", path, "--fs", "100", *extra]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "fs=100 Hz is not allowed" in err and "200 Hz" in err
    out = _run_json(capsys, ["comfort-from-signal", path, "--json"])
    a_w = amp / math.sqrt(2) * wab_abs(f)  # Wab from the standard's formula
    assert out["nmv"] == pytest.approx(6 * a_w, rel=3e-3)
