"""Types of the top-level names of :mod:`ayd_ss`, and where each is defined.

``ayd_ss/__init__.py`` reads this file to import each name on first use; type checkers
read it instead of the package (PEP 561).
"""

from ._version import __version__ as __version__

# -- model -----------------------------------------------------------------------------------
from .model.bending import (
    BendingMode as BendingMode,
    Carbody as Carbody,
    bending_mode as bending_mode,
)
from .model.elements import (
    Coordinate as Coordinate,
    Element as Element,
    OutputPoint as OutputPoint,
    VehicleDescription as VehicleDescription,
)
from .model.layout import Point as Point
from .model.modal import ModalResult as ModalResult, modal_analysis as modal_analysis
from .model.parameters import VehicleParameters as VehicleParameters
from .model.vehicle import Vehicle as Vehicle

# -- dampers ---------------------------------------------------------------------------------
from .dampers import (
    DamperModel as DamperModel,
    GeneralizedMaxwell as GeneralizedMaxwell,
    InerterSpringDamper as InerterSpringDamper,
    KelvinVoigt as KelvinVoigt,
    Maxwell as Maxwell,
    MaxwellBushing as MaxwellBushing,
    Zener as Zener,
    check_passivity as check_passivity,
    damper_from_params as damper_from_params,
    fit_damper as fit_damper,
    is_passive as is_passive,
)
from .dampers import (
    BlowOffDamper as BlowOffDamper,
    NonlinearDamper as NonlinearDamper,
    TableDamper as TableDamper,
    is_nonlinear as is_nonlinear,
)
from .dampers.blow_off_fit import fit_blow_off as fit_blow_off

# -- excitation ------------------------------------------------------------------------------
from .excitation.catalogue import plot_track_spectra as plot_track_spectra
from .excitation.delays import PadeSettings as PadeSettings
from .excitation.fra import FRASpectrum as FRASpectrum, fra_spectrum as fra_spectrum
from .excitation.measured import measured_spectrum as measured_spectrum
from .excitation.profiles import TrackProfile as TrackProfile, track_profile as track_profile
from .excitation.tabulated import (
    TabulatedSpectrum as TabulatedSpectrum,
    fit_track_psd as fit_track_psd,
)
from .excitation.track import (
    TRACK_QUALITY as TRACK_QUALITY,
    TrackSpectrum as TrackSpectrum,
    track_spectrum as track_spectrum,
)
from .io.track_files import parse_track as parse_track

# -- weighting -------------------------------------------------------------------------------
from .weighting.filters import (
    EN12299_WB as EN12299_WB,
    ISO2631_WK as ISO2631_WK,
    ISO8041_WB as ISO8041_WB,
    SPERLING_BS as SPERLING_BS,
    WEIGHTINGS as WEIGHTINGS,
    RationalWeighting as RationalWeighting,
    wa as wa,
    wab as wab,
    wb as wb,
    weighting_response as weighting_response,
)
from .weighting.scales import ComfortScale as ComfortScale
from .weighting.sperling import SperlingScale as SperlingScale

# -- comfort ---------------------------------------------------------------------------------
from ._units import kmh_to_ms as kmh_to_ms
from .comfort.batched import BatchResult as BatchResult, nmv_many as nmv_many
from .comfort.batched import nmv_many_result as nmv_many_result
from .comfort.equivalent_linear import (
    Linearisation as Linearisation,
    equivalent_linear_nmv as equivalent_linear_nmv,
    linearise as linearise,
)
from .comfort.caches import clear_caches as clear_caches
from .comfort.chain import comfort_chain as comfort_chain, track_transfer as track_transfer
from .comfort.gradients import Gradient as Gradient, nmv_gradient as nmv_gradient
from .comfort.indices import (
    RIDE_INDICES as RIDE_INDICES,
    IndexResult as IndexResult,
    plot_weightings as plot_weightings,
    ride_index as ride_index,
)
from .comfort.methods import METHODS as METHODS
from .comfort.model import (
    ComfortModel as ComfortModel,
    evaluate as evaluate,
    nmv as nmv,
    nmv_from_rms as nmv_from_rms,
)
from .comfort.results import (
    NMVResult as NMVResult,
    PointComfort as PointComfort,
    comfort_class as comfort_class,
)
from .comfort.operating_point import OperatingPoint as OperatingPoint
from .comfort.plant import Plant as Plant
from .comfort.psd import acceleration_psd as acceleration_psd
from .comfort.simulate import (
    PointSimulation as PointSimulation,
    SimulationResult as SimulationResult,
    simulate_comfort as simulate_comfort,
)
from .comfort.simulate import simulate_nonlinear as simulate_nonlinear
from .comfort.standard_method import (
    RecordIndex as RecordIndex,
    comfort_from_acceleration as comfort_from_acceleration,
    continuous_comfort as continuous_comfort,
    index_from_acceleration as index_from_acceleration,
    standard_nmv as standard_nmv,
)
from .weighting.en12299 import (
    digital_wab_response as digital_wab_response,
    weight_acceleration as weight_acceleration,
)

# -- lateral ---------------------------------------------------------------------------------
from .lateral import (
    CriticalSpeed as CriticalSpeed,
    LateralParameters as LateralParameters,
    LateralVehicle as LateralVehicle,
    critical_speed as critical_speed,
    lateral_parameters_from_mapping as lateral_parameters_from_mapping,
)
from .lateral.describing_function import (
    HuntingMap as HuntingMap,
    hunting_amplitude_map as hunting_amplitude_map,
    neutral_cycle as neutral_cycle,
)
from .lateral.nonlinear_simulation import (
    periodic_orbit_speed as periodic_orbit_speed,
    simulate_hunting as simulate_hunting,
)

