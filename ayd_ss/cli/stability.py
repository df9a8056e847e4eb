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
    add_amplitude_options(p)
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
    if getattr(args, "amplitude_mm", None) is not None or getattr(args, "plot", None):
        return run_amplitude(args, veh)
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


# --- nonlinear dampers: the hunting bifurcation curve (describing function) ------------

def add_amplitude_options(p) -> None:
    """``--amplitude-mm A`` and ``--plot PATH``: hunting with a nonlinear damper."""
    p.add_argument("--amplitude-mm", type=finite_float, default=None, metavar="MM",
                   help="with a nonlinear damper (--damper bilinear ...): the nonlinear "
                        "critical speed for a lateral perturbation of this size, from the "
                        "describing-function bifurcation curve")
    p.add_argument("--plot", metavar="PATH", default=None,
                   help="with --amplitude-mm: save the bifurcation curve (speed against "
                        "amplitude) as an image")


def run_amplitude(args: argparse.Namespace, veh) -> int:
    import numpy as np

    from ..dampers import is_nonlinear
    from ..lateral.describing_function import hunting_amplitude_map, plot_bifurcation

    if args.amplitude_mm is None:
        raise CliError("--plot is not allowed without --amplitude-mm")
    if not args.amplitude_mm > 0:
        raise CliError(f"--amplitude-mm={args.amplitude_mm:g} is not allowed: expected a "
                       "lateral amplitude > 0 mm")
    if not is_nonlinear(veh.damper):
        raise CliError(f"--amplitude-mm is not allowed with the damper "
                       f"{damper_label(veh.damper)}: expected a nonlinear damper, e.g. "
                       "--damper bilinear --damper-param k_s=1e7 c1=5e5 c2=5e4 v0=0.02")
    amps = np.unique(np.append(np.geomspace(0.25, max(8.0, 1.5 * args.amplitude_mm), 12),
                               args.amplitude_mm))
    m = hunting_amplitude_map(veh, amps, max_speed_kmh=args.max_speed)
    vnl = m.nonlinear_critical_speed(args.amplitude_mm)
    at = next(p for p in m.points if abs(1e3 * p.amplitude_m - args.amplitude_mm) < 1e-9)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        plot_bifurcation(m, ax=ax, amplitude_mm=args.amplitude_mm)
        fig.tight_layout()
        try:
            fig.savefig(args.plot)
        except (OSError, ValueError) as exc:
            raise CliError(f"--plot {args.plot!r}: {exc}") from None
        finally:
            plt.close(fig)
    if args.json:
        print(json.dumps({**m.to_dict(), "amplitude_mm": args.amplitude_mm,
                          "nonlinear_critical_speed_kmh": vnl, "cycle": at.cycle}))
        return 0
    print(f"Hunting with nonlinear anti-yaw dampers {damper_label(veh.damper)}, "
          f"alpha={veh.alpha_deg:g} deg (describing function)")
    lin = m.linear_critical_speed_kmh
    print("linear (small-amplitude) critical speed: "
          + (f"{lin:.1f} km/h" if lin is not None else f"none below {args.max_speed:g} km/h"))
    print(f"branch: {m.branch}")
    print(f"nonlinear critical speed for a {args.amplitude_mm:g} mm perturbation: "
          + (f"{vnl:.1f} km/h" if vnl is not None else f"none below {args.max_speed:g} km/h")
          + (f" ({at.cycle} on the cycle)" if at.cycle else ""))
    print(f"{'amplitude mm':>13} {'speed km/h':>11} {'freq Hz':>8}  cycle")
    for p in m.points:
        sp = "-" if p.speed_kmh is None else f"{p.speed_kmh:.1f}"
        fr = "-" if p.frequency_hz is None else f"{p.frequency_hz:.3f}"
        print(f"{1e3 * p.amplitude_m:>13.3g} {sp:>11} {fr:>8}  {p.cycle}")
    return 0
