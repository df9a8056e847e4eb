"""``ayd-ss nmv``: comfort index NMV_z at every output point (C, B1, B2) for one speed."""

from __future__ import annotations

import argparse
import json
import sys

from ._common import (
    CliError,
    add_speed_option,
    add_track_option,
    add_vehicle_options,
    add_weighting_option,
    damper_label,
    vehicle_from_args,
)

HELP = "comfort index NMV_z (EN 12299, Gaussian form) at the carbody centre and bogies"




def register(sub) -> None:
    p = sub.add_parser("nmv", help=HELP, description=HELP)
    add_speed_option(p)
    add_vehicle_options(p)
    add_track_option(p)
    from ..comfort.methods import METHODS, method_help

    p.add_argument("--method", choices=list(METHODS), default="exact",
                   help=f"variance method (default exact). {method_help()}")
    add_weighting_option(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from .._units import kmh_to_ms
    from ..comfort.model import evaluate

    try:
        kmh_to_ms(args.speed, "--speed")
    except ValueError as exc:
        raise CliError(str(exc)) from None
    veh = vehicle_from_args(args)
    res = evaluate(veh, args.speed, track=args.track, method=args.method,
                   weighting=args.weighting)
    fit = args.track.fit_error_at(args.speed / 3.6) if hasattr(
        args.track, "fit_error_at") else None  # a fitted PSD table: how well it serves here
    note = args.track.speed_note(args.speed) if hasattr(args.track, "speed_note") else None
    if note:  # e.g. an FRA class above its permitted speed: one line, not a warning dump
        sys.stderr.write(f"ayd-ss nmv: warning: {note}\n")
    if args.json:
        out = res.to_dict()
        if fit is not None:
            out["fit_error"] = fit.to_dict()
        if note:
            out["warnings"] = [note]
        print(json.dumps(out))
    else:
        track = (f"A={res.track_A:.4g} rad m" if res.track_A is not None
                 else getattr(args.track, "name", "") or str(args.track))
        print(f"NMV_z at {args.speed:g} km/h, track {track}, "
              f"method {args.method}, weighting {args.weighting}")
        print(f"anti-yaw dampers: {damper_label(veh.damper)}")
        print(res.table())
        if fit is not None:
            print(fit.summary())
    return 0
