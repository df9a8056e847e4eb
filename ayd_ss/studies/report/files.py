"""The report's files: which it owns (the manifest), how each is written (atomically), and
its provenance (who made it, when, from what)."""

from __future__ import annotations

import csv
import dataclasses
import datetime as _dt
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from ..._version import __version__
from ..sweep import save_sweep
from .settings import (
    BLOW_OFF_DATA,
    BLOW_OFF_FIGURE,
    DATA_FILES,
    FIGURES,
    INDEX_FILES,
    LATERAL_FIGURES,
    LAYOUT_FIGURE,
    MANIFEST,
    PARAMETERS,
    PER_POINT,
    TABLE_FILES,
    USER_FIGURES,
    ReportResult,
    point_file,
)


def planned(point_names) -> set[str]:
    """Every file name a report for these points may write (relative to its directory)."""
    names = set(TABLE_FILES) | set(INDEX_FILES) | set(USER_FIGURES)
    names |= {f"data/{n}" for n in DATA_FILES}
    names |= set(FIGURES) | set(LATERAL_FIGURES) | set(LAYOUT_FIGURE) | set(BLOW_OFF_FIGURE)
    names |= {point_file(f, p) for f in PER_POINT for p in point_names}
    return names


def owned(out: Path) -> set[str]:
    """Files (relative names) an earlier report wrote into ``out``."""
    try:
        doc = json.loads((out / MANIFEST).read_text())
        return {str(n) for n in doc.get("files", []) if isinstance(n, str)}
    except (OSError, ValueError, AttributeError):
        pass
    # a report written before the manifest existed: its index says so
    try:
        if (out / "report.md").read_text()[:40].startswith("# ayd_ss report"):
            return {n for n in planned(("C", "B1", "B2")) if (out / n).is_file()}
    except (OSError, UnicodeDecodeError):
        pass
    return set()


def report_conflicts(out_dir: str | os.PathLike, point_names=("C", "B1", "B2")) -> list[Path]:
    """Existing files in ``out_dir`` that the report would overwrite but did not write.

    Examples
    --------
    >>> import tempfile
    >>> from ayd_ss.studies.report import report_conflicts
    >>> report_conflicts(tempfile.mkdtemp())
    []
    """
    out = Path(out_dir)
    if not out.is_dir():
        return []
    mine = owned(out)
    return sorted(out / n for n in planned(point_names) - mine
                  if (out / n).exists() or (out / n).is_symlink())


def write_manifest(out: Path, names) -> None:
    tmp = out / f".{MANIFEST}.tmp-{os.getpid()}"
    tmp.write_text(json.dumps({"format": 1, "ayd_ss_version": __version__,
                               "files": sorted(names)}, indent=1))
    os.replace(tmp, out / MANIFEST)


def save_png(fig, path: Path, dpi: int) -> None:
    """Write ``fig`` to ``path`` atomically and close it."""
    import matplotlib.pyplot as plt

    tmp = path.with_name(f".{path.stem}.tmp-{os.getpid()}.png")
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    os.replace(tmp, path)


class ReportFiles:
    """The files of one report run: each written file is recorded in the manifest at once,
    so an interrupted run still owns what it wrote."""

    def __init__(self, out: Path, res: ReportResult, st):
        self.out, self.res, self.st = out, res, st
        self.owned_before = owned(out)
        self.written: set[str] = set()

    def wrote(self, path: Path, caption: str | None = None) -> None:
        self.res.files.append(path)
        self.written.add(path.relative_to(self.out).as_posix())
        write_manifest(self.out, self.owned_before | self.written)
        if caption is not None:
            self.res.captions[path.name] = caption

    def data(self, ds, name: str) -> None:
        """``data/<name>`` (NetCDF), when the settings keep the data."""
        if self.st.data:
            self.wrote(save_sweep(ds, self.out / "data" / name))

    def figure(self, name: str, fig_caption) -> None:
        """Save a ``(figure, caption)`` pair as ``name``."""
        fig, caption = fig_caption
        _save(fig, self.out / name, self.st.dpi)
        self.wrote(self.out / name, caption)

    def finish(self) -> None:
        """Remove the report's own stale files and write the final manifest."""
        out = self.out
        for name in sorted(self.owned_before - self.written):
            path = out / name
            if path.is_file():
                path.unlink()
                self.res.removed.append(path)
        if not self.st.data and (out / "data").is_dir() and not any((out / "data").iterdir()):
            (out / "data").rmdir()  # emptied of stale data above
        write_manifest(out, self.written)


