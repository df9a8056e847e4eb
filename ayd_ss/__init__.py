"""ayd_ss: vertical ride comfort of railway vehicles with anti-yaw dampers.

The public names, by topic (``__all__`` lists them in this order):

- **model**: the vehicle, its parameters, carbody, output points and modal analysis;
- **dampers**: anti-yaw damper laws, passivity, fitting to rig data;
- **excitation**: track spectra (ORE, FRA, tabulated, measured), profiles, Padé delays;
- **weighting**: the EN 12299 / ISO / Sperling weightings and comfort scales;
- **comfort**: NMV and the other ride indices of a vehicle, batched and differentiated,
  in the frequency and the time domain, and of measured records;
- **lateral**: the lateral model and its critical (hunting) speed;
- **studies**: sweeps, design maps, optima and the report;
- **io**: reading and writing vehicle, damper, track and acceleration files;
- **errors**: the exceptions and warnings the toolkit raises.

Everything else lives in its subpackage (``ayd_ss.comfort.batched`` ...). A name that
left this namespace still resolves here for a while, with a ``DeprecationWarning`` that
says where it went.
"""

from __future__ import annotations

import importlib
import warnings

from ._version import __version__ as __version__

# isort: split
# -- model -----------------------------------------------------------------------------------
from .model.bending import BendingMode, Carbody, bending_mode
from .model.elements import Coordinate, Element, OutputPoint, VehicleDescription
from .model.layout import Point
from .model.modal import ModalResult, modal_analysis
from .model.parameters import VehicleParameters
from .model.vehicle import Vehicle

# isort: split
# -- dampers ---------------------------------------------------------------------------------
from .dampers import (
    DamperModel,
    GeneralizedMaxwell,
    InerterSpringDamper,
    KelvinVoigt,
    Maxwell,
    MaxwellBushing,
    Zener,
    check_passivity,
    damper_from_params,
    fit_damper,
    is_passive,
)

# isort: split
# -- excitation ------------------------------------------------------------------------------
from .excitation.catalogue import plot_track_spectra
from .excitation.delays import PadeSettings
from .excitation.fra import FRASpectrum, fra_spectrum
from .excitation.measured import measured_spectrum
from .excitation.profiles import TrackProfile, track_profile
from .excitation.tabulated import TabulatedSpectrum, fit_track_psd
from .excitation.track import TRACK_QUALITY, TrackSpectrum, track_spectrum
from .io.track_files import parse_track

# isort: split
# -- weighting -------------------------------------------------------------------------------
from .weighting.filters import (
    EN12299_WB,
    ISO2631_WK,
    ISO8041_WB,
    SPERLING_BS,
    WEIGHTINGS,
    RationalWeighting,
    wa,
    wab,
    wb,
    weighting_response,
)
from .weighting.scales import ComfortScale
from .weighting.sperling import SperlingScale

# isort: split
# -- comfort ---------------------------------------------------------------------------------
from ._units import kmh_to_ms
from .comfort.batched import BatchResult, nmv_many
from .comfort.caches import clear_caches
from .comfort.chain import comfort_chain, track_transfer
from .comfort.gradients import Gradient, nmv_gradient
from .comfort.indices import RIDE_INDICES, IndexResult, plot_weightings, ride_index
from .comfort.methods import METHODS
from .comfort.model import (
    ComfortModel,
    NMVResult,
    PointComfort,
    comfort_class,
    evaluate,
    nmv,
    nmv_from_rms,
)
from .comfort.plant import Plant
from .comfort.psd import acceleration_psd
from .comfort.simulate import PointSimulation, SimulationResult, simulate_comfort
from .weighting.en12299 import (
    RecordIndex,
    comfort_from_acceleration,
    continuous_comfort,
    digital_wab_response,
    index_from_acceleration,
    standard_nmv,
    weight_acceleration,
)

# isort: split
# -- lateral ---------------------------------------------------------------------------------
from .lateral import (
    CriticalSpeed,
    LateralParameters,
    LateralVehicle,
    critical_speed,
    lateral_parameters_from_mapping,
)

# isort: split
# -- studies ---------------------------------------------------------------------------------
from .studies.design_map import best_design, design_map
from .studies.design_optimum import DesignOptimum, optimal_design
from .studies.optimum import OptimalDamping, Table3, optimal_damping, table3
from .studies.report import ReportSettings, build_report
from .studies.sweep import (
    Execution,
    SweepSpec,
    load_sweep,
    open_sweep,
    run_sweep,
    save_sweep,
    sweep,
)

# isort: split
# -- io --------------------------------------------------------------------------------------
from .dampers import load_damper_file, read_damper_csv, save_damper_file
from .dampers.fitting import sample_data_path, save_fit
from .excitation.measured import read_profile_csv
from .excitation.tabulated import read_psd_csv
from .io.signals import AccelerationRecord, read_acceleration_csv
from .model.vehicle_file import data_path, load_vehicle, save_vehicle

