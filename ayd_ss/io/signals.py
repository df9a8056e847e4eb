"""Reading measured vertical-acceleration records (CSV) for the EN 12299 standard method.

File format, as data loggers and spreadsheets write it:

* a header row naming each column, then one row per sample; lines starting with ``#`` and
  blank lines are skipped;
* delimiter: comma, semicolon or tab, taken from the header row; with a semicolon or tab
  delimiter a decimal comma (``0,123``) is read as well;
* text: UTF-8 (with or without byte-order mark) or UTF-16 with a byte-order mark; any other
  encoding must be named (``encoding="cp1252"``, CLI ``--encoding``), else the reader says
  which line holds the first byte that is not UTF-8;
* units are part of the name, ``name_unit`` or ``name [unit]`` (also ``(unit)``):
  time ``time_s``, ``t [s]``, ``timestamp_s``, ``Zeit [s]`` (seconds only: every column
  whose unit is seconds, or whose name is a word for time, is a time base, checked against
  ``fs`` and never read as acceleration); acceleration ``m/s^2`` (also ``m/s2``,
  ``m/s²``, ``m·s⁻²``, ``m_per_s2``). A column whose name carries no unit can be used when
  the unit is declared with ``unit=`` (CLI ``--unit``): ``m/s^2``, ``g`` or ``mm/s^2``.
  Columns labelled ``g`` or ``mm/s^2`` are converted to m/s^2 only when that unit is
  declared as well: nothing is converted silently. Any other unit is refused.

Either a time column or ``fs`` must be given (both: they must agree). ``time_column=``
names it when its name does not say it (it must be in seconds). The time base must be
uniform (relative deviation of any step from the median step at most
:data:`TIME_TOLERANCE`). The standard method needs 60 consecutive 5-s blocks, so a record
must hold at least 300 s of samples (checked by
:func:`ayd_ss.weighting.en12299.check_record_length`).

The file is read line by line into compact arrays: a 1-hour record at 1 kHz (3.6 million
rows) needs about 110 MB above the imports (``benchmarks/bench_csv.py`` measures it).
"""

from __future__ import annotations

import array
import codecs
import csv
import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..weighting.en12299 import BLOCK_S, N_BLOCKS, _fs, check_record_length

__all__ = ["AccelerationRecord", "MAX_ACCELERATION", "MIN_DURATION_S", "TIME_TOLERANCE",
           "UNITS", "read_acceleration_csv"]

MIN_DURATION_S = BLOCK_S * N_BLOCKS
"""Shortest record the standard method accepts: 60 x 5 s = 300 s."""
TIME_TOLERANCE = 1e-3
"""Largest accepted relative deviation of a time step from the median step."""
UNITS = {"m/s^2": 1.0, "g": 9.80665, "mm/s^2": 1e-3}
"""Acceleration units that can be declared (``unit=``, ``--unit``) -> factor to m/s^2."""
MAX_ACCELERATION = 1e4
"""Largest accepted sample magnitude, m/s^2 (about 1000 g): far above any carbody or
bogie accelerometer's range, and far below where squaring a sample would overflow (so a
corrupt sample is named instead of turning the result into NaN)."""

# spellings (after normalisation: lower case, no blanks, superscripts -> ascii) -> unit
_SPELLINGS = {
    "m/s^2": "m/s^2", "m/s2": "m/s^2", "m_per_s2": "m/s^2", "m_s-2": "m/s^2", "ms-2": "m/s^2",
    "m/s**2": "m/s^2", "ms^-2": "m/s^2", "m*s^-2": "m/s^2", "m*s-2": "m/s^2",
    "m_per_s^2": "m/s^2",
    "g": "g", "g0": "g", "g_n": "g",
    "mm/s^2": "mm/s^2", "mm/s2": "mm/s^2", "mm_per_s2": "mm/s^2", "mm/s**2": "mm/s^2",
    "mm_per_s^2": "mm/s^2", "mms-2": "mm/s^2", "mm*s^-2": "mm/s^2",
}
# other units -> what to do instead (for the error message)
_WRONG_UNITS = {
    "cm_per_s2": "divide by 100 to get m/s^2", "cm/s2": "divide by 100 to get m/s^2",
    "cm/s^2": "divide by 100 to get m/s^2", "gal": "divide by 100 to get m/s^2",
    "m_per_s": "this is a velocity, not an acceleration", "m/s": "a velocity, not an acceleration",
    "mm/s": "a velocity, not an acceleration",
    "m": "this is a displacement, not an acceleration",
    "mm": "this is a displacement, not an acceleration",
    "ms": "express time in seconds", "time_ms": "express time in seconds",
}
_HINT = {"g": "multiply by 9.80665 to get m/s^2", "mm/s^2": "divide by 1000 to get m/s^2"}
_TIME_NAMES = ("time_s", "t_s", "time [s]", "t [s]", "time[s]", "t[s]", "time (s)", "t (s)",
               "seconds", "sec", "secs")
