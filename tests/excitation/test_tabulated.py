"""Tabulated PSD: the rational fit recovers known spectra; the shaping filter is the fitted
spectrum; CSV reading and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss.excitation.tabulated import (
    PSD_COLUMNS,
    TablePSD,
    fit_track_psd,
    read_psd_csv,
)
from ayd_ss.excitation.track import track_spectrum


def _resp(A, B, C, w):
    n = A.shape[0]
    return np.array([(C @ np.linalg.solve(1j * x * np.eye(n) - A, B))[:, 0] for x in w])


@pytest.fixture(scope="module")
def ore_fit():
    om = np.geomspace(0.005, 10.0, 60)
    return fit_track_psd(om, track_spectrum("low").spatial_psd(om), name="ore")


def test_fit_recovers_ore_b176(ore_fit):
    ore = track_spectrum("low")
    assert ore_fit.fit_error.order == 2 and ore_fit.zeros == ()
    np.testing.assert_allclose(sorted(ore_fit.poles), [ore.omega_r, ore.omega_c], rtol=1e-9)
    assert ore_fit.gain**2 == pytest.approx(ore.A * ore.omega_c**2, rel=1e-9)
    assert ore_fit.fit_error.rms_db < 1e-6 and ore_fit.fit_error.variance_ratio == pytest.approx(
        1.0, abs=1e-9)
    assert ore_fit.variance() == pytest.approx(ore.variance(50.0), rel=1e-9)


@pytest.mark.parametrize("kmh", [60.0, 300.0])
def test_shaping_filter_is_the_fitted_spectrum(ore_fit, kmh):
    V = kmh / 3.6
    A, B, C, D = ore_fit.shaping_matrices(V)
    assert np.all(np.linalg.eigvals(A).real < 0) and np.all(D == 0)
    w = np.geomspace(1e-3, 1e4, 60)
    H = _resp(A, B, C, w)
    np.testing.assert_allclose(np.abs(H[:, 0]) ** 2, ore_fit.temporal_psd(w, V), rtol=1e-10)
    np.testing.assert_allclose(H[:, 1], 1j * w * H[:, 0], rtol=1e-10)  # eta_dot row
    # and the ORE spectrum's own filter (same spectrum, other realisation)
    np.testing.assert_allclose(ore_fit.temporal_psd(w, V),
                               track_spectrum("low").temporal_psd(w, V), rtol=1e-8)


def test_higher_order_spectrum_is_fitted_stable_and_minimum_phase():
    om = np.geomspace(0.005, 20.0, 80)
    ore = track_spectrum("high").spatial_psd(om)
    S = ore * (om**2 + 0.01) / (om**2 + 0.09) * 16 / (om**2 + 16) * 9 / (om**2 + 9) * (
        om**2 + 4) / 4  # S ~ Omega^-6 outside, a shelf at 0.1-0.3 rad/m
    spec = fit_track_psd(om, S)
    assert spec.fit_error.max_db < 0.05
    assert all(p > 0 for p in spec.poles) and all(z > 0 for z in spec.zeros)
    A, B, C, D = spec.shaping_matrices(40.0)
    assert np.all(np.linalg.eigvals(A).real < 0)
    np.testing.assert_allclose(spec.spatial_psd(om), S, rtol=0.012)


def test_fit_error_reports_a_poor_fit():
    om = np.geomspace(0.01, 10.0, 40)
    S = track_spectrum("low").spatial_psd(om) * (1 + 0.8 * np.sin(8 * np.log(om)))
    spec = fit_track_psd(om, S, order=2)
    assert spec.fit_error.order == 2 and spec.fit_error.max_db > 2.0


def test_table_psd_interpolates_the_data(ore_fit):
    t = ore_fit.table_spectrum()
    assert isinstance(t, TablePSD)
    om = np.array(ore_fit.omega)
    np.testing.assert_allclose(t.spatial_psd(om), ore_fit.psd, rtol=1e-12)
    # between the points: close to the smooth spectrum the table was sampled from
    mid = np.sqrt(om[1:] * om[:-1])
    np.testing.assert_allclose(t.spatial_psd(mid), track_spectrum("low").spatial_psd(mid),
                               rtol=2e-3)
    # outside: straight in log-log with the spectrum's end slopes d ln S / d ln Omega
    ore = track_spectrum("low")

    def slope(o):
        return -2 * o**2 / (o**2 + ore.omega_r**2) - 2 * o**2 / (o**2 + ore.omega_c**2)

    lo, hi = t.spatial_psd(np.array([1e-4, 1e-3])), t.spatial_psd(np.array([100.0, 1000.0]))
    assert np.log10(lo[1] / lo[0]) == pytest.approx(slope(om[0]), abs=0.01)
    assert np.log10(hi[1] / hi[0]) == pytest.approx(slope(om[-1]), abs=0.01)
    assert t.temporal_psd(2.0, 10.0) == pytest.approx(t.spatial_psd(0.2) / 10.0)


def test_csv_round_trip(tmp_path, ore_fit):
    path = tmp_path / "psd.csv"
    rows = "\n".join(f"{o:.17g},{p:.17g}" for o, p in zip(ore_fit.omega, ore_fit.psd))
    path.write_text("# my track\n" + ",".join(PSD_COLUMNS) + "\n" + rows + "\n")
    spec = read_psd_csv(path)
    np.testing.assert_allclose(sorted(spec.poles), sorted(ore_fit.poles), rtol=1e-9)
    assert spec.name == str(path)


def test_bad_tables(tmp_path):
    om = np.geomspace(0.01, 10.0, 10)
    S = track_spectrum("low").spatial_psd(om)
    with pytest.raises(ValueError, match=r"^omega/psd of shapes"):
        fit_track_psd(om[:4], S[:5])
    with pytest.raises(ValueError, match=r"^a table of 4 rows is not allowed"):
        fit_track_psd(om[:4], S[:4])
    with pytest.raises(ValueError, match=r"^row 2: omega=.* strictly increasing"):
        fit_track_psd(om[::-1], S)
    bad = S.copy()
    bad[3] = -1.0
    with pytest.raises(ValueError, match=r"^row 4: psd=-1.0 is not allowed"):
        fit_track_psd(om, bad)
    with pytest.raises(ValueError, match=r"^order=1 is not allowed"):
        fit_track_psd(om, S, order=1)
    p = tmp_path / "x.csv"
    p.write_text("f,psd\n1,2\n")
    with pytest.raises(ValueError, match=r"has columns \['f', 'psd'\]: expected"):
        read_psd_csv(p)
    p.write_text(",".join(PSD_COLUMNS) + "\n1,abc\n")
    with pytest.raises(ValueError, match=r"line 2"):
        read_psd_csv(p)
    assert math.isfinite(fit_track_psd(om, S).gain)


# -- the fit judged by the weighted variance at the speed, and the table's coverage ----------

def _peak_table():
    om = np.geomspace(0.005, 10.0, 60)
    S = track_spectrum("high").spatial_psd(om) * (1 + 3 * np.exp(-(np.log(om / 0.6) / 0.2) ** 2))
    return om, S


@pytest.fixture(scope="module")
def peak_fit():
    return fit_track_psd(*_peak_table(), name="peak")


class _LogLogTable:
    """The table interpolated by a cubic spline in log-log (independent of the fit code; a
    straight line between the points would cut 2 % off the peak's variance)."""

    def __init__(self, om, S):
        from scipy.interpolate import CubicSpline

        self.x, self.y = np.log(om), np.log(S)
        self.spline = CubicSpline(self.x, self.y)

    def spatial_psd(self, Omega):
        x = np.log(np.asarray(Omega, dtype=float))
        # inside the table only; the comfort band at 300 km/h (0.03-6 rad/m) lies inside it
        return np.where((x >= self.x[0]) & (x <= self.x[-1]),
                        np.exp(self.spline(np.clip(x, self.x[0], self.x[-1]))), 0.0)

    def temporal_psd(self, omega, speed):
        return self.spatial_psd(np.asarray(omega, dtype=float) / speed) / speed


def test_peak_table_gives_the_variance_of_the_table_itself(peak_fit):
    """Weighted carbody variance at C, 300 km/h: fitted spectrum (exact method) against the
    table times |H|^2 integrated directly (Simpson on 40 000 log-spaced frequencies)."""
    from scipy.integrate import simpson

    from ayd_ss import Vehicle
    from ayd_ss.comfort.model import ComfortModel

    m = ComfortModel(Vehicle())
    V = 300 / 3.6
    f = np.geomspace(0.02, 400.0, 40_000)
    G = m.psd(f, V, _LogLogTable(*_peak_table()), weighted=True)
    direct = simpson(G[:, 0] * f, x=np.log(f))
    got = m.variances(V, peak_fit, method="exact")[0][0]
    assert math.sqrt(got) == pytest.approx(math.sqrt(direct), rel=0.01)  # NMV within 1 %
    assert peak_fit.fit_error.variance_error <= 0.01
    assert peak_fit.fit_error_at(V).ok


def test_a_poor_fit_is_refused_at_the_speed():
    spec = fit_track_psd(*_peak_table(), order=2, name="peak")
    assert spec.fit_error_at(300 / 3.6).variance_error > 0.1
    with pytest.raises(ValueError, match=r"^PSD table peak: the fitted spectrum \(order 2\) is "
                                         r"off by .* at 300 km/h"):
        spec.shaping_matrices(300 / 3.6)
    with pytest.raises(ValueError, match=r"off by"):
        spec.temporal_psd(np.array([1.0]), 300 / 3.6)


def test_a_table_outside_the_comfort_band_is_refused():
    om = np.geomspace(0.005, 0.0117, 5)
    with pytest.raises(ValueError, match=r"covers 0.005-0.0117 rad/m \(wavelengths "
                                         r"537-1.26e\+03 m\): at no speed.*"
                                         r"wavelengths 2.08-417 m are missing"):
        fit_track_psd(om, track_spectrum("high").spatial_psd(om))


def test_coverage_is_reported_and_a_mostly_uncovered_band_refused(peak_fit):
    # at V the band's shortest wavelength is V / 80 Hz; the table ends at 2 pi / 10 rad/m
    e = peak_fit.fit_error_at(100 / 3.6)
    assert e.ok and 0.01 < e.uncovered_share < 0.5
    np.testing.assert_allclose(e.uncovered_wavelengths_m, [(100 / 3.6 / 80, 2 * math.pi / 10)])
    assert "0.347-0.628 m not in the table" in e.summary()
    assert peak_fit.fit_error_at(300 / 3.6).uncovered_wavelengths_m == ()
    with pytest.raises(ValueError, match=r"wavelengths 0.104-0.628 m it does not cover carry"):
        peak_fit.shaping_matrices(30 / 3.6)


@pytest.mark.parametrize("command", ["nmv", "comfort"])
def test_cli_shows_the_fit_error(tmp_path, capsys, command, peak_fit):
    import json

    from ayd_ss.cli import main

    p = tmp_path / "peak.csv"
    p.write_text(",".join(PSD_COLUMNS) + "\n" + "\n".join(
        f"{o:.17g},{s:.17g}" for o, s in zip(*_peak_table())) + "\n")
    assert main([command, "--speed", "300", "--track", str(p), "--json"]) == 0
    fe = json.loads(capsys.readouterr().out)["fit_error"]
    assert fe["variance_error"] <= 0.01 and fe["order"] == peak_fit.fit_error.order
    assert main([command, "--speed", "300", "--track", str(p)]) == 0
    assert "fit error" in capsys.readouterr().out
