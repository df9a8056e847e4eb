"""Vehicle and LateralVehicle follow one set of conventions: constructors, degrees, the
speed in km/h at the edge, results keyed by point name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import LateralParameters, LateralVehicle, Vehicle, Zener, nmv
from ayd_ss.dampers import Maxwell
from ayd_ss.lateral import lateral_comfort, lateral_system
from ayd_ss.lateral.comfort import lateral_variances

CLASSES = (Vehicle, LateralVehicle)


@pytest.mark.parametrize("cls", CLASSES)
def test_from_paper_takes_the_same_call_shapes(cls):
    positional = cls.from_paper(2e7, 4e5, 12.0)
    keywords = cls.from_paper(k=2e7, c=4e5, alpha_deg=12.0)
    for veh in (positional, keywords):
        assert veh.damper.parameters() == Maxwell(2e7, 4e5).parameters()
        assert veh.alpha_deg == 12.0 and veh.alpha == math.radians(12.0)
    assert cls.from_paper().damper.parameters() == Maxwell(1e7, 5e5).parameters()
    assert cls.from_paper(anti_yaw=False).damper is None
    law = Zener(k0=1e5, k=1e7, c=5e5)
    assert cls.from_paper(damper=law, alpha_deg=8.0).damper is law
    with pytest.raises(ValueError, match=r"^damper=.* is not allowed together with k/c"):
        cls.from_paper(1e7, damper=law)
    with pytest.raises(ValueError, match=r"^k=-1 N/m is not allowed"):
        cls.from_paper(-1.0)
    with pytest.raises(ValueError, match=r"^alpha_deg=95 deg is not allowed"):
        cls.from_paper(alpha_deg=95.0)
    with pytest.warns(DeprecationWarning, match=rf"^{cls.__name__}\(alpha=\.\.\.\) in radians"):
        assert cls(alpha=math.radians(20.0)).alpha_deg == pytest.approx(20.0, rel=1e-15)


@pytest.mark.parametrize("name", ["reference", "manchester"])
def test_from_file_reads_the_same_damper_and_angle(name):
    from ayd_ss.io.vehicle_file import load_lateral

    veh, lat = Vehicle.from_file(name), LateralVehicle.from_file(name)
    assert lat.params == load_lateral(name)
    assert lat.alpha_deg == veh.alpha_deg
    assert (lat.damper is None) == (veh.damper is None)
    if veh.damper is not None:
        assert lat.damper.parameters() == veh.damper.parameters()
    # the shared masses and geometry come from the file's [parameters]
    assert (lat.params.mc, lat.params.ac) == (veh.params.mc, veh.params.ac)


def test_from_kc_is_deprecated_and_builds_the_same_vehicle():
    new = LateralVehicle.from_paper(2e7, 4e5, 7.0, anti_yaw=True, params=LateralParameters())
    with pytest.warns(DeprecationWarning, match=r"LateralVehicle\.from_kc is deprecated.*"
                                                r"from_paper") as w:
        old = LateralVehicle.from_kc(k=2e7, c=4e5, alpha_deg=7.0)
    assert w[0].filename == __file__
    for a, b in zip(old.matrices(50.0), new.matrices(50.0)):
        assert np.array_equal(a, b)


def test_the_speed_is_speed_kmh_in_km_h():
    # a free wheelset (no primary suspension, small inertia) has Klingel's kinematic
    # frequency V / (2 pi sqrt(r0 l0 / conicity)) with V in m/s: 7.2 km/h is 2 m/s
    p = LateralParameters()
    p = p.with_(mw=p.mw * 1e-2, Iwz=p.Iwz * 1e-2, kpx=0.0, kpy=0.0)
    lam = LateralVehicle(p, None, alpha_deg=0.0).eigenvalues(speed_kmh=7.2)
    f = lam[(lam.imag > 1e-9) & (np.abs(lam) < 2 * math.pi * 1.0)].imag / (2 * math.pi)
    expected = 2.0 / (2 * math.pi * math.sqrt(p.r0 * p.l0 / p.conicity))
    assert f.size == 4
    np.testing.assert_allclose(f, expected, rtol=1e-3)


@pytest.mark.parametrize("method", ["system", "eigenvalues", "track_system"])
def test_the_former_speed_in_m_s_warns_and_gives_the_same_model(method):
    veh = LateralVehicle.from_paper(2e7, 4e5, 10.0)
    new = getattr(veh, method)(speed_kmh=180.0)  # 180 / 3.6 == 50.0 exactly
    with pytest.warns(DeprecationWarning, match=rf"^LateralVehicle\.{method}\(speed=\.\.\.\) "
                                                r"is deprecated.*speed_kmh=.*km/h instead "
                                                r"of m/s") as w:
        old = getattr(veh, method)(50.0)
    assert w[0].filename == __file__
    if method == "eigenvalues":
        assert np.array_equal(old, new)
    else:
        for m in ("A", "B", "C", "D"):
            assert np.array_equal(getattr(old, m), getattr(new, m))
        assert old.output_labels == new.output_labels


@pytest.mark.parametrize("call", [
    lambda: LateralVehicle().system(speed_kmh=700.0),
    lambda: LateralVehicle().eigenvalues(speed_kmh=0.0),
    lambda: LateralVehicle().track_system(speed_kmh=-5.0),
    lambda: lateral_system(700.0),
    lambda: nmv(700.0),
])
def test_both_models_refuse_a_speed_with_the_one_message(call):
    with pytest.raises(ValueError, match=r"^speed_kmh=[-.0-9]+ is not allowed: expected a "
                                         r"speed in \(0, 600\] km/h$"):
        call()


def test_a_speed_is_required_and_given_once():
    with pytest.raises(TypeError, match=r"LateralVehicle\.system\(\) missing the running "
                                        r"speed: expected speed_kmh"):
        LateralVehicle().system()
    with pytest.raises(ValueError, match=r"^speed=50\.0 is not allowed together with "
                                         r"speed_kmh"):
        LateralVehicle().system(50.0, speed_kmh=180.0)


def test_results_are_keyed_by_the_same_point_names_with_the_same_aliases():
    vertical = nmv(160.0)
    lateral = lateral_variances(LateralVehicle(), 160.0 / 3.6)
    assert list(lateral) == list(vertical.points) == ["C", "B1", "B2"]
    sys = LateralVehicle().system(speed_kmh=160.0)
    assert [s.split("_", 1)[1] for s in sys.output_labels[:3]] == list(vertical.points)
    for alias, name in (("center", "C"), ("front", "B1"), ("rear", "B2")):
        assert lateral[alias] == lateral[name]
        assert vertical.rms[alias] == vertical.rms[name]
    by_alias = lateral_comfort(160.0, point="front")
    assert by_alias == lateral_comfort(160.0, point="B1")
    assert by_alias.point == "B1"  # the canonical name
    with pytest.raises(ValueError, match=r"^point='roof' is not allowed"):
        lateral_comfort(160.0, point="roof")