_SECONDS = ("s", "sec", "secs", "seconds")
# words for a time base (English, German, French, Spanish, Italian, Dutch, Swedish)
_TIME_WORDS = ("time", "t", "timestamp", "time_stamp", "elapsed", "elapsed_time", "zeit",
               "messzeit", "temps", "tiempo", "tempo", "tijd", "tid")
_DELIMS = {"\t": "tab", ";": "';'", ",": "','"}


@dataclass(frozen=True, eq=False)
class AccelerationRecord:
    """A uniformly sampled vertical acceleration record.

    Attributes
    ----------
    accel : numpy.ndarray
        Samples, m/s^2 (converted from the declared unit).
    fs : float
        Sample rate, Hz.
    column : str
        Header of the column read.
    t0 : float
        Time of the first sample (s), 0 without a time column.
    path : str
        Where it came from.
    unit : str
        Unit of the column in the file (``m/s^2``, ``g`` or ``mm/s^2``).
    delimiter : str
        Delimiter found (``","``, ``";"``, ``"\\t"``, or ``""`` for one column).
    decimal_comma : bool
        Whether numbers were written with a decimal comma.
    warnings : tuple of str
        Doubts about the record (also issued as :class:`UserWarning`).
    """

    accel: np.ndarray = field(repr=False)
    fs: float
    column: str
    t0: float = 0.0
    path: str = ""
    unit: str = "m/s^2"
    delimiter: str = ","
    decimal_comma: bool = False
    warnings: tuple[str, ...] = ()

    @property
    def duration(self) -> float:
        """``len(accel) / fs`` (s)."""
        return self.accel.size / self.fs


def _norm_unit(unit: str) -> str:
    u = unit.strip().lower().replace(" ", "").replace("\u00b7", "*").replace("\u22c5", "*")
    u = u.replace("\u00b2", "2").replace("\u207b", "-").replace("\u2212", "-")
    u = u.replace("/s2", "/s^2") if u.endswith("/s2") and "^" not in u else u
    return u


def _unit_of(name: str) -> tuple[str, str]:
    """Split ``name`` into (base, unit) from ``base [unit]``, ``base (unit)`` or ``base_unit``."""
    m = re.fullmatch(r"\s*(.*?)\s*[\[(]\s*(.+?)\s*[\])]\s*", name)
    if m:
        return m.group(1), m.group(2).replace(" ", "")
    low = name.strip()
    keys = {_norm_unit(u) for u in set(_SPELLINGS) | set(_WRONG_UNITS)}
    for i, ch in enumerate(low):  # the longest suffix after an underscore that is a unit
        if ch == "_" and i > 0 and _norm_unit(low[i + 1:]) in keys:
            return low[:i], low[i + 1:]
    return low, ""


def _time_kind(name: str) -> str | None:
    """``"s"`` if column ``name`` is a time base in seconds (unit ``_s``, ``[s]``, ``(s)``),
    ``"other"`` if its name is a word for time (``time``, ``timestamp``, ``Zeit``, ``elapsed``
    ...) in another unit or none, else ``None``."""
    low = name.strip().lower()
    if low in _TIME_NAMES:
        return "s"
    base, unit = _unit_of(low)
    if not unit and re.fullmatch(r".+_(s|sec|secs|seconds)", low):
        base, unit = low.rsplit("_", 1)
    if unit.lower() in _SECONDS:
        return "s"
    return "other" if base.replace(" ", "_") in _TIME_WORDS else None


