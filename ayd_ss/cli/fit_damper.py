"""``ayd-ss fit-damper``: fit a damper model to rig data (dynamic stiffness vs frequency)."""

from __future__ import annotations

import argparse
import json
import sys

from . import _paths
from ._common import CliError, finite_float

HELP = "fit a damper model (any registered one) to rig data (CSV)"
SUSPECT_EXIT = 3
"""Exit code of a fit that cannot be right (without ``--force``)."""


def register(sub) -> None:
    from ..dampers.fitting import FIT_MODELS, SAMPLES
    from ..dampers.registry import ALIASES

    p = sub.add_parser("fit-damper", help=HELP, description=HELP + ". Exit code 3 (and no "
                       "output file) when the fit cannot be right, unless --force.")
    p.add_argument("data", metavar="DATA.csv", nargs="?", default=None,
                   help="rig data: frequency_hz and storage_stiffness_N_per_m, "
                        "loss_stiffness_N_per_m (or stiffness_magnitude_N_per_m, "
                        "loss_angle_deg); comma, semicolon or tab delimited")
    p.add_argument("--sample", choices=list(SAMPLES), default=None,
                   help="use the synthetic rig data shipped with the package instead of DATA")
    p.add_argument("--model", default="maxwell", choices=[*FIT_MODELS, *ALIASES],
                   help="model to fit (default maxwell)")
    p.add_argument("--branches", type=int, default=None, metavar="N",
                   help="Maxwell branches of gmaxwell (default 2)")
    p.add_argument("--fix", metavar="KEY=VALUE", nargs="+", default=None,
                   help="hold parameters at given values (SI), e.g. k_s=2e7 for maxwell_bushing")
    p.add_argument("--max-residual", type=finite_float, default=None, metavar="R",
                   help="largest acceptable rms relative residual (default 0.1)")
    p.add_argument("--force", action="store_true",
                   help="accept a fit that raised warnings (exit 0, write --out) and "
                        "overwrite an existing --out file that ayd-ss did not write")
    p.add_argument("--out", metavar="FITTED.json", default=None,
                   help="save the fit; use it with --damper-file in the other commands")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _fixed(items: list[str] | None) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise CliError(f"--fix {item!r} is not allowed: expected KEY=VALUE")
        try:
            out[key] = finite_float(text)
        except argparse.ArgumentTypeError as exc:
            raise CliError(f"--fix {key}={text!r} is not allowed: {exc}") from None
    return out


def run(args: argparse.Namespace) -> int:
    from .._validation import ConvergenceError
    from ..dampers.fitting import (
        MAX_RESIDUAL,
        fit_damper,
        read_damper_csv,
        sample_data_path,
        save_fit,
    )

    if (args.data is None) == (args.sample is None):
        raise CliError("DATA.csv and --sample are not allowed together or both missing: "
                       "expected exactly one")
    if args.out is not None:
        _paths.check_out_file("--out", args.out, force=args.force, ours=_paths.is_ayd_ss_json)
    path = sample_data_path(args.sample) if args.sample else args.data
    if args.sample is None:
        _paths.check_in_file("DATA.csv", path, "a rig-data CSV file")
    data = read_damper_csv(path)
    try:
        fit = fit_damper(data, args.model, branches=args.branches, fixed=_fixed(args.fix),
                         max_residual=MAX_RESIDUAL if args.max_residual is None
                         else args.max_residual)
    except ConvergenceError as exc:
        raise CliError(str(exc)) from None
    except ValueError as exc:
        msg = str(exc)
        for opt in ("branches=", "max_residual="):
            if msg.startswith(opt):
                msg = "--" + msg.replace("_", "-", 1) if opt == "max_residual=" else "--" + msg
        raise CliError(msg) from None
    for note in fit.warnings:
        print(f"warning: {note}", file=sys.stderr)
    if fit.warnings and not args.force:
        print(f"ayd-ss fit-damper: error: the {fit.kind} fit to {path} cannot be trusted "
              f"({len(fit.warnings)} warning(s) above); nothing printed or saved (--force to "
              "accept it)", file=sys.stderr)
        return SUSPECT_EXIT
    if args.out:
        try:
            save_fit(fit, args.out)
        except OSError as exc:
            raise CliError(f"--out {args.out!r} cannot be written: {exc.strerror}") from None
    if args.json:
        print(json.dumps(fit.to_dict(), allow_nan=False))
    else:
        print(f"{fit.kind} fitted to {fit.n_points} points of {path}")
        print(fit.table())
        if args.out:
            print(f"saved to {args.out} (use --damper-file {args.out})")
    return 0
