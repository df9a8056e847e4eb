"""CLI damper options (--damper, --damper-param, --damper-file) and ayd-ss fit-damper."""

import json
from importlib.resources import files

import pytest

from ayd_ss.cli import main
from ayd_ss.dampers import Zener, load_damper_file, read_damper_csv, save_damper_file

from .conftest import fails as _fails

ZENER_CSV = str(files("ayd_ss") / "data" / "synthetic_zener.csv")


def _json(capsys, argv):
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert err == ""
    return json.loads(out)


def test_damper_maxwell_equals_k_c(capsys):
    a = _json(capsys, ["eig", "--json", "--k", "2e7", "--c", "3e5"])
    b = _json(capsys, ["eig", "--json", "--damper", "maxwell", "--damper-param", "k=2e7",
                       "c=3e5"])
    c = _json(capsys, ["eig", "--json", "--damper", "maxwell", "--damper-param", "c=3e5",
                       "--damper-param", "k=2e7"])
    assert a == b == c
    d = _json(capsys, ["eig", "--json", "--k", "1e7", "--c", "3e5"])
    assert d != a  # the parameters do reach the vehicle


def test_zener_with_zero_parallel_spring_is_maxwell_in_the_vehicle(capsys):
    a = _json(capsys, ["eig", "--json", "--k", "2e7", "--c", "3e5"])
    z = _json(capsys, ["eig", "--json", "--damper", "zener", "--damper-param", "k0=0",
                       "k=2e7", "c=3e5"])
    assert a["modes"] == z["modes"]


def test_damper_file_round_trips_a_fit(capsys, tmp_path):
    out = tmp_path / "fitted.json"
    fit = _json(capsys, ["fit-damper", ZENER_CSV, "--model", "zener", "--out", str(out),
                         "--json"])
    assert fit["model"] == "zener" and set(fit["fit"]["stderr"]) == {"k0", "k", "c"}
    model = load_damper_file(out)
    p = fit["params"]
    assert model == Zener(p["k0"], p["k"], p["c"])
    via_file = _json(capsys, ["eig", "--json", "--damper-file", str(out)])
    via_params = _json(capsys, ["eig", "--json", "--damper", "zener", "--damper-param",
                                *(f"{k}={v!r}" for k, v in p.items())])
    assert via_file == via_params


def test_every_registered_model_runs_from_the_cli(capsys, tmp_path):
    forms = [["kelvin_voigt", "k=1e5", "c=1e4"], ["maxwell_bushing", "k=2e7", "c=5e5",
             "k_s=2e7", "k_p=1e5"], ["gmaxwell", "k0=1e5", "k1=1e7", "c1=5e5", "k2=2e6",
             "c2=2e4"], ["inerter", "k=1e7", "b=50", "c=5e4"]]
    for name, *params in forms:
        res = _json(capsys, ["eig", "--json", "--damper", name, "--damper-param", *params])
        assert res["modes"]["bounce"]["frequency_hz"] > 0
    path = tmp_path / "m.json"
    save_damper_file(Zener(1e5, 1e7, 5e5), path)
    assert _json(capsys, ["eig", "--json", "--damper-file", str(path)])["modes"]


def test_fit_damper_text_output(capsys):
    assert main(["fit-damper", ZENER_CSV, "--model", "zener"]) == 0
    out = capsys.readouterr().out
    assert "k0" in out and "rms relative residual" in out


@pytest.mark.parametrize(("argv", "pattern"), [
    (["--damper", "foo"], "--damper 'foo' is not allowed"),
    (["--damper", "maxwell", "--damper-param", "k=2e7"], "maxwell needs parameter(s) c"),
    (["--damper", "maxwell", "--damper-param", "k=2e7", "c=3e5", "x=1"],
     "maxwell parameter 'x' is not allowed"),
    (["--damper", "maxwell", "--damper-param", "k2e7"], "expected KEY=VALUE"),
    (["--damper", "maxwell", "--damper-param", "k=abc", "c=1"], "k='abc' is not allowed"),
    (["--damper", "maxwell", "--damper-param", "k=-1", "c=1"], "k=-1 N/m is not allowed"),
    (["--damper", "maxwell", "--damper-param", "k=1", "k=2"], "given twice"),
    (["--damper-param", "k=1"], "--damper-param is not allowed without --damper"),
    (["--damper", "maxwell", "--damper-param", "k=1", "c=1", "--k", "2"],
     "--k is not allowed with --damper"),
    (["--damper", "maxwell", "--damper-file", "x.json"], "not allowed together"),
    (["--no-ayd", "--damper", "zener"], "--no-ayd is not allowed with --damper"),
    (["--damper-file", "/nonexistent/f.json"], "does not exist"),
    (["--k", "-3"], "--k=-3 is not allowed"),
])
def test_bad_damper_options_exit_2_with_one_line(capsys, argv, pattern):
    _fails(capsys, ["eig", "--json", *argv], pattern)


def test_bad_damper_files_and_fit_requests(capsys, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"model": "maxwell", "params": {"k": 1e7}}')
    _fails(capsys, ["eig", "--damper-file", str(bad)], "maxwell needs parameter(s) c")
    bad.write_text("{not json")
    _fails(capsys, ["eig", "--damper-file", str(bad)], "is not valid JSON")
    csv = tmp_path / "rig.csv"
    csv.write_text("frequency_hz,storage_stiffness_N_per_m,loss_stiffness_N_per_m\n1,2,3\n"
                   "-1,2,3\n")
    _fails(capsys, ["fit-damper", str(csv)], "row 3: frequency_hz=-1 is not allowed")
    _fails(capsys, ["fit-damper", ZENER_CSV, "--branches", "2"],
           "--branches=2 is not allowed for model='maxwell'")


def test_data_reader_matches_cli_fit(capsys):
    # The CLI fits what the library reads (same data, same model).
    from ayd_ss.dampers import fit_damper

    lib = fit_damper(read_damper_csv(ZENER_CSV), "zener")
    cli = _json(capsys, ["fit-damper", ZENER_CSV, "--model", "zener", "--json"])
    assert cli["params"] == lib.model.parameters()