def _is_time(name: str) -> bool:
    """Whether column ``name`` is a time base in seconds; a time word in another unit (or
    none) is refused: it is never an acceleration, and the time must be in seconds."""
    kind = _time_kind(name)
    if kind == "other":
        _, unit = _unit_of(name.strip().lower())
        raise ValueError(
            f"column {name!r} has time unit {unit or 'none'!r}: expected seconds "
            "(name it e.g. 'time_s' or 'time [s]', or give it with --time-column)"
        )
    return kind == "s"


def _accel_unit(name: str, declared: str | None, fname: str) -> str:
    """The unit of column ``name``, checked against the declared one."""
    _, raw = _unit_of(name)
    unit = _SPELLINGS.get(_norm_unit(raw)) if raw else None
    if raw and unit is None:
        hint = _WRONG_UNITS.get(raw.lower()) or _WRONG_UNITS.get(_norm_unit(raw))
        if hint:
            raise ValueError(f"column {name!r} of {fname} has unit {raw!r}: expected m/s^2 "
                             f"({hint}, "
                             "and name the column e.g. 'accel_z_m_per_s2')")
        raise ValueError(f"column {name!r} of {fname} has unit {raw!r}: expected an "
                         f"acceleration in one of {', '.join(UNITS)}")
    if declared is not None:
        if unit is not None and unit != declared:
            raise ValueError(f"unit={declared!r} is not allowed: column {name!r} of {fname} "
                             f"is labelled {unit!r}")
        return declared
    if unit is None:
        raise ValueError(
            f"column {name!r} of {fname} has no recognised unit: expected an acceleration in "
            "m/s^2 named "
            "like 'accel_z_m_per_s2' or 'accel_z [m/s^2]', or declare the unit with unit= "
            "(--unit m/s^2, g or mm/s^2)"
        )
    if unit != "m/s^2":
        raise ValueError(
            f"column {name!r} of {fname} has unit {raw!r}: expected m/s^2 ({_HINT[unit]}), or "
            f"declare unit={unit!r} (--unit {unit}) to have it converted"
        )
    return unit


def _declared_unit(unit: str | None) -> str | None:
    if unit is None:
        return None
    u = _SPELLINGS.get(_norm_unit(str(unit)))
    if u is None:
        raise ValueError(f"unit={unit!r} is not allowed: expected one of {', '.join(UNITS)}")
    return u


def _open_lines(p: Path, encoding: str | None):
    """Yield ``(line number, text)`` of every line; decode errors name the line."""
    with p.open("rb") as fh:
        start = fh.read(4)
    if start.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)) and encoding is None:
        with p.open(encoding="utf-16", newline="") as fh:
            i = 0
            try:
                for i, line in enumerate(fh, 1):
                    yield i, line
            except UnicodeDecodeError:
                raise ValueError(f"line {i + 1} of {p.name}: not UTF-16 text, although the "
                                 "file starts with a UTF-16 byte-order mark") from None
        return
    enc = encoding or "utf-8"
    if enc.replace("-", "").replace("_", "").lower() in ("utf8", "utf8sig"):
        enc = "utf-8-sig"
    dec = codecs.getincrementaldecoder(enc)()
    with p.open("rb") as fh:
        for i, raw in enumerate(fh, 1):
            try:
                yield i, dec.decode(raw)
            except UnicodeDecodeError as exc:
                bad = raw[exc.start:exc.start + 1]
                raise ValueError(
                    f"line {i} of {p.name}: byte 0x{bad.hex() or '??'} is not {enc} text; "
                    "name the file's encoding (encoding='cp1252', --encoding cp1252, or "
                    "'latin-1'...), or save it as UTF-8"
                ) from None


