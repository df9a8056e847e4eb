"""Damper models by name, and damper files (JSON) for the CLI and saved fits."""

from __future__ import annotations

from dataclasses import MISSING, fields
from typing import Any

from .._validation import one_of
from ._base import DamperModel
from .blow_off import BlowOffDamper, TableDamper
from .bushing import MaxwellBushing
from .generalized_maxwell import GeneralizedMaxwell
from .inerter import InerterSpringDamper
from .kelvin_voigt import KelvinVoigt
from .maxwell import Maxwell
from .zener import Zener

__all__ = ["DAMPER_MODELS", "ALIASES", "damper_class", "damper_from_params", "damper_label"]

DAMPER_MODELS: dict[str, type[DamperModel]] = {
    cls.kind: cls
    for cls in (KelvinVoigt, Maxwell, Zener, MaxwellBushing, GeneralizedMaxwell,
                InerterSpringDamper, BlowOffDamper, TableDamper)
}
"""Registry name -> model class."""

ALIASES = {"kv": "kelvin_voigt", "gmaxwell": "generalized_maxwell",
           "inerter": "inerter_spring_damper", "sls": "zener", "blow_off": "bilinear",
           "table": "damper_table"}
"""Short names accepted everywhere a model name is."""


def damper_label(damper: DamperModel) -> str:
    """One-line description of a model, e.g. ``maxwell k=1e+07, c=500000``."""
    parts = []
    for key, value in damper.parameters().items():
        if isinstance(value, (list, tuple)):
            value = "[" + ", ".join(f"{v:g}" for v in value) + "]"
        else:
            value = f"{value:g}"
        parts.append(f"{key}={value}")
    return f"{damper.kind} " + ", ".join(parts)


def damper_class(name: str) -> type[DamperModel]:
    """The model class registered under ``name`` (or an alias)."""
    key = ALIASES.get(name, name) if isinstance(name, str) else name
    if key not in DAMPER_MODELS:
        one_of("damper", name, list(DAMPER_MODELS) + list(ALIASES))  # raises
    return DAMPER_MODELS[key]


def parameter_names(name: str) -> list[str]:
    """Deprecated. Parameter keys of a model; for ``generalized_maxwell`` ``k0, k1, c1, ...``."""
    from .._validation import warn_deprecated

    warn_deprecated("ayd_ss.dampers.registry.parameter_names",
                    "use dataclasses.fields(damper_class(name))")
    cls = damper_class(name)
    if cls is GeneralizedMaxwell:
        return ["k0", "k1", "c1", "k2", "c2", "..."]
    return [f.name for f in fields(cls)]


def _gmaxwell_params(params: dict[str, Any]) -> dict[str, Any]:
    # Accept k=[...], c=[...] or the flat CLI form k1=..., c1=..., k2=...
    flat = {k: v for k, v in params.items() if k not in ("k0", "k", "c")}
    if not flat:
        return params
    if "k" in params or "c" in params:
        raise ValueError("generalized_maxwell parameters mix k/c lists with k1, c1, ...: "
                         "expected one form")
    idx: dict[str, dict[int, Any]] = {"k": {}, "c": {}}
    for key, value in flat.items():
        head, num = key[:1], key[1:]
        if head not in idx or not num.isdigit() or int(num) < 1:
            raise ValueError(f"generalized_maxwell parameter {key!r} is not allowed: expected "
                             "k0 and k1, c1, k2, c2, ...")
        idx[head][int(num)] = value
    n = max(max(idx["k"], default=0), max(idx["c"], default=0))
    for head in ("k", "c"):
        missing = [f"{head}{i}" for i in range(1, n + 1) if i not in idx[head]]
        if missing:
            raise ValueError(f"generalized_maxwell with {n} branches is missing "
                             f"{', '.join(missing)}")
    return {"k0": params.get("k0", 0.0), "k": [idx["k"][i] for i in range(1, n + 1)],
            "c": [idx["c"][i] for i in range(1, n + 1)]}


def damper_from_params(name: str, **params: Any) -> DamperModel:
    """Build a registered model from keyword parameters.

    Parameters
    ----------
    name : str
        ``kelvin_voigt``, ``maxwell``, ``zener``, ``maxwell_bushing``,
        ``generalized_maxwell`` or ``inerter_spring_damper`` (aliases: ``kv``, ``sls``,
        ``gmaxwell``, ``inerter``).
    **params
        The model's parameters (SI units). ``generalized_maxwell`` takes ``k0`` and either
        ``k=[...], c=[...]`` or ``k1, c1, k2, c2, ...``.

    Returns
    -------
    DamperModel

    Examples
    --------
    >>> from ayd_ss.dampers import damper_from_params
    >>> damper_from_params("maxwell", k=2e7, c=3e5)
    Maxwell(k=20000000.0, c=300000.0)
    """
    cls = damper_class(name)
    if cls is GeneralizedMaxwell:
        params = _gmaxwell_params(params)
    names = [f.name for f in fields(cls)]
    unknown = [k for k in params if k not in names]
    if unknown:
        raise ValueError(f"{cls.kind} parameter {unknown[0]!r} is not allowed: expected "
                         f"{', '.join(names)}")
    required = [f.name for f in fields(cls)
                if f.default is MISSING and f.default_factory is MISSING]
    missing = [f for f in required if f not in params]
    if cls is GeneralizedMaxwell and "k0" in missing:
        params = {"k0": 0.0, **params}
        missing.remove("k0")
    if missing:
        raise ValueError(f"{cls.kind} needs parameter(s) {', '.join(missing)}: expected "
                         f"{', '.join(names)}")
    return cls(**params)


def __getattr__(name: str):
    # The damper-file reader and writer that lived here (load_damper_file,
    # save_damper_file) are in ayd_ss.io.damper_files, which sits above the dampers;
    # looked up on first use so that the old import paths keep working.
    if name in ("load_damper_file", "save_damper_file", "_write_text_atomic"):
        from ..io import damper_files

        return getattr(damper_files, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
