"""The study report: NMV_z against speed, PSDs, eigenfrequencies and optimal damping.

:func:`build_report` computes the study with :func:`ayd_ss.studies.sweep` and
:func:`ayd_ss.table3` on the low-quality track (A = 1.080e-6 rad m) for a base vehicle
(default: the paper's reference vehicle, which makes the report a reproduction of the
paper's Figs 3-15 and Table 3; any other vehicle gets the same figures at the points of
its description) and writes, as each is made (an interruption keeps what is written):

- ``fig03_psd_C.png`` ... ``fig15_alpha_effect.png``, PNG figures (not with ``quick``);
- ``fig00_model_layout.png``, the side view of the report's vehicle (not with ``quick``);
- ``table3.csv``, ``table3.md`` (optimal damping) and ``eigenfrequencies.csv``/``.md``
  (carbody modes without anti-yaw dampers);
- for the reference vehicle, the blow-off study of nonlinear anti-yaw dampers
  (:func:`ayd_ss.studies.blow_off_study.blow_off_study` with the settings' ``blow_off_*``):
  ``blow_off.csv``/``.md``, ``data/blow_off_study.json`` and Figs 19-20 (NMV_z and hunting
  speed against the blow-off velocity; the bifurcation curves);
- ``data/*.nc``, the sweep datasets behind the figures (NetCDF);
- ``report.md`` and ``report.html``, an index with one-line captions and links to every
  file, headed by the provenance: ayd_ss version, git commit, Python and library
  versions, date, the command and its arguments, the vehicle and its parameter table;
- ``.ayd_ss-report.json``, the list of files the report owns: a rerun replaces them and
  removes those it no longer writes (e.g. Figs 16-17 of an earlier run with a user
  damper); a file of the same name that the report did not write is not overwritten
  unless ``force=True``.

The package's rooms: :mod:`~ayd_ss.studies.report.settings` (grids, constants, file names),
:mod:`~ayd_ss.studies.report.study` (the datasets), :mod:`~ayd_ss.studies.report.figures`
(one function per figure), :mod:`~ayd_ss.studies.report.files` (ownership, provenance) and
:mod:`~ayd_ss.studies.report.html` (the index pages).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from ..._threads import one_blas_thread
from .._workers import process_pool, stop_pool
from . import figures as F
from . import study
from .files import (
    ReportFiles,
    provenance,
    report_conflicts,
    write_blow_off,
    write_eigenfrequencies,
)
from .html import write_index
from .settings import (
    BLOW_OFF_FIGURE,
    FIGURES,
    INDEX_FILES,
    LATERAL_FIGURES,
    LAYOUT_FIGURE,
    MANIFEST,
    PER_POINT,
    USER_FIGURES,
    ReportResult,
    ReportSettings,
    damper_text,
    index_labels,
    point_figures,
)

__all__ = ["ReportSettings", "ReportResult", "build_report", "report_conflicts", "FIGURES",
           "USER_FIGURES", "LATERAL_FIGURES", "LAYOUT_FIGURE", "BLOW_OFF_FIGURE", "MANIFEST"]


@one_blas_thread  # small matrices throughout: BLAS threads only contend
def build_report(
    out_dir: str | os.PathLike,
    *,
    quick: bool = False,
    settings: ReportSettings | None = None,
    jobs: int | None = None,
    progress: bool | None = None,
    damper=None,
    vehicle=None,
    command: str | None = None,
    force: bool = False,
    index: str = "nmv",
) -> ReportResult:
    """Compute the study and write figures, tables and the index to ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Created if needed; the report's own files from an earlier run are replaced and
        those this run does not write again are removed.
    quick : bool
        Coarse grids and no figures (:meth:`ReportSettings.quick`), for smoke tests.
    settings : ReportSettings, optional
        Overrides ``quick``.
    jobs : int, optional
        Worker processes for the sweeps (default all cores; 1: this process only).
    progress : bool, optional
        A progress bar over the steps (default: when stderr is a terminal).
    damper : DamperModel or control.StateSpace, optional
        A user damper model: the report then adds Figs 16-17, its NMV_z versus speed and
        its PSD at 300 km/h (alpha = 10 deg) beside the paper's reference Maxwell damper
        (k = 1e7 N/m, c = 5e5 N s/m) and the vehicle without anti-yaw dampers.
    vehicle : Vehicle, optional
        The base vehicle whose anti-yaw dampers and angle the study varies (default: the
        paper's reference vehicle). Every figure shows every output point of its
        description.
    command : str, optional
        The command line to record in the provenance header (the CLI passes its own);
        default: this Python call.
    force : bool
        Overwrite files with the report's names that the report did not write.
    index : str
        The ride index of the comfort-versus-speed figures (Figs 10-13, 15, 16), a name of
        :data:`ayd_ss.comfort.indices.RIDE_INDICES` (default ``"nmv"``); each is computed
        with its own weighting, labelled with its symbol and unit, and named in the
        provenance. Table 3 and Fig. 14 stay the paper's NMV_z optimum.

    Returns
    -------
    ReportResult
        The files written (in order), their captions, the Table 3 object, elapsed
        seconds, and the stale files removed.

    Raises
    ------
    ValueError
        ``out_dir`` is a file, or holds files with the report's names that it did not
        write (without ``force``).
    KeyboardInterrupt
        After the workers are stopped; the files written so far are complete.
    """
    from tqdm.auto import tqdm

    from ...model.vehicle import Vehicle

    t0 = time.perf_counter()
    lab = index_labels(index)  # validates index first
    st = settings or (ReportSettings.quick() if quick else ReportSettings())
    quick = settings is None and quick or not st.figures
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"out_dir={str(out)!r} is not allowed: it is a file; expected a "
                         "directory")
    default_vehicle = vehicle is None
    base = Vehicle() if vehicle is None else vehicle
    if not isinstance(base, Vehicle):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected an ayd_ss Vehicle")
    points = tuple(str(p.name) for p in base.description.points)
    conflicts = [] if force else report_conflicts(out, points)
    if conflicts:
        more = f" (and {len(conflicts) - 1} more)" if len(conflicts) > 1 else ""
        raise ValueError(f"out_dir={str(out)!r} is not allowed: it holds {conflicts[0].name}"
                         f"{more} that this report did not write; expected a new or "
                         "report-only directory (force=True overwrites)")
    if command is None:
        command = (f"build_report({str(out)!r}, quick={quick}, jobs={jobs}, damper="
                   f"{damper_text(damper)!r}, vehicle={'default' if default_vehicle else 'user'}"
                   f"{'' if index == 'nmv' else f', index={index!r}'})")
    prov = provenance(command, base, default_vehicle, st, quick)
    prov["index"] = lab["provenance"]
    (out / "data" if st.data else out).mkdir(parents=True, exist_ok=True)
    res = ReportResult(out)
    files = ReportFiles(out, res, st)
    speeds, freqs, c_grid = st.speeds(), st.freqs(), st.c_grid()
    ctx = F.FigureContext(points, lab, speeds, st.speed_step_kmh, st.n_c)
    draw = st.figures

    show = progress if progress is not None else sys.stderr.isatty()
    blow = default_vehicle and len(st.blow_off_v0) > 0  # the study models the paper's coach
    steps = ["eigenfrequencies", "PSD sweeps", "Figs 3-9", "Fig 6", "speed sweeps",
             "Figs 10-13, 15", "Table 3", "Fig 14", "index"]
    if damper is not None:
        from ...dampers import law_statespace

        law_statespace(damper, what="damper")  # fail before any work is done
        steps.insert(-1, "Figs 16-17 (user damper)")
    if blow:
        steps.insert(-1, "blow-off study, Figs 19-20")
    bar = tqdm(total=len(steps), desc="report", unit="step", disable=not show, leave=False)
    nworkers = jobs or os.cpu_count() or 1
    pool = process_pool(nworkers) if nworkers > 1 else None
    sw = {"executor": pool, "jobs": 1 if pool is None else None, "progress": False,
          "vehicle": base}

    def step(name):
        bar.set_postfix_str(name)
        bar.update(1)

    try:
        modes = study.eigenfrequencies(base)
        write_eigenfrequencies(files, modes, default_vehicle)
        if draw:
            who = "the paper's coach" if default_vehicle else "the report's vehicle (Provenance)"
            files.figure(list(LAYOUT_FIGURE)[0], F.layout_figure(base, who))
        step(steps[0])

        psd = study.psd_sweeps(freqs, sw)
        for name, ds in psd.items():
            files.data(ds, f"{name}.nc")
        step(steps[1])
        if draw:
            for fname, point in zip(point_figures(points, list(FIGURES)[:3], PER_POINT[0]),
                                    points):
                files.figure(fname, F.psd_at_point(psd["psd_k_c"], psd["psd_no_ayd"], point,
                                                   ctx))
            for fname, (name, hue, what) in F.PSD_BY.items():
                files.figure(fname, F.psd_by_parameter(psd[name], psd["psd_no_ayd"], hue,
                                                       what, ctx))
        step(steps[2])

        modal = study.modal_sweep(c_grid, sw)
        files.data(modal, "modal_k_c.nc")
        if draw:
            f0 = {m.name: m.damped_hz for m in modes}
            files.figure("fig06_eigenfrequencies.png",
                         F.eigenfrequencies_versus_c(modal, f0, c_grid, ctx))
        step(steps[3])

        sp, sp0 = study.speed_sweeps(speeds, index, sw)
        files.data(sp, "nmv_speed_k_c_alpha.nc")
        files.data(sp0, "nmv_speed_no_ayd.nc")
        step(steps[4])
        if draw:
            for fname, point in zip(point_figures(points, list(FIGURES)[7:10], PER_POINT[1]),
                                    points):
                files.figure(fname, F.index_versus_speed(sp, sp0, point, ctx))
            files.figure("fig13_nmv_reduction.png", F.index_reduction(sp, sp0, ctx))
            files.figure("fig15_alpha_effect.png", F.alpha_effect(sp, ctx))
        step(steps[5])

        t3 = study.optimum_table(base, default_vehicle)
        res.table3 = t3
        files.wrote(t3.to_csv(out / "table3.csv"))
        (out / "table3.md").write_text(t3.to_markdown())
        files.wrote(out / "table3.md")
        step(steps[6])

        vc = study.nmv_versus_c(c_grid, sw)
        files.data(vc, "nmv_vs_c_300kmh.nc")
        if draw:
            files.figure("fig14_nmv_vs_c.png", F.nmv_versus_c(vc, t3, c_grid, ctx))
        step(steps[7])

        if draw and default_vehicle:  # the shipped coach's lateral model
            files.figure("fig18_stability_comfort.png",
                         F.design_map_figure(study.design_map_data()))

        if damper is not None:
            user, user_psd = study.user_damper_sweeps(damper, speeds, freqs, index, sw)
            files.data(user, "nmv_speed_user_damper.nc")
            files.data(user_psd, "psd_user_damper.nc")
            if draw:
                label = damper_text(damper)
                files.figure("fig16_user_damper_nmv.png",
                             F.user_damper_index(user, sp, sp0, label, ctx))
                files.figure("fig17_user_damper_psd.png",
                             F.user_damper_psd(user_psd, psd["psd_no_ayd"], label, ctx))
            step(steps[-3 if blow else -2])

        if blow:
            bo = study.blow_off(st)
            res.blow_off = bo
            write_blow_off(files, bo)
            if draw:
                fig19, fig20 = BLOW_OFF_FIGURE
                files.figure(fig19, F.blow_off_figure(bo))
                files.figure(fig20, F.bifurcation_figure(bo))
            step(steps[-2])

        write_index(out, res, t3, modes, prov, quick, default_vehicle)
        files.written.update(INDEX_FILES)
        step(steps[-1])
    except KeyboardInterrupt:
        if pool is not None:
            stop_pool(pool)
            pool = None
        raise
    finally:
        bar.close()
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    files.finish()
    res.seconds = time.perf_counter() - t0
    return res


def _tradeoff_figure(out: Path, st, wrote) -> None:
    """Fig. 18 alone: the design map drawn into ``out`` (``wrote(path, caption)`` records
    it)."""
    from .files import save_png

    fig, caption = F.design_map_figure(study.design_map_data())
    save_png(fig, out / "fig18_stability_comfort.png", st.dpi)
    wrote(out / "fig18_stability_comfort.png", caption)