# -- studies ---------------------------------------------------------------------------------
from .studies.design_map import best_design as best_design, design_map as design_map
from .studies.design_map import refine_design as refine_design
from .studies.blow_off_study import BlowOffStudy as BlowOffStudy, blow_off_study as blow_off_study
from .studies.design_optimum import DesignOptimum as DesignOptimum, optimal_design as optimal_design
from .studies.optimum import (
    OptimalDamping as OptimalDamping,
    Table3 as Table3,
    optimal_damping as optimal_damping,
    table3 as table3,
)
from .studies.report import ReportSettings as ReportSettings, build_report as build_report
from .studies.sweep import (
    Execution as Execution,
    SweepSpec as SweepSpec,
    load_sweep as load_sweep,
    open_sweep as open_sweep,
    run_sweep as run_sweep,
    save_sweep as save_sweep,
    sweep as sweep,
)
from .explorer import explore as explore

# -- numerical options -----------------------------------------------------------------------
from .options import Policy as Policy, get_options as get_options, set_options as set_options

# -- io --------------------------------------------------------------------------------------
from .io.damper_files import (
    load_damper_file as load_damper_file,
    read_damper_csv as read_damper_csv,
    sample_data_path as sample_data_path,
    save_damper_file as save_damper_file,
    save_fit as save_fit,
)
from .io.signals import (
    AccelerationRecord as AccelerationRecord,
    read_acceleration_csv as read_acceleration_csv,
)
from .io.track_files import read_profile_csv as read_profile_csv, read_psd_csv as read_psd_csv
from .io.vehicle_file import (
    data_path as data_path,
    load_vehicle as load_vehicle,
    save_vehicle as save_vehicle,
)

# -- errors ----------------------------------------------------------------------------------
from ._validation import (
    ConvergenceError as ConvergenceError,
    NumericalAccuracyError as NumericalAccuracyError,
    NumericalAccuracyWarning as NumericalAccuracyWarning,
    UnstableSystemError as UnstableSystemError,
)
from .dampers import PassivityWarning as PassivityWarning, StiffLawError as StiffLawError
from .comfort.equivalent_linear import EquivalentLinearWarning as EquivalentLinearWarning
from .studies.sweep import SweepExistsError as SweepExistsError

__all__ = [
    # model
    "Vehicle", "VehicleParameters", "Carbody", "BendingMode", "bending_mode", "Point",
    "VehicleDescription", "Coordinate", "Element", "OutputPoint", "ModalResult",
    "modal_analysis",
    # dampers
    "DamperModel", "Maxwell", "KelvinVoigt", "Zener", "MaxwellBushing", "GeneralizedMaxwell",
    "InerterSpringDamper", "damper_from_params", "check_passivity", "is_passive", "fit_damper",
    "BlowOffDamper", "TableDamper", "NonlinearDamper", "is_nonlinear", "fit_blow_off",
    # excitation
    "TrackSpectrum", "track_spectrum", "TRACK_QUALITY", "FRASpectrum", "fra_spectrum",
    "TabulatedSpectrum", "fit_track_psd", "measured_spectrum", "parse_track",
    "plot_track_spectra", "TrackProfile", "track_profile", "PadeSettings",
    # weighting
    "WEIGHTINGS", "RationalWeighting", "EN12299_WB", "ISO8041_WB", "ISO2631_WK", "SPERLING_BS",
    "wa", "wb", "wab", "weighting_response", "ComfortScale", "SperlingScale",
    # comfort: of a vehicle model
    "nmv", "evaluate", "ride_index", "nmv_many", "nmv_gradient", "ComfortModel", "Plant",
    "OperatingPoint",
    "METHODS", "RIDE_INDICES", "NMVResult", "PointComfort", "IndexResult", "BatchResult",
    "Gradient", "comfort_class", "nmv_from_rms", "kmh_to_ms", "comfort_chain",
    "track_transfer", "acceleration_psd", "plot_weightings", "clear_caches",
    "nmv_many_result", "linearise", "equivalent_linear_nmv", "Linearisation",
    # comfort: in the time domain and of measured records
    "simulate_comfort", "SimulationResult", "PointSimulation", "comfort_from_acceleration",
    "index_from_acceleration", "RecordIndex", "weight_acceleration", "digital_wab_response",
    "standard_nmv", "continuous_comfort",
    "simulate_nonlinear",
    # lateral
    "LateralVehicle", "LateralParameters", "CriticalSpeed", "critical_speed",
    "lateral_parameters_from_mapping",
    "hunting_amplitude_map", "HuntingMap", "neutral_cycle", "simulate_hunting",
    "periodic_orbit_speed",
    # studies
    "sweep", "run_sweep", "SweepSpec", "Execution", "load_sweep", "open_sweep", "save_sweep",
    "design_map", "best_design", "optimal_damping", "OptimalDamping", "table3", "Table3",
    "optimal_design", "DesignOptimum", "build_report", "ReportSettings",
    "refine_design", "blow_off_study", "BlowOffStudy", "explore",
    # numerical options
    "set_options", "get_options", "Policy",
    # io
    "load_vehicle", "save_vehicle", "data_path", "read_acceleration_csv", "AccelerationRecord",
    "read_psd_csv", "read_profile_csv", "read_damper_csv", "load_damper_file",
    "save_damper_file", "save_fit", "sample_data_path",
    # errors
    "ConvergenceError", "UnstableSystemError", "NumericalAccuracyError",
    "NumericalAccuracyWarning", "PassivityWarning",
    "StiffLawError",
    "EquivalentLinearWarning", "SweepExistsError",
]
