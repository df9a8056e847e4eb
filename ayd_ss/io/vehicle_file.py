"""Vehicle files: a whole vehicle (parameters, carbody, points, anti-yaw damper) as TOML.

The format (every section optional; SI units, angles in degrees)::

    [parameters]              # any VehicleParameters field; omitted fields keep Table 2
    mc = 34000.0
    EI = 3.158e9

    [carbody]
    bending_modes = 1         # 0 = rigid carbody; 1..4 free-free Euler-Bernoulli modes
    damping_ratios = [0.015]  # optional, one per mode

    [[points]]                # output points of both models; default C (0), B1 (+ac), B2 (-ac)
    name = "C"
    x_m = 0.0                 # forward from the carbody centre, within the carbody
    label = "center"          # optional display name

    [anti_yaw_damper]         # optional; absent = no anti-yaw dampers
    model = "maxwell"         # a damper registry name with its parameters ...
    k = 1e7
    c = 5e5
    alpha_deg = 10.0          # mounting angle (default 10)
    # file = "fit.json"       # ... or a damper file, relative to this file

:func:`load_vehicle` reads one (``tomllib``; ``tomli`` on Python 3.10),
:func:`save_vehicle` writes one; floats are written with ``repr`` so a vehicle
round-trips exactly. Every mistake is a one-line :class:`ValueError` that names the
file, the key, the value and what is allowed.

Packaged vehicles (``reference``: the paper's car; ``manchester``: the Manchester
benchmark coach with a rigid carbody) are found with :func:`data_path` or by name
(:func:`load_vehicle` ``("manchester")``).
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
from dataclasses import fields
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from ..lateral.parameters import (
    SHARED_FIELDS,
    LateralParameters,
    lateral_parameters_from_mapping,
)
from ..model.bending import Carbody
from ..model.layout import Point
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle

__all__ = ["load_vehicle", "save_vehicle", "vehicle_to_toml", "vehicle_from_toml",
           "data_path", "packaged_vehicles"]

SECTIONS = ("parameters", "carbody", "points", "anti_yaw_damper", "lateral")

_PARAM_NOTES = {
    "mc": "carbody mass, kg",
    "Jc": "carbody pitch inertia, kg m^2",
    "mb": "bogie mass, kg",
    "Jb": "bogie pitch inertia, kg m^2",
    "EI": "carbody bending stiffness, N m^2",
    "Lc": "carbody length, m",
    "ac": "half the bogie pivot spacing, m",
    "ab": "half the bogie wheelbase, m",
    "h": "neutral fibre to anti-yaw damper brackets, m",
    "b": "bracket to secondary-suspension point, m",
    "k_secondary_bogie": "secondary stiffness per bogie (2 kzc), N/m",
    "c_secondary_bogie": "secondary damping per bogie (2 czc), N s/m",
    "k_primary_bogie": "primary stiffness per bogie (4 kzb), N/m",
    "c_primary_bogie": "primary damping per bogie (4 czb), N s/m",
    "mm": "bending modal mass of mode 1, kg (omit: from EI, mc, Lc)",
    "km": "bending modal stiffness of mode 1, N/m (omit: from EI, mc, Lc)",
    "cm": "bending modal damping of mode 1, N s/m",
}
_LATERAL_NOTES = {
    "mw": "wheelset mass, kg",
    "Iwz": "wheelset yaw inertia, kg m^2",
    "mb": "bogie-frame mass, kg (from [parameters])",
    "Ibz": "bogie-frame yaw inertia, kg m^2",
    "mc": "carbody mass, kg (from [parameters])",
    "Icz": "carbody yaw inertia, kg m^2",
    "ac": "half the bogie pivot spacing, m (from [parameters])",
    "ab": "half the bogie wheelbase, m (from [parameters])",
    "r0": "nominal wheel rolling radius, m",
    "l0": "half the contact-point distance, m",
    "conicity": "equivalent conicity, -",
    "f11": "Kalker longitudinal creep coefficient per wheel, N",
    "f22": "Kalker lateral creep coefficient per wheel, N",
    "f23": "Kalker lateral/spin coefficient per wheel, N m (0: no spin)",
    "f33": "Kalker spin coefficient per wheel, N m^2 (0: no spin)",
    "gravitational_stiffness": "add W lam / l0 per wheelset",
    "kpx": "primary longitudinal stiffness per axlebox, N/m",
    "cpx": "primary longitudinal damping per axlebox, N s/m",
    "kpy": "primary lateral stiffness per axlebox, N/m",
    "cpy": "primary lateral damping per axlebox, N s/m",
    "dp": "lateral semi-spacing of the primary axleboxes, m",
    "ksy": "secondary lateral stiffness per bogie, N/m",
    "csy": "secondary lateral damping per bogie, N s/m",
    "kspsi": "secondary yaw stiffness per bogie, N m/rad",
    "cspsi": "secondary yaw damping per bogie, N m s/rad",
    "d_a": "lateral offset of each anti-yaw damper, m",
    "Lc": "carbody length, m (from [parameters])",
}
_IDENT_EQ = re.compile(r"[A-Za-z_][A-Za-z0-9_\[\]]*=")


# -- reading ---------------------------------------------------------------------------------
def data_path(name: str) -> Path:
    """Path of a file shipped in the package's ``data`` directory.

    Works after a normal (non-editable) install too.

    Parameters
    ----------
    name : str
        Relative path inside ``ayd_ss/data``, e.g. ``"vehicles/manchester.toml"``.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> from ayd_ss import data_path
    >>> data_path("vehicles/manchester.toml").name
    'manchester.toml'
    """
    from importlib.resources import files

    root = files("ayd_ss").joinpath("data")
    target = root.joinpath(*Path(name).parts)
    if not target.is_file():
        known = ", ".join(repr(f"vehicles/{v}.toml") for v in packaged_vehicles())
        raise ValueError(f"name={name!r} is not allowed: no such packaged file; expected e.g. "
                         f"{known}")
    return Path(str(target))


def packaged_vehicles() -> list[str]:
    """Names of the vehicle files shipped with the package (``reference``, ``manchester``).

    Examples
    --------
    >>> from ayd_ss.io.vehicle_file import packaged_vehicles
    >>> packaged_vehicles()
    ['manchester', 'reference']
    """
    from importlib.resources import files

    folder = files("ayd_ss").joinpath("data", "vehicles")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _resolve(path: str | os.PathLike) -> Path:
    """A file path, or the packaged vehicle of that name when no such file exists."""
    p = Path(os.fspath(path))
    if not p.exists() and p.suffix == "" and len(p.parts) == 1 \
            and str(p) in packaged_vehicles():
        p = data_path(f"vehicles/{p}.toml")
    return p


def load_vehicle(path: str | os.PathLike):
    """Read a vehicle file.

    Parameters
    ----------
    path : str or path-like
        A TOML vehicle file, or the name of a packaged vehicle (``"reference"``,
        ``"manchester"``) when no file of that name exists.

    Returns
    -------
    Vehicle

    Raises
    ------
    ValueError
        One line naming the file, the key, the value and what is allowed: unknown keys,
        wrong types, values out of their physical range, points off the carbody, a bad
        damper, or a file that is missing or not TOML.

    Examples
    --------
    >>> from ayd_ss import load_vehicle
    >>> veh = load_vehicle("manchester")
    >>> veh.carbody.bending_modes, veh.damper is None
    (0, True)
    """
    p = _resolve(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"vehicle file {os.fspath(path)!r} does not exist: expected a TOML "
                         f"file or one of {', '.join(packaged_vehicles())}") from None
    except IsADirectoryError:
        raise ValueError(f"vehicle file {os.fspath(path)!r} is a directory: expected a TOML "
                         "file") from None
    except UnicodeDecodeError:
        raise ValueError(f"vehicle file {os.fspath(path)!r} is not allowed: expected UTF-8 "
                         "text (TOML)") from None
    return vehicle_from_toml(text, source=os.fspath(path), base_dir=p.parent)


def vehicle_from_toml(text: str, *, source: str = "<string>", base_dir=None):
    """Build a vehicle from the text of a vehicle file (see :func:`load_vehicle`).

    Parameters
    ----------
    text : str
    source : str
        Name used in error messages.
    base_dir : path-like, optional
        Directory that a damper ``file`` is relative to (default: the working directory).

    Returns
    -------
    Vehicle
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{source}: not a valid TOML file: {_one_line(exc)}") from None
    if not doc:  # nothing but blanks and comments: most likely the wrong file
        raise ValueError(f"{source}: an empty vehicle file is not allowed: expected at least "
                         "one of the sections [parameters], [carbody], [[points]], "
                         "[anti_yaw_damper] and [lateral] (an empty [parameters] table "
                         "keeps Table 2)")
    unknown = [k for k in doc if k not in SECTIONS]
    if unknown:
        raise ValueError(f"{source}: key {unknown[0]!r} is not allowed: expected the sections "
                         "[parameters], [carbody], [[points]], [anti_yaw_damper] and [lateral]")
    for key in ("parameters", "carbody", "anti_yaw_damper", "lateral"):
        if key in doc and not isinstance(doc[key], dict):
            raise ValueError(f"{source}: {key}={doc[key]!r} is not allowed: expected a table "
                             f"[{key}]")
    params = _parameters(doc.get("parameters", {}), source)
    carbody = _carbody(doc.get("carbody", {}), source)
    points = _points(doc["points"], source) if "points" in doc else None
    damper, alpha_deg = _damper(doc.get("anti_yaw_damper"), source, base_dir)
    if "lateral" in doc:  # validated here, so a bad [lateral] table fails every command alike
        _lateral(doc["lateral"], source, params)
    try:
        return Vehicle(params, damper, alpha_deg=alpha_deg, carbody=carbody, points=points)
    except ValueError as exc:
        msg = str(exc)
        if msg.startswith("alpha_deg="):
            msg = "anti_yaw_damper." + msg
        elif msg.startswith("damper="):
            msg = "anti_yaw_damper: " + msg
        raise ValueError(f"{source}: {msg}") from None


