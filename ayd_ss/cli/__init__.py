"""The ``ayd-ss`` command line. Each subcommand lives in its own module."""

from __future__ import annotations

import importlib
import sys
import warnings

from ._common import CliError, OneLineParser, cli_message

__all__ = ["main"]

# Subcommand modules, in --help order; each has register(subparsers) and run(args) -> int.
SUBCOMMANDS = (
    "report",
    "vehicle",
    "eig",
    "nmv",
    "comfort",
    "simulate",
    "sweep",
    "fit_damper",
    "comfort_signal",
    "stability",
    "design",
)


def build_parser() -> OneLineParser:
    parser = OneLineParser(
        prog="ayd-ss",
        description="Vertical ride comfort of railway vehicles with anti-yaw dampers.")
    from .._version import __version__

    parser.add_argument("--version", action="version", version=f"ayd-ss {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    sub.required = True
    for name in SUBCOMMANDS:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue  # not written yet
            raise
        module.register(sub)
    # Subcommand module names use "_"; the commands use "-" (e.g. fit-damper).
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code (2 for bad input, with one line on stderr)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():
            # a warning reaches the user as one line, like an error (not Python's
            # two-line "file:line: Category: message" format)
            warnings.showwarning = _one_line_warning(args.command)
            return int(args.func(args) or 0)
    except (CliError, ValueError) as exc:
        sys.stderr.write(f"ayd-ss {args.command}: error: {cli_message(str(exc))}\n")
        return 2
    except BrokenPipeError:  # the reader went away (`ayd-ss ... | head`): not a user error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no flush error
        return 0
    except OSError as exc:  # an unwritable or unreadable path given on the command line
        sys.stderr.write(f"ayd-ss {args.command}: error: {_path_error(args, exc)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"ayd-ss {args.command}: interrupted\n")
        return 130


def _one_line_warning(command: str):
    """A ``warnings.showwarning`` that writes ``ayd-ss COMMAND: warning: message``."""

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        text = " ".join(str(message).split())
        sys.stderr.write(f"ayd-ss {command}: warning: {text}\n")

    return show


def _path_error(args, exc: OSError) -> str:
    """Name the option whose path failed, e.g. ``--out=/x/y is not allowed: ...``."""
    failed = str(exc.filename or "")
    reason = exc.strerror or str(exc)
    expected = "a writable/readable path"
    if isinstance(exc, IsADirectoryError):  # said as what it is, not as a missing file
        reason, expected = "it is a directory", "a file"
    for key, value in vars(args).items():
        if isinstance(value, str) and value and key not in ("command", "func") and (
                failed.startswith(value.rstrip("/")) or value.startswith(failed or "\0")):
            return (f"--{key.replace('_', '-')}={value} is not allowed: {reason} "
                    f"({failed}); expected {expected}")
    return f"cannot use path {failed}: {reason}"


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
