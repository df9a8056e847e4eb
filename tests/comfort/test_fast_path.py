"""The batched closed-form exact-H2 path against the robust Gramian + expm path, and its
fallbacks; the performance-only shortcuts of the assembly (law matrices, passivity flag).

Independent references: the Gramian path (Lyapunov + matrix exponential, model-spec
section 5) for the closed form; for a vehicle whose damper law carries uncontrollable
(defective) states, the same vehicle with those states removed; the exact passivity check
for the ``passive_by_construction`` flag; python-control's StateSpace for the law matrices.
"""

import math
import warnings

import control as ct
import numpy as np
import pytest

from ayd_ss import Vehicle
from ayd_ss.comfort.methods.exact import closed_form_ok, closed_form_variances, gramian_variances
from ayd_ss.comfort.methods.frequency import frequency_variances
from ayd_ss.comfort.model import ComfortModel
from ayd_ss.dampers import (
    GeneralizedMaxwell,
    InerterSpringDamper,
    KelvinVoigt,
    Maxwell,
    MaxwellBushing,
    PassivityWarning,
    Zener,
    check_passivity,
)
from ayd_ss.dampers._base import law_matrices, law_statespace
from ayd_ss.excitation.track import track_spectrum
from tests.comfort.test_comfort import CONFIGS, _vehicle

LOW = track_spectrum("low")


@pytest.fixture(scope="module")
def models():
    return {cfg: ComfortModel(_vehicle(*cfg[1:])) for cfg in CONFIGS}


@pytest.mark.parametrize("cfg", CONFIGS, ids=str)
def test_fast_path_equals_gramian_path(cfg, models):
    m = models[cfg]
    v = cfg[0] / 3.6
    assert m.closed_form  # the fast path is the one under test
    fw, fu = m.variances_batch([v], LOW)
    gw, gu = gramian_variances(m, v, LOW, np.asarray(m.plant.delays(v)))
    np.testing.assert_allclose(fw[0], gw, rtol=1e-9, atol=0)
    np.testing.assert_allclose(fu[0], gu, rtol=1e-9, atol=0)


def test_batch_equals_speed_by_speed_and_has_the_documented_shape():
    m = ComfortModel(Vehicle(damper=Maxwell(2e7, 4e5), alpha_deg=12.0))
    speeds = np.linspace(5.0, 120.0, 37)
    vw, vu = m.variances_batch(speeds, "high")
    assert vw.shape == vu.shape == (37, 3)
    for i, v in enumerate(speeds):
        sw, su = m.variances(float(v), "high")
        np.testing.assert_allclose(vw[i], sw, rtol=1e-13, atol=0)
        np.testing.assert_allclose(vu[i], su, rtol=1e-13, atol=0)
    # variance scales with the roughness A (a linear system driven by it)
    lw, _ = m.variances_batch(speeds, "low")
    np.testing.assert_allclose(lw / vw, LOW.A / track_spectrum("high").A, rtol=1e-12)


def _jordan_law(k, c, r, eps):
    """F = k delta + c delta' plus a 2x2 (nearly) defective block that no input excites."""
    A = [[-r, 1.0], [0.0, -r * (1.0 + eps)]]
    return ct.ss(A, np.zeros((2, 2)), [[1e5, -3e4]], [[k, c]],
                 inputs=["delta", "delta_dot"], outputs=["F"], dt=0)


@pytest.mark.parametrize("eps", [0.0, 1e-9], ids=["defective", "nearly-defective"])
def test_ill_conditioned_eigenvectors_fall_back_to_the_gramian_path(eps):
    k, c = 2e6, 3e4
    model = ComfortModel(Vehicle(damper=_jordan_law(k, c, 30.0, eps)))
    assert not model.closed_form  # refused: eigenvector matrix ill-conditioned
    # The extra states are uncontrollable: the chain equals the plain Kelvin-Voigt one.
    ref = ComfortModel(Vehicle(damper=KelvinVoigt(k, c)))
    assert ref.closed_form
    speeds = np.array([15.0, 60.0, 110.0])
    for got, want in zip(model.variances_batch(speeds), ref.variances_batch(speeds)):
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=0)


def test_lowering_the_condition_limit_selects_the_robust_path():
    veh = Vehicle()
    fast = ComfortModel(veh)
    robust = ComfortModel(veh, cond_limit=1.0)
    assert fast.closed_form and not robust.closed_form
    for got, want in zip(robust.variances_batch([40.0, 80.0]), fast.variances_batch([40.0, 80.0])):
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=0)
    with pytest.raises(ValueError, match=r"^cond_limit="):
        ComfortModel(veh, cond_limit=0.0)


