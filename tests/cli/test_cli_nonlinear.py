"""The CLI with nonlinear anti-yaw dampers: equivalent-linear results, said so, or a refusal."""

from __future__ import annotations

import json

import pytest

from ayd_ss import Vehicle
from ayd_ss.cli import main
from ayd_ss.comfort.equivalent_linear import equivalent_linear_nmv
from ayd_ss.dampers import BlowOffDamper

from .conftest import fails

LAW = ["--damper", "bilinear", "--damper-param", "k_s=1e7", "c1=5e5", "c2=5e4"]
BUSY = [*LAW, "v0=0.002"]  # sigma_v / v0 of 2 to 5 at 250 km/h: a warning
QUIET = [*LAW, "v0=0.01"]  # sigma_v / v0 below 0.75: no warning
SPEED = ["--speed", "250"]


def _run(capsys, argv):
    assert main(argv) == 0
    return capsys.readouterr()


def test_nmv_json_is_the_equivalent_linear_result(capsys):
    cap = _run(capsys, ["nmv", *SPEED, *BUSY, "--json"])
    out = json.loads(cap.out)
    ref = equivalent_linear_nmv(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002)), 250.0,
                                warn=False)
    assert out["method"] == "equivalent-linear"
    for alias, name in (("center", "C"), ("front", "B1"), ("rear", "B2")):
        assert out[alias] == pytest.approx(ref[name].nmv, rel=1e-12)
    dampers = out["equivalent_linear"]["dampers"]
    assert len(dampers) == 4
    for name, d in ref.info["equivalent_linear"]["dampers"].items():
        assert dampers[name]["c_eq"] == pytest.approx(d["c_eq"], rel=1e-12)
        assert dampers[name]["sigma_v"] == pytest.approx(d["sigma_v"], rel=1e-12)
    # the accuracy warning: one stderr line, also in the JSON, no Python warning dump
    err = cap.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ayd-ss nmv: warning: equivalent-linear")
    assert "sigma_v/v0" in err[0] and "Warning:" not in cap.err
    assert out["warnings"] == [ref.info["warning"]]


def test_nmv_text_differs_from_the_small_amplitude_maxwell(capsys):
    text = _run(capsys, ["nmv", *SPEED, *BUSY]).out
    maxwell = _run(capsys, ["nmv", *SPEED, "--k", "1e7", "--c", "5e5"]).out
    assert "method equivalent-linear" in text and "c_eq" in text and "sigma_v" in text
    for name in ("ayd_front_outer", "ayd_front_inner", "ayd_rear_inner", "ayd_rear_outer"):
        assert name in text
    rows = [ln.split() for ln in text.splitlines() if ln.startswith(("center", "front", "rear"))]
    ref = [ln.split() for ln in maxwell.splitlines()
           if ln.startswith(("center", "front", "rear"))]
    assert len(rows) == len(ref) == 3 and rows != ref


def test_nmv_quiet_damper_has_no_warning(capsys):
    cap = _run(capsys, ["nmv", *SPEED, *QUIET])
    assert cap.err == "" and "method equivalent-linear" in cap.out


def test_vehicle_file_with_a_bilinear_damper(capsys, tmp_path):
    path = tmp_path / "coach.toml"
    Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002)).to_file(path)
    a = json.loads(_run(capsys, ["nmv", *SPEED, "--vehicle", str(path), "--json"]).out)
    b = json.loads(_run(capsys, ["nmv", *SPEED, *BUSY, "--json"]).out)
    assert a["method"] == "equivalent-linear" and a["center"] == b["center"]
    assert a["equivalent_linear"] == b["equivalent_linear"]


