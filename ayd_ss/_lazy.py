"""Heavy dependencies imported on first use.

python-control imports ``matplotlib.pyplot`` and ``scipy.signal`` when it is imported
(about 2.5 s on a small machine), while the closed-form comfort path needs neither: it works
on numpy matrices. Modules that build a :class:`control.StateSpace` therefore refer to
python-control through :data:`control`, which imports the package on its first attribute
access, and test for state-space objects with :func:`is_statespace`, which never imports it
(an object cannot be a ``StateSpace`` unless python-control has been imported).
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType

__all__ = ["control", "is_statespace", "is_lti", "pyplot", "scipy_signal"]


class _LazyModule(ModuleType):
    """A stand-in for a module that imports it on the first attribute access."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._module: ModuleType | None = None

    def _load(self) -> ModuleType:
        if self._module is None:
            self._module = importlib.import_module(self.__name__)
        return self._module

    def __getattr__(self, attr: str):
        if attr.startswith("__") and attr.endswith("__"):
            raise AttributeError(attr)
        return getattr(self._load(), attr)

    def __repr__(self) -> str:
        state = "imported" if self._module is not None else "not imported yet"
        return f"<lazy module {self.__name__!r} ({state})>"


control = _LazyModule("control")
"""python-control, imported on first use (``ct.ss(...)``, ``ct.StateSpace``)."""

pyplot = _LazyModule("matplotlib.pyplot")
"""``matplotlib.pyplot``, imported on first use."""

scipy_signal = _LazyModule("scipy.signal")
"""``scipy.signal`` (about 1 s to import), imported on first use."""


def is_statespace(obj: object) -> bool:
    """``isinstance(obj, control.StateSpace)``, without importing python-control."""
    ct = sys.modules.get("control")
    return ct is not None and isinstance(obj, ct.StateSpace)


def is_lti(obj: object) -> bool:
    """``isinstance(obj, control.LTI)``, without importing python-control."""
    ct = sys.modules.get("control")
    return ct is not None and isinstance(obj, ct.LTI)
