"""The recorded benchmark run: every figure the README and the docs quote, in one run.

Run from the repository root, on a quiet machine::

    python benchmarks/recorded_run.py > benchmarks/recorded/RUN.txt

Runs each benchmark in a fresh interpreter with the thread variables
(``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``, ``MKL_NUM_THREADS``) removed from the
environment, as a user who sets nothing runs them: the toolkit limits BLAS threads itself
where it runs batched small-matrix work. Prints the machine (CPU model, cores, memory,
Python, numpy, scipy, control), the date and the 1-minute load average before and after
each benchmark, then each benchmark's own output.
"""

from __future__ import annotations

import datetime as dt
import os
import platform
import subprocess
import sys
import time

BENCHMARKS = (
    ("cold nmv and the 200-speed curve", ["benchmarks/bench_perf.py"]),
    ("nmv_many against the per-call nmv", ["benchmarks/bench_batched.py"]),
    ("the million-point sweep", ["benchmarks/bench_grid.py", "--target-only"]),
    ("the report, quick and full", ["benchmarks/bench_report.py", "--repeats", "1"]),
    ("CLI start-up against numpy and scipy", ["benchmarks/bench_startup.py"]),
    ("one update of the Jupyter explorer", ["benchmarks/bench_explore.py"]),
    ("equivalent-linear NMV against a linear one", ["benchmarks/bench_nonlinear.py"]),
)
THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _memory_gib() -> str:
    try:
        with open("/proc/meminfo", encoding="utf-8") as fh:
            kib = int(fh.readline().split()[1])
        return f"{kib / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        return "unknown"


def _versions() -> str:
    code = ("import numpy, scipy, control, ayd_ss; "
            "print(f'numpy {numpy.__version__}, scipy {scipy.__version__}, '"
            "f'control {control.__version__}, ayd_ss {ayd_ss.__version__}')")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True).stdout.strip()


def main() -> int:
    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    env.setdefault("MPLBACKEND", "Agg")
    env["PYTHONPATH"] = os.getcwd() + (os.pathsep + env["PYTHONPATH"]
                                       if env.get("PYTHONPATH") else "")
    print("# Recorded benchmark run")
    print(f"date: {dt.datetime.now(dt.timezone.utc):%Y-%m-%d %H:%M} UTC")
    print(f"machine: {_cpu_model()}, {os.cpu_count()} cores, {_memory_gib()}, "
          f"{platform.system()} {platform.release()}")
    print(f"python {platform.python_version()}; {_versions()}")
    print("thread variables: none set (" + ", ".join(THREAD_VARIABLES) + " removed)")
    failed = 0
    for title, argv in BENCHMARKS:
        print(f"\n## {title}: python {' '.join(argv)}")
        print(f"load average before: {os.getloadavg()[0]:.2f}")
        t0 = time.perf_counter()
        run = subprocess.run([sys.executable, *argv], env=env, capture_output=True, text=True)
        print(run.stdout.rstrip())
        if run.returncode:
            failed += 1
            print(f"FAILED (exit {run.returncode}): {run.stderr.strip().splitlines()[-1:]}")
        print(f"load average after: {os.getloadavg()[0]:.2f}; "
              f"{time.perf_counter() - t0:.0f} s")
        sys.stdout.flush()
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
