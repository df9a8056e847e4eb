"""Output-path checks shared by every subcommand, made before any work is done.

- ``--out ""`` (or blanks) is refused;
- a directory where a file is expected (or a path without a file name: ``.``, ``/``,
  ``dir/``, ``dir/..``) is refused, so nothing (e.g. a ``.parts`` checkpoint directory)
  is written beside the target, outside it;
- a file where a directory is expected is refused;
- the parent of a file must be an existing directory (or creatable under an existing one);
- an existing file that ``ayd_ss`` did not write is not overwritten without ``--force``;
- an input file must exist and be a file: a directory is named as a directory.

Each refusal is a :class:`~ayd_ss.cli._common.CliError`: one stderr line, exit code 2.
"""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Callable
from pathlib import Path

from ._common import CliError

__all__ = ["add_force_option", "check_out_file", "check_out_dir", "check_in_file",
           "is_ayd_ss_netcdf", "is_ayd_ss_json"]


def add_force_option(p: argparse.ArgumentParser) -> None:
    """``--force``: overwrite an existing output that ayd_ss did not write."""
    p.add_argument("--force", action="store_true",
                   help="overwrite an existing output file that ayd-ss did not write")


def _nonempty(option: str, value) -> str:
    text = "" if value is None else os.fspath(value)
    if not text.strip():
        raise CliError(f"{option}={text!r} is not allowed: expected a path")
    return text


def _parent_ok(option: str, text: str, path: Path) -> None:
    # the nearest existing ancestor must be a directory (a file there can hold nothing)
    anc = path.parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if anc.exists() and not anc.is_dir():
        raise CliError(f"{option}={text} is not allowed: {anc} is a file, not a directory; "
                       "expected a path in a directory")
    if anc.exists() and not os.access(anc, os.W_OK | os.X_OK):
        raise CliError(f"{option}={text} is not allowed: {anc} is not writable; expected a "
                       "writable directory")


def check_out_file(option: str, value, *, force: bool = False,
                   ours: Callable[[Path], bool] | None = None) -> Path:
    """Check an output *file* path before computing; return it as a Path.

    Parameters
    ----------
    option : str
        The option's name for messages, e.g. ``"--out"``.
    value : str or path
    force : bool
        Allow overwriting an existing file that ``ours`` does not recognise.
    ours : callable, optional
        ``ours(path) -> bool``: the existing file was written by ayd_ss (may be replaced).
        Without it every existing file needs ``force``.

    Raises
    ------
    CliError
        One line naming the option and the value.
    """
    text = _nonempty(option, value)
    path = Path(text)
    if path.name in ("", ".", "..") or text.endswith(("/", os.sep)) or path.is_dir():
        raise CliError(f"{option}={text} is not allowed: it is a directory; expected a file "
                       "path such as results.nc")
    _parent_ok(option, text, path)
    if path.exists() or path.is_symlink():
        if not path.is_file():
            raise CliError(f"{option}={text} is not allowed: it exists and is not a regular "
                           "file; expected a file path")
        if not force and not (ours is not None and ours(path)):
            raise CliError(f"{option}={text} is not allowed: the file exists and was not "
                           "written by ayd-ss; expected a new path (or --force to overwrite)")
    return path


def check_in_file(option: str, value, what: str = "a CSV file") -> Path:
    """Check an input *file* path before reading it; return it as a Path.

    A directory, a missing path and a path that is neither are each said as what they are
    (a reader's own "cannot be read" or "no such file" would misname a directory).
    """
    text = _nonempty(option, value)
    path = Path(text)
    if path.is_dir():
        raise CliError(f"{option}={text} is not allowed: it is a directory; expected {what}")
    if not path.exists():
        raise CliError(f"{option}={text} is not allowed: no such file; expected {what}")
    if not path.is_file():
        raise CliError(f"{option}={text} is not allowed: it is not a regular file; expected "
                       f"{what}")
    return path


def check_out_dir(option: str, value) -> Path:
    """Check an output *directory* path before computing; return it as a Path."""
    text = _nonempty(option, value)
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise CliError(f"{option}={text} is not allowed: it is a file; expected a directory")
    _parent_ok(option, text, path / "x")
    return path


def is_ayd_ss_netcdf(path: Path) -> bool:
    """The file is a NetCDF dataset written by :func:`ayd_ss.studies.sweep.save_sweep`."""
    try:
        from ..studies.sweep import open_sweep

        with open_sweep(path) as ds:  # lazily: only the attributes are read
            return str(ds.attrs.get("title", "")).startswith("ayd_ss ")
    except Exception:  # not NetCDF, damaged, unreadable: not ours
        return False


def is_ayd_ss_json(path: Path) -> bool:
    """The file is a JSON damper file (``{"model": ..., "params": {...}}``) of ayd_ss."""
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError, UnicodeDecodeError):
        return False
    return isinstance(data, dict) and "model" in data and isinstance(data.get("params"), dict)
