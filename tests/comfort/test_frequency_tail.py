"""Frequency integration on vehicles with fast, lightly damped modes (poles far above
the band of the track excitation): the whole band is integrated and refined, so the
result agrees with the exact closed form (an independent route: residues of the modal
decomposition, no grid) or the method refuses."""

import math
import warnings

import numpy as np
import pytest

from ayd_ss import ComfortModel, Vehicle
from ayd_ss._validation import ConvergenceError
from ayd_ss.model.parameters import VehicleParameters
from ayd_ss.options import set_options

from .test_error_estimate import check

# (parameters, km/h, tolerance): the exact method's own error estimate is below 1e-10 on
# these vehicles, so a larger difference is the frequency method's
CASES = {
    "light bending mode": ({"mm": 1e2}, 100.0, 1e-8),
}


def _variances(params, kmh, **kw):
    with set_options(accuracy_limit=math.inf), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = ComfortModel(Vehicle(params=VehicleParameters(**params)))
        return model, np.concatenate(model.variances(kmh / 3.6, **kw))


@pytest.mark.parametrize("name", CASES)
def test_frequency_agrees_with_exact_on_fast_light_modes(name):
    params, kmh, tol = CASES[name]
    model, exact = _variances(params, kmh)
    assert model.prepared.modal.error[0] < tol / 10
    try:
        _, freq = _variances(params, kmh, method="frequency")
    except ConvergenceError as err:  # refusing is allowed, in one line
        assert "\n" not in str(err)
        return
    assert np.max(np.abs(freq / exact - 1)) < tol


def test_frequency_agrees_with_resolved_grid_where_exact_is_refused():
    # a bending mode near 3e6 rad/s, no anti-yaw dampers: the exact method's estimate
    # (4e-3) exceeds its tolerance; the reference is the quadrature on a grid resolving
    # every pole up to 1e3 max|lambda| (benchmarks/error_estimate_check.py), 6e-9 accurate
    v = 300 / 3.6
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = ComfortModel(Vehicle(params=VehicleParameters(
            km=1e15, mm=100, k_secondary_bogie=1e4), damper=None))
    ref, change = check.reference_variances(model, v)
    assert change < 1e-8
    freq = np.concatenate(model.variances(v, method="frequency"))
    assert np.max(np.abs(freq / ref - 1)) < 5e-8