def _lateral(table: dict, source: str, params: VehicleParameters) -> LateralParameters:
    # the lateral model's masses and geometry are the vehicle's (one vehicle, one set)
    return lateral_parameters_from_mapping(table, source, vertical=params)


def load_lateral(path: str | os.PathLike, *, required: bool = True):
    """Read the lateral model of a vehicle file: its ``[lateral]`` table, with the masses
    and geometry it shares with the vertical model (``mc``, ``mb``, ``ac``, ``ab``, ``Lc``)
    from ``[parameters]`` (see :mod:`ayd_ss.lateral`). The file's ``[[points]]`` are the
    output points of both models (:meth:`ayd_ss.lateral.LateralVehicle.from_file`).

    Parameters
    ----------
    path : str or path-like
        A TOML vehicle file, or the name of a packaged vehicle.
    required : bool
        ``False``: return ``None`` for a file without a ``[lateral]`` table.

    Returns
    -------
    LateralParameters or None

    Raises
    ------
    ValueError
        The file is not a valid vehicle file, a ``[lateral]`` value contradicts
        ``[parameters]``, or (``required=True``) the file has no ``[lateral]`` table.

    Examples
    --------
    >>> from ayd_ss.io.vehicle_file import load_lateral
    >>> lat = load_lateral("reference")
    >>> lat.mc, lat.ac, lat.conicity
    (34000.0, 9.5, 0.15)
    """
    p = _resolve(path)
    vehicle = load_vehicle(p)  # the whole file is checked, not only its lateral table
    doc = tomllib.loads(p.read_text(encoding="utf-8"))
    if "lateral" not in doc:
        if not required:
            return None
        raise ValueError(f"vehicle file {os.fspath(path)!r} has no [lateral] table: expected "
                         "one for the lateral model (see ayd-ss vehicle template --name "
                         "reference)")
    return _lateral(doc["lateral"], os.fspath(path), vehicle.params)


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _prefixed(source: str, section: str, exc: ValueError) -> ValueError:
    """``file: section.key=value is not allowed: ...`` from a library message."""
    msg = _one_line(exc)
    if _IDENT_EQ.match(msg):
        return ValueError(f"{source}: {section}.{msg}")
    return ValueError(f"{source}: [{section}] {msg}")


