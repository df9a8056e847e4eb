"""Constitutive laws for connection elements, and the damper-model protocol.

See :mod:`ayd_ss.dampers._base` for the signal convention every law follows. The model
library: :class:`KelvinVoigt`, :class:`Maxwell`, :class:`Zener`,
:class:`MaxwellBushing`, :class:`GeneralizedMaxwell`, :class:`InerterSpringDamper`;
nonlinear (a spring in series with a piecewise-linear dashpot): :class:`BlowOffDamper`,
:class:`TableDamper` (:mod:`ayd_ss.dampers.blow_off`).
Passivity: :func:`is_passive`, :func:`check_passivity`. Laws far faster than the
vehicle: :func:`residualise` (:mod:`ayd_ss.dampers.reduction`, applied by the assembly).
Rig data and fits: :class:`DamperData`, :func:`fit_damper`. Names:
:func:`damper_from_params`. The files (:func:`read_damper_csv`, :func:`load_damper_file`,
:func:`save_damper_file`, ...) live in :mod:`ayd_ss.io.damper_files`, above the dampers;
they are found here too, on first use.
"""

from ._base import LAW_INPUTS as LAW_INPUTS
from ._base import LAW_OUTPUTS as LAW_OUTPUTS
from ._base import DamperModel as DamperModel
from ._base import LawMatrices as LawMatrices
from ._base import law_dynamic_stiffness as law_dynamic_stiffness
from ._base import law_statespace as law_statespace
from .blow_off import BlowOffDamper as BlowOffDamper
from .blow_off import NonlinearDamper as NonlinearDamper
from .blow_off import TableDamper as TableDamper
from .blow_off import is_nonlinear as is_nonlinear
from .bushing import MaxwellBushing as MaxwellBushing
from .fitting import FitResult as FitResult
from .fitting import fit_damper as fit_damper
from .generalized_maxwell import GeneralizedMaxwell as GeneralizedMaxwell
from .inerter import InerterSpringDamper as InerterSpringDamper
from .kelvin_voigt import KelvinVoigt as KelvinVoigt
from .maxwell import Maxwell as Maxwell
from .passivity import PassivityCheck as PassivityCheck
from .passivity import PassivityWarning as PassivityWarning
from .passivity import check_passivity as check_passivity
from .passivity import is_passive as is_passive
from .passivity import warn_if_not_passive as warn_if_not_passive
from .reduction import FAST_RATE as FAST_RATE
from .reduction import StiffLawError as StiffLawError
from .reduction import residualise as residualise
from .registry import DAMPER_MODELS as DAMPER_MODELS
from .registry import damper_from_params as damper_from_params
from .rig_data import DamperData as DamperData
from .rig_data import synthetic_damper_data as synthetic_damper_data
from .zener import Zener as Zener

_FILE_FUNCTIONS = ("read_damper_csv", "write_damper_csv", "load_damper_file",
                   "save_damper_file")


def __getattr__(name: str):
    # looked up on first use: io.damper_files imports the dampers, so importing it here
    # would be a cycle
    if name in _FILE_FUNCTIONS:
        from ..io import damper_files

        return getattr(damper_files, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
