"""Vehicle files (TOML): round trip, packaged vehicles, one-line errors."""

import math

import numpy as np
import pytest

from ayd_ss import Carbody, Point, Vehicle, VehicleParameters, data_path, load_vehicle
from ayd_ss.dampers import GeneralizedMaxwell, KelvinVoigt, Maxwell, Zener, save_damper_file
from ayd_ss.io.vehicle_file import (
    packaged_vehicles,
    vehicle_from_toml,
    vehicle_to_toml,
)
from ayd_ss.lateral import LateralParameters


def _same_vehicle(a, b):
    assert a.params == b.params
    assert a.carbody == b.carbody
    assert a.points == b.points
    assert a.alpha_deg == b.alpha_deg
    if a.damper is None:
        assert b.damper is None
    else:
        assert type(a.damper) is type(b.damper)
        assert a.damper.parameters() == b.damper.parameters()
    for x, y in zip((a.matrices.A, a.matrices.B, a.matrices.C), (b.matrices.A, b.matrices.B,
                                                                 b.matrices.C)):
        assert np.array_equal(x, y)


VEHICLES = {
    "reference": Vehicle(),
    "odd_floats": Vehicle(VehicleParameters(mc=34_123.456789012345, EI=3.1e9 / 7, h=0.1 + 0.2,
                                            mm=35_000.1, km=8.9e7 / 3),
                          Maxwell(1e7 / 3, 5e5 / 7), alpha_deg=10.0 / 3),
    "two_modes_points": Vehicle(carbody=Carbody(2, damping_ratios=[0.015, 1 / 30]),
                                points=[Point("C", 0.0, "centre"), Point("seat_12", 4.7),
                                        Point("end", -13.2, "rear end")],
                                damper=Zener(1e5, 2e7, 4e5), alpha_deg=0.0),
    "gmaxwell": Vehicle(damper=GeneralizedMaxwell(1e5, (1e7, 3e6), (5e5, 2e4)), alpha_deg=90.0),
    "rigid_no_ayd": Vehicle(damper=None, carbody=Carbody(0)),
    "kelvin_voigt": Vehicle(damper=KelvinVoigt(0.0, 4e5), carbody=Carbody(4)),
}


@pytest.mark.parametrize("name", VEHICLES)
def test_round_trip_is_exact(name, tmp_path):
    veh = VEHICLES[name]
    path = tmp_path / "car.toml"
    veh.to_file(path)
    back = Vehicle.from_file(path)
    _same_vehicle(veh, back)
    assert load_vehicle(str(path)).params == veh.params
    assert vehicle_to_toml(back) == path.read_text()  # writing again gives the same text


def test_packaged_reference_file_is_the_paper_vehicle():
    ref = load_vehicle(data_path("vehicles/reference.toml"))
    _same_vehicle(ref, Vehicle())
    _same_vehicle(load_vehicle("reference"), Vehicle())
    # the packaged file is what to_file writes today (apart from the version line)
    strip = [ln for ln in data_path("vehicles/reference.toml").read_text().splitlines()
             if not ln.startswith("# Written by")]
    assert strip == [ln for ln in vehicle_to_toml(Vehicle(), LateralParameters()).splitlines()
                     if not ln.startswith("# Written by")]


def test_packaged_manchester_coach_maps_the_published_values():
    """Iwnicki (1998) vehicle 1: 32 t carbody, 1970 t m^2; bogie frame 2.615 t, 1.476 t m^2;
    primary 1.2 MN/m, 4 kN s/m per axlebox; secondary 0.43 MN/m, 20 kN s/m per side."""
    veh = load_vehicle("manchester")
    p = veh.params
    assert (p.mc, p.Jc, p.mb, p.Jb) == (32_000.0, 1.97e6, 2_615.0, 1_476.0)
    assert (2 * p.ac, 2 * p.ab) == (19.0, 2.56)
    assert p.k_primary == 2 * 1.2e6 and p.c_primary == 2 * 4e3  # per wheelset: 2 axleboxes
    assert p.k_secondary == 2 * 0.43e6 and p.c_secondary == 2 * 20e3  # per bogie: 2 sides
    assert veh.carbody.rigid and veh.damper is None
    assert "Tc" not in veh.description.coordinate_names
    # bounce: each bogie's secondary in series with its primary (2 wheelsets), both bogies
    from ayd_ss import modal_analysis

    k_series = 1.0 / (1.0 / p.k_secondary + 1.0 / p.k_primary_bogie)
    f_hand = math.sqrt(2 * k_series / p.mc) / (2 * math.pi)
    assert modal_analysis(veh)["bounce"].natural_frequency_hz == pytest.approx(f_hand, rel=0.01)
    assert packaged_vehicles() == ["manchester", "reference"]
    assert data_path("vehicles/manchester.toml").is_file()


def test_damper_file_is_relative_to_the_vehicle_file(tmp_path):
    save_damper_file(Zener(1e5, 1e7, 5e5), tmp_path / "fit.json")
    (tmp_path / "car.toml").write_text('[anti_yaw_damper]\nfile = "fit.json"\nalpha_deg = 15\n')
    veh = load_vehicle(tmp_path / "car.toml")
    assert isinstance(veh.damper, Zener) and veh.alpha_deg == 15.0
    assert veh.params == VehicleParameters()  # omitted sections keep Table 2 ...
    assert veh.carbody == Carbody()  # ... one bending mode, default points
    assert [p.name for p in veh.description.points] == ["C", "B1", "B2"]