def _parameters(table: dict, source: str) -> VehicleParameters:
    names = [f.name for f in fields(VehicleParameters)]
    values = {}
    for key, value in table.items():
        if key not in names:
            raise ValueError(f"{source}: parameters.{key}={value!r} is not allowed: unknown "
                             f"parameter; expected one of {', '.join(names)}")
        if not _is_number(value):
            raise ValueError(f"{source}: parameters.{key}={value!r} is not allowed: expected a "
                             "number (SI units)")
        values[key] = float(value)
    try:
        return VehicleParameters(**values)
    except ValueError as exc:
        raise _prefixed(source, "parameters", exc) from None


def _carbody(table: dict, source: str) -> Carbody:
    allowed = ("bending_modes", "damping_ratios")
    for key, value in table.items():
        if key not in allowed:
            raise ValueError(f"{source}: carbody.{key}={value!r} is not allowed: expected "
                             f"{' or '.join(allowed)}")
    n = table.get("bending_modes", 1)
    if isinstance(n, bool) or not isinstance(n, int):
        raise ValueError(f"{source}: carbody.bending_modes={n!r} is not allowed: expected an "
                         "integer in [0, 4] (0 = rigid carbody)")
    ratios = table.get("damping_ratios")
    if ratios is not None:
        if not isinstance(ratios, list) or not all(_is_number(z) for z in ratios):
            raise ValueError(f"{source}: carbody.damping_ratios={ratios!r} is not allowed: "
                             "expected a list of numbers, one per bending mode")
        ratios = tuple(float(z) for z in ratios)
    try:
        return Carbody(bending_modes=n, damping_ratios=ratios)
    except ValueError as exc:
        raise _prefixed(source, "carbody", exc) from None


