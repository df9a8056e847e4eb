"""The critical-speed search finds instability windows narrower than its grid step, names the
body that carries the hunting mode, and checks its speed range."""

from __future__ import annotations

import numpy as np
import pytest

from ayd_ss.lateral import LateralParameters, LateralVehicle, critical_speed
from ayd_ss.lateral.stability import eigen_sweep

CONICITY, K, C = 0.3, 1e9, 2.9251e6  # a carbody-yaw window of about 0.6 km/h near 100 km/h


@pytest.fixture(scope="module")
def window_vehicle():
    return LateralVehicle.from_paper(K, C, params=LateralParameters(conicity=CONICITY))


def _growth(veh, kmh):
    return float(np.max(np.linalg.eigvals(veh.matrices(kmh / 3.6)[0]).real))


@pytest.fixture(scope="module")
def brute_force_window(window_vehicle):
    """The window by brute force: max Re(lambda) on a 0.002 km/h grid over 98-103 km/h."""
    v = np.arange(98.0, 103.0, 0.002)
    g = np.array([_growth(window_vehicle, x) for x in v])
    unstable = v[g >= 0]
    assert unstable.size, "the test vehicle must have a window"
    return float(unstable[0]), float(unstable[-1])


def test_a_window_between_two_grid_points_is_found(window_vehicle, brute_force_window):
    lo, hi = brute_force_window
    assert hi - lo < 1.0  # narrower than the 2.5 km/h step ...
    assert _growth(window_vehicle, 100.0) < 0 and _growth(window_vehicle, 102.5) < 0  # ... between
    res = critical_speed(window_vehicle)
    assert res.critical_speed_kmh == pytest.approx(lo, abs=0.01)
    assert res.step_kmh == 2.5


@pytest.mark.parametrize("step", [1.0, 7.0])
def test_the_window_is_found_whatever_the_step(window_vehicle, brute_force_window, step):
    res = critical_speed(window_vehicle, step_kmh=step, max_speed_kmh=200.0)
    assert res.critical_speed_kmh == pytest.approx(brute_force_window[0], abs=0.01)


def test_carbody_yaw_hunting_is_named_carbody(window_vehicle):
    res = critical_speed(window_vehicle)
    shape = res.mode
    ac = LateralParameters().ac
    # the carbody's ends (at the bogie pivots, +-ac) move more than any wheelset
    carbody_end = shape["y_c"][0] + ac * shape["psi_c"][0]
    wheelsets = max(shape[f"y_w{i}"][0] for i in range(1, 5))
    assert carbody_end > 2 * wheelsets
    assert res.dominant_body == "carbody"
    assert 1.0 < res.hunting_frequency_hz < 2.0  # a carbody mode, not wheelset hunting


def test_bogie_hunting_is_still_named_a_bogie():
    res = critical_speed(anti_yaw=False)
    shape = res.mode
    bogie = max(shape[f"y_b{i}"][0] for i in (1, 2))
    assert bogie > shape["y_c"][0] and res.dominant_body.startswith(("bogie", "wheelset"))


def test_speed_ranges_are_checked():
    with pytest.raises(ValueError, match=r"^max_speed_kmh=2000.0 km/h is not allowed: expected a "
                                         r"speed in \(0, 1500\] km/h"):
        critical_speed(max_speed_kmh=2000.0)
    with pytest.raises(ValueError, match=r"^step_kmh=0.0 km/h is not allowed"):
        critical_speed(step_kmh=0.0)
    with pytest.raises(ValueError, match=r"^step_kmh=1000.0 km/h is not allowed: expected at most"):
        critical_speed(step_kmh=1000.0)
    with pytest.raises(ValueError, match=r"^min_speed_kmh=nan km/h is not allowed"):
        critical_speed(min_speed_kmh=float("nan"))
    # operating speeds: the one check of ayd_ss._units
    with pytest.raises(ValueError, match=r"^speeds_kmh\[1\]=700.0 is not allowed: expected a "
                                         r"speed in \(0, 600\] km/h"):
        eigen_sweep(speeds_kmh=[100.0, 700.0], anti_yaw=False)
