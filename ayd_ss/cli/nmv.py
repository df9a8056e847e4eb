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


def quiet_evaluate(func, *args, **kwargs):
    """``func(*args, **kwargs)`` (an evaluation that may linearise nonlinear dampers) with
    its :class:`~ayd_ss.comfort.equivalent_linear.EquivalentLinearWarning` held back: the
    result's ``info["warning"]`` carries it, and the command prints it as one line."""
    import warnings

    from ..comfort.equivalent_linear import EquivalentLinearWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EquivalentLinearWarning)
        return func(*args, **kwargs)


def refuse_method(veh, method: str) -> None:
    """A nonlinear damper is linearised on exact variances: ``--method`` must be exact."""
    from ..dampers import is_nonlinear

    if method != "exact" and is_nonlinear(veh.damper):
        raise CliError(f"--method {method} is not allowed with the nonlinear damper "
                       f"{damper_label(veh.damper)}: its equivalent linearisation iterates on "
                       "exact variances; expected --method exact")


def result_warnings(command: str, info: dict, notes: list[str]) -> list[str]:
    """Write each warning of a result (``info["warning"]``) and each note as one stderr
    line; return them all (the JSON's ``warnings``)."""
    out = [n for n in notes if n] + ([info["warning"]] if "warning" in info else [])
    for w in out:
        sys.stderr.write(f"ayd-ss {command}: warning: {w}\n")
    return out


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
    from ..comfort.model import evaluate_at
    from ..comfort.operating_point import OperatingPoint

    try:  # the one conversion of the speed, track and weighting
        point = OperatingPoint.from_kmh(args.speed, args.track, args.weighting,
                                        name="--speed", one=True)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    veh = vehicle_from_args(args)
    refuse_method(veh, args.method)
    # nonlinear dampers: the equivalent-linear result (method "equivalent-linear")
    res = quiet_evaluate(evaluate_at, veh, point, method=args.method)
    fit = args.track.fit_error_at(args.speed / 3.6) if hasattr(
        args.track, "fit_error_at") else None  # a fitted PSD table: how well it serves here
    note = args.track.speed_note(args.speed) if hasattr(args.track, "speed_note") else None
    # e.g. an FRA class above its permitted speed, or a linearisation beyond its
    # accuracy: one line each, not a warning dump
    warned = result_warnings("nmv", res.info, [note])
    if args.json:
        out = res.to_dict()
        if fit is not None:
            out["fit_error"] = fit.to_dict()
        if warned:
            out["warnings"] = warned
        print(json.dumps(out))
    else:
        track = (f"A={res.track_A:.4g} rad m" if res.track_A is not None
                 else getattr(args.track, "name", "") or str(args.track))
        print(f"NMV_z at {args.speed:g} km/h, track {track}, "
              f"method {res.method}, weighting {args.weighting}")
        print(f"anti-yaw dampers: {damper_label(veh.damper)}")
        print(res.table())
        if fit is not None:
            print(fit.summary())
    return 0
