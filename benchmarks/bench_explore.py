"""Time one update of the Jupyter explorer (ayd_ss.explore), control by control.

    python benchmarks/bench_explore.py [--repeat N]

An update is the whole reaction to a widget's new value, as in a notebook: the ride index,
the modal analysis and the Bode magnitude recomputed, the figure redrawn and encoded to PNG
and the HTML widgets written (what is left is the browser showing them). A change of ``k``,
``c`` or ``alpha`` also starts the critical-speed scan in a background thread; the update
does not wait for it, and its time until the critical speed is shown is printed apart. The
benchmark waits for that scan before the next move, as a person reading the result would.

The target is under 150 ms per update on the 2-core machine. The machine may be shared:
the wall time is then inflated, so the CPU time of the updating thread is printed beside it
(and the load average). ``redraws`` counts the redraws of a panel's background (axes,
ticks, labels: when its axis range has to change); the other updates draw the moving
artists over the kept background.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("MPLBACKEND", "Agg")

from ayd_ss.explorer import explore  # noqa: E402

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
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    ex = explore()
    ex.wait()
    print(f"explore() first display, critical speed included: "
          f"{1e3 * (time.perf_counter() - t0):.0f} ms")
    fig = ex._fig
    draw_artist, redraws = fig.draw_artist, [0]

    def counting_draw_artist(artist):  # a panel's background is its axes drawn anew
        redraws[0] += artist in fig.axes
        return draw_artist(artist)

    fig.draw_artist = counting_draw_artist
    print(f"{'control':<8}{'n':>4}{'wall median':>13}{'wall max':>10}{'cpu median':>12}"
          f"{'cpu max':>9}{'redraws':>9}{'critical shown':>16}")
    print(f"{'':<12}{'(ms)':>13}{'(ms)':>10}{'(ms)':>12}{'(ms)':>9}{'':>9}"
          f"{'(wall ms)':>16}")
    every_wall, every_cpu = [], []
    for name, values in MOVES.items():
        wall, cpu, critical = [], [], []
        redraws[0] = 0
        for _ in range(args.repeat):
            for v in values:
                c0 = time.thread_time()  # this thread: not the background scan
                w0 = time.perf_counter()
                getattr(ex, name).value = v
                w1 = time.perf_counter()
                cpu.append(1e3 * (time.thread_time() - c0))
                wall.append(1e3 * (w1 - w0))
                if ex.results.critical_pending:
                    ex.wait()
                    critical.append(1e3 * (time.perf_counter() - w0))
        every_wall += wall
        every_cpu += cpu
        shown = f"{statistics.median(critical):.0f}" if critical else "-"
        print(f"{name:<8}{len(wall):>4}{statistics.median(wall):>13.1f}{max(wall):>10.1f}"
              f"{statistics.median(cpu):>12.1f}{max(cpu):>9.1f}{redraws[0]:>9}{shown:>16}")
    print(f"all {len(every_wall)} updates: wall median {statistics.median(every_wall):.1f} ms, "
          f"max {max(every_wall):.1f} ms; cpu median {statistics.median(every_cpu):.1f} ms, "
          f"max {max(every_cpu):.1f} ms (target < 150 ms)")
    print(f"load average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end, on "
          f"{os.cpu_count()} CPUs")


if __name__ == "__main__":
    main()
