"""A result whose own error estimate exceeds the tolerance: exit 2, one line, no warning."""

import json

from ayd_ss import Vehicle, evaluate
from ayd_ss.cli import main

from .conftest import fails


def _vehicle_file(tmp_path, text):
    path = tmp_path / "car.toml"
    path.write_text("[parameters]\n" + text)
    return str(path)


def test_inaccurate_exact_result_is_refused(capsys, tmp_path, recwarn):
    # a very stiff, very light bending mode over a very soft secondary suspension: time
    # scales 0.3 to 3e6 rad/s
    path = _vehicle_file(tmp_path, "km = 1e15\nmm = 100.0\nk_secondary_bogie = 1e4\n")
    line = fails(capsys, ["nmv", "--vehicle", path, "--speed", "300"],
                 "exceeds the tolerance accuracy_limit=0.001")
    assert "error estimate" in line and "method='frequency'" in line
    assert not recwarn.list


def test_the_suggested_method_answers(capsys, tmp_path):
    path = _vehicle_file(tmp_path, "km = 1e15\nmm = 100.0\nk_secondary_bogie = 1e4\n")
    assert main(["nmv", "--vehicle", path, "--speed", "300", "--method", "frequency",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["center"] > 0


def test_ordinary_vehicle_unchanged(capsys, recwarn):
    assert main(["nmv", "--speed", "300", "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and not recwarn.list
    assert json.loads(out)["center"] == evaluate(Vehicle(), 300.0).center


def test_a_warning_reaches_the_user_as_one_line(tmp_path):
    # in the warning band (estimate between a tenth of the limit and the limit) the result
    # is printed and the warning is one stderr line, not Python's two-line format
    import subprocess
    import sys

    path = tmp_path / "stiff.toml"
    path.write_text("[parameters]\nkm = 1e15\nmm = 100\n")
    run = subprocess.run([sys.executable, "-m", "ayd_ss", "nmv", "--vehicle", str(path),
                          "--speed", "300"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ayd-ss nmv: warning: "), run.stderr
    assert "error estimate" in lines[0] and "UserWarning" not in run.stderr