# isort: split
# -- errors ----------------------------------------------------------------------------------
from ._validation import (
    ConvergenceError,
    NumericalAccuracyError,
    NumericalAccuracyWarning,
    UnstableSystemError,
)
from .dampers import PassivityWarning, StiffLawError

__all__ = [
    "__version__",
    # model
    "Vehicle", "VehicleParameters", "Carbody", "BendingMode", "bending_mode", "Point",
    "VehicleDescription", "Coordinate", "Element", "OutputPoint", "ModalResult",
    "modal_analysis",
    # dampers
    "DamperModel", "Maxwell", "KelvinVoigt", "Zener", "MaxwellBushing", "GeneralizedMaxwell",
    "InerterSpringDamper", "damper_from_params", "check_passivity", "is_passive", "fit_damper",
    # excitation
    "TrackSpectrum", "track_spectrum", "TRACK_QUALITY", "FRASpectrum", "fra_spectrum",
    "TabulatedSpectrum", "fit_track_psd", "measured_spectrum", "parse_track",
    "plot_track_spectra", "TrackProfile", "track_profile", "PadeSettings",
    # weighting
    "WEIGHTINGS", "RationalWeighting", "EN12299_WB", "ISO8041_WB", "ISO2631_WK", "SPERLING_BS",
    "wa", "wb", "wab", "weighting_response", "ComfortScale", "SperlingScale",
    # comfort: of a vehicle model
    "nmv", "evaluate", "ride_index", "nmv_many", "nmv_gradient", "ComfortModel", "Plant",
    "METHODS", "RIDE_INDICES", "NMVResult", "PointComfort", "IndexResult", "BatchResult",
    "Gradient", "comfort_class", "nmv_from_rms", "kmh_to_ms", "comfort_chain",
    "track_transfer", "acceleration_psd", "plot_weightings", "clear_caches",
    # comfort: in the time domain and of measured records
    "simulate_comfort", "SimulationResult", "PointSimulation", "comfort_from_acceleration",
    "index_from_acceleration", "RecordIndex", "weight_acceleration", "digital_wab_response",
    "standard_nmv", "continuous_comfort",
    # lateral
    "LateralVehicle", "LateralParameters", "CriticalSpeed", "critical_speed",
    "lateral_parameters_from_mapping",
    # studies
    "sweep", "run_sweep", "SweepSpec", "Execution", "load_sweep", "open_sweep", "save_sweep",
    "design_map", "best_design", "optimal_damping", "OptimalDamping", "table3", "Table3",
    "optimal_design", "DesignOptimum", "build_report", "ReportSettings",
    # io
    "load_vehicle", "save_vehicle", "data_path", "read_acceleration_csv", "AccelerationRecord",
    "read_psd_csv", "read_profile_csv", "read_damper_csv", "load_damper_file",
    "save_damper_file", "save_fit", "sample_data_path",
    # errors
    "ConvergenceError", "UnstableSystemError", "NumericalAccuracyWarning", "NumericalAccuracyError",
    "PassivityWarning",
    "StiffLawError",
]

# Names that left this namespace: name -> (module that defines it, why it left). Each still
# resolves, once per access with a DeprecationWarning naming its module.
_DEPRECATED = {
    "vehicle_system": ("ayd_ss.model.vehicle", "use Vehicle.from_paper(k, c, alpha_deg).system()"),
    "grid_variances": ("ayd_ss.comfort.batched",
                       "an SI kernel (speeds in m/s, angles in radians); use nmv_many or sweep"),
    "GridVariances": ("ayd_ss.comfort.batched", "the result of grid_variances"),
    "wab_matrices": ("ayd_ss.weighting.filters", "a numpy kernel of wab; use wab"),
    "delay_block": ("ayd_ss.excitation.delays", "an SI kernel (delay in s)"),
    "wheelset_delays": ("ayd_ss.excitation.delays", "an SI kernel (delays in s)"),
    "wheelset_delay_matrices": ("ayd_ss.excitation.delays", "a numpy SI kernel (delays in s)"),
    "auto_sections": ("ayd_ss.excitation.delays", "a Padé building block"),
    "phase_error": ("ayd_ss.excitation.delays", "a Padé building block"),
}


def __getattr__(name: str):
    try:
        module, why = _DEPRECATED[name]
    except KeyError:
        raise AttributeError(f"module 'ayd_ss' has no attribute {name!r}") from None
    warnings.warn(f"ayd_ss.{name} is deprecated and will be removed from the top-level "
                  f"namespace: {why}; import it from {module}", DeprecationWarning, stacklevel=2)
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return sorted(set(globals()) - set(_DEPRECATED))
