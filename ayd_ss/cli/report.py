"""``ayd-ss report``: regenerate the paper's figures (3-15), Table 3 and an index.

The output directory is checked before any work (:mod:`ayd_ss.cli._paths`); the index
records the command line, the ayd_ss version, the date and the vehicle's parameters.
"""

from __future__ import annotations

import argparse
import shlex
import sys

from . import _paths
from ._common import (
    CliError,
    add_index_option,
    add_vehicle_file_option,
    damper_from_args,
    vehicle_file_from_args,
)

HELP = ("reproduce the paper: Figs 3-15 (PNG), Table 3 (CSV, Markdown), report.md/.html, with "
        "the model drawing and (reference vehicle) the blow-off study of nonlinear anti-yaw "
        "dampers")


def register(sub) -> None:
    p = sub.add_parser("report", help=HELP, description=HELP)
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--quick", action="store_true",
                   help="coarse grids, no figures, the blow-off study at two velocities (a "
                        "smoke test in seconds, not a faithful reproduction)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes (default: all cores; 1 runs in this process)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    g = p.add_argument_group("user damper (adds Figs 16-17 beside the paper's Maxwell damper)")
    g.add_argument("--damper", metavar="NAME", default=None,
                   help="damper model name, e.g. zener, maxwell_bushing, gmaxwell")
    g.add_argument("--damper-param", nargs="+", action="extend", metavar="KEY=VALUE",
                   default=None, help="parameters of --damper (SI units)")
    g.add_argument("--damper-file", metavar="PATH", default=None,
                   help="a saved damper or fit result (JSON)")
    add_vehicle_file_option(p)
    add_index_option(p, "the index of the comfort-versus-speed figures; Table 3 stays NMV_z")
    _paths.add_force_option(p)
    # damper_from_args also reads the vehicle options that report does not take
    p.set_defaults(func=run, no_ayd=False, k=1e7, c=5e5)


def run(args: argparse.Namespace) -> int:
    from ..studies.report import build_report, report_conflicts

    out = _paths.check_out_dir("--out", args.out)
    if args.jobs is not None and args.jobs < 1:
        raise CliError(f"--jobs={args.jobs} is not allowed: expected an integer >= 1")
    damper = None
    if args.damper or args.damper_file or args.damper_param:
        damper = damper_from_args(args)
    vehicle = _base_vehicle(args)
    points = [p.name for p in vehicle.description.points] if vehicle is not None else None
    conflicts = [] if args.force else report_conflicts(out, *([points] if points else []))
    if conflicts:
        more = f" (and {len(conflicts) - 1} more)" if len(conflicts) > 1 else ""
        raise CliError(f"--out={args.out} is not allowed: it holds {conflicts[0].name}{more} "
                       "that ayd-ss report did not write; expected a new or report-only "
                       "directory (or --force to overwrite)")
    try:
        res = build_report(out, quick=args.quick, jobs=args.jobs,
                           progress=False if args.no_progress else None, damper=damper,
                           vehicle=vehicle, command=command_line(args), force=True,
                           index=args.index)
    except KeyboardInterrupt:
        sys.stderr.write(f"ayd-ss report: interrupted; the files already written in "
                         f"{args.out} are complete; re-run to finish\n")
        return 130
    pngs = sum(p.suffix == ".png" for p in res.files)
    print(f"wrote {len(res.files)} files ({pngs} figures) to {args.out} in {res.seconds:.1f} s; "
          f"open {args.out}/report.html")
    return 0


def _base_vehicle(args: argparse.Namespace):
    """The base vehicle of the report: ``--vehicle FILE``, or ``None`` (the reference
    vehicle)."""
    return vehicle_file_from_args(args)


def command_line(args: argparse.Namespace) -> str:
    """The ``ayd-ss report`` command line these arguments stand for (for the provenance)."""
    parts = ["ayd-ss", "report", "--out", str(args.out)]
    for flag, on in (("--quick", args.quick), ("--no-progress", args.no_progress),
                     ("--force", args.force)):
        if on:
            parts.append(flag)
    for opt, value in (("--jobs", args.jobs), ("--damper", args.damper),
                       ("--damper-file", args.damper_file),
                       ("--vehicle", getattr(args, "vehicle", None)),
                       ("--index", None if getattr(args, "index", "nmv") == "nmv"
                        else args.index)):
        if value is not None:
            parts += [opt, str(value)]
    if args.damper_param:
        parts += ["--damper-param", *args.damper_param]
    return shlex.join(parts)
