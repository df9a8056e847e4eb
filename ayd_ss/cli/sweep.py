"""``ayd-ss sweep``: NMV_z over a grid of speed, k, c and alpha, to NetCDF, resumable."""

from __future__ import annotations

import argparse
import logging
import math
import os
import re
import signal
import sys
import time

import numpy as np

from ..excitation.catalogue import TRACK_CHOICES
from . import _paths
from ._common import (
    CliError,
    add_vehicle_file_option,
    add_weighting_option,
    damper_from_args,
    damper_label,
    track_arg,
    vehicle_file_from_args,
)

HELP = "NMV_z over a grid of speed, k, c, alpha (and PSDs, eigenfrequencies) to NetCDF"

EPILOG = """\
Lists are space-separated; START:STOP:STEP is an inclusive range, e.g.
  ayd-ss sweep --speed 20:350:2 --k 5e6 1e7 5e7 --c 1e5 5e5 1e6 --alpha 10 --out r.nc
An interrupted sweep (Ctrl-C, kill) resumes when re-run with the same options and --out;
a finished --out of other options is replaced only with --force.
On a dask cluster: --scheduler tcp://scheduler:8786 (no shared filesystem needed).
"""

CONNECT_TIMEOUT_S = 10.0
"""How long ``--scheduler`` tries to reach the scheduler."""


