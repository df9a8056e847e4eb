"""Track files: a PSD table or a measured profile (CSV), read and fitted.

Two formats, told apart by their header (``#`` lines and blank lines are skipped):

* a PSD table, :data:`PSD_COLUMNS` ``omega_rad_per_m,psd_m2_per_rad_per_m`` (ORE B176
  convention, :mod:`ayd_ss.excitation.tabulated`), fitted by
  :func:`ayd_ss.excitation.tabulated.fit_track_psd`;
* a measured profile, :data:`PROFILE_COLUMNS` ``distance_m,irregularity_m``, whose Welch PSD is
  fitted (:func:`ayd_ss.excitation.measured.measured_spectrum`).

Errors name the file and its line (the line number in the file, comments counted).
"""

from __future__ import annotations

import csv
import re

import numpy as np

__all__ = ["PSD_COLUMNS", "PROFILE_COLUMNS", "read_psd_csv", "read_profile_csv",
           "track_csv_kind", "csv_header", "read_columns"]

PSD_COLUMNS = ("omega_rad_per_m", "psd_m2_per_rad_per_m")
"""Header of a PSD table CSV."""

PROFILE_COLUMNS = ("distance_m", "irregularity_m")
"""Header of a measured-profile CSV."""


def _rows(path):
    """``(line number, cells)`` of every line that is not blank or a comment."""
    with open(path, newline="") as fh:
        for k, line in enumerate(fh, start=1):
            if line.strip() and not line.startswith("#"):
                yield k, next(csv.reader([line]))


def csv_header(path) -> list[str]:
    """The column names of a CSV (its first line that is not blank or a comment)."""
    return [h.strip() for h in next(_rows(path), (0, []))[1]]


def track_csv_kind(path) -> str | None:
    """``"psd"`` (a PSD table), ``"profile"`` (a measured profile) or ``None``, by the header.

    Raises
    ------
    OSError
        If the file cannot be read.
    """
    header = set(csv_header(path))
    if set(PSD_COLUMNS) <= header:
        return "psd"
    if set(PROFILE_COLUMNS) <= header:
        return "profile"
    return None


def read_columns(path, columns: tuple[str, str], what: str
                 ) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Two named numeric columns of a CSV, and the file line of each row."""
    rows = _rows(path)
    first = next(rows, None)
    if first is None:
        raise ValueError(f"{what} {path} is empty: expected a header {','.join(columns)}")
    header = [h.strip() for h in first[1]]
    try:
        idx = [header.index(c) for c in columns]
    except ValueError:
        raise ValueError(f"{what} {path} has columns {header}: expected "
                         f"{', '.join(columns)}") from None
    data, lines = [], []
    for k, row in rows:
        try:
            data.append([float(row[i]) for i in idx])
        except (ValueError, IndexError):
            raise ValueError(f"{what} {path} line {k}: {row!r} is not allowed: expected two "
                             "numbers") from None
        lines.append(k)
    arr = np.array(data, dtype=float).reshape(-1, 2)
    return arr[:, 0], arr[:, 1], lines


def _in_file(exc: ValueError, what: str, path, lines: list[int]) -> ValueError:
    """A table error of :func:`fit_track_psd` restated with the file and its line numbers."""
    text = re.sub(r"\brow (\d+)\b", lambda m: f"line {lines[int(m.group(1)) - 1]}", str(exc))
    return ValueError(text if str(path) in text else f"{what} {path}: {text}")


def read_psd_csv(path, *, order: int | None = None):
    """Read a PSD table (columns :data:`PSD_COLUMNS`, ORE convention) and fit it.

    Parameters
    ----------
    path : str or path-like
        CSV with header ``omega_rad_per_m,psd_m2_per_rad_per_m`` (``#`` lines ignored).
    order : int, optional
        See :func:`ayd_ss.excitation.tabulated.fit_track_psd`.

    Returns
    -------
    TabulatedSpectrum
    """
    from ..excitation.tabulated import fit_track_psd

    om, ps, lines = read_columns(path, PSD_COLUMNS, "PSD table")
    try:
        return fit_track_psd(om, ps, order=order, name=str(path))
    except ValueError as exc:
        raise _in_file(exc, "PSD table", path, lines) from None


def read_profile_csv(path, **kwargs):
    """Read a measured profile (columns :data:`PROFILE_COLUMNS`) and fit its spectrum.

    Parameters
    ----------
    path : str or path-like
        CSV with header ``distance_m,irregularity_m``.
    **kwargs
        Passed to :func:`ayd_ss.excitation.measured.measured_spectrum`.

    Returns
    -------
    TabulatedSpectrum
    """
    from ..excitation.measured import measured_spectrum

    x, z, _ = read_columns(path, PROFILE_COLUMNS, "profile")
    return measured_spectrum(x, z, name=str(path), **kwargs)
