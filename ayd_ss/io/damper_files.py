"""Damper files (JSON), rig-data files (CSV) and fit files (JSON).

:func:`save_damper_file` writes a damper model or a fit as JSON and
:func:`load_damper_file` reads it back (``ayd-ss fit-damper`` writes such files; a vehicle
file's ``[anti_yaw_damper] file = ...`` names one).
:func:`read_damper_csv` reads rig data in either form (storage and loss stiffness, or
magnitude and loss angle) into a :class:`~ayd_ss.dampers.rig_data.DamperData`,
:func:`write_damper_csv` writes it, :func:`save_fit` writes a
:class:`~ayd_ss.dampers.fitting.FitResult` atomically as strict JSON, and
:func:`sample_data_path` finds the rig data shipped with the package.
"""

from __future__ import annotations

import csv
import json
import math
import os
import tempfile
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np

from ..dampers._base import DamperModel
from ..dampers.fitting import FitResult
from ..dampers.registry import damper_from_params
from ..dampers.rig_data import DamperData

__all__ = ["load_damper_file", "save_damper_file", "read_damper_csv", "write_damper_csv",
           "save_fit", "sample_data_path", "SAMPLES"]

FREQ = "frequency_hz"
STORAGE = "storage_stiffness_N_per_m"
LOSS = "loss_stiffness_N_per_m"
MAG = "stiffness_magnitude_N_per_m"
ANGLE = "loss_angle_deg"

SAMPLES = {"maxwell": "synthetic_maxwell.csv", "zener": "synthetic_zener.csv",
           "gmaxwell": "synthetic_gmaxwell.csv"}
"""Rig data shipped with the package: name -> file in ``ayd_ss/data``."""

def sample_data_path(name: str) -> Path:
    """Path of a rig-data sample shipped inside the package (works after any install).

    Parameters
    ----------
    name : {"maxwell", "zener", "gmaxwell"}
        Model the synthetic data were made from (2 % noise; the recipe is in the file).

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> from ayd_ss.io.damper_files import read_damper_csv, sample_data_path
    >>> len(read_damper_csv(sample_data_path("zener")))
    30
    """
    key = {"generalized_maxwell": "gmaxwell"}.get(name, name)
    if key not in SAMPLES:
        raise ValueError(f"name={name!r} is not allowed: expected one of "
                         f"{', '.join(map(repr, SAMPLES))}")
    res = files("ayd_ss") / "data" / SAMPLES[key]
    path = Path(str(res))
    if not path.is_file():  # e.g. a zipped install
        raise ValueError(f"sample {name!r} is not available as a file at {path}")
    return path


