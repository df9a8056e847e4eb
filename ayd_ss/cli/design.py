"""``ayd-ss design``: the anti-yaw damper (k, c) with the lowest NMV_z that keeps the coach
stable up to a required critical speed.

With ``--vehicle FILE`` the file's ``[lateral]`` table gives the critical speed and its
vertical model (parameters, carbody, points) NMV_z, each grid damper replacing the file's
anti-yaw damper."""

from __future__ import annotations

import argparse
import json
import math
import sys

from ._common import CliError, add_speed_option, add_track_option, finite_float

HELP = ("anti-yaw damper design: the (k, c) minimising NMV_z subject to a minimum "
        "critical speed")


def register(sub) -> None:
    p = sub.add_parser("design", help=HELP, description=HELP)
    add_speed_option(p, help="running speed of the comfort index, km/h (> 0)")
    p.add_argument("--min-critical-speed", type=finite_float, required=True, metavar="KMH",
                   help="required linear critical speed, km/h (> 0)")
    p.add_argument("--point", default="C", metavar="NAME",
                   help="carbody point of NMV_z: C, B1, B2, or a point of the --vehicle file "
                        "(default C)")
    p.add_argument("--alpha", type=finite_float, default=10.0, metavar="DEG",
                   help="damper mounting angle, degrees in [0, 90] (default 10)")
    add_track_option(p, help="vertical track of NMV_z, as for ayd-ss nmv (default low)")
    p.add_argument("--vehicle", metavar="FILE", default=None,
                   help="TOML vehicle file with a [lateral] table (default: shipped coach); "
                        "its vertical model (parameters, carbody, points) gives NMV_z, with "
                        "each grid damper in place of the file's anti-yaw damper")
    p.add_argument("--k-range", type=finite_float, nargs=2, default=[1e6, 1e8],
                   metavar=("KMIN", "KMAX"), help="stiffness range, N/m (default 1e6 1e8)")
    p.add_argument("--c-range", type=finite_float, nargs=2, default=[1e5, 5e6],
                   metavar=("CMIN", "CMAX"), help="damping range, N s/m (default 1e5 5e6)")
    p.add_argument("--n", type=int, default=9, metavar="N",
                   help="log-spaced grid values per axis, 2..40 (default 9)")
    p.add_argument("--max-speed", type=finite_float, default=None, metavar="KMH",
                   help="highest speed of the critical-speed search, km/h (default: the "
                        "larger of 600 and --min-critical-speed)")
    p.add_argument("--no-refine", action="store_true",
                   help="keep the best grid point (default: refine it between its neighbours "
                        "on two finer 5x5 grids)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _range(name: str, pair) -> tuple[float, float]:
    lo, hi = pair
    if not 0 < lo <= hi:
        raise CliError(f"{name}={lo:g} {hi:g} is not allowed: expected 0 < MIN <= MAX")
    return lo, hi


def _vertical_from_file(path: str | None, point: str):
    """The vertical :class:`~ayd_ss.Vehicle` of ``--vehicle`` (None: the paper's vehicle,
    the design map's default)."""
    if path is None:
        return None
    from ..model.vehicle_file import load_vehicle

    try:
        veh = load_vehicle(path)
    except ValueError as exc:
        raise CliError(f"--vehicle: {exc}") from None
    names = [p.name for p in veh.description.points]
    if point not in names:
        raise CliError(f"--point={point} is not allowed: the vehicle file's points are "
                       f"{names}")
    return veh


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from ..studies.design_map import POINT_NAMES, best_design, design_map, refine_design
    from .stability import lateral_from_file

    if args.speed <= 0:
        raise CliError(f"--speed={args.speed:g} is not allowed: expected a speed > 0 km/h")
    if args.min_critical_speed <= 0:
        raise CliError(f"--min-critical-speed={args.min_critical_speed:g} is not allowed: "
                       "expected a speed > 0 km/h")
    if not 0.0 <= args.alpha <= 90.0:
        raise CliError(f"--alpha={args.alpha:g} is not allowed: expected degrees in [0, 90]")
    if not 2 <= args.n <= 40:
        raise CliError(f"--n={args.n} is not allowed: expected an integer in [2, 40]")
    vmax = args.max_speed if args.max_speed is not None else max(600.0, args.min_critical_speed)
    if vmax < args.min_critical_speed or vmax <= 10.0:
        raise CliError(f"--max-speed={vmax:g} is not allowed: expected a speed > 10 km/h and "
                       ">= --min-critical-speed")
    klo, khi = _range("--k-range", args.k_range)
    clo, chi = _range("--c-range", args.c_range)
    ks = np.logspace(math.log10(klo), math.log10(khi), args.n)
    cs = np.logspace(math.log10(clo), math.log10(chi), args.n)
    params = lateral_from_file(args.vehicle)
    vertical = _vertical_from_file(args.vehicle, args.point)
    if vertical is None and args.point not in POINT_NAMES:
        raise CliError(f"--point={args.point} is not allowed: expected one of "
                       f"{', '.join(POINT_NAMES)} (or a point of the --vehicle file)")
    map_kw = dict(alpha_deg=args.alpha, speed_kmh=args.speed, point=args.point,
                  track=args.track, params=params, max_speed_kmh=vmax, vehicle=vertical)
    ds = design_map(ks, cs, **map_kw)
    if vertical is not None:
        ds.attrs["vertical_vehicle"] = str(args.vehicle)
    best = best_design(ds, args.min_critical_speed)
    if not args.no_refine:
        best = refine_design(best, ds, **map_kw)
    out = best.to_dict(ds)
    if best.edge:
        limits = {"k min": f"k = {best.k:.4g} N/m is the bottom of --k-range",
                  "k max": f"k = {best.k:.4g} N/m is the top of --k-range",
                  "c min": f"c = {best.c:.4g} N s/m is the bottom of --c-range",
                  "c max": f"c = {best.c:.4g} N s/m is the top of --c-range"}
        sys.stderr.write("ayd-ss design: warning: the optimum lies on the edge of the grid ("
                         + "; ".join(limits[e] for e in best.edge)
                         + "); the best damper may lie outside: widen the range\n")
    if args.vehicle is not None:
        out["vehicle"] = args.vehicle
    if args.json:
        print(json.dumps(out))
        return 0
    if best.k is None:
        print(out["message"])
        return 0
    vc = ("no instability below " f"{vmax:g} km/h" if out["critical_speed_kmh"] is None
          else f"{best.critical_speed_kmh:.1f} km/h")
    how = "grid" if args.no_refine else "grid, refined"
    print(f"best anti-yaw damper on a {args.n}x{args.n} {how}: k={best.k:.4g} N/m, "
          f"c={best.c:.4g} N s/m (alpha={args.alpha:g} deg)")
    print(f"NMV_z at {args.point}, {args.speed:g} km/h: {best.nmv_z:.4f} "
          f"(without anti-yaw dampers {ds.attrs['nmv_z_no_ayd']:.4f}); critical speed: {vc}")
    print(f"{best.feasible_points} of {best.grid_points} grid points reach "
          f"{args.min_critical_speed:g} km/h")
    return 0
