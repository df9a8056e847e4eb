"""Physics checks of the lateral model (analytic limits, theory trends, independent methods)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import find_peaks

from ayd_ss.dampers import KelvinVoigt, Maxwell
from ayd_ss.lateral import (
    LateralParameters,
    LateralVehicle,
    critical_speed,
    lateral_parameters_from_mapping,
)
from ayd_ss.lateral.model import COORDINATES

BASE = LateralParameters()
SMALL = 1e-2  # inertia scale for the kinematic (massless) limits


def _kinematic_frequency(veh: LateralVehicle, speed: float, fmax: float) -> np.ndarray:
    lam = veh.eigenvalues(speed_kmh=3.6 * speed)
    osc = lam[(lam.imag > 1e-9) & (np.abs(lam) < 2 * math.pi * fmax)]
    return osc.imag / (2 * math.pi)


def test_klingel_free_wheelset():
    # no primary suspension: each wheelset is free; small inertia, low speed
    p = BASE.with_(mw=BASE.mw * SMALL, Iwz=BASE.Iwz * SMALL, kpx=0.0, kpy=0.0)
    V = 2.0
    f = _kinematic_frequency(LateralVehicle(p, None, alpha_deg=0.0), V, 1.0)
    expected = V / (2 * math.pi * math.sqrt(p.r0 * p.l0 / p.conicity))
    assert f.size == 4  # one kinematic mode per wheelset
    np.testing.assert_allclose(f, expected, rtol=1e-3)


@pytest.mark.parametrize("conicity", [0.05, 0.15, 0.3])
def test_klingel_rigid_bogie(conicity):
    # primary suspension very stiff, bogies free of the carbody, small inertias
    p = BASE.with_(mw=BASE.mw * SMALL, Iwz=BASE.Iwz * SMALL, mb=BASE.mb * SMALL,
                   Ibz=BASE.Ibz * SMALL, kpx=1e10, kpy=1e10, ksy=0.0, csy=0.0, kspsi=0.0,
                   conicity=conicity)
    V = 2.0
    f = _kinematic_frequency(LateralVehicle(p, None, alpha_deg=0.0), V, 1.0)
    Lw = 2 * math.pi * math.sqrt(p.r0 * p.l0 / conicity)
    general = V / (Lw * math.sqrt(1 + (p.f22 / p.f11) * (p.ab / p.l0) ** 2))
    textbook = V / (Lw * math.sqrt(1 + (p.ab / p.l0) ** 2))  # valid only for f11 = f22
    assert f.size == 2  # one per bogie
    np.testing.assert_allclose(f, general, rtol=1e-3)
    assert np.all(np.abs(f / textbook - 1) > 0.01)  # f11 != f22 here: the textbook form fails


def test_rigid_bogie_equal_creep_coefficients_gives_textbook_form():
    p = BASE.with_(mw=BASE.mw * SMALL, Iwz=BASE.Iwz * SMALL, mb=BASE.mb * SMALL,
                   Ibz=BASE.Ibz * SMALL, kpx=1e10, kpy=1e10, ksy=0.0, csy=0.0, kspsi=0.0,
                   f22=BASE.f11)
    f = _kinematic_frequency(LateralVehicle(p, None, alpha_deg=0.0), 2.0, 1.0)
    Lw = 2 * math.pi * math.sqrt(p.r0 * p.l0 / p.conicity)
    np.testing.assert_allclose(f, 2.0 / (Lw * math.sqrt(1 + (p.ab / p.l0) ** 2)), rtol=1e-3)


def test_critical_speed_falls_with_conicity():
    # bogie hunting: higher conicity, shorter kinematic wavelength, lower critical speed
    vc = [critical_speed(anti_yaw=False, params=BASE.with_(conicity=lam)).critical_speed_kmh
          for lam in (0.1, 0.15, 0.2, 0.3, 0.4)]
    assert all(v is not None for v in vc)
    assert all(b < a for a, b in zip(vc[:-1], vc[1:])), vc


def test_yaw_damping_raises_critical_speed():
    # A small bogie-carbody yaw dashpot dissipates energy in the hunting mode: the critical
    # speed rises with c until the bogie is nearly yaw-locked to the carbody (c ~ 1e6 N s/m
    # here); beyond that the locked bogie's wheelsets hunt at low speed (not tested).
    p = BASE.with_(conicity=0.3)
    vc = [critical_speed(LateralVehicle(p, KelvinVoigt(k=0.0, c=c), alpha_deg=0.0),
                         max_speed_kmh=1500).critical_speed_kmh
          for c in (0.0, 1e4, 3e4, 1e5, 3e5, 1e6)]
    assert all(b > a for a, b in zip(vc[:-1], vc[1:])), vc


def test_anti_yaw_dampers_raise_critical_speed_of_shipped_coach():
    without = critical_speed(anti_yaw=False)
    with_ayd = critical_speed(k=1e7, c=5e5, alpha_deg=10.0, max_speed_kmh=1500)
    assert without.critical_speed_kmh is not None
    assert with_ayd.critical_speed_kmh > without.critical_speed_kmh


def test_angle_acts_through_cos_alpha():
    # Maxwell Z(s) is linear in (k, c): a damper at alpha equals one with k cos^2, c cos^2
    # at alpha = 0 (elongation and force both carry cos alpha)
    kmh = 250.0
    lam1 = np.sort_complex(LateralVehicle(BASE, Maxwell(2e7, 4e5), alpha_deg=30.0)
                           .eigenvalues(speed_kmh=kmh))
    ca2 = math.cos(math.radians(30.0)) ** 2
    lam2 = np.sort_complex(LateralVehicle(BASE, Maxwell(2e7 * ca2, 4e5 * ca2), alpha_deg=0.0)
                           .eigenvalues(speed_kmh=kmh))
    np.testing.assert_allclose(lam1, lam2, rtol=1e-9, atol=1e-9)


def test_vertical_damper_does_nothing_laterally():
    kmh = 200.0
    lam0 = np.sort_complex(LateralVehicle(BASE, None, alpha_deg=0.0).eigenvalues(speed_kmh=kmh))
    lam90 = LateralVehicle(BASE, Maxwell(2e7, 4e5), alpha_deg=90.0).eigenvalues(speed_kmh=kmh)
    lam90 = np.sort_complex(lam90[np.abs(lam90 + 2e7 / 4e5) > 1e-6])  # drop the law's pole
    np.testing.assert_allclose(lam0, lam90, rtol=1e-9, atol=1e-9)


def test_critical_speed_is_a_root():
    res = critical_speed(anti_yaw=False)
    veh = LateralVehicle(BASE, None, alpha_deg=0.0)
    vc = res.critical_speed_kmh

    def growth(kmh):
        return np.max(veh.eigenvalues(speed_kmh=kmh).real)

    assert abs(growth(vc)) < 1e-6
    assert growth(vc - 0.18) < 0 < growth(vc + 0.18)  # +-0.05 m/s
    # and it is the lowest: stable on a fine grid below it
    for kmh in np.linspace(3.6, vc - 0.18, 200):
        assert growth(kmh) < 0
    assert res.hunting_frequency_hz > 0
    assert max(a for a, _ in res.mode.values()) >= 1.0 - 1e-12


def test_no_instability_is_said_so():
    res = critical_speed(k=1e7, c=5e5, max_speed_kmh=400)
    assert res.critical_speed_kmh is None
    assert "no instability below 400 km/h" in res.message


@pytest.mark.parametrize("speed_kmh", [260.0, 320.0])
def test_time_simulation_grows_at_the_eigenvalue_rate(speed_kmh):
    veh = LateralVehicle(BASE, None, alpha_deg=0.0)
    V = speed_kmh / 3.6
    A = veh.matrices(V)[0]
    lam = veh.eigenvalues(speed_kmh=speed_kmh)
    i = int(np.argmax(lam.real))
    rate, freq = lam[i].real, abs(lam[i].imag) / (2 * math.pi)
    # start on the real part of the least-damped mode (it excites only that pair), then
    # integrate x' = A x numerically: an independent check of growth rate and frequency
    vec = np.linalg.eig(A)[1][:, i]
    x0 = 1e-3 * (vec / vec[COORDINATES.index("y_b2")]).real
    T = 8.0
    t = np.linspace(0, T, 16001)
    sol = solve_ivp(lambda _t, x: A @ x, (0, T), x0, t_eval=t, rtol=1e-10, atol=1e-14,
                    method="DOP853")
    y = sol.y[COORDINATES.index("y_b2")]
    pk, _ = find_peaks(np.abs(y))
    slope = np.polyfit(t[pk], np.log(np.abs(y[pk])), 1)[0]
    assert np.sign(slope) == np.sign(rate)
    assert slope == pytest.approx(rate, rel=0.01)
    # |y| peaks twice per period
    assert 0.5 / np.mean(np.diff(t[pk])) == pytest.approx(freq, rel=0.01)


def test_uniform_alignment_shift_moves_the_vehicle_rigidly():
    # creep forces depend on y - y_t and velocities only: a constant lateral shift of the
    # track is followed exactly in steady state (DC gain 1 to every carbody point)
    sys = LateralVehicle().track_system(speed_kmh=200.0)
    A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    g = D[:, 0] - C @ np.linalg.solve(A, B[:, 0])
    out = list(sys.output_labels)
    for pnt in ("C", "B1", "B2"):
        assert g[out.index(f"y_{pnt}")] == pytest.approx(1.0, rel=1e-9)
        assert g[out.index(f"ay_{pnt}")] == pytest.approx(0.0, abs=1e-9)


def test_gravitational_stiffness_value():
    p = BASE.with_(gravitational_stiffness=True)
    W = 9.81 * (p.mc / 4 + p.mb / 2 + p.mw)
    assert p.k_gravity == pytest.approx(W * p.conicity / p.l0)
    assert BASE.k_gravity == 0.0
    # massless free wheelset with gravity: 2 f22 (y'/V - psi) = -k_g y and
    # psi' = -V lam y / (r0 l0), so s^2 + (k_g V / (2 f22)) s + V^2 lam / (r0 l0) = 0:
    # the gravitational stiffness damps the kinematic mode
    q = p.with_(mw=p.mw * SMALL, Iwz=p.Iwz * SMALL, kpx=0.0, kpy=0.0)
    V = 2.0
    expected = np.roots([1.0, q.k_gravity * V / (2 * q.f22), V**2 * q.conicity / (q.r0 * q.l0)])
    expected = expected[expected.imag > 0][0]
    lam = LateralVehicle(q, None, alpha_deg=0.0).eigenvalues(speed_kmh=3.6 * V)
    got = lam[np.argmin(np.abs(lam - expected))]
    assert abs(got - expected) < 1e-3 * abs(expected)
    assert expected.real < 0


def test_spin_terms_change_the_model_only_when_given():
    v = 200 / 3.6
    a = LateralVehicle(BASE, None, alpha_deg=0.0).matrices(v)[0]
    b = LateralVehicle(BASE.with_(f23=1e3, f33=10.0), None, alpha_deg=0.0).matrices(v)[0]
    assert not np.allclose(a, b)


def test_parameters_from_mapping_errors():
    with pytest.raises(ValueError, match=r"^f\.toml: \[lateral\] key 'lam' is not allowed"):
        lateral_parameters_from_mapping({"lam": 0.1}, "f.toml")
    with pytest.raises(ValueError, match=r"conicity=-0\.1 is not allowed: expected a finite "
                                         r"value > 0"):
        lateral_parameters_from_mapping({"conicity": -0.1}, "f.toml")
    with pytest.raises(ValueError, match=r"d_a='x' is not allowed: expected a number"):
        lateral_parameters_from_mapping({"d_a": "x"}, "f.toml")
    with pytest.raises(ValueError, match="gravitational_stiffness=1 is not allowed"):
        lateral_parameters_from_mapping({"gravitational_stiffness": 1}, "f.toml")
    p = lateral_parameters_from_mapping({"conicity": 0.2, "gravitational_stiffness": True}, "x")
    assert p.conicity == 0.2 and p.gravitational_stiffness


def test_bad_inputs_are_one_line_errors():
    with pytest.raises(ValueError, match=r"^alpha_deg=100 deg is not allowed"):
        critical_speed(alpha_deg=100)
    with pytest.raises(ValueError, match=r"^max_speed_kmh=-1 km/h is not allowed"):
        critical_speed(max_speed_kmh=-1)
    with pytest.raises(ValueError, match=r"^ab=10 is not allowed"):
        LateralParameters(ab=10.0)


def test_any_damper_law_and_bad_law():
    import control as ct

    from ayd_ss.dampers import Zener

    kmh = 250.0
    # a Zener with zero parallel spring is the Maxwell element
    zener = LateralVehicle(BASE, Zener(k0=0.0, k=2e7, c=4e5), alpha_deg=6.0)
    a = np.sort_complex(zener.eigenvalues(speed_kmh=kmh))
    maxwell = LateralVehicle(BASE, Maxwell(2e7, 4e5), alpha_deg=6.0)
    b = np.sort_complex(maxwell.eigenvalues(speed_kmh=kmh))
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9)
    bad = ct.ss([[1.0]], [[1.0, 0.0]], [[1.0]], [[0.0, 0.0]], inputs=["delta", "delta_dot"],
                outputs=["F"])
    with pytest.raises(ValueError, match="damper is not asymptotically stable"):
        LateralVehicle(BASE, bad, alpha_deg=0.0)


def test_angle_in_degrees_and_deprecated_radians_give_identical_matrices():
    v = 230 / 3.6
    new = LateralVehicle(BASE, Maxwell(2e7, 4e5), alpha_deg=37.0)
    with pytest.warns(DeprecationWarning, match=r"LateralVehicle\(alpha=\.\.\.\) in radians is "
                                                r"deprecated: use alpha_deg"):
        old = LateralVehicle(BASE, Maxwell(2e7, 4e5), alpha=math.radians(37.0))
    with pytest.warns(DeprecationWarning, match="alpha_deg"):
        positional = LateralVehicle(BASE, Maxwell(2e7, 4e5), math.radians(37.0))
    for veh in (old, positional):
        assert veh.alpha_deg == pytest.approx(37.0, rel=1e-15)
        for m_old, m_new in zip(veh.matrices(v), new.matrices(v)):
            np.testing.assert_allclose(m_old, m_new, rtol=1e-14, atol=0.0)
    # the elongation carries cos(alpha): 37 deg, not 37 rad (cos 37 rad = 0.765 vs 0.799)
    ayd = [e for e in new.description.elements if e.name.startswith("ayd_b1")][0]
    assert abs(ayd.G["psi_c"]) == pytest.approx(
        BASE.d_a * math.cos(math.radians(37.0)), rel=1e-14)
    assert new.alpha == math.radians(37.0)  # read-only radians, for old callers
    with pytest.raises(AttributeError):
        new.alpha = 0.1
    assert LateralVehicle().alpha_deg == 10.0
    assert LateralVehicle.from_paper(alpha_deg=12.5).alpha_deg == 12.5


def test_bad_angle_is_a_one_line_error():
    with pytest.raises(ValueError, match=r"^alpha_deg=95 deg is not allowed: expected a "
                                         r"value in \[0, 90\] deg$"):
        LateralVehicle(alpha_deg=95.0)
    with pytest.raises(ValueError, match=r"^alpha_deg=nan is not allowed: expected a finite "
                                         r"number$"):
        LateralVehicle(alpha_deg=float("nan"))
    with pytest.raises(ValueError, match=r"^alpha=0.1 is not allowed together with alpha_deg"):
        LateralVehicle(alpha=0.1, alpha_deg=5.0)
    with pytest.warns(DeprecationWarning), pytest.raises(ValueError, match=r"^alpha=2 rad"):
        LateralVehicle(alpha=2.0)
    with pytest.raises(ValueError, match=r"^params=1 is not allowed: expected a "
                                         r"LateralParameters$"):
        LateralVehicle(1)
