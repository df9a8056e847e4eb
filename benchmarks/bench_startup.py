"""Start-up time of the command line against that of numpy and scipy, in one run.

    python benchmarks/bench_startup.py [--repeat N]

Measures the wall time of three commands, each in a fresh interpreter, N times (default 7)
in interleaved order, so a change in the machine's load affects all three alike:

* ``python -c "import numpy, scipy.linalg, scipy.optimize"`` (the reference),
* ``python -m ayd_ss nmv --speed 300``,
* ``python -m ayd_ss eig``,

and prints the median and minimum of each and the ratios of the medians to the reference
(the target: at most 1.5).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

COMMANDS = {
    "import numpy, scipy": [sys.executable, "-c", "import numpy, scipy.linalg, scipy.optimize"],
    "ayd-ss nmv --speed 300": [sys.executable, "-m", "ayd_ss", "nmv", "--speed", "300"],
    "ayd-ss eig": [sys.executable, "-m", "ayd_ss", "eig"],
}
TARGET = 1.5


def _run(cmd: list[str], env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="runs of each command (default 7)")
    args = ap.parse_args()
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    for cmd in COMMANDS.values():  # warm the file cache; not timed
        _run(cmd, env)
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for _ in range(args.repeat):
        for name, cmd in COMMANDS.items():
            times[name].append(_run(cmd, env))
    ref = statistics.median(times["import numpy, scipy"])
    print(f"{'command':<26}{'median (s)':>11}{'min (s)':>9}{'ratio':>7}")
    for name, ts in times.items():
        med = statistics.median(ts)
        print(f"{name:<26}{med:>11.3f}{min(ts):>9.3f}{med / ref:>7.2f}")
    worst = max(statistics.median(ts) for n, ts in times.items() if n != "import numpy, scipy")
    verdict = "meets" if worst / ref <= TARGET else "misses"
    print(f"worst ratio {worst / ref:.2f} {verdict} the target <= {TARGET} "
          f"({args.repeat} runs each; load average {os.getloadavg()[0]:.1f} on "
          f"{os.cpu_count()} CPUs)")


if __name__ == "__main__":
    main()
