"""ayd_ss: vertical ride comfort of railway vehicles with anti-yaw dampers.

The data flow, one module per step:
parameters -> bending -> dampers (constitutive laws) -> elements/layout (description)
-> assembly/vehicle -> modal; track, delays, filters -> chain -> comfort -> studies
-> plots/CLI.
"""

from .bending import BendingMode as BendingMode
from .bending import bending_mode as bending_mode
from .elements import Coordinate as Coordinate
from .elements import Element as Element
from .elements import OutputPoint as OutputPoint
from .elements import VehicleDescription as VehicleDescription
from .modal import ModalResult as ModalResult
from .modal import modal_analysis as modal_analysis
from .parameters import VehicleParameters as VehicleParameters
from .vehicle import Vehicle as Vehicle
from .vehicle import vehicle_system as vehicle_system

__version__ = "0.1.0"