def read_acceleration_csv(
    path: str | Path,
    *,
    fs: float | None = None,
    column: str | None = None,
    unit: str | None = None,
    time_column: str | None = None,
    encoding: str | None = None,
) -> AccelerationRecord:
    """Read a vertical acceleration record from a CSV file and check it.

    Parameters
    ----------
    path : str or Path
        CSV file with a header row (see the module docstring for delimiters and units).
    fs : float, optional
        Sample rate (Hz). Required without a time column; with one, it must agree.
    column : str, optional
        Header of the acceleration column; needed only when there are several.
    unit : {"m/s^2", "g", "mm/s^2"}, optional
        Declared unit of the acceleration column; needed when its name carries none, and
        to convert a column labelled ``g`` or ``mm/s^2``. It must agree with a unit in
        the name.
    time_column : str, optional
        Header of the time column (seconds), when its name does not say it is time.
    encoding : str, optional
        Text encoding (default UTF-8, or UTF-16 when the file starts with its
        byte-order mark).

    Returns
    -------
    AccelerationRecord
        Samples in m/s^2. A record labelled m/s^2 whose mean is near 1 (it looks like g)
        or labelled g whose mean is near 9.81 gets a warning.

    Raises
    ------
    ValueError
        One line naming the file line, column or parameter: missing or unreadable file,
        undecodable bytes, wrong units, a row with the wrong number of fields (naming
        the delimiter), NaN, text or empty cells, non-uniform or non-increasing time, too
        short (< 300 s), sample rate below :data:`ayd_ss.weighting.en12299.MIN_FS_HZ`.

    Examples
    --------
    >>> import tempfile, os, numpy as np
    >>> d = tempfile.mkdtemp(); f = os.path.join(d, "a.csv")
    >>> t = np.arange(0, 300, 0.005)
    >>> np.savetxt(f, np.c_[t, 0.1 * np.sin(6 * t)], delimiter=";",
    ...            header="Zeit [s];Beschl. Z [m/s²]", comments="")
    >>> rec = read_acceleration_csv(f, time_column="Zeit [s]")
    >>> round(rec.fs, 6), rec.column, rec.delimiter
    (200.0, 'Beschl. Z [m/s²]', ';')
    """
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"path={str(path)!r} is not allowed: no such file")
    if fs is not None:
        fs = _fs(fs)
    declared = _declared_unit(unit)
    if encoding is not None:
        try:
            codecs.lookup(encoding)
        except (LookupError, TypeError):
            raise ValueError(f"encoding={encoding!r} is not allowed: not a known text "
                             "encoding") from None
    try:
        return _read(p, fs, column, declared, time_column, encoding)
    except OSError as exc:
        raise ValueError(f"path={str(path)!r} is not allowed: {exc.strerror}") from None


def _split_header(text: str) -> tuple[list[str], str]:
    for d in ("\t", ";", ","):
        if d in text:
            break
    else:
        d = ""
    if not d:
        return [text.strip()], d
    try:
        return [h.strip() for h in next(csv.reader([text], delimiter=d))], d
    except csv.Error as exc:  # e.g. a field longer than the csv module's limit
        raise ValueError(f"malformed CSV ({exc})") from None


