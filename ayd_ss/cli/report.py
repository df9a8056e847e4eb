"""``ayd-ss report``: regenerate the paper's figures (3-15), Table 3 and an index."""

from __future__ import annotations

import argparse
import sys

from ._common import CliError

HELP = "reproduce the paper: Figs 3-15 (PNG), Table 3 (CSV, Markdown), report.md/.html"


def register(sub) -> None:
    p = sub.add_parser("report", help=HELP, description=HELP)
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--quick", action="store_true",
                   help="coarse grids (a smoke test in seconds, not a faithful reproduction)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes (default: all cores; 1 runs in this process)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..report import build_report

    if args.jobs is not None and args.jobs < 1:
        raise CliError(f"--jobs={args.jobs} is not allowed: expected an integer >= 1")
    try:
        res = build_report(args.out, quick=args.quick, jobs=args.jobs,
                           progress=False if args.no_progress else None)
    except KeyboardInterrupt:
        sys.stderr.write(f"ayd-ss report: interrupted; the files already written in "
                         f"{args.out} are complete; re-run to finish\n")
        return 130
    pngs = sum(p.suffix == ".png" for p in res.files)
    print(f"wrote {len(res.files)} files ({pngs} figures) to {args.out} in {res.seconds:.1f} s; "
          f"open {args.out}/report.html")
    return 0
