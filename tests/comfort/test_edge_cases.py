"""Numerical edge cases: each one gives a number checked by an independent route, or is
refused with a specific error type and message, never a plausible wrong number."""

from __future__ import annotations

import math
import warnings

import control as ct
import numpy as np
import pytest

from ayd_ss import (
    ComfortModel,
    KelvinVoigt,
    Maxwell,
    PadeSettings,
    PassivityWarning,
    UnstableSystemError,
    Vehicle,
    VehicleParameters,
    evaluate,
    nmv,
    track_spectrum,
)

from .conftest import rel

REF = VehicleParameters()


def both(model, speed_kmh, **kw):
    return np.concatenate(model.variances(speed_kmh / 3.6, **kw))


def law(A, B, C, D, states=None):
    return ct.ss(A, B, C, D, inputs=["delta", "delta_dot"], outputs=["F"], states=states, dt=0)


# -- very low speed: long delays --------------------------------------------------------------
def _gl_integral(f, edges):
    x, w = np.polynomial.legendre.leggauss(8)
    a, b = edges[:-1, None], edges[1:, None]
    om = ((b - a) / 2 * x + (b + a) / 2).ravel()
    wt = ((b - a) / 2 * w).ravel()
    return (wt[:, None] * f(om)).sum(0)


def low_speed_limit(veh: Vehicle, A_track: float):
    """``lim var(V)/V^3`` as V -> 0, by quadrature of the delay-free wheelset responses.

    At low speed ``G(omega) -> A Omc^2 V^3 / omega^4`` over the vehicle's band, and the
    cross terms between wheelsets carry ``e^{-j omega d/V}`` and average out, so
    ``var/V^3 -> (A Omc^2/pi) int sum_j |a_j(j w)|^2 / w^4 dw`` (weighted: times |Wab|^2).
    """
    m = veh.matrices
    npt, nw = 3, 4
    A, B, Ca, Da = m.A, m.B, m.C[:npt], m.D[:npt]
    model = ComfortModel(veh)

    def integrand(om):
        s = 1j * om
        X = np.linalg.solve(s[:, None, None] * np.eye(A.shape[0]) - A,
                            np.broadcast_to(B, (len(s),) + B.shape))
        Hv = np.einsum("pn,fnu->fpu", Ca, X) + Da
        G = Hv[:, :, :nw] + s[:, None, None] * Hv[:, :, nw:]  # per-wheelset a_p / z_j
        u = (np.abs(G) ** 2).sum(-1) / om[:, None] ** 4
        _, Hw = model.track_response(om, np.zeros(nw))
        return np.concatenate([u * (np.abs(Hw) ** 2)[:, None], u], axis=1)

    edges = np.unique(np.concatenate([np.geomspace(1e-7, 1.0, 300),
                                      np.arange(1.0, 2 * np.pi * 60, 0.1),
                                      2 * np.pi * 60 * 1.02 ** np.arange(300)]))
    oc = track_spectrum("low").omega_c
    return A_track * oc**2 / np.pi * _gl_integral(integrand, edges)


def test_very_low_speed_tends_to_the_uncorrelated_wheelset_limit():
    veh = Vehicle()
    model = ComfortModel(veh)
    spec = track_spectrum("low")
    K = low_speed_limit(veh, spec.A)

    def gap(v_kmh):
        V = v_kmh / 3.6
        return np.abs(both(model, v_kmh) / V**3 / K - 1)

    g1, g02 = gap(1.0), gap(0.2)
    # delays of 78 s (1 km/h) and 388 s (0.2 km/h): the exact method still converges to the
    # limit, the weighted gap like V^2 and the unweighted one like V
    assert np.all(g1 < 2e-2)
    assert np.all((0.03 < g02[:3] / g1[:3]) & (g02[:3] / g1[:3] < 0.055))
    assert np.all((0.15 < g02[3:] / g1[3:]) & (g02[3:] / g1[3:] < 0.25))


def test_low_speed_exact_equals_frequency_integration():
    # 10 km/h: tau4 = 7.8 s, the frequency grid needs ~2e5 points (about 4 s)
    model = ComfortModel(Vehicle())
    assert rel(both(model, 10.0), both(model, 10.0, method="frequency")) < 1e-6


def test_pade_refuses_a_chain_too_large_for_very_low_speed():
    from ayd_ss import PadeSettings

    limit = PadeSettings().max_states
    for speed in (2.0, 10.0):  # 10 km/h needs ~1900 delay states; the default limit is 1000
        with pytest.raises(ValueError, match=rf"^max_states={limit} is not allowed.*exact"):
            evaluate(Vehicle(), speed, method="pade")


# -- very light damping -----------------------------------------------------------------------
def lightly_damped(eps: float) -> Vehicle:
    return Vehicle(VehicleParameters(cm=0.0, c_secondary_bogie=eps, c_primary_bogie=eps), None)


def test_frequency_method_resolves_a_lightly_damped_vehicle():
    # the graded grid resolves the slow, lightly damped poles: frequency integration
    # agrees with the exact closed form (an independent route)
    model = ComfortModel(lightly_damped(1.0))
    assert rel(both(model, 300.0, method="frequency"), both(model, 300.0)) < 1e-8


def test_exact_method_on_a_lightly_damped_vehicle():
    # Light-damping asymptotics: each resonant contribution is inversely proportional to
    # the damping, and with every damper scaled by eps the resonances dominate, so
    # eps * var(eps) tends to a constant.
    v1 = both(ComfortModel(lightly_damped(1.0)), 300.0)
    v05 = both(ComfortModel(lightly_damped(0.5)), 300.0)
    assert rel(0.5 * v05, 1.0 * v1) < 1e-4
    # and the Gramian + expm route agrees
    v1g = both(ComfortModel(lightly_damped(1.0), cond_limit=1.0), 300.0)
    assert rel(v1g, v1) < 1e-6