def _points(entries: Any, source: str) -> tuple[Point, ...]:
    if not isinstance(entries, list) or not entries \
            or not all(isinstance(e, dict) for e in entries):
        raise ValueError(f"{source}: points={entries!r} is not allowed: expected one or more "
                         "[[points]] tables with name and x_m")
    out = []
    for i, entry in enumerate(entries):
        for key, value in entry.items():
            if key not in ("name", "x_m", "label"):
                raise ValueError(f"{source}: points[{i}].{key}={value!r} is not allowed: "
                                 "expected name, x_m and optionally label")
        for key in ("name", "x_m"):
            if key not in entry:
                raise ValueError(f"{source}: points[{i}] has no {key}: expected name "
                                 "(identifier) and x_m (m, forward from the carbody centre)")
        if not _is_number(entry["x_m"]):
            raise ValueError(f"{source}: points[{i}].x_m={entry['x_m']!r} is not allowed: "
                             "expected a number (m)")
        try:
            out.append(Point(entry["name"], float(entry["x_m"]), entry.get("label", "")))
        except ValueError as exc:
            raise _prefixed(source, f"points[{i}]", exc) from None
    return tuple(out)


def _damper(table: dict | None, source: str, base_dir) -> tuple[Any, float]:
    from ..dampers import damper_from_params
    from .damper_files import load_damper_file

    if table is None:
        return None, 10.0
    alpha_deg = table.get("alpha_deg", 10.0)
    if not _is_number(alpha_deg):
        raise ValueError(f"{source}: anti_yaw_damper.alpha_deg={alpha_deg!r} is not allowed: "
                         "expected a number of degrees in [0, 90]")
    rest = {k: v for k, v in table.items() if k != "alpha_deg"}
    model, file = rest.pop("model", None), rest.pop("file", None)
    if (model is None) == (file is None):
        raise ValueError(f"{source}: [anti_yaw_damper] is not allowed without exactly one of "
                         "model (a damper name, e.g. \"maxwell\") and file (a damper JSON "
                         "file); leave the section out for no anti-yaw dampers")
    try:
        if file is not None:
            if not isinstance(file, str):
                raise ValueError(f"file={file!r} is not allowed: expected a path (string)")
            if rest:
                key = next(iter(rest))
                raise ValueError(f"{key}={rest[key]!r} is not allowed with file: the damper "
                                 "file holds the parameters")
            path = Path(file)
            if base_dir is not None and not path.is_absolute():
                path = Path(base_dir) / path
            return load_damper_file(path), float(alpha_deg)
        if not isinstance(model, str):
            raise ValueError(f"model={model!r} is not allowed: expected a damper name, e.g. "
                             "\"maxwell\"")
        for key, value in rest.items():
            vals = value if isinstance(value, list) else [value]
            if not vals or not all(_is_number(v) and math.isfinite(v) for v in vals):
                raise ValueError(f"{key}={value!r} is not allowed: expected a finite number "
                                 "(or a list of them), SI units")
        try:
            return damper_from_params(model, **rest), float(alpha_deg)
        except ValueError as exc:
            msg = _one_line(exc)
            if msg.startswith("damper="):
                msg = "model=" + msg[len("damper="):]
            raise ValueError(msg) from None
    except ValueError as exc:
        raise _prefixed(source, "anti_yaw_damper", exc) from None


