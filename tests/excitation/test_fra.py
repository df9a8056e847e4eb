"""FRA spectra on the rate protocol: the filter against the spectrum, conventions, and an exact
variance check on a 1-DOF vehicle driven by the track rate."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, linalg

from ayd_ss.excitation.fra import FRA_AV, FRASpectrum, fra_spectrum
from ayd_ss.weighting.filters import wab_matrices


def _resp(mats, w):
    A, B, C, D = mats
    n = A.shape[0]
    return np.array([(C @ np.linalg.solve(1j * x * np.eye(n) - A, B) + D)[0, 0] for x in w])


def test_published_constants_and_convention():
    assert FRA_AV == {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}
    s = fra_spectrum(4)
    Om = np.geomspace(1e-3, 30, 50)
    # literature (one-sided, cm^2/(rad/m)) by hand
    lit = 0.25 * 0.5376 * 0.8245**2 / (Om**2 * (Om**2 + 0.8245**2))
    np.testing.assert_allclose(s.spatial_psd_published(Om), lit, rtol=1e-14)
    # ORE convention: same variance over any band, (1/pi) int S = int S_lit (cm^2 -> m^2)
    a, b = 0.05, 5.0
    ore = integrate.quad(lambda x: float(s.spatial_psd(x)), a, b, limit=200)[0] / math.pi
    one_sided = integrate.quad(lambda x: float(s.spatial_psd_published(x)), a, b,
                               limit=200)[0] * 1e-4
    assert ore == pytest.approx(one_sided, rel=1e-10)
    # classes ordered: class 1 roughest
    assert all(fra_spectrum(k).level > fra_spectrum(k + 1).level for k in range(1, 6))


@pytest.mark.parametrize("kmh", [20.0, 120.0, 300.0])
def test_rate_filter_is_the_rate_spectrum(kmh):
    V = kmh / 3.6
    s = fra_spectrum(2)
    w = np.geomspace(1e-3, 1e4, 80)
    H = _resp(s.rate_shaping_matrices(V), w)
    np.testing.assert_allclose(np.abs(H) ** 2, w**2 * s.temporal_psd(w, V), rtol=1e-12)
    np.testing.assert_allclose(s.rate_temporal_psd(w, V), w**2 * s.temporal_psd(w, V),
                               rtol=1e-12)
    A, B, C, D = s.rate_shaping_matrices(V)
    assert np.all(np.linalg.eigvals(A).real < 0) and np.all(D == 0)
    # variance of eta_dot: closed form vs (1/pi) int_0^inf omega^2 G
    num = integrate.quad(lambda x: float(s.rate_temporal_psd(x, V)), 0, np.inf)[0] / math.pi
    assert s.rate_variance(V) == pytest.approx(num, rel=1e-8)


def _one_dof_rate_plant(m, k, c):
    """Mass on a spring-damper over the track, driven by eta_dot: states (z', z - eta)."""
    A = np.array([[-c / m, -k / m], [1.0, 0.0]])
    B = np.array([[c / m], [-1.0]])
    C = np.array([[-c / m, -k / m]])  # z''
    D = np.array([[c / m]])
    return A, B, C, D


@pytest.mark.parametrize("kmh", [40.0, 200.0])
@pytest.mark.parametrize("weighting", ["en12299", "sperling"])
def test_rate_form_gives_the_exact_variance_of_a_one_dof_vehicle(kmh, weighting):
    """Lyapunov on rate filter -> rate plant -> weighting, against integrating the displacement
    spectrum (1/Omega^2 at low wavenumber) times |z''/eta|^2 = |s^2 (c s + k)/(m s^2 + c s + k)|^2,
    which vanishes at s = 0 and cancels the pole of the spectrum."""
    V = kmh / 3.6
    s = fra_spectrum(5)
    m, k, c = 1000.0, 4e5, 8e3
    Ar, Br, Cr, _ = s.rate_shaping_matrices(V)
    Ap, Bp, Cp, Dp = _one_dof_rate_plant(m, k, c)
    Aw, Bw, Cw, _ = wab_matrices(weighting)
    nr, npl, nw = 1, 2, Aw.shape[0]
    N = nr + npl + nw
    A = np.zeros((N, N))
    A[:nr, :nr] = Ar
    A[nr:nr + npl, :nr] = Bp @ Cr
    A[nr:nr + npl, nr:nr + npl] = Ap
    A[nr + npl:, :nr] = Bw @ Dp @ Cr
    A[nr + npl:, nr:nr + npl] = Bw @ Cp
    A[nr + npl:, nr + npl:] = Aw
    B = np.zeros((N, 1))
    B[:nr] = Br
    Cw_full = np.zeros((1, N))
    Cw_full[0, nr + npl:] = Cw[0]
    Cu = np.zeros((1, N))
    Cu[0, :nr] = (Dp @ Cr)[0]
    Cu[0, nr:nr + npl] = Cp[0]
    Pg = linalg.solve_continuous_lyapunov(A, -B @ B.T)
    var_w, var_u = float((Cw_full @ Pg @ Cw_full.T)[0, 0]), float((Cu @ Pg @ Cu.T)[0, 0])

    def integrand(w, weighted):
        sj = 1j * w
        h_acc = sj**2 * (c * sj + k) / (m * sj**2 + c * sj + k)
        g = s.temporal_psd(w, V) * np.abs(h_acc) ** 2
        if weighted:
            g = g * np.abs(_resp(wab_matrices(weighting), w)) ** 2
        return g

    # Gauss-Legendre on geometric panels 1e-4 ... 1e6 rad/s (plus [0, 1e-4])
    x, wg = np.polynomial.legendre.leggauss(16)
    edges = np.concatenate([[0.0], np.geomspace(1e-4, 1e6, 400)])
    a, b = edges[:-1, None], edges[1:, None]
    w = ((b - a) / 2 * x + (b + a) / 2).ravel()
    weights = ((b - a) / 2 * wg).ravel()
    # unweighted tail beyond 1e6 rad/s: G |H|^2 -> level V^3 (c/m)^2 / omega^2
    tail = s.level * V**3 * (c / m) ** 2 / edges[-1]
    for var, weighted in ((var_w, True), (var_u, False)):
        num = (float(np.sum(weights * integrand(w, weighted))) + (0 if weighted else tail))
        assert var == pytest.approx(num / math.pi, rel=1e-9)


def test_bad_input():
    for bad in (0, 7, "1", True, 2.5):
        with pytest.raises(ValueError, match=r"^track_class="):
            fra_spectrum(bad)
    with pytest.raises(ValueError, match=r"^A_v="):
        FRASpectrum(A_v=-1.0)
    with pytest.raises(ValueError, match=r"^speed="):
        fra_spectrum(1).rate_shaping_matrices(0.0)


# 49 CFR 213.9(a): maximum allowable operating speed of passenger trains by track class (mph)
CFR_213_9_PASSENGER_MPH = {1: 15, 2: 30, 3: 60, 4: 80, 5: 90, 6: 110}


@pytest.mark.parametrize("cls", list(CFR_213_9_PASSENGER_MPH))
def test_fra_class_speed_limits(cls):
    limit_kmh = CFR_213_9_PASSENGER_MPH[cls] * 1.609344
    spec = fra_spectrum(cls)
    assert spec.max_speed_kmh == pytest.approx(limit_kmh, rel=1e-12)
    assert spec.speed_note(limit_kmh) is None and spec.speed_note(0.99 * limit_kmh) is None
    note = spec.speed_note(1.01 * limit_kmh)
    assert f"up to {CFR_213_9_PASSENGER_MPH[cls]} mph" in note and "\n" not in note


@pytest.mark.parametrize("command", ["nmv", "comfort"])
def test_cli_warns_in_one_line_above_the_class_speed(capsys, command):
    import json

    from ayd_ss.cli import main

    assert main([command, "--speed", "300", "--track", "fra4", "--json"]) == 0
    cap = capsys.readouterr()
    assert cap.err.count("\n") == 1 and cap.err.startswith(f"ayd-ss {command}: warning: track "
                                                           "fra4 (FRA class 4)")
    assert "80 mph (129 km/h" in cap.err and "Traceback" not in cap.err
    assert json.loads(cap.out)["warnings"] == [cap.err.split("warning: ", 1)[1].strip()]
    assert main([command, "--speed", "150", "--track", "fra6"]) == 0  # within 110 mph
    assert capsys.readouterr().err == ""
