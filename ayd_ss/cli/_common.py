"""Shared pieces of the command-line interface: parsers, option groups, error handling."""

from __future__ import annotations

import argparse
import math
import re
import sys

__all__ = ["CliError", "OneLineParser", "finite_float", "cli_message", "add_vehicle_options",
           "vehicle_from_args",
           "damper_from_args", "damper_label", "add_vehicle_file_option", "vehicle_file_from_args",
           "track_arg", "add_speed_option", "add_track_option", "add_index_option"]


class CliError(Exception):
    """A user error: printed as one line on stderr, exit code 2."""


# A negative number in any notation argparse's own pattern (``-3``, ``-.5``) misses:
# ``-1e7``, ``-2.5E-3``, ``-inf``. Such a word is a value (refused later with its range),
# not an unknown option.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$",
                              re.IGNORECASE)

# Damper values beyond these bounds are not a damper but a typing error: at k = 1e20 N/m
# the spring is rigid to double precision (its compliance is 1e-13 of the primary
# suspension's), at c = 1e12 N s/m the damper locks the bogie to the carbody (1e6 times a
# real anti-yaw damper); far beyond them the vehicle's matrices lose its slow modes to
# rounding, which would be reported as an instability.
K_MAX, C_MAX = 1e20, 1e12

# ``--track A``: the ORE coefficients are 4.03e-7 (high quality) and 1.08e-6 rad m (low);
# NMV scales with sqrt(A), so these bounds span any real track and then some.
TRACK_A_RANGE = (1e-10, 1e-4)


class OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2.

    A negative number such as ``-1e7`` is read as the value of the option before it (and
    then refused by its range check), not as an unknown option.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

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


