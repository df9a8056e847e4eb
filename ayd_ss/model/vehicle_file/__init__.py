"""The former home of the vehicle-file reader and writer, now :mod:`ayd_ss.io.vehicle_file`.

Kept so that ``ayd_ss.model.vehicle_file`` imports keep working; new code imports
:mod:`ayd_ss.io.vehicle_file`. A package rather than a module, so that the file itself
is recorded as moved.
"""

from ...io.vehicle_file import (  # noqa: F401
    _PARAM_NOTES,
    SECTIONS,
    data_path,
    load_lateral,
    load_vehicle,
    packaged_vehicles,
    save_vehicle,
    vehicle_from_toml,
    vehicle_to_toml,
)

__all__ = ["load_vehicle", "save_vehicle", "vehicle_to_toml", "vehicle_from_toml",
           "data_path", "packaged_vehicles", "load_lateral"]
