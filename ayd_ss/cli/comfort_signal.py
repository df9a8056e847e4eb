"""``ayd-ss comfort-from-signal``: EN 12299 NMV_z and Cc from a measured acceleration record."""

from __future__ import annotations

import argparse
import json
import sys
import warnings

from . import _paths
from ._common import CliError, add_index_option, add_weighting_option, finite_float

HELP = ("EN 12299 standard-method NMV_z of every 5-minute zone, comfort class and continuous "
        "comfort Cc from a measured vertical acceleration CSV (or, with --index, Sperling "
        "W_z or ISO 2631-1 a_wz of the whole record)")


def register(sub) -> None:
    p = sub.add_parser("comfort-from-signal", help=HELP, description=HELP)
    p.add_argument("file", metavar="FILE.csv",
                   help="CSV with a header: 'time_s' (optional) and e.g. 'accel_z_m_per_s2'; "
                        "comma, semicolon or tab delimited")
    p.add_argument("--fs", type=finite_float, default=None, metavar="HZ",
                   help="sample rate, Hz (needed without a time column)")
    p.add_argument("--column", default=None, metavar="NAME",
                   help="acceleration column to use (needed when there are several)")
    p.add_argument("--unit", default=None, choices=["m/s^2", "g", "mm/s^2"],
                   help="declared unit of the acceleration column (needed when its name "
                        "carries none; converts g and mm/s^2 to m/s^2)")
    p.add_argument("--time-column", default=None, metavar="NAME",
                   help="time column (seconds) when its name does not say so")
    p.add_argument("--encoding", default=None, metavar="NAME",
                   help="text encoding of the file (default UTF-8, or UTF-16 with a BOM)")
    add_weighting_option(p)
    add_index_option(p, "nmv by the EN 12299 standard method; another index is its formula "
                     "of the RMS weighted with its own weighting over the record")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..io.signals import read_acceleration_csv
    from ..weighting.en12299 import comfort_from_acceleration

    if args.fs is not None and args.fs <= 0:
        raise CliError(f"--fs={args.fs:g} is not allowed: expected a sample rate > 0 Hz")
    _paths.check_in_file("FILE.csv", args.file, "an acceleration CSV file")
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")  # the doubts are printed below, once
        rec = read_acceleration_csv(args.file, fs=args.fs, column=args.column, unit=args.unit,
                                    time_column=args.time_column, encoding=args.encoding)
    for note in rec.warnings:
        print(f"warning: {note}", file=sys.stderr)
    if args.index != "nmv":
        return _run_index(args, rec)
    try:
        res = comfort_from_acceleration(rec.accel, rec.fs, weighting=args.weighting, t0=rec.t0)
    except ArithmeticError as exc:
        raise CliError(str(exc)) from None
    if args.json:
        out = {**res.to_dict(), "column": rec.column, "unit_in_file": rec.unit,
               "duration_s": rec.duration, "weighting": args.weighting, "file": rec.path,
               "warnings": list(rec.warnings)}
        print(json.dumps(out, allow_nan=False))
        return 0
    cc = res.cc.summary()
    conv = "" if rec.unit == "m/s^2" else f", converted from {rec.unit}"
    print(f"{rec.path}: column {rec.column!r}{conv}, {rec.duration:.6g} s at {rec.fs:.6g} Hz")
    tail = (f"; last {res.ignored_tail_s:.6g} s (less than a zone) left out"
            if res.ignored_tail_s > 0 else "")
    print(f"analysed {res.analysed_s:.6g} s from t = {res.t0:.6g} s: {len(res.zones)} "
          f"complete 5-minute zone(s){tail}")
    print(f"NMV_z = {res.nmv:.3f} ({res.comfort}): EN 12299 standard method, the largest "
          f"of the zones (zone {res.headline_zone})")
    print(f"{'zone':>4} {'t_start_s':>10} {'t_end_s':>10} {'NMV_z':>7} {'a_p95':>8} "
          f"{'rms':>8} {'6*1.645*rms':>11} {'Cc_max':>8}  comfort")
    for z in res.zones:
        print(f"{z.index:>4} {z.t_start_s:>10.6g} {z.t_end_s:>10.6g} {z.nmv:>7.3f} "
              f"{z.a_p95:>8.4f} {z.rms:>8.4f} {z.nmv_gaussian:>11.3f} {z.cc_max:>8.4f}  "
              f"{z.comfort}")
    print(f"over all zones: a_w RMS {res.rms:.4f} m/s^2 (Gaussian shortcut 6*1.645*RMS = "
          f"{res.nmv_gaussian:.3f}); Cc_z(t) (5-s running RMS), m/s^2: max {cc['max']:.4f}, "
          f"mean {cc['mean']:.4f}, p95 {cc['p95']:.4f}")
    print("(a_p95, rms, Cc in m/s^2)")
    return 0


def _run_index(args: argparse.Namespace, rec) -> int:
    """A non-NMV index: the index formula of the RMS over the record."""
    from ..comfort.indices import RIDE_INDICES
    from ..weighting.en12299 import index_from_acceleration

    own = RIDE_INDICES[args.index].weighting
    if args.weighting not in ("en12299", own):
        raise CliError(f"--weighting={args.weighting} is not allowed with --index "
                       f"{args.index}: the index fixes the weighting ({own})")
    try:
        res = index_from_acceleration(rec.accel, rec.fs, index=args.index, t0=rec.t0)
    except ArithmeticError as exc:
        raise CliError(str(exc)) from None
    if args.json:
        out = {**res.to_dict(), "column": rec.column, "unit_in_file": rec.unit,
               "file": rec.path, "warnings": list(rec.warnings)}
        print(json.dumps(out, allow_nan=False))
        return 0
    conv = "" if rec.unit == "m/s^2" else f", converted from {rec.unit}"
    print(f"{rec.path}: column {rec.column!r}{conv}, {rec.duration:.6g} s at {rec.fs:.6g} Hz")
    unit = "" if res.unit == "-" else f" {res.unit}"
    print(f"{res.symbol} = {res.value:.4g}{unit} ({res.comfort}): {args.index}, the index of "
          f"the {res.weighting}-weighted RMS a_w = {res.rms:.4f} m/s^2 over the whole record")
    return 0
