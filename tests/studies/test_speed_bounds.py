"""Sweeps, design maps and optimal designs take speeds in (0, 600] km/h, refused in the one
message of ``ayd_ss._units`` (the sweep had no upper bound)."""

import re

import pytest

from ayd_ss.cli import main
from ayd_ss.studies.design_map import design_map
from ayd_ss.studies.design_optimum import optimal_design
from ayd_ss.studies.sweep import sweep

MESSAGE = "is not allowed: expected a speed in (0, 600] km/h"


@pytest.mark.parametrize("speeds", [[100.0, 700.0], 600.5, [0.0], [float("nan")], [-50.0]])
def test_sweep_refuses_speeds_outside_the_bound(speeds):
    with pytest.raises(ValueError, match=r"^speed_kmh(\[\d\])?=.*" + re.escape(MESSAGE)):
        sweep(speeds, jobs=1)


def test_the_bound_itself_is_allowed():
    assert sweep([600.0], jobs=1).sizes["speed_kmh"] == 1


def test_design_map_and_optimal_design_refuse_700_kmh():
    with pytest.raises(ValueError, match="speed_kmh=700"):
        design_map([1e7], [5e5], speed_kmh=700.0)
    with pytest.raises(ValueError, match=r"speeds_kmh\[1\]=601"):
        optimal_design(speeds_kmh=[300.0, 601.0])


def test_cli_sweep_refuses_700_kmh_in_one_line(tmp_path, capsys):
    assert main(["sweep", "--speed", "100", "700", "--jobs", "1", "--out",
                 str(tmp_path / "x.nc")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "--speed=700" in lines[0] and "(0, 600] km/h" in lines[0], lines
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize("entry", ["nmv", "nmv_many", "nmv_many_array", "lateral", "ride_index"])
def test_every_speed_entry_gives_the_one_message(entry):
    """nmv, nmv_many (scalar and array speeds), the lateral system and ride_index refuse
    700 km/h with the same one-line message of ayd_ss._units."""
    import numpy as np

    from ayd_ss import nmv, nmv_many, ride_index
    from ayd_ss.lateral import LateralVehicle

    calls = {
        "nmv": lambda: nmv(700.0),
        "nmv_many": lambda: nmv_many(700.0, k=[1e7, 2e7]),
        "nmv_many_array": lambda: nmv_many(np.array([[100.0], [700.0]]), k=[1e7, 2e7]),
        "lateral": lambda: LateralVehicle().system(speed_kmh=700.0),
        "ride_index": lambda: ride_index(700.0),
    }
    with pytest.raises(ValueError, match=r"^speed_kmh(\[\d\])?=700(\.0)? " + re.escape(MESSAGE)
                       + "$"):
        calls[entry]()
