"""``ayd-ss comfort``: any ride index (NMV_z, Sperling W_z, ISO 2631-1 a_wz) at C, B1, B2."""

from __future__ import annotations

import argparse
import json

from ._common import (
    CliError,
    add_index_option,
    add_speed_option,
    add_vehicle_options,
    damper_label,
    vehicle_from_args,
)
from .nmv import quiet_evaluate, refuse_method, result_warnings

HELP = "a ride index (nmv, wz, iso2631) at the carbody centre and above the bogies"


def register(sub) -> None:
    from ..comfort.methods import METHODS, method_help
    from ..excitation.catalogue import TRACK_CHOICES

    p = sub.add_parser("comfort", help=HELP, description=HELP)
    add_index_option(p, "it fixes the weighting")
    add_speed_option(p)
    add_vehicle_options(p)
    p.add_argument("--track", default="low", metavar=TRACK_CHOICES,
                   help="track: ORE B176 low/high or A (rad m), FRA class, or a CSV (PSD table "
                        "omega_rad_per_m,psd_m2_per_rad_per_m or profile distance_m,"
                        "irregularity_m); default low")
    p.add_argument("--method", choices=list(METHODS), default="exact",
                   help=f"variance method (default exact). {method_help()}")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _vehicle(args: argparse.Namespace):
    return vehicle_from_args(args)


def run(args: argparse.Namespace) -> int:
    from ..comfort.indices import ride_index
    from ..io.track_files import parse_track

    if args.speed <= 0:
        raise CliError(f"--speed={args.speed:g} is not allowed: expected a speed > 0 km/h")
    try:
        track = parse_track(args.track)
    except ValueError as exc:
        raise CliError("--" + str(exc)) from None
    veh = _vehicle(args)
    refuse_method(veh, args.method)
    # nonlinear dampers: the index of the equivalent linear vehicle
    res = quiet_evaluate(ride_index, args.speed, index=args.index, vehicle=veh, track=track,
                         method=args.method)
    out = res.to_dict()
    out["track"] = args.track
    fit = track.fit_error_at(args.speed / 3.6) if hasattr(track, "fit_error_at") else None
    note = track.speed_note(args.speed) if hasattr(track, "speed_note") else None
    # e.g. an FRA class above its permitted speed, or a linearisation beyond its
    # accuracy: one line each, not a warning dump
    warned = result_warnings("comfort", res.info, [note])
    if warned:
        out["warnings"] = warned
    if fit is not None:  # a fitted PSD table: how well it serves at this speed
        out["fit_error"] = fit.to_dict()
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{res.symbol} ({args.index}, weighting {res.weighting}) at {args.speed:g} km/h, "
              f"track {args.track}, method {res.method}")
        print(f"anti-yaw dampers: {damper_label(veh.damper)}")
        print(res.table())
        if fit is not None:
            print(fit.summary())
    return 0