def test_default_points_follow_ac():
    veh = vehicle_from_toml("[parameters]\nac = 8.0\n")
    assert [p.xi for p in veh.description.points] == [0.0, 8.0, -8.0]
    assert veh.damper is None  # no [anti_yaw_damper]: no dampers


BAD = [
    ("[parameters]\nmc = -1.0\n", r"car\.toml: parameters\.mc=-1 kg is not allowed"),
    ("[parameters]\nmass = 1.0\n", r"car\.toml: parameters\.mass=1\.0 is not allowed: unknown"),
    ('[parameters]\nmc = "heavy"\n', r"parameters\.mc='heavy' is not allowed: expected a number"),
    ("[parameters]\nab = 9.9\n", r"car\.toml: parameters\.ab=9\.9 m is not allowed"),
    ("[parameters]\nac = 12.5\n", r"car\.toml: \[parameters\] ac\+ab=13\.78 m is not allowed"),
    ("[carbody]\nbending_modes = 5\n", r"car\.toml: carbody\.bending_modes=5 is not allowed"),
    ("[carbody]\nbending_modes = 1.5\n", r"carbody\.bending_modes=1\.5 is not allowed"),
    ("[carbody]\nbending_modes = 2\ndamping_ratios = [0.01]\n",
     r"carbody\.damping_ratios=\[0\.01\] is not allowed: expected one ratio per bending mode"),
    ("[carbody]\ndamping_ratios = [1.5]\n", r"carbody\.damping_ratios\[0\]=1\.5 is not allowed"),
    ("[carbody]\nmodes = 2\n", r"carbody\.modes=2 is not allowed: expected bending_modes"),
    ('[[points]]\nname = "far"\nx_m = 14.0\n',
     r"car\.toml: points\[0\]\.x_m=14 m is not allowed: .*\[-13\.2, 13\.2\]"),
    ('[[points]]\nname = "1st"\nx_m = 0.0\n', r"points\[0\]\.name='1st' is not allowed"),
    ('[[points]]\nname = "a"\nx_m = 0.0\n[[points]]\nname = "a"\nx_m = 1.0\n',
     r"points\[1\]\.name='a' is not allowed: point names must be unique"),
    ('[[points]]\nname = "a"\n', r"points\[0\] has no x_m"),
    ('[[points]]\nname = "a"\nx_m = 0.0\ny_m = 1.0\n', r"points\[0\]\.y_m=1\.0 is not allowed"),
    ('[anti_yaw_damper]\nmodel = "maxwel"\nk = 1e7\nc = 5e5\n',
     r"anti_yaw_damper\.model='maxwel' is not allowed: expected one of"),
    ('[anti_yaw_damper]\nmodel = "maxwell"\nk = 1e7\n',
     r"\[anti_yaw_damper\] maxwell needs parameter\(s\) c"),
    ('[anti_yaw_damper]\nmodel = "maxwell"\nk = -1e7\nc = 5e5\n',
     r"anti_yaw_damper\.k=-1e\+07 N/m is not allowed"),
    ('[anti_yaw_damper]\nmodel = "maxwell"\nk = 1e7\nc = 5e5\nalpha_deg = 95\n',
     r"anti_yaw_damper\.alpha_deg=95 deg is not allowed: expected a value in \[0, 90\]"),
    ('[anti_yaw_damper]\nk = 1e7\n', r"\[anti_yaw_damper\] is not allowed without exactly one"),
    ('[anti_yaw_damper]\nfile = "nope.json"\n', r"damper file .*nope\.json' does not exist"),
    ("[vehicle]\nmc = 1.0\n", r"car\.toml: key 'vehicle' is not allowed"),
    ("parameters = 3\n", r"car\.toml: parameters=3 is not allowed: expected a table"),
    ("[parameters\nmc = 1\n", r"car\.toml: not a valid TOML file"),
]


@pytest.mark.parametrize("text, pattern", BAD)
def test_bad_files_give_one_line_errors(text, pattern, tmp_path):
    path = tmp_path / "car.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=pattern) as exc:
        load_vehicle(path)
    assert "\n" not in str(exc.value)
    assert str(exc.value).startswith(str(path))


def test_missing_file_and_unwritable_damper(tmp_path):
    with pytest.raises(ValueError, match=r"vehicle file '.*nope\.toml' does not exist"):
        load_vehicle(tmp_path / "nope.toml")
    with pytest.raises(ValueError, match=r"^name='vehicles/x\.toml' is not allowed"):
        data_path("vehicles/x.toml")
    import control as ct

    law = ct.ss([[-20.0]], [[20.0, 0.0]], [[-1e7]], [[1e7, 0.0]],
                inputs=["delta", "delta_dot"], outputs=["F"], states=["e"])
    with pytest.raises(ValueError, match="user StateSpace"):
        Vehicle(damper=law).to_file(tmp_path / "x.toml")
