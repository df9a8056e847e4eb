"""Reading measured acceleration CSV files: units, time base, NaN, length."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from ayd_ss.io.signals import MIN_DURATION_S, read_acceleration_csv


def _write(path, header, cols):
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="")
    return path


def test_time_column_gives_fs_and_samples(tmp_path):
    t = np.arange(int(300 * 250)) / 250 + 12.0
    a = 0.3 * np.cos(7.0 * t)
    rec = read_acceleration_csv(_write(tmp_path / "a.csv", "time_s,accel_z_m_per_s2", [t, a]))
    assert rec.fs == pytest.approx(250.0, rel=1e-9)
    assert rec.t0 == pytest.approx(12.0)
    np.testing.assert_allclose(rec.accel, a, rtol=1e-15)  # savetxt keeps 18 digits
    assert rec.duration == pytest.approx(300.0)


def test_fs_without_time_column_and_column_choice(tmp_path):
    n = 300 * 100
    x, z = np.zeros(n), np.full(n, 2.0)
    f = _write(tmp_path / "b.csv", "accel_x [m/s^2],accel_z [m/s^2]", [x, z])
    rec = read_acceleration_csv(f, fs=100.0, column="accel_z [m/s^2]")
    assert rec.fs == 100.0 and np.all(rec.accel == 2.0)
    with pytest.raises(ValueError, match=r"^column=None is not allowed: b.csv has 2 data"):
        read_acceleration_csv(f, fs=100.0)
    with pytest.raises(ValueError, match=r"^column='accel_y'"):
        read_acceleration_csv(f, fs=100.0, column="accel_y")


@pytest.mark.parametrize("header, hint", [
    ("time_s,accel_z_g", "multiply by 9.80665"),
    ("time_s,accel_z_mm_per_s2", "divide by 1000"),
    ("time_s,accel_z [mm/s2]", "divide by 1000"),
    ("time_s,vel_z_m_per_s", "velocity"),
    ("time_s,accel_z", "no recognised unit"),
])
def test_wrong_acceleration_units_are_refused(tmp_path, header, hint):
    t = np.arange(300 * 100 + 1) / 100
    f = _write(tmp_path / "u.csv", header, [t, 0 * t])
    with pytest.raises(ValueError, match=r"^column '.*' of u.csv has") as info:
        read_acceleration_csv(f)
    assert hint in str(info.value) and "\n" not in str(info.value)


def test_time_in_milliseconds_refused(tmp_path):
    t = np.arange(300 * 100 + 1) * 10.0
    f = _write(tmp_path / "ms.csv", "time_ms,accel_z_m_per_s2", [t, 0 * t])
    with pytest.raises(ValueError, match=r"^column 'time_ms' has time unit 'ms'"):
        read_acceleration_csv(f)


def test_nan_names_the_line(tmp_path):
    t = np.arange(300 * 100 + 1) / 100
    a = np.zeros_like(t)
    a[41] = np.nan
    f = _write(tmp_path / "n.csv", "time_s,accel_z_m_per_s2", [t, a])
    # header is line 1, sample k is on line k + 2
    with pytest.raises(ValueError, match=r"^line 43 of n.csv, column 'accel_z_m_per_s2': 'nan'"):
        read_acceleration_csv(f)


def test_empty_cell_names_the_line(tmp_path):
    f = tmp_path / "e.csv"
    rows = ["time_s,accel_z_m_per_s2"] + [f"{k / 100},0.0" for k in range(30001)]
    rows[5] = "0.04,"
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(ValueError, match=r"^line 6 of e.csv, column 'accel_z_m_per_s2': empty"):
        read_acceleration_csv(f)


def test_non_uniform_time_base_names_the_line(tmp_path):
    t = np.arange(300 * 100 + 1) / 100
    t[1000:] += 0.004  # one step 40 % long
    f = _write(tmp_path / "j.csv", "time_s,accel_z_m_per_s2", [t, 0 * t])
    with pytest.raises(ValueError, match=r"^line 1002 of j.csv: non-uniform time base"):
        read_acceleration_csv(f)
    t2 = np.arange(300 * 100 + 1) / 100
    t2[500] = t2[499]
    f2 = _write(tmp_path / "k.csv", "time_s,accel_z_m_per_s2", [t2, 0 * t2])
    with pytest.raises(ValueError, match=r"^line 502 of k.csv: time .* does not increase"):
        read_acceleration_csv(f2)


def test_too_short_states_the_minimum(tmp_path):
    assert MIN_DURATION_S == 300.0
    t = np.arange(int(299.5 * 100)) / 100
    f = _write(tmp_path / "s.csv", "time_s,accel_z_m_per_s2", [t, 0 * t])
    with pytest.raises(ValueError, match=r"needs at least 300 s = 60 x 5 s \(30000 samples\)"):
        read_acceleration_csv(f)


def test_fs_missing_disagreeing_or_too_low(tmp_path):
    n = 300 * 100
    f = _write(tmp_path / "z.csv", "accel_z_m_per_s2", [np.zeros(n)])
    with pytest.raises(ValueError, match=r"^fs=None is not allowed"):
        read_acceleration_csv(f)
    with pytest.raises(ValueError, match=r"^fs=50 Hz is not allowed"):
        read_acceleration_csv(f, fs=50.0)
    t = np.arange(n + 1) / 100
    g = _write(tmp_path / "y.csv", "time_s,accel_z_m_per_s2", [t, 0 * t])
    with pytest.raises(ValueError, match=r"^fs=200 Hz is not allowed: the time column"):
        read_acceleration_csv(g, fs=200.0)
    with pytest.raises(ValueError, match=r"^path=.* no such file"):
        read_acceleration_csv(tmp_path / "missing.csv")


@pytest.mark.parametrize("time_name", ["timestamp_s", "Zeit [s]", "elapsed [s]", "t (s)",
                                       "Messzeit_sec", "time_seconds"])
def test_every_column_in_seconds_is_a_time_base(tmp_path, time_name):
    t = np.arange(300 * 200 + 1) / 200 + 3.0  # 200 Hz by construction
    a = 0.1 * np.sin(2 * np.pi * 2.0 * t)
    f = _write(tmp_path / "t.csv", f"{time_name},accel_z_m_per_s2", [t, a])
    rec = read_acceleration_csv(f)  # one data column left: the time is not a candidate
    assert rec.fs == pytest.approx(200.0, rel=1e-9) and rec.t0 == pytest.approx(3.0)
    assert rec.column == "accel_z_m_per_s2"
    # checked against fs, also when the acceleration column is named
    for kw in ({}, {"column": "accel_z_m_per_s2"}):
        with pytest.raises(ValueError, match=r"^fs=100 Hz is not allowed: the time column"):
            read_acceleration_csv(f, fs=100.0, **kw)
    with pytest.raises(ValueError, match=r"it is a time column \(in seconds\), not an accel"):
        read_acceleration_csv(f, column=time_name)


@pytest.mark.parametrize("time_name", ["timestamp_ms", "Zeit [min]", "elapsed", "timestamp"])
def test_time_words_in_other_units_are_refused(tmp_path, time_name):
    t = np.arange(300 * 100 + 1) / 100
    f = _write(tmp_path / "w.csv", f"{time_name},accel_z_m_per_s2", [t, 0 * t])
    with pytest.raises(ValueError, match=r"has time unit .*: expected seconds.*--time-column"):
        read_acceleration_csv(f, fs=100.0, column="accel_z_m_per_s2")


def test_without_a_time_column_the_errors_suggest_time_column(tmp_path):
    n = 300 * 100
    f = _write(tmp_path / "n.csv", "clock,accel_z_m_per_s2", [np.arange(n) / 100, np.zeros(n)])
    with pytest.raises(ValueError, match=r"choose one with --column.*--time-column"):
        read_acceleration_csv(f)
    g = _write(tmp_path / "m.csv", "accel_z_m_per_s2", [np.zeros(n)])
    with pytest.raises(ValueError, match=r"^fs=None is not allowed: .*--time-column"):
        read_acceleration_csv(g)
    # named, the column is the time base and is checked against fs
    rec = read_acceleration_csv(f, time_column="clock")
    assert rec.fs == pytest.approx(100.0)
    with pytest.raises(ValueError, match=r"^fs=200 Hz is not allowed: the time column"):
        read_acceleration_csv(f, time_column="clock", fs=200.0)


@pytest.mark.parametrize("unit,header", [("m/s^2", "accel_z_m_per_s2"), ("g", "accel_z_g")])
def test_an_absurd_sample_is_named_not_turned_into_nan(tmp_path, unit, header):
    # squaring 1e300 overflows: the record must be refused at that sample, in one line
    t = np.arange(300 * 100 + 1) / 100
    a = 0.1 * np.sin(t)
    a[500] = 1e300
    f = _write(tmp_path / "big.csv", f"time_s,{header}", [t, a])
    with pytest.raises(ValueError, match=rf"^line 502 of big.csv, column '{header}': "
                                         rf"1e\+300 {re.escape(unit)} is not allowed"):
        read_acceleration_csv(f, unit=unit)


def test_an_absurd_sample_gives_exit_2_and_one_line(tmp_path, capsys):
    from ayd_ss.cli import main

    t = np.arange(300 * 100 + 1) / 100
    a = 0.1 * np.sin(t)
    a[7] = -1e300
    f = _write(tmp_path / "big.csv", "time_s,accel_z_m_per_s2", [t, a])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy overflow warning leaks
        assert main(["comfort-from-signal", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "line 9 of big.csv" in err and "Traceback" not in err
