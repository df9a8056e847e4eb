"""ayd_ss: vertical ride comfort of railway vehicles with anti-yaw dampers.

The public names, by topic (``__all__`` lists them in this order):

- **model**: the vehicle, its parameters, carbody, output points and modal analysis;
- **dampers**: anti-yaw damper laws, passivity, fitting to rig data;
- **excitation**: track spectra (ORE, FRA, tabulated, measured), profiles, Padé delays;
- **weighting**: the EN 12299 / ISO / Sperling weightings and comfort scales;
- **comfort**: NMV and the other ride indices of a vehicle, batched and differentiated,
  in the frequency and the time domain, and of measured records;
- **lateral**: the lateral model and its critical (hunting) speed;
- **studies**: sweeps, design maps, optima, the report and the Jupyter explorer;
- **numerical options**: the thresholds of the closed form (:func:`set_options`);
- **io**: reading and writing vehicle, damper, track and acceleration files;
- **errors**: the exceptions and warnings the toolkit raises.

Everything else lives in its subpackage (``ayd_ss.comfort.batched`` ...). A name that
left this namespace still resolves here for a while, with a ``DeprecationWarning`` that
says where it went.
"""

from __future__ import annotations

import ast
import importlib
import warnings
from pathlib import Path

from ._version import __version__ as __version__


def _exports() -> tuple[dict[str, str], list[str]]:
    """Where each public name is defined, and ``__all__``, read from ``__init__.pyi``.

    The stub is the one list of the public names: type checkers read it, and this module
    imports each name from the module it names on first access (the pattern of
    scientific-python's lazy_loader), so ``import ayd_ss`` loads no subpackage, and
    ``ayd-ss nmv`` loads only what the closed-form path needs.
    """
    tree = ast.parse(Path(__file__).with_suffix(".pyi").read_text(encoding="utf-8"))
    where: dict[str, str] = {}
    names: list[str] = []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module != "_version":
            for alias in node.names:
                where[alias.asname or alias.name] = "." * node.level + (node.module or "")
        elif isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            names = list(ast.literal_eval(node.value))
    return where, names


_WHERE, __all__ = _exports()

# Names that left this namespace: name -> (module that defines it, why it left). Each still
# resolves, once per access with a DeprecationWarning naming its module.
_DEPRECATED = {
    "vehicle_system": ("ayd_ss.model.vehicle", "use Vehicle.from_paper(k, c, alpha_deg).system()"),
    "grid_variances": ("ayd_ss.comfort.grid",
                       "an SI kernel (speeds in m/s, angles in radians); use nmv_many or sweep"),
    "GridVariances": ("ayd_ss.comfort.grid", "the result of grid_variances"),
    "wab_matrices": ("ayd_ss.weighting.filters", "a numpy kernel of wab; use wab"),
    "delay_block": ("ayd_ss.excitation.delays", "an SI kernel (delay in s)"),
    "wheelset_delays": ("ayd_ss.excitation.delays", "an SI kernel (delays in s)"),
    "wheelset_delay_matrices": ("ayd_ss.excitation.delays", "a numpy SI kernel (delays in s)"),
    "auto_sections": ("ayd_ss.excitation.delays", "a Padé building block"),
    "phase_error": ("ayd_ss.excitation.delays", "a Padé building block"),
}


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name], __name__), name)
        globals()[name] = value  # looked up once
        return value
    try:
        module, why = _DEPRECATED[name]
    except KeyError:
        raise AttributeError(f"module 'ayd_ss' has no attribute {name!r}") from None
    warnings.warn(f"ayd_ss.{name} is deprecated and will be removed from the top-level "
                  f"namespace: {why}; import it from {module}", DeprecationWarning, stacklevel=2)
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return sorted(set(__all__) | {"__version__"})