def connect(address: str):
    """A ``distributed.Client`` of the scheduler at ``address`` (one-line CliError if not)."""
    try:
        import distributed
    except ImportError:
        raise CliError(f"--scheduler={address} is not allowed: dask.distributed is not "
                       "installed; expected pip install 'ayd-ss[dask]'") from None
    _probe(address)  # before a Client exists: a failed one hangs 20 s in its __del__
    quiet = [logging.getLogger(n) for n in ("distributed", "distributed.client",
                                             "distributed.comm", "distributed.core")]
    levels = [lg.level for lg in quiet]
    for lg in quiet:  # its connection errors would add lines to our one-line error
        lg.setLevel(logging.CRITICAL)
    try:
        return distributed.Client(address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except Exception as exc:  # OSError, TimeoutError, ValueError for a bad address, ...
        text = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise CliError(f"--scheduler={address} is not allowed: no dask scheduler answered "
                       f"({type(exc).__name__}: {text}); expected the address of a running "
                       "scheduler, e.g. tcp://host:8786") from None
    finally:
        for lg, level in zip(quiet, levels):
            lg.setLevel(level)



def _no_scheduler(address: str, why: str) -> CliError:
    return CliError(f"--scheduler={address} is not allowed: no dask scheduler answered "
                    f"({why}); expected the address of a running scheduler, e.g. "
                    "tcp://host:8786")


def _probe(address: str) -> None:
    """Refuse a malformed address, or a TCP address where nothing listens, in one line.

    ``distributed.Client`` raises on both too, but the half-built client then waits 20 s
    in its ``__del__`` and prints a traceback at exit.
    """
    import socket

    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location) if scheme in ("tcp", "tls", "ws", "wss") \
            else (None, None)
    except (ValueError, TypeError) as exc:
        raise _no_scheduler(address, f"malformed address: {' '.join(str(exc).split())}") \
            from None
    if host is None:  # another transport (inproc, ucx): the Client's own check
        return
    try:
        socket.create_connection((host or "localhost", port), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        raise _no_scheduler(address, f"cannot connect to {host or 'localhost'}:{port}: "
                            f"{exc.strerror or type(exc).__name__}") from None


def parse_list(option: str, tokens: list[str]) -> list[float]:
    """Space-separated numbers and inclusive ``START:STOP:STEP`` ranges, in order."""
    out: list[float] = []
    for tok in tokens:
        parts = tok.split(":")
        try:
            nums = [float(p) for p in parts]
        except ValueError:
            raise CliError(f"{option} {tok!r} is not allowed: expected a number or "
                           "START:STOP:STEP") from None
        if not all(math.isfinite(x) for x in nums) or len(nums) not in (1, 3):
            raise CliError(f"{option} {tok!r} is not allowed: expected a finite number or "
                           "START:STOP:STEP")
        if len(nums) == 1:
            out.append(nums[0])
            continue
        start, stop, step = nums
        if step <= 0 or stop < start:
            raise CliError(f"{option} {tok!r} is not allowed: expected START:STOP:STEP with "
                           "STEP > 0 and STOP >= START")
        n = int(math.floor((stop - start) / step + 1e-9)) + 1
        if n > 1_000_000:
            raise CliError(f"{option} {tok!r} is not allowed: expected at most 1e6 values")
        out.extend(float(v) for v in start + step * np.arange(n))
    return out


def register(sub) -> None:
    p = sub.add_parser("sweep", help=HELP, description=HELP, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--speed", nargs="+", required=True, metavar="KMH",
                   help="running speeds, km/h (> 0)")
    g = p.add_argument_group("vehicle")
    add_vehicle_file_option(g)
    g.add_argument("--k", nargs="+", default=None, metavar="N_PER_M",
                   help="Maxwell anti-yaw damper stiffness values, N/m (default 1e7)")
    g.add_argument("--c", nargs="+", default=None, metavar="NS_PER_M",
                   help="Maxwell anti-yaw damper damping values, N s/m (default 5e5)")
    g.add_argument("--alpha", nargs="+", default=["10"], metavar="DEG",
                   help="mounting angles, degrees in [0, 90] (default 10)")
    g.add_argument("--no-ayd", action="store_true", help="leave the anti-yaw dampers out")
    g.add_argument("--damper", metavar="NAME", default=None,
                   help="anti-yaw damper model (kelvin_voigt, maxwell, zener, maxwell_bushing, "
                        "generalized_maxwell, inerter_spring_damper, bilinear; a nonlinear "
                        "law is linearised at every point: Gaussian equivalent linearisation)")
    g.add_argument("--damper-param", metavar="KEY=VALUES", nargs="+", default=None,
                   action="extend", dest="damper_param",
                   help="parameters of --damper, SI units; a comma list or START:STOP:STEP "
                        "sweeps that parameter, e.g. k=1e7,2e7 c=5e5")
    g.add_argument("--damper-file", metavar="PATH", default=None,
                   help="anti-yaw damper from a JSON file (ayd-ss fit-damper --out)")
    p.add_argument("--track", nargs="+", type=track_arg, default=["low"], metavar=TRACK_CHOICES,
                   help="track quality or ORE B176 A values, rad m (default low)")
    p.add_argument("--psd", nargs="+", default=None, metavar="HZ",
                   help="also store the acceleration PSD at these frequencies, Hz")
    p.add_argument("--modal", action="store_true",
                   help="also store the carbody eigenfrequencies and damping ratios")
    from ..comfort.methods import METHODS, method_help

    p.add_argument("--method", choices=list(METHODS), default="exact",
                   help=f"variance method (default exact): {method_help()}")
    add_weighting_option(p)
    from ..comfort.indices import RIDE_INDICES

    p.add_argument("--index", nargs="+", choices=list(RIDE_INDICES), default=["nmv"],
                   metavar="NAME",
                   help=f"ride indices to store, of {', '.join(RIDE_INDICES)} (default nmv); "
                        "each with its own weighting (--weighting sets that of nmv)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes (default: all cores; 1 runs in this process)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the tasks on a dask.distributed cluster, e.g. tcp://host:8786 "
                        "(needs the dask extra and the same ayd_ss on the workers; this "
                        "process writes the checkpoints and --out)")
    p.add_argument("--compress", type=int, default=0, metavar="LEVEL",
                   help="gzip level 1-9 of the NetCDF variables (default 0: none)")
    p.add_argument("--chunk-size", type=int, default=None, metavar="N",
                   help="vehicles per task and per checkpoint (default: automatic)")
    p.add_argument("--out", required=True, metavar="PATH", help="NetCDF output file")
    p.add_argument("--fresh", action="store_true",
                   help="recompute everything instead of resuming")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    _paths.add_force_option(p)
    p._option_string_actions["--force"].help = (
        "overwrite an existing --out that ayd-ss did not write, or that holds a finished "
        "sweep of other options")
    p.set_defaults(func=run)


def _damper_params(items: list[str]) -> tuple[list[str], dict[str, object]]:
    """``KEY=VALUES`` items -> (scalar items for damper_from_args, params with lists)."""
    scalar, params = [], {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise CliError(f"--damper-param {item!r} is not allowed: expected KEY=VALUE, "
                           "e.g. k=2e7")
        if key in params:
            raise CliError(f"--damper-param {key} is given twice: expected each key once")
        values = parse_list(f"--damper-param {key}=", [t for t in text.split(",") if t])
        if not values:
            raise CliError(f"--damper-param {item!r} is not allowed: expected a value")
        params[key] = values[0] if len(values) == 1 and "," not in text and ":" not in text \
            else values
        scalar.append(f"{key}={values[0]!r}")
    return scalar, params


def _grid_kwargs(args: argparse.Namespace) -> dict:
    """The sweep() keywords the vehicle options describe (conflicts as one-line errors)."""
    given = {o for o, v in (("--k", args.k), ("--c", args.c)) if v is not None}
    scalar, params = _damper_params(args.damper_param) if args.damper_param else ([], None)
    ns = argparse.Namespace(
        k=parse_list("--k", args.k)[0] if args.k else 1e7,
        c=parse_list("--c", args.c)[0] if args.c else 5e5,
        no_ayd=args.no_ayd, damper=args.damper, damper_file=args.damper_file,
        damper_param=scalar if args.damper_param is not None else None, _given=given)
    alpha = parse_list("--alpha", args.alpha)
    for a in alpha:
        if not 0.0 <= a <= 90.0:
            raise CliError(f"--alpha={a:g} is not allowed: expected degrees in [0, 90]")
    kw: dict = {"alpha_deg": alpha}
    if args.no_ayd and given:
        raise CliError(f"{sorted(given)[0]} is not allowed with --no-ayd: expected one of them")
    if args.no_ayd or args.damper is not None or args.damper_file is not None:
        damper = damper_from_args(ns)  # the shared checks and the single-model forms
        if damper is None:
            kw["anti_yaw"] = False
        elif params is not None and any(isinstance(v, list) for v in params.values()):
            kw.update(damper=args.damper, damper_params=params)
        else:
            kw["damper"] = damper
        return kw
    if args.damper_param is not None:
        damper_from_args(ns)  # raises: --damper-param without --damper
    kw["k"] = parse_list("--k", args.k) if args.k else [1e7]
    kw["c"] = parse_list("--c", args.c) if args.c else [5e5]
    return kw


def _exit_now(code: int) -> None:
    """End the process now, after flushing its streams.

    The finished chunks are on disk (each written atomically as it arrived) and the
    workers are killed. The interpreter's exit handlers would join the process pool's
    management and queue threads, which can block on the killed workers' pipes
    (minutes) or write to pipes already closed (an ignored ``OSError`` printed at exit).
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


class _StderrLines(logging.Handler):
    def emit(self, record: logging.LogRecord) -> None:
        sys.stderr.write(f"ayd-ss sweep: {record.getMessage()}\n")


def run(args: argparse.Namespace) -> int:
    from ..studies.sweep import SweepExistsError, parts_dir, sweep

    _paths.check_out_file("--out", args.out, force=args.force, ours=_paths.is_ayd_ss_netcdf)
    speeds = parse_list("--speed", args.speed)
    for v in speeds:
        if v <= 0:
            raise CliError(f"--speed={v:g} is not allowed: expected speeds > 0 km/h")
    if args.jobs is not None and args.jobs < 1:
        raise CliError(f"--jobs={args.jobs} is not allowed: expected an integer >= 1")
    if args.scheduler is not None and args.jobs is not None:
        raise CliError("--jobs is not allowed with --scheduler: expected one of them (the "
                       "cluster's workers run the tasks)")
    if not 0 <= args.compress <= 9:
        raise CliError(f"--compress={args.compress} is not allowed: expected a gzip level, "
                       "an integer in [0, 9]")
    if args.chunk_size is not None and args.chunk_size < 1:
        raise CliError(f"--chunk-size={args.chunk_size} is not allowed: expected an "
                       "integer >= 1")
    kw = _grid_kwargs(args)
    base = vehicle_file_from_args(args)
    if base is not None:
        kw["vehicle"] = base
    psd = parse_list("--psd", args.psd) if args.psd else None
    track = args.track[0] if len(args.track) == 1 else list(args.track)
    logger = logging.getLogger("ayd_ss.studies.sweep")
    handler = _StderrLines(logging.INFO)
    logger.addHandler(handler)
    old_level = logger.level
    logger.setLevel(logging.INFO)
    client = connect(args.scheduler) if args.scheduler is not None else None
    t0 = time.perf_counter()
    try:
        ds = sweep(speeds, track=track, psd_f_hz=psd, modal=args.modal, method=args.method,
                   weighting=args.weighting, index=list(dict.fromkeys(args.index)),
                   jobs=args.jobs, chunk_size=args.chunk_size, executor=client,
                   out=args.out, resume=not args.fresh, compress=args.compress,
                   progress=False if args.no_progress else None, overwrite=args.force,
                   **kw)
    except SweepExistsError:
        raise CliError(f"--out={args.out} is not allowed: the file holds a finished sweep of "
                       "other options; expected a new path, the same options to reuse it, or "
                       "--force to replace it") from None
    except ValueError as exc:  # say the CLI option, not the keyword argument
        msg = re.sub(r"^speed_kmh\[\d+\]=", "speed_kmh=", str(exc))
        if msg.startswith("method="):  # a nonlinear damper with another method
            msg = re.sub(r"method='(\w+)'", r"--method \1", msg)
        for lib, opt in (("k=", "--k="), ("c=", "--c="), ("alpha_deg=", "--alpha="),
                         ("out=", "--out="),
                         ("psd_f_hz", "--psd"), ("track=", "--track="), ("speed_kmh", "--speed")):
            if msg.startswith(lib):
                msg = opt + msg[len(lib):]
                break
        raise CliError(msg) from None
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C adds no traceback
        sys.stderr.write(f"ayd-ss sweep: interrupted; finished chunks are kept in "
                         f"{parts_dir(args.out)}; re-run the same command to resume\n")
        _exit_now(130)
        return 130  # not reached (kept for readers and for a patched _exit_now)
    finally:
        logger.removeHandler(handler)
        logger.setLevel(old_level)
        if client is not None:
            client.close()
    elapsed = time.perf_counter() - t0
    first = args.index[0]
    main_var = ds[first] if first in ds else ds["status"]
    sizes = ", ".join(f"{d}: {n}" for d, n in main_var.sizes.items())
    bad = int((ds.status.astype(str).str.startswith("error")).sum())
    what = ("no anti-yaw dampers" if not kw.get("anti_yaw", True)
            else damper_label(kw["damper"]) if "damper" in kw and "damper_params" not in kw
            else f"{kw['damper']} grid" if "damper" in kw else "maxwell k x c grid")
    if ds.attrs.get("method") == "equivalent-linear":
        warned = int(ds.status.astype(str).str.startswith("warning: equivalent-linear").sum())
        what += (f" (equivalent-linear: {warned} point(s) whose estimated error exceeds "
                 f"{100 * ds.estimated_error.attrs['warn_threshold']:g} %)")
    print(f"wrote {args.out}: {sizes}; {what}; {bad} failed configuration(s); "
          f"{elapsed:.1f} s")
    if bad:
        first = next(s for s in ds.status.values.ravel() if str(s).startswith("error"))
        print(f"first failure: {first}")
    ds.close()  # opened lazily from --out
    return 0

