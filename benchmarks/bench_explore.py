"""Time one update of the Jupyter explorer (ayd_ss.explore), widget by widget.

    python benchmarks/bench_explore.py [--repeat N]

Each update recomputes the ride index, the modal analysis, the Bode magnitude and (when the
damper or the angle changed) the critical speed, and redraws the figure to PNG. The target
is under 150 ms per update on the 2-core machine. Prints the median and the worst wall time
per control, and the CPU time (which a loaded machine inflates less than the wall time).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("MPLBACKEND", "Agg")

from ayd_ss.explore import explore  # noqa: E402

MOVES = {  # control -> values it takes in turn
    "speed": [200.0, 250.0, 300.0, 350.0],
    "k": [5e6, 2e7, 4e7, 1e7],
    "c": [2e5, 8e5, 1.5e6, 5e5],
    "alpha": [5.0, 20.0, 40.0, 10.0],
    "track": ["high", "low", "high", "low"],
    "index": ["wz", "iso2631", "nmv", "wz"],
    "point": ["B1", "C", "B2", "all"],
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2, help="passes over the moves (default 2)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    ex = explore()
    print(f"explore() first display: {1e3 * (time.perf_counter() - t0):.0f} ms")
    print(f"{'control':<8}{'n':>4}{'median (ms)':>13}{'max (ms)':>10}{'cpu median (ms)':>17}")
    every = []
    for name, values in MOVES.items():
        wall, cpu = [], []
        for _ in range(args.repeat):
            for v in values:
                c0 = time.process_time()
                w0 = time.perf_counter()
                getattr(ex, name).value = v
                wall.append(1e3 * (time.perf_counter() - w0))
                cpu.append(1e3 * (time.process_time() - c0))
        every += wall
        print(f"{name:<8}{len(wall):>4}{statistics.median(wall):>13.1f}{max(wall):>10.1f}"
              f"{statistics.median(cpu):>17.1f}")
    print(f"all updates: median {statistics.median(every):.1f} ms, max {max(every):.1f} ms "
          f"(target < 150 ms); load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")


if __name__ == "__main__":
    main()
