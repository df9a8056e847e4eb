"""Sweep checkpoints: one ``.npz`` per finished task in ``<out>.parts/``, beside a manifest
keyed by the grid's hash, so an interrupted sweep resumes."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from ...io.sweep_store import atomic_write as _atomic_write

SWEEP_FORMAT = 3
"""Version of the checkpoint and dataset layout (part of the grid hash)."""


def parts_dir(out: str | os.PathLike) -> Path:
    """The checkpoint directory of a sweep writing to ``out``: ``<out>.parts``.

    Raises
    ------
    ValueError
        For a path without a file name (``""``, ``"."``, ``"/"``, ``"dir/.."``) or an
        existing directory: the parts would land outside the target.
    """
    out = _out_file(out)
    return out.with_name(out.name + ".parts")


def _out_file(out) -> Path:
    """``out`` as a file path, refused when it names no file (one-line ValueError)."""
    text = os.fspath(out)
    path = Path(text)
    if not str(text).strip() or path.name in ("", ".", "..") or str(text).endswith(os.sep):
        raise ValueError(f"out={str(text)!r} is not allowed: expected a file path such as "
                         "'results.nc'")
    if path.is_dir():
        raise ValueError(f"out={str(text)!r} is not allowed: it is a directory; expected a "
                         "file path such as 'results.nc'")
    return path


def _save_chunk(parts: Path, i: int, data: dict, run_id: str) -> None:
    def write(tmp):
        with open(tmp, "wb") as fh:
            np.savez(fh, run_id=np.array(run_id), **data)

    _atomic_write(_part_path(parts, i), write)


def _load_chunk(path: Path, keys=None) -> dict[str, np.ndarray]:
    """The arrays of a part (only ``keys`` when given: an npz member is read on access)."""
    with np.load(path, allow_pickle=False) as z:
        return {key: z[key] for key in z.files if key != "run_id" and (keys is None
                                                                      or key in keys)}


def _clear_parts(parts: Path) -> None:
    if parts.is_dir():
        # a run killed mid-write leaves its temporary files (.chunk-*.npz.tmp-*) behind too
        for pattern in ("chunk-*.npz", ".chunk-*.npz.tmp-*", ".manifest.json.tmp-*"):
            for p in parts.glob(pattern):
                p.unlink(missing_ok=True)
        (parts / "manifest.json").unlink(missing_ok=True)
        try:
            parts.rmdir()
        except OSError:  # someone else's file in there: leave the directory
            pass


def _part_path(parts: Path, i: int) -> Path:
    return parts / f"chunk-{i:05d}.npz"


_PART_KEYS = frozenset({"vw", "vu", "psd", "freq", "zeta", "status_code", "modal_code",
                        "status_text"})


def _open_parts(parts: Path, grid_hash: str, n_chunks: int, resume: bool,
                run_id: str) -> set[int]:
    """The finished tasks found in ``parts`` (their data stay on disk)."""
    manifest = parts / "manifest.json"
    done: set[int] = set()
    if parts.is_dir():
        ok = False
        if resume and manifest.exists():
            try:
                ok = json.loads(manifest.read_text()).get("grid_hash") == grid_hash
            except (OSError, ValueError):
                ok = False
        if ok:
            for p in sorted(parts.glob("chunk-*.npz")):
                i = int(p.stem.split("-")[1])
                try:
                    with np.load(p, allow_pickle=False) as z:  # reads the index only
                        if not _PART_KEYS <= set(z.files) or not 0 <= i < n_chunks:
                            raise ValueError("not a part of this sweep")
                    done.add(i)
                except Exception:  # a damaged part (should not happen: writes are atomic)
                    p.unlink()
        else:
            _clear_parts(parts)
    parts.mkdir(parents=True, exist_ok=True)
    info = {"grid_hash": grid_hash, "n_chunks": n_chunks, "format": SWEEP_FORMAT, "runs": []}
    if done and manifest.exists():
        info = json.loads(manifest.read_text())
    info["runs"].append({"run_id": run_id, "resumed": sorted(done)})
    _atomic_write(manifest, lambda tmp: tmp.write_text(json.dumps(info, indent=1)))
    return done
