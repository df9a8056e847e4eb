"""The exact method's own error estimate: an upper bound of its real error, and a refusal.

The real error is measured against frequency integration on a grid that resolves every
pole (the quadrature of the frequency method, an independent route: no eigenvectors, no
Lyapunov equation), from benchmarks/error_estimate_check.py.
"""

import importlib.util
import math
import pathlib
import warnings

import numpy as np
import pytest

from ayd_ss import ComfortModel, Maxwell, NumericalAccuracyError, Vehicle, evaluate
from ayd_ss.comfort.closed_form import error_estimate
from ayd_ss.model.parameters import VehicleParameters
from ayd_ss.options import Policy, set_options

_SPEC = importlib.util.spec_from_file_location(
    "error_estimate_check",
    pathlib.Path(__file__).parents[2] / "benchmarks" / "error_estimate_check.py")
check = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(check)

V = 300 / 3.6
# vehicles at the edges of the parameter ranges whose exact-method error is measurable
# (well above the reference's own), each with a different mechanism
CLOSED_FORM_CASES = {
    "stiff light bending mode": ({"km": 1e13, "mm": 1e2}, check.DEFAULT),
    "stiffer, lighter bending mode": ({"km": 1e15, "mm": 1e2}, check.DEFAULT),
    "stiffest carbody": ({"EI": 1e17}, check.DEFAULT),
    "fast Maxwell relaxation": ({}, Maxwell(k=1e8, c=0.11)),
    "light bogie, fast Maxwell": ({"Jb": 10.0}, Maxwell(k=1e10, c=1e2)),
}
GRAMIAN_CASES = {
    "stiff light bending mode": {"km": 1e13, "mm": 1e2},
    "stiffest carbody": {"EI": 1e17},
    "stiff primary, light bogie": {"k_primary_bogie": 1e9, "mb": 1e2},
}


def _model(params, damper=check.DEFAULT, **options):
    with set_options(**options), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ComfortModel(Vehicle(params=VehicleParameters(**params), damper=damper))


def _actual(model, ref):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = np.concatenate(model.variances(V))
    return float(np.max(np.abs(got / ref - 1)))


@pytest.mark.parametrize("name", CLOSED_FORM_CASES)
def test_closed_form_estimate_bounds_the_real_error(name):
    params, damper = CLOSED_FORM_CASES[name]
    model = _model(params, damper, accuracy_limit=math.inf)
    assert model.prepared.closed_form
    ref, change = check.reference_variances(model, V)
    actual = _actual(model, ref)
    assert actual > 10 * change  # measurable: the reference is far more accurate
    assert model.prepared.modal.error[0] >= actual


@pytest.mark.parametrize("name", GRAMIAN_CASES)
def test_gramian_estimate_bounds_the_real_error(name):
    model = _model(GRAMIAN_CASES[name], cond_limit=0.0, accuracy_limit=math.inf)
    assert not model.prepared.closed_form
    ref, change = check.reference_variances(model, V)
    actual = _actual(model, ref)
    assert actual > 10 * change
    lam, vec = np.linalg.eig(model.plant.A)
    assert error_estimate(lam, np.linalg.cond(vec, 1), gramian=True) >= actual


def test_former_estimate_understated_the_error():
    # the former claim, 1e-14 max|lambda|, against the real error of the closed form
    model = _model({"km": 1e15, "mm": 1e2}, accuracy_limit=math.inf)
    ref, _ = check.reference_variances(model, V)
    former = 1e-14 * float(np.abs(np.linalg.eigvals(model.plant.A)).max())
    assert _actual(model, ref) > 100 * former


