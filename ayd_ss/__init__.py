"""ayd_ss: vertical ride comfort of railway vehicles with anti-yaw dampers.

The data flow, one module per step:
parameters -> bending -> dampers (constitutive laws) -> elements/layout (description)
-> assembly/vehicle -> modal; track, delays, filters -> chain -> comfort/psd -> studies
-> plots/CLI.
"""

from ._validation import ConvergenceError as ConvergenceError
from ._validation import NumericalAccuracyWarning as NumericalAccuracyWarning
from ._validation import UnstableSystemError as UnstableSystemError
from .bending import BendingMode as BendingMode
from .bending import bending_mode as bending_mode
from .chain import comfort_chain as comfort_chain
from .chain import track_transfer as track_transfer
from .comfort import ComfortModel as ComfortModel
from .comfort import NMVResult as NMVResult
from .comfort import PointComfort as PointComfort
from .comfort import comfort_class as comfort_class
from .comfort import evaluate as evaluate
from .comfort import nmv as nmv
from .dampers import DamperModel as DamperModel
from .dampers import GeneralizedMaxwell as GeneralizedMaxwell
from .dampers import InerterSpringDamper as InerterSpringDamper
from .dampers import KelvinVoigt as KelvinVoigt
from .dampers import Maxwell as Maxwell
from .dampers import MaxwellBushing as MaxwellBushing
from .dampers import PassivityWarning as PassivityWarning
from .dampers import Zener as Zener
from .dampers import check_passivity as check_passivity
from .dampers import damper_from_params as damper_from_params
from .dampers import fit_damper as fit_damper
from .dampers import is_passive as is_passive
from .dampers import load_damper_file as load_damper_file
from .dampers import read_damper_csv as read_damper_csv
from .dampers import save_damper_file as save_damper_file
from .delays import PadeSettings as PadeSettings
from .delays import auto_sections as auto_sections
from .delays import delay_block as delay_block
from .delays import phase_error as phase_error
from .delays import wheelset_delay_matrices as wheelset_delay_matrices
from .delays import wheelset_delays as wheelset_delays
from .elements import Coordinate as Coordinate
from .elements import Element as Element
from .elements import OutputPoint as OutputPoint
from .elements import VehicleDescription as VehicleDescription
from .en12299 import comfort_from_acceleration as comfort_from_acceleration
from .en12299 import continuous_comfort as continuous_comfort
from .en12299 import standard_nmv as standard_nmv
from .en12299 import weight_acceleration as weight_acceleration
from .filters import EN12299_WB as EN12299_WB
from .filters import ISO8041_WB as ISO8041_WB
from .filters import WEIGHTINGS as WEIGHTINGS
from .filters import wa as wa
from .filters import wab as wab
from .filters import wab_matrices as wab_matrices
from .filters import wb as wb
from .filters import weighting_response as weighting_response
from .modal import ModalResult as ModalResult
from .modal import modal_analysis as modal_analysis
from .optimum import OptimalDamping as OptimalDamping
from .optimum import Table3 as Table3
from .optimum import optimal_damping as optimal_damping
from .optimum import table3 as table3
from .parameters import VehicleParameters as VehicleParameters
from .profiles import TrackProfile as TrackProfile
from .profiles import track_profile as track_profile
from .psd import acceleration_psd as acceleration_psd
from .report import ReportSettings as ReportSettings
from .report import build_report as build_report
from .signals import AccelerationRecord as AccelerationRecord
from .signals import read_acceleration_csv as read_acceleration_csv
from .simulate import PointSimulation as PointSimulation
from .simulate import SimulationResult as SimulationResult
from .simulate import simulate_comfort as simulate_comfort
from .sweep import load_sweep as load_sweep
from .sweep import save_sweep as save_sweep
from .sweep import sweep as sweep
from .track import TRACK_QUALITY as TRACK_QUALITY
from .track import TrackSpectrum as TrackSpectrum
from .track import track_spectrum as track_spectrum
from .vehicle import Vehicle as Vehicle
from .vehicle import vehicle_system as vehicle_system

__version__ = "0.1.0"