def _read(p, fs, column, declared, time_column, encoding) -> AccelerationRecord:
    lines = _open_lines(p, encoding)
    hline, header_text = next(((i, x) for i, x in lines
                                if x.strip() and not x.lstrip().startswith("#")), (0, ""))
    if not hline:
        raise ValueError(f"path={str(p)!r} is not allowed: the file has no header row")
    header_text = header_text.lstrip("\ufeff")
    try:
        header, delim = _split_header(header_text.rstrip("\r\n"))
    except ValueError as exc:
        raise ValueError(f"line {hline} of {p.name}: {exc}") from None
    if any(_looks_numeric(h) for h in header):
        raise ValueError(
            f"line {hline} of {p.name} is not a header: expected column names with units, "
            "e.g. 'time_s,accel_z_m_per_s2'"
        )
    # every column in seconds is a time base: never read as acceleration
    if time_column is None:
        time_cols = [i for i, h in enumerate(header) if _is_time(h)]
    else:  # the other time bases (whatever their unit) are left out
        time_cols = [i for i, h in enumerate(header) if h != time_column and _time_kind(h)]
    if time_column is not None:
        if time_column not in header:
            raise ValueError(f"time_column={time_column!r} is not allowed: expected one of "
                             f"{', '.join(map(repr, header))}")
        tcol = header.index(time_column)
        _, tunit = _unit_of(time_column)
        if tunit and tunit.lower() not in _SECONDS:
            raise ValueError(f"time_column={time_column!r} is not allowed: its unit is "
                             f"{tunit!r}, expected seconds")
    else:
        if len(time_cols) > 1:
            raise ValueError(f"{p.name} has {len(time_cols)} time columns "
                             f"({', '.join(repr(header[i]) for i in time_cols)}): expected at "
                             "most one (choose one with time_column= / --time-column)")
        tcol = time_cols[0] if time_cols else None
    data_cols = [i for i in range(len(header)) if i != tcol and i not in time_cols]
    if column is not None:
        if column in header and header.index(column) not in data_cols:
            raise ValueError(f"column={column!r} is not allowed: it is a time column (in "
                             "seconds), not an acceleration; expected one of "
                             f"{', '.join(repr(header[i]) for i in data_cols)}")
        if column not in header:
            raise ValueError(
                f"column={column!r} is not allowed: expected one of "
                f"{', '.join(repr(header[i]) for i in data_cols)}"
            )
        acol = header.index(column)
    elif len(data_cols) == 1:
        acol = data_cols[0]
    else:
        raise ValueError(
            f"column=None is not allowed: {p.name} has {len(data_cols)} data columns "
            f"({', '.join(repr(header[i]) for i in data_cols)}); choose one with --column"
            + ("" if tcol is not None else
               ", and if one of them is the time (in seconds), name it with --time-column")
        )
    unit = _accel_unit(header[acol], declared, p.name)
    a, t, dec_comma = _read_rows(lines, p.name, header, delim, acol, tcol)
    if a.size == 0:
        raise ValueError(f"{p.name} has no data rows after the header (line {hline})")

    t0 = 0.0
    if t is not None:
        if t.size < 2:
            raise ValueError(f"{p.name} has {t.size} samples: expected at least 2")
        dt = np.diff(t)
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            i = bad[0] + 1
            line = _line_of(p, encoding, hline, i)
            raise ValueError(
                f"line {line} of {p.name}: time {t[i]:g} s does not increase "
                f"(previous {t[i - 1]:g} s)"
            )
        med = float(np.median(dt))
        dt -= med
        np.abs(dt, out=dt)  # in place: a long record must not need many copies
        worst = int(np.argmax(dt))
        if dt[worst] > TIME_TOLERANCE * med:
            dt = np.diff(t[worst:worst + 2])
            line = _line_of(p, encoding, hline, worst + 1)
            raise ValueError(
                f"line {line} of {p.name}: non-uniform time base, step "
                f"{dt[0]:.6g} s against the median {med:.6g} s (allowed relative "
                f"deviation {TIME_TOLERANCE:g}; resample to a uniform rate first)"
            )
        fs_t = (t.size - 1) / (t[-1] - t[0])
        if fs is not None and abs(fs - fs_t) > TIME_TOLERANCE * fs:
            raise ValueError(
                f"fs={fs:g} Hz is not allowed: the time column of {p.name} gives {fs_t:.6g} Hz"
            )
        if fs is None:
            try:
                fs = _fs(fs_t)
            except ValueError as exc:
                raise ValueError(f"the time column of {p.name} gives {exc}") from None
        t0 = float(t[0])
        del t, dt
    elif fs is None:
        raise ValueError(
            f"fs=None is not allowed: {p.name} has no time column (a column in seconds, e.g. "
            "'time_s' or 'Zeit [s]'); give the sample rate with --fs, or name the time column "
            "with --time-column"
        )
    check_record_length(a.size, fs, name=f"{p.name}: len(samples)")
    if UNITS[unit] != 1.0:
        a *= UNITS[unit]
    big = np.flatnonzero(np.abs(a) > MAX_ACCELERATION)
    if big.size:
        k = int(big[0])
        raise ValueError(
            f"line {_line_of(p, encoding, hline, k)} of {p.name}, column {header[acol]!r}: "
            f"{a[k] / UNITS[unit]:g} {unit} is not allowed: expected a sample of at most "
            f"{MAX_ACCELERATION:g} m/s^2 in magnitude (about 1000 g)")
    notes = []
    mean = float(np.mean(a))
    if unit == "m/s^2" and abs(abs(mean) - 1.0) < 0.1:
        notes.append(f"column {header[acol]!r} of {p.name} is labelled m/s^2 but its mean is "
                     f"{mean:.3g} m/s^2, close to 1 g: if it is in g, declare --unit g")
    if unit == "g" and abs(abs(mean) / 9.80665 - 9.81) < 0.5:
        notes.append(f"column {header[acol]!r} of {p.name} is declared in g but its mean is "
                     f"{mean / 9.80665:.3g} g, close to 9.81: if it is in m/s^2, declare "
                     "--unit m/s^2")
    for note in notes:
        warnings.warn(note, UserWarning, stacklevel=3)
    return AccelerationRecord(accel=a, fs=float(fs), column=header[acol], t0=t0, path=str(p),
                              unit=unit, delimiter=delim, decimal_comma=dec_comma,
                              warnings=tuple(notes))