def _cell(text: str, col: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise ValueError(f"{where}: {col}={text.strip()!r} is not allowed: expected a finite "
                         "number")
    return value


def read_damper_csv(path: str | os.PathLike) -> DamperData:
    """Read rig data from a CSV file.

    The header names ``frequency_hz`` and either ``storage_stiffness_N_per_m`` and
    ``loss_stiffness_N_per_m``, or ``stiffness_magnitude_N_per_m`` and
    ``loss_angle_deg``; other columns are ignored. The delimiter (comma, semicolon or
    tab) is the header row's; with a semicolon or tab a decimal comma is read as well.
    Lines starting with ``#`` and blank lines are skipped. Rows are numbered as lines of
    the file, from 1 (as a spreadsheet shows them).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    DamperData

    Raises
    ------
    ValueError
        Naming the file and row: a missing column, a missing, non-numeric or non-finite
        cell, a frequency that is not > 0, a negative magnitude, or a loss angle outside
        ``[-180, 180]`` degrees.

    Examples
    --------
    >>> from importlib.resources import files
    >>> from ayd_ss.io.damper_files import read_damper_csv
    >>> data = read_damper_csv(files("ayd_ss") / "data" / "synthetic_maxwell.csv")
    >>> len(data)
    30
    """
    name = os.fspath(path)
    try:
        fh = open(path, newline="", encoding="utf-8-sig")
    except FileNotFoundError:
        raise ValueError(f"damper data file {name!r} does not exist") from None
    except OSError as exc:  # a directory, no permission...
        raise ValueError(f"damper data file {name!r} cannot be read: {exc.strerror}") from None
    reader = csv.reader([])
    try:
        with fh:
            # the delimiter of the header row, as for acceleration records: comma,
            # semicolon or tab (then a decimal comma is read as well)
            lines = list(fh)
            head = next((x for x in lines if x.strip() and not x.lstrip().startswith("#")), "")
            delim = next((d for d in ("\t", ";") if d in head), ",")
            reader = csv.reader(lines, delimiter=delim)
            rows = [(i, r if delim == "," else [c.replace(",", ".") for c in r])
                    for i, r in enumerate(reader, 1)
                    if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    except UnicodeDecodeError:
        raise ValueError(f"{name}: not UTF-8 text: expected a CSV file") from None
    except csv.Error as exc:  # e.g. a field longer than the csv module's limit
        raise ValueError(f"{name}, row {reader.line_num}: malformed CSV ({exc})") from None
    if not rows:
        raise ValueError(f"{name}: no header row: expected columns {FREQ} and either "
                         f"{STORAGE}, {LOSS} or {MAG}, {ANGLE}")
    hline, header = rows[0]
    cols = {c.strip(): j for j, c in enumerate(header)}
    if FREQ in cols and STORAGE in cols and LOSS in cols:
        wanted, polar = (FREQ, STORAGE, LOSS), False
    elif FREQ in cols and MAG in cols and ANGLE in cols:
        wanted, polar = (FREQ, MAG, ANGLE), True
    else:
        have = STORAGE in cols or LOSS in cols or not (MAG in cols or ANGLE in cols)
        need = (FREQ, STORAGE, LOSS) if have else (FREQ, MAG, ANGLE)
        missing = [c for c in need if c not in cols]
        raise ValueError(f"{name}, row {hline} (header): missing column {missing[0]!r}: "
                         f"expected {FREQ} and either {STORAGE}, {LOSS} or {MAG}, {ANGLE}")
    out = np.empty((len(rows) - 1, 3))
    for n, (line, cells) in enumerate(rows[1:]):
        where = f"{name}, row {line}"
        for j, col in enumerate(wanted):
            k = cols[col]
            if k >= len(cells) or not cells[k].strip():
                raise ValueError(f"{where}: {col} is missing: expected a finite number")
            out[n, j] = _cell(cells[k], col, where)
        f, a, b = out[n]
        if f <= 0:
            raise ValueError(f"{where}: {FREQ}={f:g} is not allowed: expected a finite "
                             "value > 0 Hz")
        if polar and a < 0:
            raise ValueError(f"{where}: {MAG}={a:g} is not allowed: expected a value >= 0")
        if polar and not -180.0 <= b <= 180.0:
            raise ValueError(f"{where}: {ANGLE}={b:g} is not allowed: expected degrees in "
                             "[-180, 180]")
    if out.shape[0] == 0:
        raise ValueError(f"{name}: no data rows after the header (row {hline})")
    if polar:
        return DamperData.from_magnitude_angle(out[:, 0], out[:, 1], out[:, 2], source=name)
    return DamperData(out[:, 0], out[:, 1], out[:, 2], source=name)


def write_damper_csv(data: DamperData, path: str | os.PathLike, *, polar: bool = False,
                     comment: str = "") -> None:
    """Write rig data as CSV (storage/loss, or magnitude/loss angle with ``polar=True``)."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        for line in comment.splitlines():
            fh.write(f"# {line}\n")
        w = csv.writer(fh, lineterminator="\n")
        if polar:
            w.writerow([FREQ, MAG, ANGLE])
            rows = zip(data.frequency_hz, data.magnitude, data.loss_angle_deg)
        else:
            w.writerow([FREQ, STORAGE, LOSS])
            rows = zip(data.frequency_hz, data.storage, data.loss)
        for r in rows:
            w.writerow([f"{v:.10g}" for v in r])


def save_fit(fit: FitResult, path: str | os.PathLike) -> None:
    """Write a fit as strict JSON, atomically: the file is complete or untouched.

    The document is built and serialised first (``allow_nan=False``), written to a
    temporary file beside ``path`` and renamed over it.

    Parameters
    ----------
    fit : FitResult
    path : str or path-like

    Raises
    ------
    OSError
        If the directory cannot be written (``path`` is then unchanged).
    """
    text = json.dumps(fit.to_dict(), indent=2, allow_nan=False) + "\n"
    _write_text_atomic(path, text)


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
    >>> from ayd_ss.dampers import Maxwell
    >>> from ayd_ss.io.damper_files import load_damper_file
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
