"""Damper models by name, and damper files (JSON) for the CLI and saved fits."""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import MISSING, fields
from pathlib import Path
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

__all__ = ["DAMPER_MODELS", "ALIASES", "damper_class", "damper_from_params", "damper_label",
           "load_damper_file", "save_damper_file", "parameter_names"]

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
    """Parameter keys of a model; for ``generalized_maxwell`` they read ``k0, k1, c1, ...``."""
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


def _write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` atomically: the file is complete or untouched.

    The text goes to a temporary file beside ``path`` (same directory, so the rename
    cannot cross file systems), is flushed to disk and renamed over ``path`` with
    :func:`os.replace`; on any failure the temporary file is removed and ``path`` keeps
    its previous content.

    Raises
    ------
    OSError
        If the directory cannot be written (``path`` is then unchanged).
    """
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp",
                               dir=target.parent if str(target.parent) else ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_damper_file(model_or_fit: Any, path: str | os.PathLike) -> None:
    """Write a damper model, or a :class:`~ayd_ss.dampers.FitResult`, as JSON, atomically.

    The file holds ``{"model": name, "params": {...}}`` and, for a fit, a ``"fit"``
    object (standard errors, residual). :func:`load_damper_file` reads both. The document
    is serialised first (strict JSON), then written to a temporary file beside ``path``
    and renamed over it: an existing file is replaced whole or left as it was.

    Parameters
    ----------
    model_or_fit : DamperModel or FitResult
    path : str or path-like

    Raises
    ------
    ValueError
        If ``model_or_fit`` is neither, or does not serialise to strict JSON (e.g. a
        non-finite parameter); ``path`` is then unchanged.
    OSError
        If the directory cannot be written (``path`` is then unchanged).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from ayd_ss.dampers import Maxwell, load_damper_file
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_damper_file(Maxwell(k=1e7, c=5e5), pathlib.Path(d) / "ayd.json")
    ...     load_damper_file(pathlib.Path(d) / "ayd.json")
    Maxwell(k=10000000.0, c=500000.0)
    """
    if isinstance(model_or_fit, DamperModel):
        doc = model_or_fit.to_dict()
    elif hasattr(model_or_fit, "to_dict") and hasattr(model_or_fit, "model"):
        doc = model_or_fit.to_dict()
    else:
        raise ValueError(f"model_or_fit={model_or_fit!r} is not allowed: expected a "
                         "DamperModel or a FitResult")
    try:
        text = json.dumps(doc, indent=2, allow_nan=False) + "\n"
    except (TypeError, ValueError) as exc:
        raise ValueError(f"model_or_fit={model_or_fit!r} is not allowed: it does not "
                         f"serialise to strict JSON ({exc})") from None
    _write_text_atomic(path, text)


def load_damper_file(path: str | os.PathLike) -> DamperModel:
    """Read a damper file written by :func:`save_damper_file` (or ``ayd-ss fit-damper``).

    Raises
    ------
    ValueError
        If the file is missing, is not JSON, or does not describe a registered model.
    """
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except FileNotFoundError:
        raise ValueError(f"damper file {os.fspath(path)!r} does not exist") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        msg = str(exc).splitlines()[0]
        raise ValueError(f"damper file {os.fspath(path)!r} is not valid JSON: {msg}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("model"), str) \
            or not isinstance(doc.get("params"), dict):
        raise ValueError(f"damper file {os.fspath(path)!r} is not allowed: expected an object "
                         'with "model" (a name) and "params" (an object)')
    params = doc["params"]
    for key, value in params.items():
        vals = value if isinstance(value, list) else [value]
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                   and math.isfinite(v) for v in vals):
            raise ValueError(f"damper file {os.fspath(path)!r}: parameter {key}={value!r} is "
                             "not allowed: expected finite numbers")
    try:
        return damper_from_params(doc["model"], **params)
    except ValueError as exc:
        raise ValueError(f"damper file {os.fspath(path)!r}: {exc}") from None
