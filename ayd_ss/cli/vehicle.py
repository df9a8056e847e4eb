"""``ayd-ss vehicle``: vehicle files (TOML): write a template, show what a file describes."""

from __future__ import annotations

import argparse
import json

from ._common import CliError

HELP = "vehicle files: 'template' prints one to edit, 'show FILE' what a file describes"


def register(sub) -> None:
    p = sub.add_parser("vehicle", help=HELP, description=HELP)
    actions = p.add_subparsers(dest="action", metavar="ACTION", parser_class=type(p))
    actions.required = True
    t = actions.add_parser(
        "template", help="print a vehicle file (default: the paper's reference vehicle)",
        description="Print a packaged vehicle file, to redirect into a file and edit: "
                    "ayd-ss vehicle template > car.toml")
    t.add_argument("--name", default="reference", metavar="NAME",
                   help="packaged vehicle: reference (the paper's car, default) or manchester "
                        "(Manchester benchmark coach, rigid carbody)")
    t.set_defaults(func=run_template)
    s = actions.add_parser(
        "show", help="parameters, carbody modes, points, damper and lateral model of a "
                     "vehicle file",
        description="Print a vehicle file's parameters, the derived modal values of each "
                    "bending mode (modal mass, stiffness, frequency, damping), its points, "
                    "its anti-yaw damper and its lateral model ([lateral]).")
    s.add_argument("file", metavar="FILE", help="vehicle file (TOML) or a packaged name")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.set_defaults(func=run_show)
    ls = actions.add_parser("list", help="names of the packaged vehicles")
    ls.set_defaults(func=run_list)


def run_template(args: argparse.Namespace) -> int:
    from ..io.vehicle_file import data_path, packaged_vehicles

    names = packaged_vehicles()
    if args.name not in names:
        raise CliError(f"--name={args.name!r} is not allowed: expected one of "
                       f"{', '.join(names)}")
    print(data_path(f"vehicles/{args.name}.toml").read_text(encoding="utf-8"), end="")
    return 0


def run_list(args: argparse.Namespace) -> int:
    from ..io.vehicle_file import packaged_vehicles

    print("\n".join(packaged_vehicles()))
    return 0


def _g(value) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def run_show(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from ..io.vehicle_file import _LATERAL_NOTES, _PARAM_NOTES, load_lateral, load_vehicle

    try:
        veh = load_vehicle(args.file)
        lateral = load_lateral(args.file, required=False)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    info = veh.summary()
    lat = None if lateral is None else asdict(lateral)
    if args.json:
        print(json.dumps({"file": args.file, **info, "lateral": lat}))
        return 0
    lines = [f"Vehicle {args.file}", "", "parameters (SI units):"]
    for key, value in info["parameters"].items():
        text = "computed" if value is None else _g(value)
        lines.append(f"  {key:<18} {text:>12}   {_PARAM_NOTES[key]}")
    cb = info["carbody"]
    n = cb["bending_modes"]
    lines += ["", "carbody: " + ("rigid (no bending coordinates)" if n == 0 else
                                 f"{n} free-free bending mode{'s' * (n > 1)}")]
    if n:
        lines.append(f"  {'mode':<5}{'coord':<7}{'shape':<15}{'m (kg)':>12}{'k (N/m)':>12}"
                     f"{'f (Hz)':>9}{'c (N s/m)':>12}{'zeta':>8}")
        for m in cb["modes"]:
            shape = "symmetric" if m["symmetric"] else "antisymmetric"
            lines.append(f"  {m['number']:<5}{m['coordinate']:<7}{shape:<15}"
                         f"{m['modal_mass']:>12.6g}{m['modal_stiffness']:>12.6g}"
                         f"{m['frequency_hz']:>9.3f}{m['modal_damping']:>12.6g}"
                         f"{m['damping_ratio']:>8.4f}")
        lines.append("  (f and zeta of the free carbody mode, without the suspension)")
    lines += ["", "points:"]
    for p in info["points"]:
        lines.append(f"  {p['name']:<10} x = {p['x_m']:+8.3f} m   {p['label']}")
    d = info["anti_yaw_damper"]
    if d is None:
        lines += ["", "anti-yaw dampers: none"]
    else:
        params = ", ".join(f"{k}={_g(v) if not isinstance(v, list) else v}"
                           for k, v in d["params"].items())
        lines += ["", f"anti-yaw dampers: {d['model']} {params}, alpha = {d['alpha_deg']:g} deg"]
    ws = ", ".join(f"{x:+g}" for x in info["wheelset_positions_m"])
    lines += [f"wheelsets at x = {ws} m; {info['states']} states"]
    if lat is None:
        lines += ["", "lateral model: none (no [lateral] table; ayd-ss stability and design "
                      "need one, see ayd-ss vehicle template)"]
    else:
        lines += ["", "lateral model ([lateral]; mc, mb, ac, ab, Lc from [parameters], "
                      "output points as above):"]
        for key, value in lat.items():
            text = str(value).lower() if isinstance(value, bool) else _g(float(value))
            lines.append(f"  {key:<24} {text:>12}   {_LATERAL_NOTES[key]}")
    print("\n".join(lines))
    return 0