def test_result_above_the_tolerance_is_refused():
    params = {"km": 1e15, "mm": 1e2, "k_secondary_bogie": 1e4}
    veh = Vehicle(params=VehicleParameters(**params))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(NumericalAccuracyError, match=r"error estimate .* exceeds the "
                           r"tolerance accuracy_limit=0\.001.*method='frequency'") as info:
            evaluate(veh, 300.0)
    assert "\n" not in str(info.value)
    assert isinstance(info.value, ValueError)  # the CLI's exit 2
    # the estimate still bounds the number it would have given (conservatively here)
    model = _model(params, accuracy_limit=math.inf)
    ref, change = check.reference_variances(model, V)
    assert 10 * change < _actual(model, ref) <= model.prepared.modal.error[0]
    # and the suggested method answers
    assert evaluate(veh, 300.0, method="frequency").center > 0


def test_tolerance_is_the_policy_s():
    params = {"km": 1e15, "mm": 1e2}  # estimate 6.5e-4: within 1e-3, beyond 1e-4
    veh = Vehicle(params=VehicleParameters(**params))
    with set_options(accuracy_limit=1e-4), pytest.raises(NumericalAccuracyError):
        evaluate(veh, 300.0)
    with pytest.warns(Warning, match="is within the tolerance accuracy_limit=0.001"):
        evaluate(veh, 300.0)


def test_ordinary_vehicle_is_unchanged_and_quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = ComfortModel(Vehicle())
        exact = np.concatenate(model.variances(V))
    assert model.prepared.modal.error[0] < 1e-11
    ref, _ = check.reference_variances(model, V)
    assert np.max(np.abs(exact / ref - 1)) < 1e-11


@pytest.mark.parametrize("value", [0.0, -1e-3, math.nan, "1e-3", True])
def test_accuracy_limit_is_validated(value):
    with pytest.raises(ValueError, match="accuracy_limit=.* is not allowed"):
        Policy(accuracy_limit=value)


def test_infinite_limit_turns_the_refusal_off():
    assert Policy(accuracy_limit=math.inf).accuracy_limit == math.inf


def test_batched_paths_apply_the_same_estimate_and_tolerance():
    """nmv_many and the grid judge each configuration by the exact method's own estimate,
    with the tolerance in force: a result within a factor 10 of it is returned with one
    warning (within its estimate of frequency integration), one above it is refused
    naming the configuration (nmv_many) or recorded as an error (grid), as nmv refuses
    it."""
    import numpy as np

    from ayd_ss import NumericalAccuracyWarning, nmv, nmv_many
    from ayd_ss.comfort.grid import grid_variances

    k, c, a, v = 1e8, 0.5, 10.0, 250.0  # a fast Maxwell relaxation (k/c = 2e8 1/s)
    est = ComfortModel(Vehicle.from_paper(k, c, a)).prepared.modal.error[0]
    assert 1e-9 < est < 1e-4
    with set_options(accuracy_limit=2 * est):
        with pytest.warns(NumericalAccuracyWarning, match="1 of 2 configuration"):
            many = nmv_many(v, k=[k, 1e7], c=[c, 5e5], alpha_deg=a)
        with pytest.warns(NumericalAccuracyWarning):
            one = nmv(v, k=k, c=c, alpha_deg=a)
    # both within their estimate of frequency integration (an independent route)
    ref = nmv(v, k=k, c=c, alpha_deg=a, method="frequency").points["C"].nmv
    assert many[0, 0] == pytest.approx(ref, rel=est)
    assert one.points["C"].nmv == pytest.approx(ref, rel=est)
    with set_options(accuracy_limit=est / 2):
        with pytest.raises(NumericalAccuracyError, match=r"k=1e\+08, c=0.5"):
            nmv_many(v, k=[1e7, k], c=[5e5, c], alpha_deg=a)
        with pytest.raises(NumericalAccuracyError):
            nmv(v, k=k, c=c, alpha_deg=a)
        g = grid_variances(None, [v / 3.6], [1e7, k], [5e5, c], np.radians([a, a]))
    assert g.status[0, 0] == "ok" and g.status[1, 0].startswith("error: ")
    assert "error estimate" in g.status[1, 0] and np.isnan(g.weighted[0, 1, 0]).all()
