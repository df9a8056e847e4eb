"""Readers and writers of user files live in ayd_ss.io; their former import paths still
give the same objects (users' code keeps working)."""

import importlib

import pytest

MOVED = [
    ("ayd_ss.model.vehicle_file", "ayd_ss.io.vehicle_file",
     ["load_vehicle", "save_vehicle", "vehicle_to_toml", "vehicle_from_toml", "data_path",
      "packaged_vehicles", "load_lateral"]),
    ("ayd_ss.dampers.fitting", "ayd_ss.io.damper_files",
     ["read_damper_csv", "write_damper_csv", "save_fit", "sample_data_path", "SAMPLES"]),
    ("ayd_ss.dampers.registry", "ayd_ss.io.damper_files",
     ["load_damper_file", "save_damper_file"]),
    ("ayd_ss.dampers", "ayd_ss.io.damper_files",
     ["read_damper_csv", "write_damper_csv", "load_damper_file", "save_damper_file"]),
    ("ayd_ss.dampers.fitting", "ayd_ss.dampers.rig_data",
     ["DamperData", "synthetic_damper_data"]),
    ("ayd_ss", "ayd_ss.io.vehicle_file", ["load_vehicle", "save_vehicle", "data_path"]),
    ("ayd_ss", "ayd_ss.io.damper_files",
     ["read_damper_csv", "load_damper_file", "save_damper_file", "save_fit",
      "sample_data_path"]),
]


@pytest.mark.parametrize(("old", "new", "names"), MOVED, ids=[f"{o}->{n}" for o, n, _ in MOVED])
def test_old_import_path_gives_the_same_object(old, new, names):
    old_mod, new_mod = importlib.import_module(old), importlib.import_module(new)
    for name in names:
        assert getattr(old_mod, name) is getattr(new_mod, name), name


@pytest.mark.parametrize("module", ["ayd_ss.dampers.fitting", "ayd_ss.dampers.registry"])
def test_unknown_name_is_still_an_attribute_error(module):
    with pytest.raises(AttributeError, match="no_such_name"):
        importlib.import_module(module).no_such_name  # noqa: B018


def test_vehicle_facades_use_the_io_format(tmp_path):
    from ayd_ss import Vehicle, VehicleParameters
    from ayd_ss.io.vehicle_file import vehicle_to_toml

    veh = Vehicle(VehicleParameters(mc=33000.0))
    path = tmp_path / "car.toml"
    veh.to_file(path)
    assert path.read_text(encoding="utf-8") == vehicle_to_toml(veh) == veh.to_toml()
    assert Vehicle.from_file(path).params == veh.params
