"""``ayd-ss simulate``: time-domain run over a seeded track; EN 12299 standard-method NMV_z."""

from __future__ import annotations

import argparse
import inspect
import json

from ._common import (
    CliError,
    add_index_option,
    add_speed_option,
    add_track_option,
    add_vehicle_options,
    add_weighting_option,
    damper_label,
    finite_float,
    vehicle_from_args,
)

HELP = ("time-domain simulation over a seeded track realisation: EN 12299 standard-method "
        "NMV_z beside the Gaussian shortcut")


def register(sub) -> None:
    p = sub.add_parser("simulate", help=HELP, description=HELP)
    add_speed_option(p)
    add_vehicle_options(p)
    add_track_option(p)
    p.add_argument("--duration", type=finite_float, default=300.0, metavar="S",
                   help="evaluated duration after the warm-up, s (>= 300; default 300)")
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="seed of the track realisation (default 0)")
    p.add_argument("--fs", type=finite_float, default=500.0, metavar="HZ",
                   help="sample rate of the simulation, Hz (>= 100; default 500)")
    add_weighting_option(p)
    add_index_option(p, "nmv by the EN 12299 standard method; another index is its formula "
                     "of the RMS weighted with its own weighting over the record")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _simulate(veh, args: argparse.Namespace):
    from ..comfort.simulate import simulate_comfort
    from ..dampers import Maxwell
    from ..model.vehicle import Vehicle

    common = dict(duration_s=args.duration, seed=args.seed, track=args.track, fs=args.fs,
                  standard=args.weighting)
    if args.index != "nmv":
        common["index"] = args.index
    if "vehicle" in inspect.signature(simulate_comfort).parameters:
        return simulate_comfort(args.speed, vehicle=veh, **common)
    # simulate_comfort without a vehicle argument builds the paper's vehicle itself
    ref = Vehicle()
    if (veh.params != ref.params or veh.carbody != ref.carbody or veh.points is not None
            or not (veh.damper is None or isinstance(veh.damper, Maxwell))):
        raise CliError("this vehicle is not allowed: this version simulates only the paper's "
                       "vehicle with Maxwell anti-yaw dampers (or none); expected no --vehicle "
                       "and --k/--c/--no-ayd")
    kc = dict(k=veh.damper.k, c=veh.damper.c) if veh.damper is not None else {}
    return simulate_comfort(args.speed, alpha_deg=veh.alpha_deg, anti_yaw=veh.damper is not None,
                            **kc, **common)


def run(args: argparse.Namespace) -> int:
    if args.speed <= 0:
        raise CliError(f"--speed={args.speed:g} is not allowed: expected a speed > 0 km/h")
    veh = vehicle_from_args(args)
    try:
        res = _simulate(veh, args)
    except ValueError as exc:
        msg = str(exc)
        for lib, cli in (("duration_s=", "--duration="), ("fs=", "--fs="),
                         ("speed_kmh=", "--speed="), ("weighting=", "--weighting=")):
            if msg.startswith(lib):
                msg = cli + msg[len(lib):]
        raise CliError(msg) from None
    if args.json:
        print(json.dumps(res.to_dict()))
    else:
        what = "NMV_z" if args.index == "nmv" else f"ride index {args.index}"
        print(f"Time-domain {what} at {args.speed:g} km/h, track A={res.track_A:.4g} rad m, "
              f"{res.duration_s:g} s (+{res.warmup_s:.3g} s warm-up) at {res.fs:g} Hz, "
              f"seed {res.seed}, weighting {res.info.get('weighting', args.weighting)}")
        print(f"anti-yaw dampers: {damper_label(veh.damper)}")
        print(res.table())
    return 0
