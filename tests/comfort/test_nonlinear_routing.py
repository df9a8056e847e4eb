"""Every public comfort entry point either linearises a nonlinear damper or refuses it.

A nonlinear damper assembles as its small-amplitude tangent Maxwell ``(k_s, c1)``; a
comfort result of that tangent is a plausible but wrong number, since the damper's
linear model depends on the speed and the track.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import Vehicle, evaluate, ride_index
from ayd_ss.comfort.batched import batch_variances, nmv_many
from ayd_ss.comfort.equivalent_linear import (
    EquivalentLinearWarning,
    equivalent_linear_nmv,
    linearise,
)
from ayd_ss.comfort.gradients import nmv_gradient
from ayd_ss.comfort.grid import grid_variances
from ayd_ss.comfort.model import ComfortModel
from ayd_ss.comfort.plant import Plant
from ayd_ss.comfort.prepared import prepare
from ayd_ss.dampers import BlowOffDamper, Maxwell, TableDamper
from ayd_ss.dampers.nonlinear_dynamics import with_laws
from ayd_ss.excitation.delays import PadeSettings
from ayd_ss.options import get_options
from ayd_ss.weighting.sperling import wz_from_rms

SPEED = 250.0
K_S, C1, C2 = 1e7, 5e5, 5e4
# v0 = 2 mm/s: sigma_v / v0 is 2 to 5 at 250 km/h on the low-quality track, far beyond
# the knee, so c_eq is far below c1 and the tangent's answer is wrong
BUSY = BlowOffDamper(K_S, C1, C2, 0.002)
POINTS = ("C", "B1", "B2")


def _busy_result():
    with pytest.warns(EquivalentLinearWarning, match="sigma_v/v0"):
        return evaluate(Vehicle(damper=BUSY), SPEED)


def _one_line(exc_info) -> str:
    msg = str(exc_info.value)
    assert "\n" not in msg
    return msg


def test_evaluate_gives_the_equivalent_linear_result():
    res = _busy_result()
    ref = equivalent_linear_nmv(Vehicle(damper=BUSY), SPEED, warn=False)
    tangent = evaluate(Vehicle(damper=Maxwell(K_S, C1)), SPEED)
    assert res.method == "equivalent-linear"
    for p in POINTS:
        assert res[p].rms == ref[p].rms and res[p].nmv == ref[p].nmv
    # far beyond the knee the tangent's answer differs by percents at the bogies
    assert max(abs(res[p].rms / tangent[p].rms - 1) for p in POINTS) > 0.02
    dampers = res.info["equivalent_linear"]["dampers"]
    assert len(dampers) == 4
    for d in dampers.values():
        # the fixed point of the bilinear law's closed form E[f'(v)] (tolerance 1e-5)
        g = C2 + (C1 - C2) * math.erf(BUSY.v0 / (d["sigma_v"] * math.sqrt(2)))
        assert d["c_eq"] == pytest.approx(g, rel=2e-5)
        assert d["sigma_v"] / BUSY.v0 > 1.5
    assert "warning" in res.info and res.to_dict()["warnings"] == [res.info["warning"]]


def test_reported_c_eq_reproduce_the_result_as_maxwell_dampers():
    # independent of the iteration: the vehicle with Maxwell(k_s, c_eq) in each position,
    # evaluated as a linear vehicle, has the result's accelerations
    res = _busy_result()
    desc = Vehicle(damper=BUSY).description
    laws = {n: Maxwell(K_S, d["c_eq"]) for n, d in res.info["equivalent_linear"]["dampers"]
            .items()}
    lin = evaluate(with_laws(desc, laws), SPEED)
    assert lin.method == "exact"
    for p in POINTS:
        assert res[p].rms == pytest.approx(lin[p].rms, rel=1e-12)
        assert res[p].rms_unweighted == pytest.approx(lin[p].rms_unweighted, rel=1e-12)


@pytest.mark.parametrize("law", [BlowOffDamper(K_S, C1, C1, 0.002),
                                 TableDamper(K_S, (0.001, 0.003), (C1 * 0.001, C1 * 0.003))])
def test_linear_limit_is_the_maxwell_result(law):
    # c1 = c2 (a table of one slope): the law is the Maxwell element (k_s, c1)
    res = evaluate(Vehicle(damper=law), SPEED)
    ref = evaluate(Vehicle(damper=Maxwell(K_S, C1)), SPEED)
    assert res.method == "equivalent-linear"
    for p in POINTS:
        assert res[p].rms == pytest.approx(ref[p].rms, rel=1e-12, abs=0)
        assert res[p].rms_unweighted == pytest.approx(ref[p].rms_unweighted, rel=1e-12, abs=0)


def test_text_and_html_show_each_dampers_c_eq():
    res = _busy_result()
    text, html = res.table(), res._repr_html_()
    for name, d in res.info["equivalent_linear"]["dampers"].items():
        assert name in text and f"{d['c_eq']:.5g}" in text and f"{d['sigma_v']:.4g}" in text
        assert name in html
    assert "c_eq" not in evaluate(Vehicle(), SPEED).table()  # linear: unchanged


def test_a_description_with_one_nonlinear_bogie():
    desc = Vehicle(damper=Maxwell(K_S, C1)).description
    front = {e.name: BUSY for e in desc.elements if e.name.startswith("ayd_front")}
    assert len(front) == 2
    with pytest.warns(EquivalentLinearWarning):
        res = evaluate(with_laws(desc, front), SPEED)
    assert res.method == "equivalent-linear"
    assert sorted(res.info["equivalent_linear"]["dampers"]) == sorted(front)


@pytest.mark.parametrize("kwargs, name", [({"method": "pade"}, "method='pade'"),
                                          ({"method": "frequency"}, "method='frequency'"),
                                          ({"pade": PadeSettings()}, "pade=")])
def test_other_methods_are_refused(kwargs, name):
    with pytest.raises(ValueError) as info:
        evaluate(Vehicle(damper=BUSY), SPEED, **kwargs)
    msg = _one_line(info)
    assert msg.startswith(name) and "bilinear" in msg and "exact" in msg


def test_comfort_model_and_prepare_refuse():
    with pytest.raises(ValueError) as info:
        ComfortModel(Vehicle(damper=BUSY))
    msg = _one_line(info)
    assert "bilinear k_s=1e+07" in msg and "ComfortModel" in msg and "evaluate" in msg
    desc = with_laws(Vehicle().description, {"ayd_rear_outer": BUSY})
    with pytest.raises(ValueError, match="element ayd_rear_outer") as info:
        ComfortModel(desc)
    _one_line(info)
    with pytest.raises(ValueError, match="bilinear.*not allowed in prepare") as info:
        prepare(Vehicle(damper=BUSY), "en12299", get_options())
    _one_line(info)
    with pytest.raises(ValueError, match="expected a Plant"):
        prepare(Vehicle(), "en12299", get_options())
    # the linearised vehicle is linear: accepted
    lin = linearise(Vehicle(damper=BUSY), SPEED)
    assert prepare(Plant.from_description(lin.description), "en12299", get_options())


@pytest.mark.parametrize("index, weighting, from_rms", [
    ("wz", "sperling", wz_from_rms),
    ("nmv", "en12299", lambda a: 6 * 1.6448536269514722 * a)])
def test_ride_index_runs_on_the_linearised_vehicle(index, weighting, from_rms):
    veh = Vehicle(damper=BUSY)
    with pytest.warns(EquivalentLinearWarning):
        res = ride_index(SPEED, index=index, vehicle=veh)
    lin = linearise(veh, SPEED)
    vw, _ = ComfortModel(lin.description, weighting=weighting).variances(SPEED / 3.6)
    tangent = ride_index(SPEED, index=index, vehicle=Vehicle(damper=Maxwell(K_S, C1)))
    assert res.method == "equivalent-linear"
    for p, v in zip(POINTS, vw):
        assert res.values[p] == pytest.approx(from_rms(math.sqrt(v)), rel=1e-9)
    assert max(abs(res.values[p] / tangent.values[p] - 1) for p in POINTS) > 0.01
    d = res.to_dict()["equivalent_linear"]["dampers"]
    for name, x in lin.dampers.items():
        assert d[name]["c_eq"] == pytest.approx(x.c_eq, rel=1e-9)
    assert "c_eq" in res.table()


def test_batched_grid_and_gradient_refuse_a_nonlinear_vehicle():
    veh = Vehicle(damper=BUSY)
    calls = {
        "nmv_many": lambda: nmv_many(SPEED, k=[1e7, 2e7], c=5e5, vehicle=veh),
        "batch_variances": lambda: batch_variances(
            np.array([SPEED / 3.6]), np.array([1e7]), np.array([5e5]), np.array([0.17]),
            vehicle=veh),
        "grid_variances": lambda: grid_variances(veh, [SPEED / 3.6], [1e7], [5e5], [0.17]),
        "nmv_gradient": lambda: nmv_gradient(SPEED, vehicle=veh),
    }
    for where, call in calls.items():
        with pytest.raises(ValueError) as info:
            call()
        msg = _one_line(info)
        assert f"not allowed in {where}" in msg and "bilinear" in msg and "evaluate" in msg


def test_sweep_and_optima_refuse_a_nonlinear_base_vehicle():
    # the nonlinear law itself is accepted (damper=, tests/studies/test_sweep_nonlinear.py,
    # test_optimum_nonlinear.py); a base vehicle carrying it is refused
    from ayd_ss.studies.design_optimum import optimal_design
    from ayd_ss.studies.optimum import optimal_damping
    from ayd_ss.studies.sweep import sweep

    veh = Vehicle(damper=BUSY)
    calls = {
        # the grid would replace the base vehicle's damper by Maxwell(1e7, 5e5)
        "sweep (as the base vehicle": lambda: sweep([SPEED], vehicle=veh, jobs=1,
                                                     progress=False),
        "optimal_damping": lambda: optimal_damping(1e7, speed_kmh=SPEED, params=veh),
        "optimal_design": lambda: optimal_design(speeds_kmh=SPEED, vehicle=veh),
    }
    for where, call in calls.items():
        with pytest.raises(ValueError) as info:
            call()
        msg = _one_line(info)
        assert f"not allowed in {where}" in msg and "bilinear" in msg, msg


def test_sweep_of_modes_only_takes_the_small_amplitude_damper():
    from ayd_ss.model.modal import modal_analysis
    from ayd_ss.studies.sweep import sweep

    ds = sweep([SPEED], damper=BUSY, nmv=False, modal=True, jobs=1, progress=False)
    ref = modal_analysis(Vehicle(damper=Maxwell(K_S, C1)))
    assert ds.frequency_hz.sel(mode="bounce").item() == pytest.approx(
        ref.modes["bounce"].frequency_hz, rel=1e-9)