# -- writing ---------------------------------------------------------------------------------
def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"value={value!r} is not allowed in a vehicle file: expected a "
                             "finite number")
        return repr(value)  # shortest round-tripping form; valid TOML
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise ValueError(f"value={value!r} is not allowed in a vehicle file: expected a number, "
                     "a string or a list")


def _line(key: str, value: Any, note: str = "") -> str:
    text = f"{key} = {_toml_value(value)}"
    return f"{text:<34}# {note}" if note else text


def _lateral_lines(lateral: LateralParameters, params: VehicleParameters) -> list[str]:
    for key in SHARED_FIELDS:
        if getattr(lateral, key) != getattr(params, key):
            raise ValueError(f"lateral.{key}={getattr(lateral, key)!r} is not allowed: it "
                             f"contradicts the vehicle's {key}={getattr(params, key)!r}; "
                             "expected one set of masses and one geometry")
    # the packaged vehicle files hold this text (they are what this function writes)
    out = ["# The lateral model (ayd-ss stability, ayd-ss design; ayd_ss.lateral). Its masses",
           "# and geometry mc, mb, ac and ab are those of [parameters]; a different value",
           "# here is refused. ayd_ss.lateral.LateralParameters gives the defaults' sources.",
           "[lateral]"]
    for f in fields(LateralParameters):
        if f.name in SHARED_FIELDS:
            continue
        value = getattr(lateral, f.name)
        out.append(_line(f.name, value if isinstance(value, bool) else float(value),
                         _LATERAL_NOTES[f.name]))
    return out


