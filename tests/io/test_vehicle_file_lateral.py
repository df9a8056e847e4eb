"""The lateral model of a vehicle file: one vehicle, one set of masses and one geometry.

The shared quantities (mc, mb, ac, ab) come from [parameters]; a [lateral] value that
contradicts them is refused. The expected critical speeds are those of LateralParameters
built directly with the same values (the lateral model's own API, no file involved).
"""

import json
import subprocess
import sys
from dataclasses import asdict

import pytest

from ayd_ss import Vehicle, VehicleParameters
from ayd_ss.cli import main
from ayd_ss.io.vehicle_file import load_lateral, load_vehicle, save_vehicle, vehicle_from_toml
from ayd_ss.lateral import LateralParameters, critical_speed
from ayd_ss.lateral.parameters import SHARED_FIELDS


def _stability(capsys, path, *extra):
    assert main(["stability", "--vehicle", str(path), "--json", *extra]) == 0
    return json.loads(capsys.readouterr().out)["critical_speed_kmh"]


def test_parameters_set_the_lateral_masses_and_geometry(tmp_path, capsys):
    f = tmp_path / "coach.toml"
    f.write_text("[parameters]\nac = 7.0\nmc = 45000.0\n\n[lateral]\nconicity = 0.15\n")
    lat = load_lateral(f)
    assert (lat.ac, lat.mc) == (7.0, 45000.0)
    # the same values given to the lateral model directly (the file has no anti-yaw damper)
    direct = critical_speed(anti_yaw=False, params=LateralParameters(ac=7.0, mc=45000.0))
    shipped = critical_speed(anti_yaw=False)
    got = _stability(capsys, f)
    assert got == pytest.approx(direct.critical_speed_kmh, rel=1e-12)
    # and they matter: the shipped coach's value differs by far more than the root
    # tolerance of the search (1e-4 m/s = 3.6e-4 km/h)
    assert abs(got - shipped.critical_speed_kmh) > 0.1


def test_consistent_repetition_in_lateral_is_accepted(tmp_path, capsys):
    both = tmp_path / "both.toml"
    both.write_text("[parameters]\nac = 7.0\nmc = 45000.0\n\n[lateral]\nac = 7.0\nmc = 45000\n")
    only = tmp_path / "only.toml"
    only.write_text("[parameters]\nac = 7.0\nmc = 45000.0\n\n[lateral]\n")
    assert load_lateral(both) == load_lateral(only)
    assert _stability(capsys, both) == _stability(capsys, only)


@pytest.mark.parametrize("key, value, vertical", [
    ("mc", 45000.0, 34000.0), ("mb", 2615.0, 3200.0), ("ac", 7.0, 9.5), ("ab", 1.0, 1.28),
])
def test_contradicting_lateral_value_is_refused(tmp_path, capsys, key, value, vertical):
    f = tmp_path / "coach.toml"
    f.write_text(f"[lateral]\n{key} = {value!r}\n")  # [parameters] omitted: Table 2
    with pytest.raises(ValueError) as err:
        load_vehicle(f)
    msg = str(err.value)
    assert "\n" not in msg
    assert f"lateral.{key}={value!r} is not allowed" in msg and f"{key}={vertical!r}" in msg
    assert main(["stability", "--vehicle", str(f)]) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and f"lateral.{key}" in out.err


def test_from_mapping_with_the_vertical_parameters():
    vp = VehicleParameters(mc=45000.0, mb=2615.0, ac=7.0, ab=1.0)
    lat = LateralParameters().with_(conicity=0.2)
    from ayd_ss.lateral import lateral_parameters_from_mapping

    got = lateral_parameters_from_mapping({"conicity": 0.2}, vertical=vp)
    assert got == lat.with_(mc=45000.0, mb=2615.0, ac=7.0, ab=1.0)
    assert {k: getattr(got, k) for k in SHARED_FIELDS} == {k: getattr(vp, k)
                                                          for k in SHARED_FIELDS}
    # without the vertical parameters the table alone decides (the API's own mapping)
    assert lateral_parameters_from_mapping({"mc": 45000.0}).mc == 45000.0


