"""``ayd-ss stability``: linear critical (hunting) speed of the coach's lateral model."""

from __future__ import annotations

import argparse
import json

from ._common import (
    CliError,
    add_vehicle_options,
    damper_label,
    finite_float,
    vehicle_from_args,
)

HELP = "lateral stability: critical (hunting) speed, hunting frequency and mode shape"


def register(sub) -> None:
    p = sub.add_parser("stability", help=HELP, description=HELP)
    add_vehicle_options(p)  # --vehicle FILE: its [lateral] table replaces the default coach
    p.add_argument("--max-speed", type=finite_float, default=600.0, metavar="KMH",
                   help="highest speed searched, km/h (default 600, at most 1500: a search "
                        "range, not an operating speed)")
    p.add_argument("--step-kmh", type=finite_float, default=2.5, metavar="KMH",
                   help="grid step of the search, km/h (default 2.5); instability windows "
                        "narrower than a step are found between the grid points")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def lateral_from_file(path: str | None):
    """The ``[lateral]`` table of a vehicle file as LateralParameters (None: the shipped
    coach)."""
    from ..lateral.parameters import LateralParameters
    from ..model.vehicle_file import load_lateral

    if path is None:
        return LateralParameters()
    try:
        return load_lateral(path)
    except ValueError as exc:
        raise CliError(f"--vehicle: {exc}") from None


def lateral_vehicle_from_args(args: argparse.Namespace):
    """The :class:`~ayd_ss.lateral.LateralVehicle` the options describe."""
    from ..lateral.model import LateralVehicle

    params = lateral_from_file(args.vehicle)
    # the vertical vehicle's options (file damper, command-line overrides, --no-ayd) decide
    # the anti-yaw damper; the lateral model takes the same law and angle
    veh = vehicle_from_args(args)
    return LateralVehicle(params, veh.damper, alpha_deg=veh.alpha_deg)


def run(args: argparse.Namespace) -> int:
    from ..lateral.stability import critical_speed

    if args.max_speed <= 10.0:
        raise CliError(f"--max-speed={args.max_speed:g} is not allowed: expected a speed > 10 "
                       "km/h")
    veh = lateral_vehicle_from_args(args)
    try:
        res = critical_speed(veh, max_speed_kmh=args.max_speed, step_kmh=args.step_kmh)
    except ValueError as exc:  # name the options, not the function's parameters
        text = str(exc).replace("max_speed_kmh=", "--max-speed=").replace("step_kmh=",
                                                                           "--step-kmh=")
        raise CliError(text) from None
    if args.json:
        print(json.dumps(res.to_dict()))
        return 0
    what = damper_label(veh.damper)
    if veh.damper is not None:
        what = f"anti-yaw dampers {what}, alpha={veh.alpha_deg:g} deg"
    print(f"Lateral stability, {what}")
    print(res.message)
    if res.mode is not None:
        print("mode shape (amplitude, phase deg; lateral in m per m, yaw in rad per m):")
        for name, (amp, ph) in res.mode.items():
            print(f"  {name:7s} {amp:10.4g} {ph:8.1f}")
    return 0
