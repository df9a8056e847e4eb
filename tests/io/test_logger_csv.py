"""Acceleration CSV files as data loggers and spreadsheets write them (issue 13.3)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from ayd_ss.io.signals import read_acceleration_csv

FS = 100.0
N = 30000  # 300 s at 100 Hz


def _signal():
    t = np.arange(N) / FS
    return t, 0.25 * np.sin(2 * np.pi * 1.7 * t) + 0.05 * np.cos(2 * np.pi * 9.0 * t)


def _write(path, header, t, a, *, delim=",", dec=".", encoding="utf-8", nl="\n"):
    rows = []
    for ti, ai in zip(t, a):
        cells = [f"{ti:.6f}", f"{ai:.9e}"] if t is not None else [f"{ai:.9e}"]
        rows.append(delim.join(c.replace(".", dec) for c in cells))
    path.write_bytes((header + nl + nl.join(rows) + nl).encode(encoding))
    return path


@pytest.mark.parametrize("delim, dec", [(",", "."), (";", "."), ("\t", "."), (";", ","),
                                        ("\t", ",")])
def test_delimiters_and_decimal_commas(tmp_path, delim, dec):
    t, a = _signal()
    f = _write(tmp_path / "d.csv", delim.join(["time_s", "accel_z_m_per_s2"]), t, a,
               delim=delim, dec=dec)
    rec = read_acceleration_csv(f)
    assert rec.fs == pytest.approx(FS, rel=1e-9)
    np.testing.assert_allclose(rec.accel, a, rtol=1e-8, atol=1e-12)
    assert rec.delimiter == delim and rec.decimal_comma == (dec == ",")


@pytest.mark.parametrize("name", ["a_z [m/s²]", "a_z (m/s²)", "a_z [m·s⁻²]", "a_z_m/s²",
                                  "a_z [m s^-2]", "Beschleunigung Z [m/s2]"])
def test_unicode_units(tmp_path, name):
    t, a = _signal()
    rec = read_acceleration_csv(_write(tmp_path / "u.csv", "time_s;" + name, t, a, delim=";"))
    assert rec.unit == "m/s^2" and rec.column == name
    np.testing.assert_allclose(rec.accel, a, rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize("unit, factor", [("g", 9.80665), ("mm/s^2", 1e-3), ("m/s^2", 1.0),
                                          ("m/s²", 1.0)])
def test_declared_unit_for_a_column_without_unit(tmp_path, unit, factor):
    t, a = _signal()
    f = _write(tmp_path / "n.csv", "t,acc", t, a)
    with pytest.raises(ValueError, match=r"^column 'acc' of n.csv has no recognised unit"):
        read_acceleration_csv(f, time_column="t")
    rec = read_acceleration_csv(f, column="acc", unit=unit, time_column="t")
    np.testing.assert_allclose(rec.accel, factor * a, rtol=1e-8, atol=1e-12)
    assert rec.fs == pytest.approx(FS, rel=1e-9)


def test_labelled_g_needs_declaration_and_conflicts_are_refused(tmp_path):
    t, a = _signal()
    f = _write(tmp_path / "g.csv", "time_s,accel_z [g]", t, a)
    with pytest.raises(ValueError, match=r"declare unit='g' \(--unit g\)"):
        read_acceleration_csv(f)
    rec = read_acceleration_csv(f, unit="g")
    np.testing.assert_allclose(rec.accel, 9.80665 * a, rtol=1e-8, atol=1e-12)
    with pytest.raises(ValueError, match=r"^unit='mm/s\^2' is not allowed: column 'acc.*g.csv"):
        read_acceleration_csv(f, unit="mm/s^2")
    with pytest.raises(ValueError, match=r"^unit='furlong' is not allowed: expected one of"):
        read_acceleration_csv(f, unit="furlong")


def test_time_column_option(tmp_path):
    t, a = _signal()
    f = _write(tmp_path / "tc.csv", "Zeit;Z [m/s^2]", t + 3.0, a, delim=";")
    # a word for time without a unit: a time base, but seconds must be said
    with pytest.raises(ValueError, match=r"^column 'Zeit' has time unit 'none': expected "
                                         r"seconds .*--time-column"):
        read_acceleration_csv(f)
    rec = read_acceleration_csv(f, time_column="Zeit")
    assert rec.t0 == pytest.approx(3.0) and rec.fs == pytest.approx(FS, rel=1e-9)
    with pytest.raises(ValueError, match=r"^time_column='Time' is not allowed: expected one of"):
        read_acceleration_csv(f, time_column="Time")


def test_utf16_with_bom_and_latin1_named_or_refused(tmp_path):
    t, a = _signal()
    f16 = _write(tmp_path / "w.csv", "time_s\taccel [m/s²]", t, a, delim="\t",
                 encoding="utf-16", nl="\r\n")
    assert read_acceleration_csv(f16).column == "accel [m/s²]"
    lat = _write(tmp_path / "l.csv", "time_s;accel [m/s²]", t, a, delim=";",
                 encoding="latin-1")
    with pytest.raises(ValueError, match=r"^line 1 of l.csv: byte 0xb2 is not utf-8-sig text; "
                                         r"name the file's encoding") as info:
        read_acceleration_csv(lat)
    assert "\n" not in str(info.value)
    rec = read_acceleration_csv(lat, encoding="latin-1")
    np.testing.assert_allclose(rec.accel, a, rtol=1e-8, atol=1e-12)
    with pytest.raises(ValueError, match=r"^encoding='klingon' is not allowed"):
        read_acceleration_csv(lat, encoding="klingon")


def test_errors_name_the_real_cause(tmp_path):
    t, a = _signal()
    f = tmp_path / "x.csv"
    rows = ["time_s,accel_z_m_per_s2"] + [f"{ti:.6f},{ai:.6e}" for ti, ai in zip(t, a)]
    rows[10] = rows[10].replace(",", ";")  # one row with another delimiter
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(ValueError, match=r"^line 11 of x.csv has 1 field\(s\) but the header "
                                         r"has 2 \(delimiter ','.*uses ';' instead"):
        read_acceleration_csv(f)
    # decimal commas with a comma delimiter: ambiguous, said so
    rows = ["time_s,accel_z_m_per_s2"] + [f"{ti:.6f},{ai:.6e}".replace(".", ",")
                                          for ti, ai in zip(t, a)]
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(ValueError, match=r"^line 2 of x.csv has 4 field.*decimal commas"):
        read_acceleration_csv(f)
    # one decimal comma in a ';' file with decimal points
    rows = ["time_s;accel_z_m_per_s2"] + [f"{ti:.6f};{ai:.6e}" for ti, ai in zip(t, a)]
    rows[7] = rows[7].split(";")[0] + ";0,5"
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(ValueError, match=r"^line 8 of x.csv, column 'accel_z_m_per_s2': '0,5' "
                                         r"is not a number \(a decimal comma"):
        read_acceleration_csv(f)


def test_mean_near_one_labelled_m_per_s2_warns(tmp_path):
    t, a = _signal()
    f = _write(tmp_path / "w.csv", "time_s,accel_z_m_per_s2", t, a + 1.0)
    with pytest.warns(UserWarning, match=r"labelled m/s\^2 but its mean is 1 m/s\^2, close to "
                                         r"1 g: if it is in g, declare --unit g"):
        rec = read_acceleration_csv(f)
    assert len(rec.warnings) == 1
    # gravity in m/s^2 (mean 9.81) or removed (mean 0): no warning
    for offset in (9.81, 0.0):
        g = _write(tmp_path / "ok.csv", "time_s,accel_z_m_per_s2", t, a + offset)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert read_acceleration_csv(g).warnings == ()
