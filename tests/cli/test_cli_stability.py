import json

import pytest

from ayd_ss.cli import main
from ayd_ss.lateral import LateralParameters, critical_speed


def test_stability_json_no_ayd_matches_the_api(capsys):
    assert main(["stability", "--no-ayd", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = critical_speed(anti_yaw=False)
    assert out["critical_speed_kmh"] == pytest.approx(ref.critical_speed_kmh, rel=1e-9)
    assert out["hunting_frequency_hz"] > 0
    assert out["mode"]["dominant_body"].startswith(("bogie", "wheelset", "carbody"))
    assert set(out["mode"]["shape"]) >= {"y_w1", "psi_w1", "y_b1", "y_c", "psi_c"}


def test_stability_says_when_stable_up_to_the_maximum(capsys):
    assert main(["stability", "--k", "1e7", "--c", "5e5", "--max-speed", "400", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["critical_speed_kmh"] is None and out["hunting_frequency_hz"] is None
    assert "no instability below 400 km/h" in out["message"]
    assert main(["stability", "--max-speed", "400"]) == 0
    assert "no instability below 400 km/h" in capsys.readouterr().out


def test_stability_vehicle_file_lateral_table(tmp_path, capsys):
    f = tmp_path / "coach.toml"
    f.write_text("[lateral]\nconicity = 0.3\n")
    assert main(["stability", "--vehicle", str(f), "--no-ayd", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = critical_speed(anti_yaw=False, params=LateralParameters(conicity=0.3))
    assert out["critical_speed_kmh"] == pytest.approx(ref.critical_speed_kmh, rel=1e-9)


def test_stability_takes_the_vehicle_files_angle(tmp_path, capsys):
    # the file's alpha_deg (not the --alpha default of 10) reaches the lateral model and
    # the printed header
    f = tmp_path / "coach.toml"
    f.write_text("[anti_yaw_damper]\nmodel = \"maxwell\"\nk = 1e7\nc = 5e5\nalpha_deg = 60.0\n"
                 "[lateral]\nconicity = 0.3\n")
    assert main(["stability", "--vehicle", str(f), "--max-speed", "1500", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    params = LateralParameters(conicity=0.3)
    ref = critical_speed(k=1e7, c=5e5, alpha_deg=60.0, params=params, max_speed_kmh=1500)
    at_10 = critical_speed(k=1e7, c=5e5, alpha_deg=10.0, params=params, max_speed_kmh=1500)
    assert ref.critical_speed_kmh != pytest.approx(at_10.critical_speed_kmh, rel=1e-3)
    assert out["critical_speed_kmh"] == pytest.approx(ref.critical_speed_kmh, rel=1e-9)
    assert main(["stability", "--vehicle", str(f), "--max-speed", "1500"]) == 0
    assert "alpha=60 deg" in capsys.readouterr().out


@pytest.mark.parametrize("argv, needle", [
    (["stability", "--alpha", "120"], "--alpha=120"),
    (["stability", "--c", "-3"], "--c=-3"),
    (["stability", "--max-speed", "5"], "--max-speed=5"),
    (["stability", "--no-ayd", "--damper", "maxwell"], "--no-ayd"),
    (["stability", "--vehicle", "/nonexistent/x.toml"], "--vehicle"),
    (["stability", "--vehicle", "BADTOML"], "not a valid TOML file"),
    (["stability", "--vehicle", "NOLAT"], "no [lateral] table"),
    (["stability", "--vehicle", "BADKEY"], "key 'lam' is not allowed"),
])
def test_stability_bad_input_is_one_line_exit_2(argv, needle, capsys, tmp_path):
    files = {"BADTOML": "[lateral\n", "NOLAT": "[parameters]\nmc = 30000.0\n",
             "BADKEY": "[lateral]\nlam=1\n"}
    argv = list(argv)
    if argv[-1] in files:
        p = tmp_path / "v.toml"
        p.write_text(files[argv[-1]])
        argv[-1] = str(p)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err


def test_stability_finds_a_window_narrower_than_the_step(tmp_path, capsys):
    f = tmp_path / "coach.toml"
    f.write_text("[lateral]\nconicity = 0.3\n")
    argv = ["stability", "--vehicle", str(f), "--k", "1e9", "--c", "2.9251e6", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert 100.0 < out["critical_speed_kmh"] < 101.0 and out["mode"]["dominant_body"] == "carbody"
    assert main([*argv, "--step-kmh", "10"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["critical_speed_kmh"] == pytest.approx(out["critical_speed_kmh"], abs=0.01)
    assert again["step_kmh"] == 10.0


@pytest.mark.parametrize("args, name", [(["--step-kmh", "0"], "--step-kmh=0.0"),
                                        (["--step-kmh", "-2"], "--step-kmh=-2.0"),
                                        (["--max-speed", "5000"], "--max-speed=5000.0")])
def test_stability_bad_search_range(capsys, args, name):
    assert main(["stability", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{name} km/h is not allowed" in err
