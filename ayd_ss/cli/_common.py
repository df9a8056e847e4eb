"""Shared pieces of the command-line interface: parsers, option groups, error handling."""

from __future__ import annotations

import argparse
import math
import sys

__all__ = ["CliError", "OneLineParser", "finite_float", "add_vehicle_options", "vehicle_from_args"]


class CliError(Exception):
    """A user error: printed as one line on stderr, exit code 2."""


class OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str):  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def finite_float(text: str) -> float:
    """argparse type: a finite float (checked for range later, where the name is known)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def add_vehicle_options(p: argparse.ArgumentParser) -> None:
    """``--k --c --alpha --no-ayd`` with the paper's defaults."""
    g = p.add_argument_group("vehicle")
    g.add_argument("--k", type=finite_float, default=1e7, metavar="N_PER_M",
                   help="anti-yaw damper (Maxwell) stiffness, N/m (default 1e7)")
    g.add_argument("--c", type=finite_float, default=5e5, metavar="NS_PER_M",
                   help="anti-yaw damper (Maxwell) damping, N s/m (default 5e5)")
    g.add_argument("--alpha", type=finite_float, default=10.0, metavar="DEG",
                   help="damper mounting angle to the horizontal, degrees in [0, 90] (default 10)")
    g.add_argument("--no-ayd", action="store_true", help="leave the anti-yaw dampers out")


def vehicle_from_args(args: argparse.Namespace):
    """Build the :class:`~ayd_ss.Vehicle` the vehicle options describe."""
    from ..vehicle import Vehicle

    if args.k < 0:
        raise CliError(f"--k={args.k:g} is not allowed: expected a stiffness > 0 N/m")
    if args.c < 0:
        raise CliError(f"--c={args.c:g} is not allowed: expected a damping > 0 N s/m")
    if not 0.0 <= args.alpha <= 90.0:
        raise CliError(f"--alpha={args.alpha:g} is not allowed: expected degrees in [0, 90]")
    try:
        return Vehicle.from_paper(args.k, args.c, args.alpha, anti_yaw=not args.no_ayd)
    except ValueError as exc:
        raise CliError(_cli_names(str(exc))) from None


def _cli_names(message: str) -> str:
    # Library messages name keyword arguments; say the CLI option instead.
    for lib, cli in (("k=", "--k="), ("c=", "--c="), ("alpha_deg=", "--alpha=")):
        if message.startswith(lib):
            return cli + message[len(lib):]
    return message
