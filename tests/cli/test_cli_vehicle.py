"""``--vehicle FILE``, ``ayd-ss vehicle template/show/list`` and ``ayd-ss simulate``."""

import json
import math

import pytest

from ayd_ss import Carbody, Vehicle, evaluate, load_vehicle, modal_analysis
from ayd_ss.cli import main
from ayd_ss.dampers import Maxwell

from .conftest import fails as _fails


def _out(capsys, argv):
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert err == ""
    return out


def _template(capsys, tmp_path, edits=(), name=None):
    text = _out(capsys, ["vehicle", "template"] + (["--name", name] if name else []))
    for old, new in edits:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "car.toml"
    path.write_text(text)
    return path


def test_template_edit_nmv(capsys, tmp_path):
    """The workflow: ayd-ss vehicle template > car.toml, edit, ayd-ss nmv --vehicle car.toml."""
    path = _template(capsys, tmp_path, [("mc = 34000.0 ", "mc = 36000.0 "),
                                        ("bending_modes = 1 ", "bending_modes = 2 ")])
    got = json.loads(_out(capsys, ["nmv", "--vehicle", str(path), "--speed", "200", "--json"]))
    veh = load_vehicle(path)
    assert veh.params.mc == 36000.0 and veh.carbody.bending_modes == 2
    expected = evaluate(veh, 200.0).to_dict()
    for point in ("center", "front", "rear"):
        assert got[point] == pytest.approx(expected[point], rel=1e-12)
    # and the edit matters: the unedited vehicle gives another number
    assert got["center"] != pytest.approx(evaluate(Vehicle(), 200.0).center, rel=1e-3)


def test_template_is_the_reference_vehicle(capsys, tmp_path):
    path = _template(capsys, tmp_path)
    ref = json.loads(_out(capsys, ["eig", "--json"]))
    assert json.loads(_out(capsys, ["eig", "--json", "--vehicle", str(path)])) == ref
    man = _template(capsys, tmp_path, name="manchester")
    assert load_vehicle(man).carbody.rigid
    assert _out(capsys, ["vehicle", "list"]).split() == ["manchester", "reference"]


def test_eig_json_names_every_bending_mode(capsys, tmp_path):
    path = _template(capsys, tmp_path, [("bending_modes = 1 ", "bending_modes = 3 ")])
    out = json.loads(_out(capsys, ["eig", "--json", "--no-ayd", "--vehicle", str(path)]))
    assert list(out["modes"]) == ["bounce", "pitch", "bending", "bending_2", "bending_3"]
    lib = modal_analysis(Vehicle(damper=None, carbody=Carbody(3)))
    assert out["modes"]["bending_2"]["frequency_hz"] == lib["bending_2"].frequency_hz
    rigid = json.loads(_out(capsys, ["eig", "--json", "--vehicle", "manchester"]))
    assert list(rigid["modes"]) == ["bounce", "pitch"]
    assert len(rigid["eigenvalues"]) == 12  # 6 DOF, no dampers


def test_damper_options_override_the_file(capsys, tmp_path):
    path = _template(capsys, tmp_path, [("k = 10000000.0", "k = 30000000.0"),
                                        ("c = 500000.0", "c = 200000.0"),
                                        ("alpha_deg = 10.0", "alpha_deg = 25.0")])
    eig = ["eig", "--json", "--vehicle", str(path)]

    def lam(argv):
        return json.loads(_out(capsys, argv))["eigenvalues"]

    def lib(veh):
        return json.loads(json.dumps(modal_analysis(veh).to_dict()))["eigenvalues"]

    assert lam(eig) == lib(Vehicle(damper=Maxwell(3e7, 2e5), alpha_deg=25.0))
    # --c alone keeps the file's k; --alpha alone keeps its damper
    assert lam(eig + ["--c", "4e5"]) == lib(Vehicle(damper=Maxwell(3e7, 4e5), alpha_deg=25.0))
    assert lam(eig + ["--alpha", "5"]) == lib(Vehicle(damper=Maxwell(3e7, 2e5), alpha_deg=5.0))
    zener = eig + ["--damper", "zener", "--damper-param", "k0=1e5", "k=1e7", "c=5e5"]
    assert len(lam(zener)) == 18
    assert len(lam(eig + ["--no-ayd"])) == 14
    # a file without dampers gets them from the options
    assert len(lam(["eig", "--json", "--vehicle", "manchester", "--k", "2e7"])) == 16


