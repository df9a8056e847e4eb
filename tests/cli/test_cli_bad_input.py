"""Bad input to every ``ayd-ss`` subcommand: exit code 2, one line on stderr naming the
parameter, never a traceback; and sweeps leave no corrupt or temporary files behind."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from importlib.resources import files

import pytest

from ayd_ss.cli import main

from .conftest import fails

MAXWELL_CSV = str(files("ayd_ss") / "data" / "synthetic_maxwell.csv")


@pytest.fixture()
def inputs(tmp_path):
    """Malformed and unreadable files, and a regular file to use as a parent directory."""
    p = {
        "missing": str(tmp_path / "missing.csv"),
        "dir": str(tmp_path),
        "afile": str(tmp_path / "afile"),
        "notjson": str(tmp_path / "notjson.json"),
        "badjson": str(tmp_path / "bad.json"),
        "unknown_model": str(tmp_path / "unknown.json"),
        "bad_damper_csv": str(tmp_path / "bad_damper.csv"),
        "bad_accel_csv": str(tmp_path / "bad_accel.csv"),
        "binary": str(tmp_path / "binary.csv"),
    }
    (tmp_path / "afile").write_text("I am a file, not a directory\n")
    (tmp_path / "notjson.json").write_text("not json {\n")
    (tmp_path / "bad.json").write_text(json.dumps({"model": "maxwell", "params": {"k": -1}}))
    (tmp_path / "unknown.json").write_text(json.dumps({"model": "magic", "params": {}}))
    (tmp_path / "bad_damper.csv").write_text(
        "frequency_hz,storage_stiffness_N_per_m,loss_stiffness_N_per_m\n1,abc,3\n")
    (tmp_path / "bad_accel.csv").write_text("time_s,accel_z_m_per_s2\n0,0.1\n0.01,x\n")
    (tmp_path / "binary.csv").write_bytes(b"\xff\xfe\x00garbage\x81\n")
    return p


# (argv, text the one-line message must contain). {name} is filled from the fixture.
VEHICLE_CASES = [
    (["--k", "abc"], "--k"),                      # non-numeric
    (["--k", "-1"], "--k"),                       # negative
    (["--c", "nan"], "--c"),                      # NaN
    (["--k", "inf"], "--k"),                      # inf
    (["--alpha", "91"], "--alpha"),               # out-of-range angle
    (["--alpha", "-0.5"], "--alpha"),
    (["--damper", "nope"], "--damper"),           # unknown name
    (["--damper", "zener", "--damper-param", "k0=abc"], "k0"),
    (["--damper", "zener", "--damper-param", "bogus=1"], "bogus"),
    (["--damper-file", "{missing}"], "missing.csv"),  # unreadable file
    (["--damper-file", "{notjson}"], "notjson.json"),  # malformed file
    (["--damper-file", "{badjson}"], "bad.json"),
    (["--damper-file", "{unknown_model}"], "magic"),
]

CASES = (
    [("eig", *c) for c in VEHICLE_CASES]
    + [("nmv", ["--speed", "300", *a], m) for a, m in VEHICLE_CASES]
    + [
        ("nmv", ["--speed", "fast"], "--speed"),
        ("nmv", ["--speed", "-5"], "--speed"),
        ("nmv", ["--speed", "nan"], "--speed"),
        ("nmv", ["--speed", "inf"], "--speed"),
        ("nmv", ["--speed", "300", "--track", "medium"], "--track"),
        ("nmv", ["--speed", "300", "--track", "-1e-6"], "--track"),
        ("nmv", ["--speed", "300", "--track", "nan"], "--track"),
        ("nmv", ["--speed", "300", "--method", "magic"], "--method"),
        ("nmv", ["--speed", "300", "--weighting", "iso"], "--weighting"),
        ("nmv", [], "--speed"),
        ("fit-damper", ["{missing}"], "missing.csv"),
        ("fit-damper", ["{dir}"], "{dir}"),
        ("fit-damper", ["{bad_damper_csv}"], "storage_stiffness_N_per_m"),
        ("fit-damper", ["{binary}"], "binary.csv"),
        ("fit-damper", ["--model", "magic", MAXWELL_CSV], "--model"),
        ("fit-damper", ["--model", "gmaxwell", "--branches", "abc", MAXWELL_CSV], "--branches"),
        ("fit-damper", ["--model", "gmaxwell", "--branches", "-1", MAXWELL_CSV], "branches"),
        ("fit-damper", ["--out", "{afile}/fit.json", MAXWELL_CSV], "--out"),
        ("comfort-from-signal", ["{missing}"], "missing.csv"),
        ("comfort-from-signal", ["{dir}"], "{dir}"),
        ("comfort-from-signal", ["{bad_accel_csv}"], "accel_z_m_per_s2"),
        ("comfort-from-signal", ["{binary}"], "binary.csv"),
        ("comfort-from-signal", ["--fs", "abc", "{bad_accel_csv}"], "--fs"),
        ("comfort-from-signal", ["--fs", "-100", "{bad_accel_csv}"], "--fs"),
        ("comfort-from-signal", ["--fs", "nan", "{bad_accel_csv}"], "--fs"),
        ("comfort-from-signal", ["--fs", "inf", "{bad_accel_csv}"], "--fs"),
        ("comfort-from-signal", ["--column", "nope", "{bad_accel_csv}"], "nope"),
        ("comfort-from-signal", ["--weighting", "iso", "{bad_accel_csv}"], "--weighting"),
        ("sweep", ["--speed", "fast", "--out", "{dir}/s.nc"], "--speed"),
        ("sweep", ["--speed", "-5", "--out", "{dir}/s.nc"], "--speed"),
        ("sweep", ["--speed", "nan", "--out", "{dir}/s.nc"], "--speed"),
        ("sweep", ["--speed", "inf", "--out", "{dir}/s.nc"], "--speed"),
        ("sweep", ["--speed", "5:1:1", "--out", "{dir}/s.nc"], "--speed"),
        ("sweep", ["--speed", "100", "--alpha", "95", "--out", "{dir}/s.nc"], "--alpha"),
        ("sweep", ["--speed", "100", "--k", "-1", "--out", "{dir}/s.nc"], "k="),
        ("sweep", ["--speed", "100", "--c", "nan", "--out", "{dir}/s.nc"], "--c"),
        ("sweep", ["--speed", "100", "--damper", "nope", "--out", "{dir}/s.nc"], "--damper"),
        ("sweep", ["--speed", "100", "--damper", "maxwell", "--damper-param", "k=abc",
                   "--out", "{dir}/s.nc"], "--damper-param"),
        ("sweep", ["--speed", "100", "--damper-file", "{notjson}", "--out", "{dir}/s.nc"],
         "notjson.json"),
        ("sweep", ["--speed", "100", "--track", "bad", "--out", "{dir}/s.nc"], "--track"),
        ("sweep", ["--speed", "100", "--psd", "-1", "--out", "{dir}/s.nc"], "psd"),
        ("sweep", ["--speed", "100", "--jobs", "0", "--out", "{dir}/s.nc"], "--jobs"),
        ("sweep", ["--speed", "100", "--method", "magic", "--out", "{dir}/s.nc"], "--method"),
        ("sweep", ["--speed", "100"], "--out"),
        ("report", ["--out", "{dir}/r", "--damper", "nope"], "--damper"),
        ("report", ["--out", "{dir}/r", "--damper", "zener", "--damper-param", "k0=abc"], "k0"),
        ("report", ["--out", "{dir}/r", "--damper-file", "{missing}"], "missing.csv"),
        ("report", ["--out", "{dir}/r", "--jobs", "-1"], "--jobs"),
        ("report", [], "--out"),
        ("magic", [], "magic"),
    ]
)


def _fill(items, paths):
    return [s.format(**paths) for s in items]


@pytest.mark.parametrize(("command", "argv", "named"), CASES,
                         ids=[f"{c}:{' '.join(a)}" for c, a, _ in CASES])
def test_bad_input_is_one_line_exit_2(command, argv, named, inputs, capsys):
    args = [command, *_fill(argv, inputs), *(["--no-progress"] if command == "sweep" else [])]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert named.format(**inputs) in lines[0]
    assert lines[0].startswith("ayd-ss")
    if command == "sweep":
        assert not os.path.exists(os.path.join(inputs["dir"], "s.nc"))
    if command == "report":
        assert not os.path.exists(os.path.join(inputs["dir"], "r"))


def test_no_traceback_reaches_a_real_terminal(inputs):
    for argv in (["nmv", "--speed", "-5"], ["fit-damper", inputs["binary"]],
                 ["comfort-from-signal", inputs["dir"]]):
        proc = subprocess.run([sys.executable, "-m", "ayd_ss", *argv], capture_output=True,
                              text=True, timeout=120)
        assert proc.returncode == 2, proc.stderr
        assert "Traceback" not in proc.stderr
        assert len(proc.stderr.splitlines()) == 1


def test_successful_sweep_leaves_only_its_output(tmp_path):
    import xarray as xr

    out = tmp_path / "ok.nc"
    assert main(["sweep", "--speed", "100", "200", "--jobs", "1", "--no-progress",
                 "--out", str(out)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.nc"]
    with xr.open_dataset(out) as ds:
        assert ds.sizes  # readable NetCDF


def test_interrupted_sweep_leaves_no_corrupt_output(tmp_path):
    # Ctrl-C in the middle of a sweep: exit 130, one line, no --out file yet; only the
    # documented checkpoint directory (<out>.parts) may remain, for resuming.
    out = tmp_path / "big.nc"
    argv = [sys.executable, "-m", "ayd_ss", "sweep", "--speed", "20:350:1", "--k",
            "1e6:1e8:2e6", "--c", "1e5:5e6:1e5", "--jobs", "1", "--no-progress",
            "--out", str(out)]
    # A background job may inherit SIGINT ignored; give the child the default disposition so
    # that Python turns the signal into KeyboardInterrupt, as at a terminal.
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    parts = tmp_path / "big.nc.parts"
    t0 = time.monotonic()  # signal mid-sweep, not during the imports of a loaded machine
    while not any(parts.glob("chunk-*.npz")) and time.monotonic() - t0 < 120:
        assert proc.poll() is None
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert "Traceback" not in err
    assert proc.returncode == 130, err  # the grid takes ~30 s: the signal comes mid-sweep
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()
    leftovers = {p.name for p in tmp_path.iterdir()}
    assert leftovers <= {"big.nc.parts"}, leftovers


# -- absurd values, negative numbers, misleading messages ------------------------------------
@pytest.mark.parametrize(("argv", "pattern"), [
    (["--k", "-1e7"], "--k=-1e+07 is not allowed"),        # argparse took -1e7 for an option
    (["--c", "-2.5E3"], "--c=-2500 is not allowed"),
    (["--alpha", "-1e1"], "--alpha=-10 is not allowed"),
    (["--k", "-inf"], "--k"),
    (["--k", "1e300"], "--k=1e+300 is not allowed: expected a stiffness in (0, 1e+20] N/m"),
    (["--c", "1e300"], "--c=1e+300 is not allowed: expected a damping in (0, 1e+12] N s/m"),
    (["--track", "1e300"], "track='1e300' is not allowed: expected a value of A in"),
    (["--track", "1e-300"], "track='1e-300' is not allowed"),
])
def test_absurd_and_negative_numbers_are_range_errors(capsys, argv, pattern):
    line = fails(capsys, ["nmv", "--speed", "200", *argv], pattern)
    assert "expected one argument" not in line and "asymptotically stable" not in line


def test_negative_speed_in_exponent_notation_is_a_speed_error(capsys):
    fails(capsys, ["nmv", "--speed", "-3e2"], "--speed")
    fails(capsys, ["eig", "--k", "-1e7"], "--k=-1e+07")


def test_a_vehicle_file_with_an_absurd_inertia_is_refused(capsys, tmp_path):
    text = (files("ayd_ss") / "data" / "vehicles" / "reference.toml").read_text()
    assert "Jc = 1963840.0" in text
    f = tmp_path / "car.toml"
    f.write_text(text.replace("Jc = 1963840.0", "Jc = 1e-9"))
    fails(capsys, ["nmv", "--speed", "300", "--vehicle", str(f)], "Jc=1e-09 kg m^2 is not allowed")


@pytest.mark.parametrize("argv", [["comfort-from-signal", "{dir}"], ["fit-damper", "{dir}"],
                                  ["eig", "--damper-file", "{dir}"]])
def test_a_directory_is_called_a_directory(capsys, tmp_path, argv):
    line = fails(capsys, [a.format(dir=tmp_path) for a in argv], str(tmp_path))
    assert "is a directory" in line and "no such file" not in line.lower()
    assert "writable" not in line


def test_fit_damper_reads_a_semicolon_csv_as_comfort_from_signal_does(capsys, tmp_path):
    comma = (files("ayd_ss") / "data" / "synthetic_maxwell.csv").read_text()
    semi = tmp_path / "rig.csv"
    # a spreadsheet's export: semicolons and decimal commas
    semi.write_text("\n".join(line if line.startswith("#") else
                              line.replace(",", ";").replace(".", ",")
                              for line in comma.splitlines()) + "\n")
    assert main(["fit-damper", "--json", MAXWELL_CSV]) == 0
    ref = json.loads(capsys.readouterr().out)
    assert main(["fit-damper", "--json", str(semi)]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["params"] == pytest.approx(ref["params"], rel=1e-12)


def test_fit_damper_suspect_exit_names_the_program(capsys):
    # a Maxwell fit to Zener data cannot be right: exit 3 with warnings, then one error line
    zener = str(files("ayd_ss") / "data" / "synthetic_zener.csv")
    assert main(["fit-damper", "--model", "maxwell", zener]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("ayd-ss fit-damper: error:"), err


def test_pade_limits_are_said_in_cli_terms(capsys):
    line = fails(capsys, ["nmv", "--speed", "1", "--method", "pade"], "--method pade")
    for knob in ("max_states", "f_max_hz", "phase_tol", "method='exact'"):
        assert knob not in line
    assert "--method exact" in line


@pytest.mark.slow
@pytest.mark.parametrize("track", ["fra1", "table"])
def test_simulate_takes_the_tracks_its_help_advertises(capsys, tmp_path, track):
    import numpy as np

    from ayd_ss import fra_spectrum, nmv

    spec = fra_spectrum(1)
    if track == "table":  # FRA 1 tabulated, fine enough for its rational fit
        omega = np.geomspace(1e-3, 20.0, 200)
        path = tmp_path / "psd.csv"
        path.write_text("omega_rad_per_m,psd_m2_per_rad_per_m\n" + "\n".join(
            f"{w:.17g},{s:.17g}" for w, s in zip(omega, spec.spatial_psd(omega))) + "\n")
        track = str(path)
    assert "FRA class or a CSV file" in " ".join(
        build_help(["simulate", "--help"], capsys).split())
    assert main(["simulate", "--speed", "200", "--track", track, "--json"]) == 0
    out, err = capsys.readouterr()
    sim = json.loads(out)
    ref = nmv(200.0, track=spec)
    # a 300 s realisation: its RMS within 5 % of the closed form (independent route)
    assert sim["center"]["rms"] == pytest.approx(ref.rms["center"], rel=0.05)


def build_help(argv, capsys):
    with pytest.raises(SystemExit):
        main(argv)
    return capsys.readouterr().out