def vehicle_to_toml(vehicle, lateral: LateralParameters | None = None) -> str:
    """The text of the vehicle file for ``vehicle`` (see :func:`save_vehicle`).

    Parameters
    ----------
    vehicle : Vehicle
    lateral : LateralParameters, optional
        The lateral model, written as a ``[lateral]`` table (its ``mc``, ``mb``, ``ac``,
        ``ab``, ``Lc`` must be the vehicle's; they are read from ``[parameters]``).

    Examples
    --------
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.io.vehicle_file import vehicle_from_toml, vehicle_to_toml
    >>> text = vehicle_to_toml(Vehicle())
    >>> vehicle_from_toml(text).params == Vehicle().params
    True
    """
    from .._version import __version__
    from ..dampers import DamperModel

    p, cb = vehicle.params, vehicle.carbody
    out = [
        "# ayd_ss vehicle file (TOML): SI units, angles in degrees.",
        f"# Written by ayd_ss {__version__}. Omitted [parameters] keep Table 2 of",
        "# Dumitriu & Stanica, Appl. Sci. 10, 8167 (2020). Read with ayd_ss.load_vehicle.",
        "",
        "[parameters]",
    ]
    for f in fields(VehicleParameters):
        value = getattr(p, f.name)
        if value is None:
            out.append(f"{'# ' + f.name + ' = ...':<34}# {_PARAM_NOTES[f.name]}")
        else:
            out.append(_line(f.name, float(value), _PARAM_NOTES[f.name]))
    out += ["", "[carbody]",
            _line("bending_modes", cb.bending_modes, "0 = rigid carbody; 1..4 bending modes")]
    if cb.damping_ratios is not None:
        out.append(_line("damping_ratios", list(cb.damping_ratios), "one per bending mode"))
    else:
        out.append(f"{'# damping_ratios = [...]':<34}# one per mode; default: mode 1 from cm, "
                   "higher modes at mode 1's ratio")
    out.append("")
    if vehicle.points is None:
        out += ["# Output points. Omitted: C (x_m = 0), B1 (x_m = +ac) and B2 (x_m = -ac),",
                "# which follow ac. To set your own, one table per point:",
                "# [[points]]", '# name = "C"', "# x_m = 0.0", '# label = "center"', ""]
    else:
        for pt in vehicle.points:
            out += ["[[points]]", _line("name", pt.name),
                    _line("x_m", float(pt.x_m), "m, forward from the carbody centre")]
            if pt.label:
                out.append(_line("label", pt.label))
            out.append("")
    damper = vehicle.damper
    if damper is None:
        out += ["# No [anti_yaw_damper] section: the vehicle has no anti-yaw dampers.",
                "# [anti_yaw_damper]", '# model = "maxwell"', "# k = 10000000.0",
                "# c = 500000.0", "# alpha_deg = 10.0"]
    elif isinstance(damper, DamperModel):
        out += ["[anti_yaw_damper]", _line("model", damper.kind, "see ayd_ss.dampers")]
        for key, value in damper.parameters().items():
            if isinstance(value, (list, tuple)):
                out.append(_line(key, [float(v) for v in value]))
            else:
                out.append(_line(key, float(value)))
        out.append(_line("alpha_deg", float(vehicle.alpha_deg), "mounting angle, degrees"))
    else:
        raise ValueError("damper=<user StateSpace> is not allowed in a vehicle file: expected "
                         "a registered damper model (ayd_ss.dampers) or None")
    if lateral is not None:
        out += [""] + _lateral_lines(lateral, p)
    return "\n".join(out) + "\n"


def save_vehicle(vehicle, path: str | os.PathLike, *,
                 lateral: LateralParameters | None = None) -> None:
    """Write ``vehicle`` as a TOML vehicle file that :func:`load_vehicle` reads back exactly.

    Parameters
    ----------
    vehicle : Vehicle
        Its damper must be a registered model (or ``None``); a user StateSpace cannot be
        written. Without a damper the mounting angle is not stored.
    path : str or path-like
    lateral : LateralParameters, optional
        Also write the lateral model (``[lateral]``, read back by :func:`load_lateral`).
    """
    text = vehicle_to_toml(vehicle, lateral)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
