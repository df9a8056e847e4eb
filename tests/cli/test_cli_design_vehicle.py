"""``ayd-ss design --vehicle FILE``: the file's vertical model gives NMV_z (its damper
replaced by each grid damper), its [lateral] table the critical speed."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest

from ayd_ss import Maxwell, Vehicle, load_vehicle
from ayd_ss.cli import main
from ayd_ss.comfort.model import ComfortModel
from ayd_ss.lateral import LateralParameters
from ayd_ss.studies.design_map import design_map

ARGS = ["design", "--speed", "200", "--min-critical-speed", "200", "--n", "3", "--json"]
GRID_ONLY = [*ARGS, "--no-refine"]


def _manchester_with_lateral(tmp_path):
    text = (resources.files("ayd_ss") / "data" / "vehicles" / "manchester.toml").read_text()
    f = tmp_path / "manchester_lat.toml"
    assert "\nconicity = 0.15 " in text
    f.write_text(text.replace("\nconicity = 0.15 ", "\nconicity = 0.3 "))
    return f


def _nmv(template, k, c, point, speed=200.0, alpha_deg=10.0):
    damper = None if k is None else Maxwell(k, c)
    veh = Vehicle(template.params, damper, alpha_deg=alpha_deg, carbody=template.carbody,
                  points=template.points)
    return ComfortModel(veh).nmv(speed)[point].nmv


def test_design_takes_the_vertical_vehicle_from_the_file(tmp_path, capsys):
    f = _manchester_with_lateral(tmp_path)
    assert main([*GRID_ONLY, "--point", "B1", "--vehicle", str(f)]) == 0
    out = json.loads(capsys.readouterr().out)
    man = load_vehicle(f)
    assert man.carbody.bending_modes == 0  # the Manchester coach, not the reference
    # the chosen design is the lowest ComfortModel NMV_z of the Manchester coach among the
    # grid points whose critical speed (lateral table of the file) reaches 200 km/h
    ks = np.logspace(6, 8, 3)
    cs = np.logspace(5, np.log10(5e6), 3)
    vc = design_map(ks, cs, speed_kmh=200.0, point="B1",
                    params=LateralParameters(conicity=0.3, mc=32000.0, mb=2615.0, Icz=1.97e6)
                    )["critical_speed_kmh"].values
    grid = np.array([[_nmv(man, k, c, "B1") for c in cs] for k in ks])
    masked = np.where(vc >= 200.0, grid, np.inf)
    i, j = np.unravel_index(np.argmin(masked), masked.shape)
    assert (out["k"], out["c"]) == pytest.approx((ks[i], cs[j]), rel=1e-12)
    assert out["nmv_z"] == pytest.approx(grid[i, j], rel=1e-9)
    assert out["feasible_points"] == int((vc >= 200.0).sum())
    assert out["nmv_z_no_ayd"] == pytest.approx(_nmv(man, None, None, "B1"), rel=1e-9)
    assert out["vehicle"] == str(f)
    # the reference coach's NMV_z would differ
    ref = _nmv(Vehicle(), ks[i], cs[j], "B1")
    assert abs(out["nmv_z"] / ref - 1) > 1e-2


def test_design_file_with_lateral_table_only_keeps_the_reference_nmv(tmp_path, capsys):
    f = tmp_path / "coach.toml"
    f.write_text("[lateral]\nconicity = 0.3\n")
    assert main([*ARGS, "--vehicle", str(f)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["nmv_z"] == pytest.approx(_nmv(Vehicle(), out["k"], out["c"], "C"), rel=1e-9)


def test_design_point_missing_on_the_file_vehicle_is_one_line_exit_2(tmp_path, capsys):
    f = tmp_path / "door.toml"
    f.write_text("[[points]]\nname = \"door\"\nx_m = 11.0\n[lateral]\nconicity = 0.3\n")
    assert main([*ARGS, "--vehicle", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--point=C" in err and "door" in err


def test_design_refines_between_the_grid_neighbours(capsys):
    from ayd_ss.lateral.stability import critical_speed

    assert main([*ARGS, "--k-range", "1e6", "1e8", "--c-range", "1e5", "5e6"]) == 0
    out = json.loads(capsys.readouterr().out)
    ks, cs = np.logspace(6, 8, 3), np.logspace(5, np.log10(5e6), 3)
    i = int(np.argmin(abs(np.log(ks / out["grid_k"]))))
    j = int(np.argmin(abs(np.log(cs / out["grid_c"]))))
    assert ks[max(i - 1, 0)] <= out["k"] <= ks[min(i + 1, 2)]
    assert cs[max(j - 1, 0)] <= out["c"] <= cs[min(j + 1, 2)]
    # independent checks of the refined choice: its NMV_z and its critical speed
    nmv_refined = _nmv(Vehicle(), out["k"], out["c"], "C")
    assert out["nmv_z"] == pytest.approx(nmv_refined, rel=1e-9)
    assert nmv_refined <= out["grid_nmv_z"] * (1 + 1e-12)
    vc = critical_speed(k=out["k"], c=out["c"], alpha_deg=10.0, max_speed_kmh=600.0)
    assert vc.critical_speed_kmh is None or vc.critical_speed_kmh >= 200.0


def test_design_warns_when_the_optimum_is_on_the_edge(capsys):
    assert main([*ARGS, "--k-range", "1e6", "1e10", "--no-refine"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    lines = cap.err.strip().splitlines()
    assert out["on_edge"] is True and out["edge"], out
    assert len(lines) == 1 and "on the edge of the grid" in lines[0], lines
    assert "--k-range" in lines[0] or "--c-range" in lines[0]
    # an interior choice carries no warning: the 3x3 grid centred on it
    k, c = out["k"], out["c"]
    assert main([*ARGS, "--no-refine", "--k-range", str(k / 10), str(k * 10), "--c-range",
                 str(c / 10), str(c * 10)]) == 0
    cap = capsys.readouterr()
    inner = json.loads(cap.out)
    if not inner["on_edge"]:
        assert cap.err == ""