def test_cm_zero_alone_is_still_damped_and_both_methods_agree():
    model = ComfortModel(Vehicle(REF.with_(cm=0.0)))
    assert rel(both(model, 300.0), both(model, 300.0, method="frequency")) < 1e-8


def test_undamped_vehicle_is_refused():
    p = VehicleParameters(cm=0.0, c_secondary_bogie=0.0, c_primary_bogie=0.0)
    with pytest.raises(UnstableSystemError, match="not asymptotically stable"):
        ComfortModel(Vehicle(p, None))


# -- stiff Maxwell element --------------------------------------------------------------------
@pytest.mark.parametrize("k, c", [(1e9, 1e3), (1e9, 10.0)])
def test_stiff_maxwell_agrees_with_frequency_and_dashpot(k, c):
    # k/c = 1e6 and 1e8 1/s: the corner is far above the band, so the damper is a dashpot.
    model = ComfortModel(Vehicle(REF, Maxwell(k, c)))
    exact = both(model, 300.0)
    assert rel(exact, both(model, 300.0, method="frequency")) < 1e-6
    dashpot = both(ComfortModel(Vehicle(REF, KelvinVoigt(0.0, c))), 300.0)
    assert rel(exact, dashpot) < 10 * c * 2 * np.pi * 30 / k + 1e-6


# -- mounting angle at the ends of its range --------------------------------------------------
def test_alpha_zero_with_no_lever_is_no_damper():
    # alpha = 0 and h = 0: the damper's kinematic row is zero, it does nothing.
    p = REF.with_(h=0.0)
    with_d = both(ComfortModel(Vehicle(p, Maxwell(1e7, 5e5), alpha_deg=0.0)), 200.0)
    without = both(ComfortModel(Vehicle(p, None, alpha_deg=0.0)), 200.0)
    assert rel(with_d, without) < 1e-10


def test_alpha_ninety_does_not_see_the_lever():
    # alpha = 90 deg: a vertical damper; the h cos(alpha) lever vanishes.
    a = both(ComfortModel(Vehicle(REF.with_(h=0.3), Maxwell(1e7, 5e5), alpha_deg=90.0)), 200.0)
    b = both(ComfortModel(Vehicle(REF.with_(h=2.5), Maxwell(1e7, 5e5), alpha_deg=90.0)), 200.0)
    assert rel(a, b) < 1e-10


@pytest.mark.parametrize("alpha_deg", [0.0, 90.0])
def test_alpha_limits_exact_equals_frequency(alpha_deg):
    model = ComfortModel(Vehicle.from_paper(1e7, 5e5, alpha_deg))
    assert rel(both(model, 300.0), both(model, 300.0, method="frequency")) < 1e-6


@pytest.mark.parametrize("alpha_deg", [-1e-9, 90.000001, math.nan, math.inf])
def test_alpha_out_of_range_is_refused(alpha_deg):
    with pytest.raises(ValueError, match=r"^alpha_deg=.* is not allowed"):
        nmv(300.0, alpha_deg=alpha_deg)


@pytest.mark.parametrize("speed", [0.0, -5.0, math.nan, math.inf, "fast"])
def test_bad_speed_is_refused(speed):
    with pytest.raises(ValueError, match=r"^speed_kmh=.* is not allowed"):
        nmv(speed)


# -- unstable or active user dampers ----------------------------------------------------------
def test_unstable_user_damper_is_refused():
    bad = law([[1.0]], [[1.0, 0.0]], [[1.0]], [[0.0, 0.0]], states=["e"])
    with pytest.raises(UnstableSystemError, match=r"^damper is not asymptotically stable"):
        Vehicle(REF, bad)


def test_active_damper_that_destabilises_the_vehicle_is_refused():
    # F = -3e5 delta_dot: negative damping. Stable on its own (no states), not passive.
    active = law(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), [[0.0, -3e5]])
    with pytest.warns(PassivityWarning):
        veh = Vehicle(REF, active, alpha_deg=90.0)
    with pytest.raises(UnstableSystemError, match="not asymptotically stable"):
        ComfortModel(veh)


# -- ill-conditioned eigenvector matrix -------------------------------------------------------
def test_defective_vehicle_matrix_falls_back_and_is_right():
    # A damper law with a Jordan block (double pole, one eigenvector) and no output: the
    # assembled A is exactly defective, the pole-residue form must be refused, and the
    # answer is the vehicle without dampers.
    r = 20.0
    jordan = law([[-r, 1.0], [0.0, -r]], [[0.0, 0.0], [0.0, 1.0]], [[0.0, 0.0]], [[0.0, 0.0]],
                 states=["x1", "x2"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        veh = Vehicle(REF, jordan)
    _, V = np.linalg.eig(veh.matrices.A)
    assert np.linalg.cond(V) > 1e12  # the premise: numerically defective
    got = both(ComfortModel(veh), 300.0)
    assert rel(got, both(ComfortModel(Vehicle(REF, None)), 300.0)) < 1e-8


# -- high Padé order --------------------------------------------------------------------------
def test_pade_order_above_the_accurate_limit_is_refused():
    with pytest.raises(ValueError, match=r"^order=17 is not allowed"):
        PadeSettings(order=17)


def test_highest_pade_order_is_still_accurate():
    veh = Vehicle()
    pade = evaluate(veh, 300.0, method="pade", pade=PadeSettings(order=16))
    exact = evaluate(veh, 300.0)
    for p in ("center", "front", "rear"):
        assert getattr(pade, p) == pytest.approx(getattr(exact, p), rel=1e-6)
