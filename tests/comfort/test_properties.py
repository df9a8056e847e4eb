"""Property-based tests over physically valid random vehicles and dampers (hypothesis).

Every property is a law of the physics or of the mathematics, checked by an independent
route: two variance algorithms that share no code past the vehicle matrices, the linearity
of the variance in the track coefficient ``A``, the mirror symmetry of the vehicle, the
passivity -> stability theorem, and the analytic limits of the Maxwell law. The examples
are bounded by the ``ci`` hypothesis profile of ``conftest.py``.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ayd_ss import (
    ComfortModel,
    GeneralizedMaxwell,
    KelvinVoigt,
    Maxwell,
    MaxwellBushing,
    NumericalAccuracyError,
    NumericalAccuracyWarning,
    Vehicle,
    VehicleParameters,
    Zener,
)

from .conftest import rel

REF = VehicleParameters()


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda x: 10.0**x)


def scaled(value: float, spread: float) -> st.SearchStrategy[float]:
    """``value`` times a log-uniform factor in ``[1/spread, spread]``."""
    return log_uniform(1.0 / spread, spread).map(lambda f: value * f)


@st.composite
def vehicle_parameters(draw) -> VehicleParameters:
    """Masses +-50 %, stiffnesses and dampings over a factor 3, geometry within its rules."""
    Lc = draw(st.floats(20.0, 30.0))
    half = Lc / 2
    ac = draw(st.floats(0.25, 0.42)) * Lc
    room = half - ac  # >= 0.08 Lc = 1.6 m: wheelbase and bracket must fit outside ac
    ab = min(draw(st.floats(0.3, 0.95)) * room, 2.0)
    b = draw(st.floats(0.1, 0.95)) * room
    return VehicleParameters(
        mc=draw(st.floats(0.5, 1.5)) * REF.mc,
        Jc=draw(st.floats(0.5, 1.5)) * REF.Jc,
        mb=draw(st.floats(0.5, 1.5)) * REF.mb,
        Jb=draw(st.floats(0.5, 1.5)) * REF.Jb,
        EI=draw(scaled(REF.EI, 3.0)),
        Lc=Lc, ac=ac, ab=ab, b=b,
        h=draw(st.floats(0.0, 2.5)),
        k_secondary_bogie=draw(scaled(REF.k_secondary_bogie, 3.0)),
        c_secondary_bogie=draw(scaled(REF.c_secondary_bogie, 3.0)),
        k_primary_bogie=draw(scaled(REF.k_primary_bogie, 3.0)),
        c_primary_bogie=draw(scaled(REF.c_primary_bogie, 3.0)),
        cm=draw(scaled(REF.cm, 3.0)),
    )


K = log_uniform(1e5, 1e9)
C = log_uniform(1e3, 1e7)

maxwell = st.builds(Maxwell, k=K, c=C)
zener = st.builds(Zener, k0=st.one_of(st.just(0.0), log_uniform(1e4, 1e7)), k=K, c=C)
bushing = st.builds(MaxwellBushing, k=K, c=C, k_s=log_uniform(1e6, 1e9),
                    k_p=st.one_of(st.just(0.0), log_uniform(1e3, 1e6)))
gmaxwell = st.integers(1, 3).flatmap(lambda n: st.builds(
    GeneralizedMaxwell, k0=st.one_of(st.just(0.0), log_uniform(1e4, 1e7)),
    k=st.tuples(*[K] * n), c=st.tuples(*[C] * n)))
kelvin_voigt = st.builds(KelvinVoigt, k=st.one_of(st.just(0.0), log_uniform(1e3, 1e7)), c=C)
passive_damper = st.one_of(st.none(), maxwell, zener, bushing, gmaxwell, kelvin_voigt)
alpha = st.floats(0.0, math.pi / 2)


@st.composite
def vehicles(draw) -> Vehicle:
    return Vehicle(draw(vehicle_parameters()), draw(passive_damper),
                   alpha_deg=math.degrees(draw(alpha)))


# -- two independent variance algorithms ------------------------------------------------------
# The frequency method integrates |H(j w)|^2 G(w) on a grid that must resolve the delay
# oscillation e^{-j w tau4}; its cost grows as 1/V (about 8 s per example at 5 km/h, 0.4 s
# at 50 km/h), so this property starts at 80 km/h. Low speeds are covered below by the
# residue-vs-Gramian property (5-500 km/h) and in test_edge_cases.py by one frequency check.
@settings(max_examples=20)
@given(veh=vehicles(), speed_kmh=st.floats(80.0, 500.0))
def test_exact_equals_frequency_integration(veh, speed_kmh):
    model = ComfortModel(veh)
    ew, eu = model.variances(speed_kmh / 3.6, method="exact")
    fw, fu = model.variances(speed_kmh / 3.6, method="frequency")
    assert rel(ew, fw) < 1e-6
    assert rel(eu, fu) < 1e-6


@given(veh=vehicles(), speed_kmh=st.floats(5.0, 500.0))
def test_residue_path_equals_gramian_expm_path(veh, speed_kmh):
    # cond_limit=1 refuses the pole-residue closed form, so every speed goes through the
    # observability Gramian + expm formula of model-spec section 5. The two routes are
    # compared, not their error estimates (tests/comfort/test_error_estimate.py checks
    # those): a drawn vehicle whose estimate warns or refuses is compared where it answers.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalAccuracyWarning)
        try:
            fast = ComfortModel(veh).variances(speed_kmh / 3.6)
            slow = ComfortModel(veh, cond_limit=1.0).variances(speed_kmh / 3.6)
        except NumericalAccuracyError:
            assume(False)
    assert rel(fast[0], slow[0]) < 1e-6
    assert rel(fast[1], slow[1]) < 1e-6


# -- passivity implies stability --------------------------------------------------------------
@settings(max_examples=60)
@given(veh=vehicles())
def test_passive_vehicle_is_strictly_stable(veh):
    # Every element passive and every suspension damped: all modes decay. Relative margin:
    # an undamped mode computes as Re ~ 1e-16 |lambda|.
    lam = np.linalg.eigvals(veh.matrices.A)
    assert np.all(np.isfinite(lam))
    assert np.all(lam.real < -1e-9 * np.abs(lam))


# -- scaling with the track coefficient -------------------------------------------------------
@given(veh=vehicles(), speed_kmh=st.floats(5.0, 500.0),
       A1=log_uniform(1e-8, 1e-4), A2=log_uniform(1e-8, 1e-4))
def test_nmv_scales_with_sqrt_of_track_A(veh, speed_kmh, A1, A2):
    model = ComfortModel(veh)
    r1, r2 = model.nmv(speed_kmh, A1), model.nmv(speed_kmh, A2)
    expect = math.sqrt(A2 / A1)
    for point in ("center", "front", "rear"):
        ratio = getattr(r2, point) / getattr(r1, point)
        ratio_u = r2.rms_unweighted[point] / r1.rms_unweighted[point]
        assert ratio == pytest.approx(expect, rel=1e-10)
        assert ratio_u == pytest.approx(expect, rel=1e-10)


# -- mirror symmetry --------------------------------------------------------------------------
OMEGA = 2 * np.pi * np.geomspace(0.05, 80.0, 200)


@given(veh=vehicles())
def test_zero_delay_front_and_rear_are_equal(veh):
    # With every wheelset on the same irregularity the excitation is mirror-symmetric, and so
    # is the vehicle (the dampers' axes are mirrored, section 3): B1 and B2 move alike.
    model = ComfortModel(veh)
    H, _ = model.track_response(OMEGA, np.zeros(4))
    scale = np.max(np.abs(H))
    np.testing.assert_allclose(H[:, 1], H[:, 2], rtol=0, atol=1e-10 * scale)


@given(veh=vehicles(), speed_kmh=st.floats(5.0, 500.0))
def test_mirror_maps_front_to_rear_with_reversed_delays(veh, speed_kmh):
    # Mirroring swaps wheelsets j <-> 5-j and points B1 <-> B2; the delay pattern
    # (0, 2ab, 2ac, 2ac+2ab)/V is its own mirror, so
    # H_B2(jw; tau) = e^{-jw tau4} H_B1(jw; -tau).
    model = ComfortModel(veh)
    taus = np.asarray(veh.description.delays(speed_kmh / 3.6))
    H, _ = model.track_response(OMEGA, taus)
    Hm, _ = model.track_response(OMEGA, -taus)
    scale = np.max(np.abs(H[:, 2]))
    np.testing.assert_allclose(H[:, 2], np.exp(-1j * OMEGA * taus[-1]) * Hm[:, 1],
                               rtol=0, atol=1e-9 * scale)
    # and the centre maps to itself
    np.testing.assert_allclose(H[:, 0], np.exp(-1j * OMEGA * taus[-1]) * Hm[:, 0],
                               rtol=0, atol=1e-9 * np.max(np.abs(H[:, 0])))


# -- analytic limits of the Maxwell anti-yaw damper -------------------------------------------
def _var(damper, alpha_rad, speed_kmh):
    veh = Vehicle(REF, damper, alpha_deg=math.degrees(alpha_rad))
    vw, vu = ComfortModel(veh).variances(speed_kmh / 3.6)
    return np.concatenate([vw, vu])


def _gap(damper, limit, alpha_rad, speed_kmh):
    a = _var(damper, alpha_rad, speed_kmh)
    return float(np.max(np.abs(a - limit) / limit))


limit_alpha = st.floats(math.radians(1.0), math.pi / 2)
limit_speed = st.floats(5.0, 500.0)


# The limits are probed with k/c <= 1e7 1/s: stiffer Maxwell elements leave the pole-residue
# path for the Gramian + expm one, whose relative error grows with k/c (about 1e-7 at
# k/c = 1e8, 1e-5 at 1e10; see test_edge_cases.py), and would blur gaps of order 1e-5.
@settings(max_examples=30)
@given(k=log_uniform(1e5, 1e7), c_small=log_uniform(10.0, 100.0), a=limit_alpha, v=limit_speed)
def test_maxwell_tends_to_no_damper_as_c_vanishes(k, c_small, a, v):
    # Z = k c s/(c s + k) ~ c s: the difference from "no damper" is first order in c.
    none = _var(None, a, v)
    d1 = _gap(Maxwell(k, c_small), none, a, v)
    d2 = _gap(Maxwell(k, c_small / 10), none, a, v)
    assert d1 < 1e-2
    assert 0.07 < d2 / d1 < 0.13


@settings(max_examples=30)
@given(c=C, k_small=log_uniform(1.0, 100.0), a=limit_alpha, v=limit_speed)
def test_maxwell_tends_to_no_damper_as_k_vanishes(c, k_small, a, v):
    # Z ~ k (a weak spring) away from s = 0: first order in k.
    none = _var(None, a, v)
    d1 = _gap(Maxwell(k_small, c), none, a, v)
    d2 = _gap(Maxwell(k_small / 10, c), none, a, v)
    assert d1 < 1e-2
    assert 0.07 < d2 / d1 < 0.13


@settings(max_examples=30)
@given(c=log_uniform(1e5, 1e7), ratio=log_uniform(1e4, 10**5.5), a=limit_alpha, v=limit_speed)
def test_maxwell_tends_to_dashpot_as_k_grows(c, ratio, a, v):
    # Z = c s / (1 + c s/k) = c s - (c s)^2/k + ...: the gap to the pure dashpot ~ 1/k.
    k_big = ratio * c  # corner k/c far above the 0-60 Hz band
    dashpot = _var(KelvinVoigt(k=0.0, c=c), a, v)
    d1 = _gap(Maxwell(k_big, c), dashpot, a, v)
    d2 = _gap(Maxwell(10 * k_big, c), dashpot, a, v)
    assert d1 < 1e-2
    assert 0.07 < d2 / d1 < 0.13


@settings(max_examples=10)
@given(p=vehicle_parameters(), a=alpha, v=limit_speed)
def test_zero_kelvin_voigt_is_no_damper(p, a, v):
    # A damper with Z = 0 exerts no force: the same vehicle as one without dampers.
    zero = Vehicle(p, KelvinVoigt(0.0, 0.0), alpha_deg=math.degrees(a))
    with_zero = ComfortModel(zero).variances(v / 3.6)
    without = ComfortModel(Vehicle(p, None, alpha_deg=math.degrees(a))).variances(v / 3.6)
    assert rel(with_zero[0], without[0]) < 1e-9
    assert rel(with_zero[1], without[1]) < 1e-9