def _read_rows(lines, fname, header, delim, acol, tcol):
    """Parse the data rows into float arrays (8 bytes a value, no per-row objects kept)."""
    acc = array.array("d")
    tim = array.array("d") if tcol is not None else None
    ncol = len(header)
    need = max(acol, -1 if tcol is None else tcol) + 1
    dec_comma = None  # decided on the first data row
    for lineno, text in lines:
        body = text.strip()
        if not body or body.startswith("#"):
            continue
        if delim and '"' in body:
            try:
                cells = next(csv.reader([body], delimiter=delim))
            except csv.Error as exc:
                raise ValueError(f"line {lineno} of {fname}: malformed CSV ({exc})") from None
        else:
            cells = body.split(delim) if delim else [body]
        if len(cells) != ncol and not (len(cells) >= need and len(cells) < ncol):
            raise ValueError(_field_count_message(fname, lineno, len(cells), ncol, delim, body))
        if dec_comma is None:
            dec_comma = delim != "," and any("," in c for c in cells) and \
                not any("." in c for c in cells)
        acc.append(_cell(cells, acol, lineno, header[acol], fname, delim, dec_comma))
        if tim is not None:
            tim.append(_cell(cells, tcol, lineno, header[tcol], fname, delim, dec_comma))
    # views on the arrays' buffers, no copy
    a = np.frombuffer(acc, dtype=float)
    t = None if tim is None else np.frombuffer(tim, dtype=float)
    return a, t, bool(dec_comma)


def _line_of(p: Path, encoding, hline: int, k: int) -> int:
    """File line of data row ``k`` (from 0), by reading the file again (error path only)."""
    n = -1
    for lineno, text in _open_lines(p, encoding):
        body = text.strip()
        if lineno > hline and body and not body.startswith("#"):
            n += 1
            if n == k:
                return lineno
    return -1  # pragma: no cover


def _field_count_message(fname, lineno, got, ncol, delim, body) -> str:
    name = _DELIMS.get(delim, "none")
    msg = (f"line {lineno} of {fname} has {got} field(s) but the header has {ncol} "
           f"(delimiter {name}, from the header)")
    if delim == "," and got > ncol:
        msg += ": are these decimal commas? With decimal commas use ';' or tab as delimiter"
    else:
        others = [_DELIMS[d] for d in _DELIMS if d != delim and d in body]
        if others:
            msg += f": this row uses {' and '.join(others)} instead"
    return msg


def _looks_numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _cell(cells, col, lineno, name, fname, delim, dec_comma) -> float:
    if col >= len(cells) or not cells[col].strip():
        raise ValueError(f"line {lineno} of {fname}, column {name!r}: empty cell")
    text = cells[col].strip()
    try:
        v = float(text.replace(",", ".") if dec_comma else text)
    except ValueError:
        raise ValueError(
            f"line {lineno} of {fname}, column {name!r}: {text!r} is not a number"
            + _why(text, delim, dec_comma)
        ) from None
    if not math.isfinite(v):
        raise ValueError(
            f"line {lineno} of {fname}, column {name!r}: {text!r} is not finite "
            "(NaN or infinite samples are not allowed)"
        )
    return v


def _why(text: str, delim: str, dec_comma: bool) -> str:
    for d, label in _DELIMS.items():
        if d != delim and d in text and not (d == "," and dec_comma):
            if d == "," and _looks_numeric(text.replace(",", ".")):
                return (" (a decimal comma, but the first data row has none: write all rows "
                        "alike)")
            return f" (it holds {label}, but the delimiter from the header is " \
                f"{_DELIMS.get(delim, 'none')})"
    if dec_comma and "." in text:
        return " (decimal point in a file with decimal commas)"
    return ""
