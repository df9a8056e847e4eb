"""Optimal damping level of a nonlinear anti-yaw damper (``optimal_damping(damper=...)``),
checked by independent evaluations of the nonlinear vehicle, and the canonical point names."""

from __future__ import annotations

import math

import pytest

from ayd_ss import Vehicle, evaluate
from ayd_ss._validation import ConvergenceError
from ayd_ss.comfort.equivalent_linear import EquivalentLinearWarning
from ayd_ss.dampers import BlowOffDamper, Maxwell
from ayd_ss.studies.optimum import optimal_damping

K_S = 1e7
LAW = BlowOffDamper(K_S, 5e5, 5e4, 0.015)  # sigma_v / v0 about 0.8 at the optimum: no warning


def _nmv(law, point, speed=300.0):
    return evaluate(Vehicle(damper=law), speed)[point].nmv


@pytest.mark.parametrize("law", [BlowOffDamper(K_S, 3e5, 3e5, 0.002),
                                 BlowOffDamper(K_S, 3e5, 3e4, 1e3)], ids=["c1=c2", "v0->inf"])
@pytest.mark.parametrize("point", ["C", "B1"])
def test_linear_limit_is_the_maxwell_optimum(law, point):
    nl = optimal_damping(damper=law, point=point)
    mx = optimal_damping(K_S, point=point)
    assert nl.method == "equivalent-linear" and mx.method == "exact"
    assert nl.c == pytest.approx(mx.c, rel=1e-12, abs=0)
    assert nl.nmv == pytest.approx(mx.nmv, rel=1e-12, abs=0)
    assert nl.k == K_S and nl.nmv_no_ayd == mx.nmv_no_ayd
    for d in nl.linearisation["dampers"].values():
        assert d["c_eq"] == pytest.approx(nl.c, rel=1e-12)


@pytest.mark.parametrize("point", ["C", "B1", "B2"])
def test_the_optimum_is_a_true_local_minimum_of_the_nonlinear_vehicle(point):
    opt = optimal_damping(damper=LAW, point=point)
    assert opt.point == point and opt.method == "equivalent-linear"
    law = opt.damper
    assert law.c1 == opt.c and law.c2 / law.c1 == pytest.approx(0.1, rel=1e-15)
    assert (law.k_s, law.v0) == (K_S, LAW.v0)
    here = _nmv(law, point)
    assert here == pytest.approx(opt.nmv, rel=1e-12)
    # neighbours at the search's accuracy (1 %) and further away are higher
    for f in (1.01, 1 / 1.01, 1.25, 0.8):
        assert _nmv(law.with_damping(f * opt.c), point) >= here
    assert _nmv(law.with_damping(1.25 * opt.c), point) > here
    assert _nmv(law.with_damping(0.8 * opt.c), point) > here
    # the blow-off moves the optimum away from the Maxwell damper's (k = k_s)
    assert abs(opt.c / optimal_damping(K_S, point=point).c - 1) > 0.03


def test_the_result_gives_c_eq_and_sigma_v_at_the_optimum():
    opt = optimal_damping(damper=LAW, point="B2", speed_kmh=250.0)
    ref = evaluate(Vehicle(damper=opt.damper), 250.0).info["equivalent_linear"]
    lin = opt.linearisation
    assert set(lin["dampers"]) == set(ref["dampers"]) and len(lin["dampers"]) == 4
    for name, d in ref["dampers"].items():
        assert lin["dampers"][name]["c_eq"] == d["c_eq"]
        assert lin["dampers"][name]["sigma_v"] == d["sigma_v"]
        # below the small-amplitude damping, above c2: the valve opens part of the time
        assert 0.1 * opt.c < d["c_eq"] < opt.c
        g = opt.damper.c2 + (opt.damper.c1 - opt.damper.c2) * math.erf(
            LAW.v0 / (d["sigma_v"] * math.sqrt(2)))
        assert d["c_eq"] == pytest.approx(g, rel=2e-5)
    assert lin["estimated_error"] == ref["estimated_error"] and "warning" not in lin


def test_a_busy_optimum_warns():
    with pytest.warns(EquivalentLinearWarning, match="sigma_v/v0"):
        opt = optimal_damping(damper=BlowOffDamper(K_S, 5e5, 5e4, 0.01))
    assert "sigma_v/v0" in opt.linearisation["warning"]


def test_aliases_give_the_canonical_point():
    for alias, name in (("center", "C"), ("front", "B1"), ("rear", "B2")):
        a = optimal_damping(K_S, point=alias)
        assert a.point == name
        assert a == optimal_damping(K_S, point=name)


@pytest.mark.parametrize("kw, msg", [
    (dict(damper=Maxwell(K_S, 5e5)), "damper=Maxwell(k=10000000.0, c=500000.0) is not allowed"),
    (dict(k=K_S, damper=LAW), "k=10000000.0 is not allowed with damper="),
    (dict(damper=LAW, method="pade"), "method='pade' is not allowed with a nonlinear damper"),
    (dict(), "k=None is not allowed"),
    (dict(k=K_S, point="middle"), "point='middle' is not allowed: expected one of 'C', 'B1'"),
])
def test_bad_input_is_one_line(kw, msg):
    with pytest.raises(ValueError) as info:
        optimal_damping(**kw)
    assert msg in str(info.value) and "\n" not in str(info.value)


def test_an_optimum_on_a_bound_is_an_error():
    with pytest.raises(ConvergenceError, match="do not bracket the optimum"):
        optimal_damping(damper=LAW, bounds=(1e6, 1e7))
