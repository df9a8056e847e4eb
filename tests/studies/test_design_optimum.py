"""optimal_design: stationary points (KKT), and the 1-D optimum of optimal_damping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import ConvergenceError, nmv, optimal_damping, optimal_design


def test_one_dimensional_matches_optimal_damping():
    opt = optimal_design(vary=("c",), k=1e7, speeds_kmh=300.0, point="center")
    ref = optimal_damping(1e7, speed_kmh=300.0, point="center", rtol=1e-5)
    assert opt.x["c"] == pytest.approx(ref.c, rel=1e-4)
    assert opt.point == ref.point == "C"  # the alias in, the canonical name out
    assert opt.objective == pytest.approx(ref.nmv, rel=1e-9)
    assert opt.at_bound == {"c": None}
    # stationary: dNMV/dlog10(c) ~ 0 (NMV ~ 1.8; a 1 % change of c moves it ~1e-5)
    assert abs(opt.gradient["c"] * opt.x["c"] * math.log(10)) < 1e-6


def test_rear_point_one_dimensional():
    opt = optimal_design(vary=("c",), k=5e6, point="rear")
    ref = optimal_damping(5e6, point="rear", rtol=1e-5)
    assert opt.x["c"] == pytest.approx(ref.c, rel=1e-4)
    assert opt.point == "B2"


def test_k_and_c_jointly_is_a_kkt_point():
    bounds = {"k": (1e6, 3e7), "c": (1e4, 1e7)}
    opt = optimal_design(vary=("k", "c"), speeds_kmh=[160.0, 250.0, 300.0],
                         weights=[1.0, 1.0, 2.0], bounds=bounds)
    for name, (lo, hi) in bounds.items():
        x, g = opt.x[name], opt.gradient[name] * opt.x[name] * math.log(10)
        if opt.at_bound[name] == "lower":
            assert x == pytest.approx(lo, rel=1e-9) and g > 0
        elif opt.at_bound[name] == "upper":
            assert x == pytest.approx(hi, rel=1e-9) and g < 0
        else:
            assert lo < x < hi and abs(g) < 1e-5
    # the objective is the weighted NMV, recomputed by the robust path
    ref = sum(w * nmv(v, k=opt.x["k"], c=opt.x["c"]).center
              for v, w in zip([160.0, 250.0, 300.0], [0.25, 0.25, 0.5]))
    assert opt.objective == pytest.approx(ref, rel=1e-9)
    # with k free the optimum cannot be worse than the 1-D optimum at the start's k
    one = optimal_design(vary=("c",), speeds_kmh=[160.0, 250.0, 300.0],
                         weights=[1.0, 1.0, 2.0])
    assert opt.objective <= one.objective * (1 + 1e-12)
    # and no neighbouring feasible design is better (a direct check of optimality)
    for dk, dc in [(1.01, 1.0), (0.99, 1.0), (1.0, 1.01), (1.0, 0.99)]:
        kk = min(max(opt.x["k"] * dk, 1e6), 3e7)
        f = sum(w * nmv(v, k=kk, c=opt.x["c"] * dc).center
                for v, w in zip([160.0, 250.0, 300.0], [0.25, 0.25, 0.5]))
        assert f >= opt.objective * (1 - 1e-12)


def test_trust_constr_agrees():
    a = optimal_design(vary=("c",), k=1e7)
    b = optimal_design(vary=("c",), k=1e7, method="trust-constr")
    assert b.x["c"] == pytest.approx(a.x["c"], rel=1e-4)


@pytest.mark.parametrize("kw, msg", [
    ({"vary": ("mass",)}, "vary="), ({"vary": ()}, "vary="),
    ({"c": 1e8}, "c=.* the start must lie"), ({"weights": [-1.0]}, "weights="),
    ({"bounds": {"k": (1e6, 1e8)}, "vary": ("c",)}, "bounds="),
    ({"bounds": {"c": (0.0, 1e6)}, "vary": ("c",)}, r"bounds\['c'\]="),
])
def test_bad_input(kw, msg):
    with pytest.raises(ValueError, match=msg):
        optimal_design(**kw)


def test_convergence_error_is_raised_when_stopped_early():
    with pytest.raises(ConvergenceError, match="stationary"):
        optimal_design(vary=("k", "c"), k=2e6, c=2e4, maxiter=1)
    assert np.isfinite(optimal_design(vary=("c",), k=1e7).objective)


# -- any vertical vehicle (vehicle=) --------------------------------------------------------

def _vehicle_objective(template, x, speeds, weights, point):
    """The weighted NMV_z of the design ``x`` on ``template``, by ComfortModel (the robust
    path, independent of the gradient)."""
    from ayd_ss import Maxwell, Vehicle
    from ayd_ss.comfort.model import ComfortModel

    th = {"k": 1e7, "c": 5e5, "alpha_deg": 10.0, **x}
    fields = {n: v for n, v in x.items() if n not in ("k", "c", "alpha_deg")}
    params = template.params.with_(**fields) if fields else template.params
    model = ComfortModel(Vehicle(params, Maxwell(th["k"], th["c"]), alpha_deg=th["alpha_deg"],
                                 carbody=template.carbody, points=template.points))
    w = np.asarray(weights, float) / np.sum(weights)
    return sum(wi * model.nmv(v)[point].nmv for v, wi in zip(speeds, w))


@pytest.mark.parametrize("vary, speeds, weights", [
    (("k", "c"), [120.0, 200.0, 250.0], [1.0, 2.0, 1.0]),  # both interior at B2
    (("c", "alpha_deg", "k_secondary_bogie"), [200.0], [1.0]),  # the stiffness at a bound
])
def test_manchester_design_is_not_beaten_by_its_neighbours(vary, speeds, weights):
    from ayd_ss import load_vehicle
    from ayd_ss.studies.design_optimum import DEFAULT_BOUNDS

    man = load_vehicle("manchester")
    opt = optimal_design(vehicle=man, vary=vary, point="B2", speeds_kmh=speeds,
                         weights=weights)
    assert opt.point == "B2"
    f0 = _vehicle_objective(man, opt.x, speeds, weights, "B2")
    assert opt.objective == pytest.approx(f0, rel=1e-9)
    # the Manchester optimum is not the reference vehicle's
    ref = optimal_design(vary=vary, point="rear", speeds_kmh=speeds, weights=weights)
    assert abs(ref.objective / opt.objective - 1) > 1e-2
    bounds = {n: DEFAULT_BOUNDS.get(n) or (getattr(man.params, n) / 3.0,
                                           getattr(man.params, n) * 3.0) for n in vary}
    for name in vary:
        for step in (math.exp(0.01), math.exp(-0.01)):  # +-1 % in log, kept in the bounds
            lo, hi = bounds[name]
            x = dict(opt.x)
            x[name] = min(max(opt.x[name] * step, lo), hi)
            if x[name] == opt.x[name]:
                continue  # held by the bound on this side
            f = _vehicle_objective(man, x, speeds, weights, "B2")
            assert f >= opt.objective * (1 - 1e-12), (name, step)


def test_vehicle_one_dimensional_matches_a_scalar_search():
    """vary=("c",) on the 2-mode carbody with a door point against a bounded Brent search
    of ComfortModel's NMV_z at that point."""
    from scipy.optimize import minimize_scalar

    from ayd_ss import Carbody, Point, Vehicle

    veh = Vehicle(damper=None, carbody=Carbody(bending_modes=2),
                  points=[Point("C", 0.0), Point("door", 11.0)])
    opt = optimal_design(vary=("c",), k=1e7, speeds_kmh=250.0, point="door", vehicle=veh)
    assert opt.at_bound == {"c": None}
    res = minimize_scalar(
        lambda z: _vehicle_objective(veh, {"k": 1e7, "c": 10.0 ** z}, [250.0], [1.0], "door"),
        bounds=(4.0, 7.0), method="bounded", options={"xatol": 1e-7})
    assert opt.x["c"] == pytest.approx(10.0 ** res.x, rel=1e-4)
    assert opt.objective <= res.fun * (1 + 1e-12)


def test_vehicle_bad_input():
    from ayd_ss import VehicleParameters, load_vehicle

    man = load_vehicle("manchester")
    with pytest.raises(ValueError, match="vehicle= and params=") as exc:
        optimal_design(vehicle=man, params=VehicleParameters())
    assert "\n" not in str(exc.value)
    with pytest.raises(ValueError, match="point="):
        optimal_design(vehicle=man, point="door")  # not a point of this vehicle
