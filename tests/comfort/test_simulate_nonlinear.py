"""The nonlinear time-domain simulation: the truth the equivalent linearisation is checked by."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from ayd_ss import Vehicle, evaluate
from ayd_ss.comfort.equivalent_linear import ERROR_TABLE, equivalent_linear_nmv, estimated_error
from ayd_ss.comfort.simulate import simulate_comfort, simulate_nonlinear
from ayd_ss.dampers import BlowOffDamper, Maxwell
from ayd_ss.dampers.nonlinear_dynamics import PiecewiseLinearStepper

SPEED = 250.0


def test_stepper_single_maxwell_against_fine_explicit_integration():
    """A mass on a bilinear Maxwell element, released from a displacement: the stepper at
    1 ms against RK45 at tight tolerance on the same ODE (independent integrator)."""
    from scipy.integrate import solve_ivp

    from ayd_ss.dampers.nonlinear_dynamics import DamperChannel

    law = BlowOffDamper(k_s=1e5, c1=2e3, c2=2e2, v0=0.05)
    m, k = 10.0, 4e3  # a mass on a spring k, and the damper to ground
    # states [x, xdot, r]; r' = xdot - f^-1(k_s r); m x'' = -k x - k_s r
    c = law.c1
    A = np.array([[0, 1, 0], [-k / m, 0, -law.k_s / m], [0, 1, -law.k_s / c]])
    st = PiecewiseLinearStepper(A, np.zeros((3, 0)), [DamperChannel("d", 2, law.k_s,
                                                                    law.k_s / c, c)],
                                [law], 1e-3)
    x0 = np.array([[0.05], [0.0], [0.0]])
    _, Y, vel = st.run(x0, 2000, outputs=np.eye(3))

    def rhs(t, y):
        x, v, r = y
        return [v, (-k * x - law.k_s * r) / m, v - float(law.velocity(law.k_s * r))]

    ref = solve_ivp(rhs, (0, 2.0), x0[:, 0], rtol=1e-10, atol=1e-13, method="Radau",
                    t_eval=np.arange(2001) * 1e-3)
    assert np.max(np.abs(Y[0, 0] - ref.y[0])) < 2e-3 * 0.05
    assert np.max(np.abs(vel[0, 0])) > 2 * law.v0  # the knee is crossed


def test_linear_law_reproduces_simulate_comfort_realisation():
    """c1 = c2: the same realisations and hold as simulate_comfort, so the same record."""
    veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e5, 0.01))
    nl = simulate_nonlinear(veh, SPEED, realisations=2, duration_s=300.0, fs=400.0)
    lin = simulate_comfort(SPEED, duration_s=300.0, seed=0, fs=400.0, k=1e7, c=5e5,
                           warmup_s=nl.warmup_s)
    for p in ("C", "B1", "B2"):
        assert nl.points[p].per_realisation[0] == pytest.approx(lin[p].rms, rel=1e-6)


def test_bad_arguments():
    veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.01))
    with pytest.raises(ValueError, match="realisations=1"):
        simulate_nonlinear(veh, SPEED, realisations=1)
    with pytest.raises(ValueError, match="fs=100"):
        simulate_nonlinear(veh, SPEED, fs=100.0)
    with pytest.raises(ValueError, match="speed"):
        simulate_nonlinear(veh, 700.0)


# The Monte Carlo tests run at fs = 400 Hz, the lowest rate simulate_nonlinear allows: on the
# same band-limited track realisations the weighted RMS at 400 Hz and at 1600 Hz differ by
# 0.02 % at sigma_v / v0 = 5 (test_step_is_converged_at_400_hz), far below their standard
# errors. The cost is one matrix product per step for a whole batch of realisations, so
# many shorter realisations integrated together give the most record per CPU second.


def test_step_is_converged_at_400_hz(monkeypatch):
    """400 Hz against 1600 Hz on the same track realisations (a fine profile, truncated to
    each rate's band), at sigma_v / v0 about 5: the step error is far below the Monte Carlo
    error of the tests that use 400 Hz."""
    import ayd_ss.comfort.simulate as simulate_module
    from ayd_ss.excitation.profiles import track_profile

    dx_fine = SPEED / 3.6 / 1600.0
    fine = {}

    def common_profile(spec, *, length_m, dx, seed):
        if seed not in fine:
            length = 1200.0
            while (p := track_profile(spec, length_m=length, dx=dx_fine, seed=seed)).n % 8:
                length += 7.0  # a length divisible by every rate ratio
            fine[seed] = p
        p = fine[seed]
        m = round(dx / dx_fine)
        n = p.n // m
        assert math.isclose(m * dx_fine, dx) and n * dx >= length_m
        c = p.coefficients[:n // 2 + 1] / m  # the same polynomial, sampled every m points
        c[-1] = c[-1].real
        return replace(p, dx=dx, n=n, coefficients=c)

    monkeypatch.setattr(simulate_module, "track_profile", common_profile)
    veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002))
    coarse, ref = (simulate_nonlinear(veh, SPEED, realisations=2, duration_s=10.0, fs=fs,
                                      warmup_s=2.0, seed=7) for fs in (400.0, 1600.0))
    assert max(d.ratio for d in ref.dampers.values()) > 3  # well beyond the knee
    for p in ("C", "B1", "B2"):
        assert coarse[p].per_realisation == pytest.approx(ref[p].per_realisation, rel=2e-3)
    for name, d in ref.dampers.items():
        assert coarse.dampers[name].rms == pytest.approx(d.rms, rel=2e-3)
        assert coarse.dampers[name].kurtosis == pytest.approx(d.kurtosis, rel=1e-2)


@pytest.mark.slow
def test_linear_limit_matches_h2_within_monte_carlo_error():
    veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 1e6))  # v0 -> inf
    # 96 x 50 s: a standard error of about 0.35 % of the RMS
    sim = simulate_nonlinear(veh, SPEED, realisations=96, duration_s=50.0, fs=400.0,
                             batch=32)
    ref = evaluate(Vehicle(damper=Maxwell(1e7, 5e5)), SPEED)
    for p in ("C", "B1", "B2"):
        se = sim[p].rms_se
        assert se / sim[p].rms < 0.005
        assert abs(sim[p].rms - ref[p].rms) < 3 * se
    for d in sim.dampers.values():
        assert d.kurtosis == pytest.approx(3.0, abs=0.15)  # Gaussian


# six cases, sigma_v / v0 of the busiest damper from about 0.3 to 5 at 250 km/h
V0S = (0.02, 0.01, 0.005, 0.003, 0.0025, 0.002)


@pytest.mark.slow
@pytest.mark.parametrize("v0", V0S)
def test_equivalent_linear_against_simulation(v0):
    veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, v0))
    el = equivalent_linear_nmv(veh, SPEED, warn=False)
    # other seeds than the benchmark that made ERROR_TABLE: an independent check of it
    # 32 x 25 s (as much record as the 8 x 100 s ERROR_TABLE was measured with): a standard
    # error of 0.6-0.8 % at C, up to 1.5 % at B2
    sim = simulate_nonlinear(veh, SPEED, realisations=32, duration_s=25.0, batch=32, seed=100,
                             fs=400.0)
    info = el.info["equivalent_linear"]
    ratio = max(d["sigma_v_over_v0"] for d in info["dampers"].values())
    assert 0.25 < ratio < 6
    for p in ("C", "B1", "B2"):
        assert el[p].rms == pytest.approx(sim[p].rms, rel=0.10)
    # the tabulated error estimate against the simulation, within the MC error + 2 points
    actual = 1.0 - el["C"].rms / sim["C"].rms
    r = info["dampers"]["ayd_front_outer"]["sigma_v_over_v0"]
    est = estimated_error(r, 5e5, 5e4)
    assert abs(actual - est) < 2 * sim["C"].rms_se / sim["C"].rms + 0.02
    # a warning exactly where the estimate exceeds 2 %
    assert ("warning" in el.info) == (info["estimated_error"] > 0.02)


# two more laws than ERROR_TABLE's c2/c1 = 0.1, near the knee and far beyond it
KNEE_CASES = [(0.3, 0.005), (0.3, 0.003), (0.03, 0.005), (0.03, 0.003)]


@pytest.mark.slow
@pytest.mark.parametrize("ratio, v0", KNEE_CASES)
def test_error_estimate_of_other_knees_against_simulation(ratio, v0):
    # the scaling of the estimate with c2/c1 (KNEE_EXPONENT), on other seeds than the
    # benchmark it was fitted to, within 2 standard errors (about 1 % here) + 1 point:
    # tighter than the check of the table itself. The former linear scaling of the table,
    # |1 - c2/c1| / 0.9, fails it at c2/c1 = 0.03, v0 = 0.003 (5.7 % for a measured 9.5 %,
    # 3.8 points off where 3.0 are allowed); at 0.3 this record's standard error cannot
    # tell the two apart (the benchmark's 8 x 100 s at 1 kHz does)
    c1 = 5e5
    veh = Vehicle(damper=BlowOffDamper(1e7, c1, ratio * c1, v0))
    el = equivalent_linear_nmv(veh, SPEED, warn=False)
    sim = simulate_nonlinear(veh, SPEED, realisations=32, duration_s=25.0, batch=32, seed=200,
                             fs=400.0)
    r = el.info["equivalent_linear"]["dampers"]["ayd_front_outer"]["sigma_v_over_v0"]
    assert 1.2 < r < 4
    actual = 1.0 - el["C"].rms / sim["C"].rms
    est = estimated_error(r, c1, ratio * c1)
    assert abs(actual - est) < 2 * sim["C"].rms_se / sim["C"].rms + 0.01
    assert ("warning" in el.info) == (el.info["equivalent_linear"]["estimated_error"] > 0.02)


def test_error_table_is_monotone_and_zero_at_zero():
    x, y = np.array(ERROR_TABLE).T
    assert y[0] == 0 and np.all(np.diff(x) > 0) and np.all(np.diff(y) >= 0)
    assert estimated_error(2.0, 5e5, 5e5) == 0.0  # no knee, no error
    assert math.isclose(estimated_error(0.0, 5e5, 5e4), 0.0)