def _save(fig, path: Path, dpi: int) -> None:
    # looked up at call time: the one place a figure goes to disk
    save_png(fig, path, dpi)


EIG_COLUMNS = ("mode", "damped_frequency_hz", "natural_frequency_hz", "damping_ratio")
EIG_HEADERS = ("Mode", "Damped frequency (Hz)", "Natural frequency (Hz)", "Damping ratio (-)")


def write_eigenfrequencies(files: ReportFiles, modes, default_vehicle: bool) -> str:
    """``eigenfrequencies.csv`` and ``.md``; returns the Markdown table."""
    out = files.out
    with open(out / "eigenfrequencies.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(EIG_COLUMNS)
        w.writerows([(m.name, repr(m.damped_hz), repr(m.natural_hz), repr(m.damping_ratio))
                     for m in modes])
    files.wrote(out / "eigenfrequencies.csv")
    paper = (" (paper: bounce 1.17 Hz, pitch 1.46 Hz, bending 8 Hz)"
             if default_vehicle else "")
    md = [f"Carbody eigenfrequencies without anti-yaw dampers{paper}", "",
          "| " + " | ".join(EIG_HEADERS) + " |", "|:---|---:|---:|---:|"]
    md += [f"| {m.name} | {m.damped_hz:.3f} | {m.natural_hz:.3f} | {m.damping_ratio:.4f} |"
           for m in modes]
    (out / "eigenfrequencies.md").write_text("\n".join(md) + "\n")
    files.wrote(out / "eigenfrequencies.md")
    return "\n".join(md)


BLOW_OFF_COLUMNS = ("v0_m_per_s", "nmv_C", "nmv_B1", "nmv_B2", "estimated_error",
                    "hunting_speed_kmh", "blow_off_force_N", "feasible")
BLOW_OFF_HEADERS = ("Blow-off velocity v0 (m/s)", "NMV_z at C (-)", "NMV_z at B1 (-)",
                    "NMV_z at B2 (-)", "Estimated error of the equivalent linearisation (%)",
                    "Hunting speed, {} mm perturbation (km/h)", "Blow-off force c1 v0 (kN)",
                    "In the design range")


def blow_off_rows(bo) -> list[tuple[str, ...]]:
    """The blow-off study's rows as the report shows them (readable units)."""
    rows = []
    for i, v in enumerate(bo.v0):
        h = bo.hunting_speed_kmh[i]
        rows.append((f"{v:.4g}", *(f"{bo.nmv[p][i]:.3f}" for p in ("C", "B1", "B2")),
                     f"{100 * bo.estimated_error[i]:.1f}",
                     "none up to the search limit" if not np.isfinite(h) else f"{h:.1f}",
                     f"{1e-3 * bo.blow_off_force_N[i]:.2f}", "yes" if bo.feasible[i] else "no"))
    return rows


def blow_off_headers(bo) -> tuple[str, ...]:
    mm = bo.settings.get("perturbation_mm")
    return tuple(h.format(f"{mm:g}") for h in BLOW_OFF_HEADERS)


def blow_off_range_text(bo) -> str:
    """The design range in one sentence, with the constraints that set it."""
    s = bo.settings
    cap = ("" if s.get("max_blow_off_force_N") is None
           else f", blow-off force <= {1e-3 * s['max_blow_off_force_N']:g} kN")
    rng = bo.design_range
    found = ("none on this grid" if rng is None
             else f"v0 from {rng[0]:.4g} to {rng[1]:.4g} m/s")
    return (f"Design range (NMV_z <= {s['nmv_limit']:g} at C, B1 and B2, hunting speed for a "
            f"{s['perturbation_mm']:g} mm perturbation >= {s['min_hunting_speed_kmh']:g} "
            f"km/h{cap}): {found}.")


def write_blow_off(files: ReportFiles, bo) -> str:
    """``blow_off.csv`` (full precision), ``blow_off.md`` and, with the data kept,
    ``data/blow_off_study.json`` (:meth:`BlowOffStudy.to_dict`); returns the Markdown."""
    out = files.out
    with open(out / "blow_off.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(BLOW_OFF_COLUMNS)
        for i, v in enumerate(bo.v0):
            w.writerow([repr(float(v)), *(repr(float(bo.nmv[p][i])) for p in ("C", "B1", "B2")),
                        repr(float(bo.estimated_error[i])), repr(float(bo.hunting_speed_kmh[i])),
                        repr(float(bo.blow_off_force_N[i])), bool(bo.feasible[i])])
    files.wrote(out / "blow_off.csv")
    md = md_table(blow_off_headers(bo), blow_off_rows(bo), ["---:"] * 7 + [":---"])
    md += ["", blow_off_range_text(bo)]
    (out / "blow_off.md").write_text("\n".join(md) + "\n")
    files.wrote(out / "blow_off.md")
    if files.st.data:
        path = out / "data" / BLOW_OFF_DATA
        path.write_text(json.dumps(bo.to_dict(), indent=1))
        files.wrote(path)
    return "\n".join(md)


def md_table(headers, rows, align) -> list[str]:
    """A Markdown table (``align``: one ``:---`` or ``---:`` per column)."""
    out = ["| " + " | ".join(headers) + " |", "|" + "|".join(align) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return out


def git_commit() -> str | None:
    """The commit of the ayd_ss source tree (with ``+dirty`` for local changes), or None
    when it is not a git checkout or git is missing."""
    root = Path(__file__).resolve().parents[3]
    if not (root / ".git").exists():
        return None
    try:
        run = dict(cwd=root, capture_output=True, text=True, timeout=5, check=True)
        sha = subprocess.run(["git", "rev-parse", "HEAD"], **run).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               **run).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{sha}{'+dirty' if dirty else ''}" if sha else None


def versions() -> str:
    """Python and the numerical libraries the results depend on."""
    from importlib.metadata import PackageNotFoundError, version

    parts = [f"Python {sys.version.split()[0]}"]
    for name in ("numpy", "scipy", "control", "xarray", "matplotlib"):
        try:
            parts.append(f"{name} {version(name)}")
        except PackageNotFoundError:
            parts.append(f"{name} not installed")
    return ", ".join(parts)


def _param_rows(vehicle) -> list[tuple[str, str, str, object]]:
    """(name, description, unit, value) of each field of the vehicle's parameters."""
    params = getattr(vehicle, "params", None)
    if params is None or not dataclasses.is_dataclass(params):
        return []
    rows = []
    for f in dataclasses.fields(params):
        text, unit = PARAMETERS.get(f.name, (f.name, "SI"))
        rows.append((f.name, text, unit, getattr(params, f.name)))
    return rows


def provenance(command: str, vehicle, default_vehicle: bool, st, quick: bool) -> dict:
    """Who made the report, when, from what (text pieces for report.md and report.html)."""
    points = [(str(p.name), float(p.xi)) for p in vehicle.description.points]
    return {
        "version": __version__,
        "commit": git_commit() or "not a git checkout",
        "versions": versions(),
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        "command": command,
        "vehicle": ("the paper's reference vehicle (Dumitriu & Stanica 2020, Table 2)"
                    if default_vehicle else vehicle_label(vehicle)),
        "points": ", ".join(f"{n} (xi = {x:+g} m)" for n, x in points),
        "params": _param_rows(vehicle),
        "grids": (f"speeds {st.speed_range_kmh[0]:g}-{st.speed_range_kmh[1]:g} km/h step "
                  f"{st.speed_step_kmh:g} km/h; PSD 0-20 Hz step {st.f_step_hz:g} Hz; "
                  f"{st.n_c}-point log c grids" + ("; --quick: coarse grids, no figures"
                                                   if quick else "")),
    }


def vehicle_label(vehicle) -> str:
    """One line saying which vehicle: carbody model, output points and anti-yaw damper (the
    file it came from is in the recorded command)."""
    from ...dampers.registry import damper_label

    n = vehicle.carbody.bending_modes
    body = "rigid carbody" if n == 0 else f"carbody with {n} bending mode(s)"
    damper = "none" if vehicle.damper is None else damper_label(vehicle.damper)
    return (f"user vehicle: {body}, {len(vehicle.description.points)} output points, "
            f"anti-yaw damper of the file: {damper}")
