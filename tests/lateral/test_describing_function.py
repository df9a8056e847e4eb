"""Hunting with nonlinear anti-yaw dampers: describing function against simulation."""

from __future__ import annotations

import json

import pytest

from ayd_ss.cli import main
from ayd_ss.dampers import BlowOffDamper, Maxwell
from ayd_ss.lateral import LateralVehicle, critical_speed
from ayd_ss.lateral.describing_function import hunting_amplitude_map, neutral_cycle
from ayd_ss.lateral.nonlinear_simulation import periodic_orbit_speed, perturbation_growth

LAW = BlowOffDamper(1e7, 5e5, 5e4, 0.01)


def test_linear_limit_is_the_linear_critical_speed():
    ref = critical_speed(LateralVehicle(damper=Maxwell(1e7, 5e5)), max_speed_kmh=1000,
                         step_kmh=5.0).critical_speed_kmh
    for law in (BlowOffDamper(1e7, 5e5, 5e4, 1e6), BlowOffDamper(1e7, 5e5, 5e5, 0.01)):
        m = hunting_amplitude_map(damper=law, amplitudes_mm=[1.0, 5.0])
        assert m.linear_critical_speed_kmh == pytest.approx(ref, rel=1e-12)
        for s in m.speeds_kmh:
            assert s == pytest.approx(ref, rel=1e-12)
        assert m.branch == "linear"


def test_blow_off_makes_a_subcritical_branch():
    m = hunting_amplitude_map(damper=LAW, amplitudes_mm=[0.5, 3.0, 6.0])
    assert m.branch == "subcritical"
    s = m.speeds_kmh
    assert s[0] == pytest.approx(m.linear_critical_speed_kmh) and s[2] < s[1] < s[0]
    assert m.nonlinear_critical_speed(6.0) == pytest.approx(s[2])
    # at large amplitude c_eq approaches c2: the speed approaches that of Maxwell (k_s, c2)
    low = critical_speed(LateralVehicle(damper=Maxwell(1e7, 5e4)), max_speed_kmh=1000)
    assert s[2] > low.critical_speed_kmh
    with pytest.raises(ValueError, match="amplitude_mm=9"):
        m.nonlinear_critical_speed(9.0)


def test_perturbation_grows_above_and_decays_below_the_predicted_speed():
    veh = LateralVehicle(damper=LAW)
    p = neutral_cycle(veh, dashpot_amplitude=5 * LAW.v0)
    up, _ = perturbation_growth(veh, 1.05 * p.speed_kmh, p.mode.real, p.frequency_hz)
    down, _ = perturbation_growth(veh, 0.95 * p.speed_kmh, p.mode.real, p.frequency_hz)
    assert up > 2.0 and down < 0.5


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [2.0, 5.0, 10.0])
def test_describing_function_within_3_percent_of_the_periodic_orbit(ratio):
    # 1000 Hz and a 1 km/h bracket: the orbit speed is the same as at 2000 Hz and 0.25 km/h
    # to within 0.5 km/h (0.15 %), against a 3 % tolerance
    o = periodic_orbit_speed(LateralVehicle(damper=LAW), ratio * LAW.v0, fs=1000.0,
                             tol_kmh=1.0)
    assert abs(o.relative_difference) < 0.03
    assert o.cycle in ("one bogie", "both bogies")


def test_cli_refuses_bad_laws_and_linear_dampers(capsys):
    for params in (["k_s=1e7", "c1=5e5", "c2=-5e4", "v0=0.01"],
                   ["k_s=1e7", "c1=5e5", "c2=5e4", "v0=0"]):
        assert main(["stability", "--damper", "bilinear", "--damper-param", *params,
                     "--amplitude-mm", "3"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "not allowed" in err
    assert main(["stability", "--amplitude-mm", "3"]) == 2
    assert "nonlinear damper" in capsys.readouterr().err


@pytest.mark.slow
def test_cli_amplitude_json_and_plot(tmp_path, capsys):
    png = tmp_path / "bif.png"
    assert main(["stability", "--damper", "bilinear", "--damper-param", "k_s=1e7", "c1=5e5",
                 "c2=5e4", "v0=0.01", "--amplitude-mm", "3", "--max-speed", "1000",
                 "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["branch"] == "subcritical" and png.stat().st_size > 1000
    assert out["nonlinear_critical_speed_kmh"] < out["linear_critical_speed_kmh"]