def test_track_pole_on_a_vehicle_pole_falls_back_for_that_speed_only():
    m = ComfortModel(Vehicle())
    lam = np.linalg.eigvals(m.A)
    real = lam[np.abs(lam.imag) < 1e-12].real
    # speed at which the track pole -a1 = -V omega_c lands on a real vehicle pole
    v0 = float(-real[np.argmin(np.abs(real + 15.0))] / LOW.omega_c)
    g, a1, a2 = LOW.shaping_coefficients(v0)
    assert not closed_form_ok(m, np.array([a1]), np.array([a2]))[0]
    assert closed_form_variances(m, v0, LOW, np.asarray(m.plant.delays(v0))) is None
    h = 2e-3  # just outside the closed form's exclusion band (1e-3 relative)
    speeds = v0 * np.array([1 - h, 1.0, 1 + h])
    vw, vu = m.variances_batch(speeds)
    taus = np.asarray(m.plant.delays(v0))
    gw, gu = gramian_variances(m, v0, LOW, taus)
    np.testing.assert_allclose(vw[1], gw, rtol=1e-12)
    np.testing.assert_allclose(vu[1], gu, rtol=1e-12)
    # an independent method at the coincidence: frequency integration with exact delays
    qw, qu = frequency_variances(m, v0, LOW, taus)
    np.testing.assert_allclose(vw[1], qw, rtol=1e-8)
    np.testing.assert_allclose(vu[1], qu, rtol=1e-8)
    # the neighbours take the closed form and agree with the robust path there too
    coef = np.array([LOW.shaping_coefficients(v) for v in speeds])
    assert closed_form_ok(m, coef[:, 1], coef[:, 2]).tolist() == [True, False, True]
    for i in (0, 2):
        ref = gramian_variances(m, float(speeds[i]), LOW, m.plant.distances / speeds[i])
        np.testing.assert_allclose(vw[i], ref[0], rtol=1e-9)


@pytest.mark.parametrize("speeds", [[10.0, -1.0], [np.nan], [[10.0, 20.0]], [0.0]])
def test_bad_speeds_are_refused_in_one_line(speeds):
    with pytest.raises(ValueError, match=r"^speeds_m_s(\[\d+\])?(=| has shape)[^\n]*$"):
        ComfortModel(Vehicle()).variances_batch(speeds)


LIBRARY = [
    lambda r: Maxwell(r(1e5, 1e9), r(1e3, 1e7)),
    lambda r: KelvinVoigt(r(1e5, 1e9), r(1e3, 1e7)),
    lambda r: Zener(r(1e4, 1e8), r(1e5, 1e9), r(1e3, 1e7)),
    lambda r: MaxwellBushing(r(1e5, 1e9), r(1e3, 1e7), r(1e5, 1e9), r(1e3, 1e7)),
    lambda r: GeneralizedMaxwell(r(1e3, 1e7), (r(1e5, 1e9), r(1e5, 1e9)),
                                 (r(1e3, 1e7), r(1e2, 1e6))),
    lambda r: InerterSpringDamper(r(1e5, 1e9), r(1.0, 1e3), r(1e2, 1e6)),
]


@pytest.mark.parametrize("make", LIBRARY, ids=lambda f: "")
def test_flagged_library_models_are_passive_and_their_matrices_match_statespace(make):
    rng = np.random.default_rng(7)

    def r(lo, hi):
        return float(10 ** rng.uniform(math.log10(lo), math.log10(hi)))

    for _ in range(5):
        law = make(r)
        assert type(law).__dict__["passive_by_construction"] is True
        assert check_passivity(law).passive  # the exact check agrees with the flag
        fast, sys = law_matrices(law), law_statespace(law)
        for a, b in zip(fast[:4], (sys.A, sys.B, sys.C, sys.D)):
            np.testing.assert_array_equal(a, np.asarray(b, dtype=float))
        assert fast.state_labels == tuple(sys.state_labels)


def test_a_subclass_does_not_inherit_the_passivity_shortcut():
    class NegativeMaxwell(Maxwell):  # overrides the law: a negative damper in parallel
        def statespace(self):
            r = self.relaxation_rate
            return ct.ss([[-r]], [[r, 0.0]], [[-self.k]], [[self.k, -1e4]],
                         inputs=["delta", "delta_dot"], outputs=["F"], dt=0)

    with pytest.warns(PassivityWarning):
        Vehicle(damper=NegativeMaxwell(1e7, 5e5))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Vehicle(damper=Maxwell(1e7, 5e5))  # the flagged parent stays silent


def test_an_invalid_user_law_still_names_the_damper():
    class Unstable(Maxwell):
        def statespace(self):
            from ayd_ss.dampers._base import _named

            return _named([[+1.0]], [[1.0, 0.0]], [[-self.k]], [[self.k, 0.0]], states=["e"])

    with pytest.raises(ValueError, match=r"^damper is not asymptotically stable"):
        Vehicle(damper=Unstable(1e7, 5e5))
