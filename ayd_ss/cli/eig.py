"""``ayd-ss eig``: eigenfrequencies and damping of the carbody modes."""

from __future__ import annotations

import argparse
import json

from ._common import add_vehicle_options, damper_label, vehicle_from_args

HELP = ("carbody eigenfrequencies (bounce, pitch, bending, bending_2, ...) and all vehicle "
        "eigenvalues")


def register(sub) -> None:
    p = sub.add_parser("eig", help=HELP, description=HELP)
    add_vehicle_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..dampers import is_nonlinear
    from ..model.modal import modal_analysis

    veh = vehicle_from_args(args)
    res = modal_analysis(veh)
    # a nonlinear damper's modes are those of its small-amplitude tangent Maxwell element
    note = (f"nonlinear anti-yaw dampers: small-amplitude modes (tangent Maxwell k_s="
            f"{veh.damper.k_s:g}, c={veh.damper.small_amplitude_damping:g} N s/m)"
            if is_nonlinear(veh.damper) else None)
    if args.json:
        out = res.to_dict()
        if note:
            out["note"] = note
        print(json.dumps(out))
    else:
        what = damper_label(veh.damper)
        if veh.damper is not None:
            what = f"anti-yaw dampers {what}, alpha={veh.alpha_deg:g} deg"
        n = veh.carbody.bending_modes
        body = "rigid carbody" if n == 0 else f"{n} carbody bending mode{'s' * (n > 1)}"
        source = f"{args.vehicle}, " if args.vehicle else ""
        print(f"Carbody modes, {source}{body}, {what}")
        if note:
            print(note)
        print(res.table())
        print(f"({len(res.eigenvalues)} vehicle eigenvalues; --json lists them)")
    return 0
