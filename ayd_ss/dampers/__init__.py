"""Constitutive laws for connection elements, and the damper-model protocol.

See :mod:`ayd_ss.dampers._base` for the signal convention every law follows.
"""

from ._base import (
    LAW_INPUTS as LAW_INPUTS,
)
from ._base import (
    LAW_OUTPUTS as LAW_OUTPUTS,
)
from ._base import (
    DamperModel as DamperModel,
)
from ._base import (
    PassivityWarning as PassivityWarning,
)
from ._base import (
    law_dynamic_stiffness as law_dynamic_stiffness,
)
from ._base import (
    law_statespace as law_statespace,
)
from .kelvin_voigt import KelvinVoigt as KelvinVoigt
from .maxwell import Maxwell as Maxwell