def test_save_vehicle_writes_the_lateral_table(tmp_path):
    veh = Vehicle(VehicleParameters(mc=40000.0, ac=8.0))
    lat = LateralParameters(mc=40000.0, ac=8.0, conicity=0.25, gravitational_stiffness=True)
    f = tmp_path / "car.toml"
    save_vehicle(veh, f, lateral=lat)
    assert load_lateral(f) == lat
    assert load_vehicle(f).params == veh.params
    with pytest.raises(ValueError, match=r"^lateral\.mc=34000\.0 is not allowed"):
        save_vehicle(veh, f, lateral=LateralParameters(ac=8.0))


def test_template_has_a_lateral_table_that_stability_and_design_use(tmp_path, capsys):
    assert main(["vehicle", "template"]) == 0
    f = tmp_path / "car.toml"
    f.write_text(capsys.readouterr().out)
    # the template is the paper's vehicle with the shipped coach's lateral model
    assert load_lateral(f) == LateralParameters()
    for extra in ([], ["--no-ayd"]):
        assert main(["stability", "--json", *extra]) == 0
        shipped = json.loads(capsys.readouterr().out)
        assert main(["stability", "--vehicle", str(f), "--json", *extra]) == 0
        assert json.loads(capsys.readouterr().out) == shipped
    design = ["design", "--speed", "200", "--min-critical-speed", "250", "--n", "3", "--json"]
    assert main(design) == 0
    shipped = json.loads(capsys.readouterr().out)
    assert main([*design, "--vehicle", str(f)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out.pop("vehicle") == str(f)
    shipped.pop("vehicle", None)
    assert out == shipped


def test_vehicle_show_prints_the_lateral_model(tmp_path, capsys):
    f = tmp_path / "coach.toml"
    f.write_text("[parameters]\nac = 7.0\n\n[lateral]\nconicity = 0.25\n")
    assert main(["vehicle", "show", str(f)]) == 0
    text = capsys.readouterr().out
    lines = {ln.split()[0]: ln.split()[1] for ln in text.split("lateral model")[1].splitlines()
             if ln.startswith("  ")}
    assert lines["conicity"] == "0.25" and lines["ac"] == "7" and lines["mw"] == "1813"
    assert main(["vehicle", "show", str(f), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["lateral"] == asdict(load_lateral(f))
    plain = tmp_path / "plain.toml"
    plain.write_text("[parameters]\nmc = 30000.0\n")
    assert main(["vehicle", "show", str(plain), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["lateral"] is None
    assert main(["vehicle", "show", str(plain)]) == 0
    assert "lateral model: none" in capsys.readouterr().out


def test_packaged_manchester_coach_has_its_own_lateral_masses():
    """Iwnicki (1998) vehicle 1: carbody 32 t, bogie frame 2.615 t (yaw 3067 kg m^2),
    wheelset 1.813 t (yaw 1120 kg m^2), 19 m pivot spacing, 2.56 m wheelbase."""
    lat = load_lateral("manchester")
    assert (lat.mc, lat.mb, lat.Ibz, lat.mw, lat.Iwz) == (32000.0, 2615.0, 3067.0, 1813.0,
                                                          1120.0)
    assert (2 * lat.ac, 2 * lat.ab) == (19.0, 2.56)
    assert lat.Icz == load_vehicle("manchester").params.Jc


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "  \n# a\n\n"])
def test_empty_vehicle_file_is_refused(tmp_path, capsys, text):
    with pytest.raises(ValueError, match="empty vehicle file is not allowed") as err:
        vehicle_from_toml(text, source="car.toml")
    assert "\n" not in str(err.value) and str(err.value).startswith("car.toml: ")
    f = tmp_path / "car.toml"
    f.write_text(text)
    assert main(["nmv", "--vehicle", str(f), "--speed", "200"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and "empty vehicle file" in out.err
    # an empty [parameters] table is a deliberate choice: the paper's vehicle
    assert vehicle_from_toml("[parameters]\n").params == Vehicle().params


def test_empty_vehicle_file_through_the_cli_has_no_traceback(tmp_path):
    f = tmp_path / "car.toml"
    f.write_text("")
    run = subprocess.run([sys.executable, "-m", "ayd_ss", "vehicle", "show", str(f)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert run.stderr.count("\n") == 1 and "empty vehicle file" in run.stderr