def test_comfort_index_is_equivalent_linear(capsys):
    cap = _run(capsys, ["comfort", "--index", "wz", *SPEED, *BUSY, "--json"])
    out = json.loads(cap.out)
    maxwell = json.loads(_run(capsys, ["comfort", "--index", "wz", *SPEED, "--json"]).out)
    assert out["method"] == "equivalent-linear" and maxwell["method"] == "exact"
    assert set(out["equivalent_linear"]["dampers"]) == {
        "ayd_front_outer", "ayd_front_inner", "ayd_rear_inner", "ayd_rear_outer"}
    assert abs(out["values"]["B2"] / maxwell["values"]["B2"] - 1) > 0.01
    err = cap.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ayd-ss comfort: warning: equivalent-linear")
    assert out["warnings"] == [err[0].removeprefix("ayd-ss comfort: warning: ")]
    text = _run(capsys, ["comfort", *SPEED, *QUIET]).out
    assert "method equivalent-linear" in text and "c_eq" in text


@pytest.mark.parametrize("command", ["nmv", "comfort"])
def test_other_methods_are_refused(capsys, command):
    line = fails(capsys, [command, *SPEED, *QUIET, "--method", "pade"], "--method pade")
    assert "bilinear" in line and "--method exact" in line


def test_eig_says_small_amplitude(capsys):
    text = _run(capsys, ["eig", *QUIET]).out
    notes = [ln for ln in text.splitlines() if "small-amplitude" in ln]
    assert len(notes) == 1 and "c=500000" in notes[0]
    out = json.loads(_run(capsys, ["eig", *QUIET, "--json"]).out)
    assert "small-amplitude" in out["note"]
    assert "small-amplitude" not in _run(capsys, ["eig"]).out


def test_sweep_of_a_bilinear_damper_is_equivalent_linear(capsys, tmp_path):
    import xarray as xr

    out = str(tmp_path / "s.nc")
    text = _run(capsys, ["sweep", *SPEED, *LAW, "v0=0.002,0.01", "--out", out, "--jobs", "1",
                         "--no-progress"]).out
    # v0 = 2 mm/s warns (sigma_v / v0 of 2 to 5), 10 mm/s does not
    assert "v0: 2" in text and "equivalent-linear: 1 point(s)" in text
    with xr.open_dataset(out) as ds:
        assert ds.attrs["method"] == "equivalent-linear"
        at = ds.sel(v0=0.002, speed_kmh=250.0).isel(alpha_deg=0)
        ref = equivalent_linear_nmv(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002)),
                                    250.0, warn=False)
        assert at.nmv.sel(point="C").item() == ref["C"].nmv
        d = ref.info["equivalent_linear"]["dampers"]["ayd_rear_inner"]
        assert at.c_eq.sel(damper_element="ayd_rear_inner").item() == d["c_eq"]
    line = fails(capsys, ["sweep", *SPEED, *LAW, "v0=0.01,-0.01", "--out", out, "--jobs", "1"],
                 "v0=-0.01 m/s is not allowed")
    line = fails(capsys, ["sweep", *SPEED, *BUSY, "--method", "pade", "--out",
                          str(tmp_path / "p.nc"), "--jobs", "1"], "--method pade")
    assert "bilinear" in line and "--method exact" in line


def test_sweep_refuses_a_bilinear_base_vehicle(capsys, tmp_path):
    out = str(tmp_path / "s.nc")
    path = tmp_path / "coach.toml"
    Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002)).to_file(path)
    fails(capsys, ["sweep", *SPEED, "--vehicle", str(path), "--out", out, "--jobs", "1"],
          "as the base vehicle")
    assert not (tmp_path / "s.nc").exists()


def test_simulate_refuses_a_bilinear_damper(capsys):
    # the linear simulation would run the small-amplitude tangent: refused, and pointed
    # to the nonlinear simulation
    line = fails(capsys, ["simulate", *SPEED, *BUSY], "not allowed in simulate_comfort")
    assert "bilinear" in line and "simulate_nonlinear" in line
    from ayd_ss.comfort.simulate import simulate_comfort

    with pytest.raises(ValueError, match="simulate_nonlinear"):
        simulate_comfort(250.0, vehicle=Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002)))