class _Given(argparse.Action):
    """Store the value and remember that the option was given (defaults are not "given")."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        namespace._given = getattr(namespace, "_given", set()) | {option_string}


class _Extend(_Given):
    def __call__(self, parser, namespace, values, option_string=None):
        old = getattr(namespace, self.dest, None) or []
        super().__call__(parser, namespace, [*old, *values], option_string)


def track_arg(text: str):
    """argparse type of every ``--track``: ``low``, ``high``, ``A`` (rad m), ``fra1..fra6``
    or a CSV file (a PSD table or a measured profile), by :func:`ayd_ss.parse_track`."""
    from ..io.track_files import parse_track

    try:
        track = parse_track(text)
    except (ValueError, OSError) as exc:
        raise argparse.ArgumentTypeError(str(exc).splitlines()[0]) from None
    lo, hi = TRACK_A_RANGE
    if isinstance(track, float) and not lo <= track <= hi:
        raise argparse.ArgumentTypeError(
            f"track={text!r} is not allowed: expected a value of A in [{lo:g}, {hi:g}] rad m "
            "(ORE: high 4.03e-7, low 1.08e-6), low, high, fra1 ... fra6 or FILE.csv")
    return track


def add_speed_option(p: argparse.ArgumentParser,
                     help: str = "running speed, km/h (> 0)") -> None:
    """``--speed KMH`` (required, one finite number; its range is checked by the command)."""
    p.add_argument("--speed", type=finite_float, required=True, metavar="KMH", help=help)


def add_track_option(p: argparse.ArgumentParser, help: str = "ORE B176 track quality, or the "
                     "coefficient A in rad m, an FRA class or a CSV file (default low)") -> None:
    """``--track``: one spectrum of :func:`track_arg` (default ``low``)."""
    from ..excitation.catalogue import TRACK_CHOICES

    p.add_argument("--track", type=track_arg, default="low", metavar=TRACK_CHOICES, help=help)


def add_index_option(p: argparse.ArgumentParser, what: str) -> None:
    """``--index NAME``: a name of the ride-index registry (default ``nmv``); ``what`` ends
    the help text (what the index is used for in this command)."""
    from ..comfort.indices import RIDE_INDICES

    p.add_argument("--index", choices=list(RIDE_INDICES), default="nmv", metavar="NAME",
                   help=f"ride index, one of {', '.join(RIDE_INDICES)} (default nmv); {what}")


def add_weighting_option(p: argparse.ArgumentParser) -> None:
    """``--weighting``: the Wb parameter sets of :data:`ayd_ss.weighting.filters.WEIGHTINGS`."""
    from ..weighting.filters import WEIGHTINGS

    p.add_argument("--weighting", choices=list(WEIGHTINGS), default="en12299",
                   help="Wb parameter set (default EN 12299)")


def add_vehicle_options(p: argparse.ArgumentParser) -> None:
    """``--vehicle``, ``--k --c --alpha --no-ayd`` and ``--damper --damper-param --damper-file``.

    ``--damper maxwell --damper-param k=2e7 c=3e5`` is the same vehicle as
    ``--k 2e7 --c 3e5``; ``--damper-file`` reads a saved model or fit (JSON).
    ``--vehicle FILE`` reads a vehicle file (TOML, :func:`ayd_ss.load_vehicle`); damper
    options given beside it replace the file's damper, ``--alpha`` its mounting angle.
    """
    g = p.add_argument_group("vehicle")
    add_vehicle_file_option(g)
    g.add_argument("--k", type=finite_float, default=1e7, metavar="N_PER_M", action=_Given,
                   help="anti-yaw damper (Maxwell) stiffness, N/m (default 1e7)")
    g.add_argument("--c", type=finite_float, default=5e5, metavar="NS_PER_M", action=_Given,
                   help="anti-yaw damper (Maxwell) damping, N s/m (default 5e5)")
    g.add_argument("--alpha", type=finite_float, default=10.0, metavar="DEG", action=_Given,
                   help="damper mounting angle to the horizontal, degrees in [0, 90] (default 10)")
    g.add_argument("--no-ayd", action="store_true", help="leave the anti-yaw dampers out")
    g.add_argument("--damper", metavar="NAME", default=None, action=_Given,
                   help="anti-yaw damper model: kelvin_voigt, maxwell, zener, maxwell_bushing, "
                        "generalized_maxwell (gmaxwell), inerter_spring_damper (inerter); "
                        "nonlinear: bilinear (blow_off), damper_table (table)")
    g.add_argument("--damper-param", metavar="KEY=VALUE", nargs="+", default=None,
                   action=_Extend, dest="damper_param",
                   help="parameters of --damper in SI units, e.g. k=2e7 c=3e5 "
                        "(generalized_maxwell: k0=... k1=... c1=... k2=...)")
    g.add_argument("--damper-file", metavar="PATH", default=None, action=_Given,
                   help="anti-yaw damper from a JSON file (ayd-ss fit-damper --out)")
    p.set_defaults(_given=set())


def add_vehicle_file_option(p) -> None:
    """``--vehicle FILE``: a vehicle file (TOML) or a packaged vehicle name."""
    p.add_argument("--vehicle", metavar="FILE", default=None,
                   help="vehicle file (TOML; 'ayd-ss vehicle template' writes one) or a "
                        "packaged vehicle: reference, manchester (default: the paper's car)")


def vehicle_file_from_args(args: argparse.Namespace):
    """The :class:`~ayd_ss.Vehicle` of ``--vehicle``, or ``None`` when it is not given."""
    from ..model.vehicle_file import load_vehicle

    path = getattr(args, "vehicle", None)
    if path is None:
        return None
    try:
        return load_vehicle(path)
    except ValueError as exc:
        raise CliError(f"--vehicle: {exc}") from None


def _damper_params(items: list[str], name: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise CliError(f"--damper-param {item!r} is not allowed: expected KEY=VALUE, "
                           "e.g. k=2e7")
        try:
            value = finite_float(text)
        except argparse.ArgumentTypeError:
            raise CliError(f"--damper-param {key}={text!r} is not allowed: expected a finite "
                           "number") from None
        if key in out:
            raise CliError(f"--damper-param {key} is given twice: expected each key once")
        out[key] = value
    return out


def damper_from_args(args: argparse.Namespace, base=None):
    """The anti-yaw damper law the options describe (``None`` with ``--no-ayd``).

    Parameters
    ----------
    args : argparse.Namespace
    base : DamperModel, optional
        The damper of ``--vehicle``: a ``--k`` or ``--c`` given alone takes the other
        value from it when it is a Maxwell damper.

    Raises
    ------
    CliError
        For conflicting options (``--damper`` with ``--damper-file``, either of them with
        ``--k``/``--c``, any damper option or ``--alpha`` with ``--no-ayd``,
        ``--damper-param`` without ``--damper``) and for bad names, parameters or files.
    """
    from ..dampers import Maxwell, damper_from_params, load_damper_file

    given = getattr(args, "_given", set())
    has_params = getattr(args, "damper_param", None) is not None
    name, path = getattr(args, "damper", None), getattr(args, "damper_file", None)
    kc = sorted(o for o in given if o in ("--k", "--c"))
    if name is not None and path is not None:
        raise CliError("--damper and --damper-file are not allowed together: expected one")
    if (name is not None or path is not None) and kc:
        other = "--damper" if name is not None else "--damper-file"
        raise CliError(f"{kc[0]} is not allowed with {other}: give the parameters with "
                       "--damper-param (or use --k/--c alone for a Maxwell damper)")
    if has_params and name is None:
        raise CliError("--damper-param is not allowed without --damper NAME")
    if args.no_ayd:
        if name is not None or path is not None:
            raise CliError("--no-ayd is not allowed with --damper or --damper-file: expected "
                           "one of them")
        others = kc + (["--alpha"] if "--alpha" in given else [])
        if others:
            raise CliError(f"--no-ayd is not allowed with {others[0]}: expected one of them "
                           "(without anti-yaw dampers there is nothing to set)")
        return None
    try:
        if path is not None:
            return load_damper_file(path)
        if name is not None:
            return damper_from_params(name, **_damper_params(args.damper_param or [], name))
    except ValueError as exc:
        msg = str(exc)
        if msg.startswith("damper="):
            msg = "--damper " + msg[len("damper="):]
        raise CliError(msg) from None
    k, c = args.k, args.c
    if isinstance(base, Maxwell):  # --k or --c alone changes one value of the file's damper
        k = k if "--k" in given else base.k
        c = c if "--c" in given else base.c
    if not 0 < k <= K_MAX:
        raise CliError(f"--k={k:g} is not allowed: expected a stiffness in (0, {K_MAX:g}] N/m")
    if not 0 < c <= C_MAX:
        raise CliError(f"--c={c:g} is not allowed: expected a damping in (0, {C_MAX:g}] N s/m")
    try:
        return Maxwell(k=k, c=c)
    except ValueError as exc:
        raise CliError(_cli_names(str(exc))) from None


def damper_label(damper) -> str:
    """One-line description of a damper law for CLI output, e.g. ``maxwell k=1e+07, c=5e+05``."""
    from ..dampers import DamperModel
    from ..dampers.registry import damper_label as model_label

    if damper is None:
        return "no anti-yaw dampers"
    if not isinstance(damper, DamperModel):
        return "user StateSpace"
    return model_label(damper)


def vehicle_from_args(args: argparse.Namespace):
    """Build the :class:`~ayd_ss.Vehicle` the vehicle options describe.

    Without ``--vehicle``: the paper's vehicle with the damper options. With it: the
    file's vehicle; ``--no-ayd`` or damper options replace its damper, ``--alpha`` its
    mounting angle.
    """
    from dataclasses import replace

    from ..model.vehicle import Vehicle

    given = getattr(args, "_given", set())
    if not 0.0 <= args.alpha <= 90.0:
        raise CliError(f"--alpha={args.alpha:g} is not allowed: expected degrees in [0, 90]")
    base = vehicle_file_from_args(args)
    try:
        if base is None:
            return Vehicle(None, damper_from_args(args), alpha_deg=args.alpha)
        damper_given = args.no_ayd or bool(given & {"--k", "--c", "--damper", "--damper-file"}) \
            or getattr(args, "damper_param", None) is not None
        damper = damper_from_args(args, base.damper) if damper_given else base.damper
        alpha = args.alpha if "--alpha" in given else base.alpha_deg
        if "--alpha" in given and damper is None:
            raise CliError(f"--alpha is not allowed: the vehicle {args.vehicle} has no anti-yaw "
                           "dampers; expected damper options with it")
        return replace(base, damper=damper, alpha_deg=alpha)
    except ValueError as exc:
        raise CliError(_cli_names(str(exc))) from None


_PADE_STATES = re.compile(r"^max_states=(\d+) is not allowed for these delays: (\d+) states are "
                          r"needed")
_PADE_TAU = re.compile(r"^tau=(\S+) s is not allowed: more than (\d+) states would be needed")


def cli_message(message: str) -> str:
    """A library error said in the CLI's terms, on one line.

    The Padé realisation's limits name library knobs (``max_states``, ``f_max_hz``,
    ``phase_tol``) that no command has; the CLI's remedy is another ``--method`` or a
    higher ``--speed``.
    """
    msg = message.strip().splitlines()[0] if message.strip() else message
    m = _PADE_STATES.match(msg)
    if m:
        return (f"--method pade is not allowed for these wheelset delays: the Padé "
                f"realisation needs {m.group(2)} states, more than its {m.group(1)}; expected "
                "--method exact or frequency, or a higher --speed")
    m = _PADE_TAU.match(msg)
    if m:
        return (f"--method pade is not allowed for a wheelset delay of {m.group(1)} s: the "
                f"Padé realisation needs more than {m.group(2)} states; expected --method "
                "exact or frequency, or a higher --speed")
    return msg


def _cli_names(message: str) -> str:
    # Library messages name keyword arguments; say the CLI option instead.
    for lib, cli in (("k=", "--k="), ("c=", "--c="), ("alpha_deg=", "--alpha=")):
        if message.startswith(lib):
            return cli + message[len(lib):]
    return message