@pytest.mark.parametrize("extra, pattern", [
    (["--k", "2e7"], "--no-ayd is not allowed with --k"),
    (["--c", "2e5"], "--no-ayd is not allowed with --c"),
    (["--alpha", "12"], "--no-ayd is not allowed with --alpha"),
    (["--damper", "zener"], "--no-ayd is not allowed with --damper"),
])
@pytest.mark.parametrize("command", [["eig"], ["nmv", "--speed", "200"]])
def test_no_ayd_with_damper_options_is_refused(capsys, command, extra, pattern):
    _fails(capsys, command + ["--no-ayd", *extra], pattern)


def test_bad_vehicle_files_exit_2_naming_the_file(capsys, tmp_path):
    path = _template(capsys, tmp_path, [("mc = 34000.0 ", "mc = -5.0 ")])
    line = _fails(capsys, ["nmv", "--speed", "200", "--vehicle", str(path)],
                  "parameters.mc=-5 kg is not allowed")
    assert str(path) in line
    _fails(capsys, ["eig", "--vehicle", str(tmp_path / "none.toml")], "does not exist")
    _fails(capsys, ["vehicle", "show", str(tmp_path / "none.toml")], "does not exist")
    _fails(capsys, ["vehicle", "template", "--name", "tgv"], "--name='tgv' is not allowed")
    _fails(capsys, ["eig", "--vehicle", "manchester", "--alpha", "5"],
           "--alpha is not allowed: the vehicle manchester has no anti-yaw dampers")


def test_vehicle_show(capsys, tmp_path):
    path = _template(capsys, tmp_path, [("bending_modes = 1 ", "bending_modes = 2 ")])
    text = _out(capsys, ["vehicle", "show", str(path)])
    assert "2 free-free bending modes" in text and "antisymmetric" in text
    assert "B1" in text and "+9.500" in text and "maxwell" in text
    info = json.loads(_out(capsys, ["vehicle", "show", str(path), "--json"]))
    m1, m2 = info["carbody"]["modes"]
    assert m1["coordinate"] == "Tc" and m2["coordinate"] == "Tc2"
    assert m2["frequency_hz"] / m1["frequency_hz"] == pytest.approx((7.8532 / 4.7300) ** 2,
                                                                    rel=1e-4)
    zeta1 = 53_117.0 / (2 * math.sqrt(m1["modal_stiffness"] * m1["modal_mass"]))
    assert m1["damping_ratio"] == pytest.approx(zeta1) and m2["damping_ratio"] == pytest.approx(
        zeta1)  # higher modes default to mode 1's ratio
    assert [p["name"] for p in info["points"]] == ["C", "B1", "B2"]
    assert info["anti_yaw_damper"]["params"] == {"k": 1e7, "c": 5e5}
    rigid = _out(capsys, ["vehicle", "show", "manchester"])
    assert "rigid" in rigid and "anti-yaw dampers: none" in rigid


def test_simulate(capsys):
    out = json.loads(_out(capsys, ["simulate", "--speed", "200", "--fs", "100", "--seed", "3",
                                   "--json"]))
    assert out["seed"] == 3 and out["duration_s"] == pytest.approx(300.0)
    gauss = evaluate(Vehicle(), 200.0).center
    # a 300-s record estimates the RMS to a few per cent (the hold costs < 1 % at 100 Hz
    # below 5 Hz, where the weighted response lies)
    assert out["center"]["nmv_gaussian"] == pytest.approx(gauss, rel=0.15)
    _fails(capsys, ["simulate", "--speed", "-1"], "--speed=-1 is not allowed")
    _fails(capsys, ["simulate", "--speed", "200", "--duration", "10"], "--duration=10")
    _fails(capsys, ["simulate", "--speed", "200", "--no-ayd", "--k", "1"], "--no-ayd")
