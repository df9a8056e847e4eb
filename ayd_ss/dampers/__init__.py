"""Constitutive laws for connection elements, and the damper-model protocol.

See :mod:`ayd_ss.dampers._base` for the signal convention every law follows. The model
library: :class:`KelvinVoigt`, :class:`Maxwell`, :class:`Zener`,
:class:`MaxwellBushing`, :class:`GeneralizedMaxwell`, :class:`InerterSpringDamper`;
nonlinear (a spring in series with a piecewise-linear dashpot): :class:`BlowOffDamper`,
:class:`TableDamper` (:mod:`ayd_ss.dampers.blow_off`).
Passivity: :func:`is_passive`, :func:`check_passivity`. Laws far faster than the
vehicle: :func:`residualise` (:mod:`ayd_ss.dampers.reduction`, applied by the assembly).
Rig data and fits: :func:`read_damper_csv`, :func:`fit_damper`. Names and files:
:func:`damper_from_params`, :func:`load_damper_file`, :func:`save_damper_file`.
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
from .fitting import DamperData as DamperData
from .fitting import FitResult as FitResult
from .fitting import fit_damper as fit_damper
from .fitting import read_damper_csv as read_damper_csv
from .fitting import synthetic_damper_data as synthetic_damper_data
from .fitting import write_damper_csv as write_damper_csv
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
from .registry import load_damper_file as load_damper_file
from .registry import save_damper_file as save_damper_file
from .zener import Zener as Zener
