"""``ayd-ss report --quick`` against the full report: time of each, and their ratio.

Run from the repository root::

    PYTHONPATH=$PWD python benchmarks/bench_report.py [--repeats 2]

No thread variable is needed: the report limits BLAS to one thread itself
(:mod:`ayd_ss._threads`), as a user who sets nothing runs it.

Each run is a fresh ``python -m ayd_ss report --jobs 1 --no-progress [--quick]`` process
into a new temporary directory (so imports count, as they do for a user). Printed per
mode: the report's own elapsed time (the ``in X s`` of its last line), the wall time of
the whole process and its CPU time (user + system, from ``getrusage`` of the child), each
the median over the repeats; then quick/full for each. The runs alternate quick and full
so that a burst of another user's load hits both. The target is quick <= 25 % of full.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def one_run(quick: bool) -> tuple[float, float, float]:
    """(report seconds, process wall seconds, process CPU seconds) of one report."""
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, "-m", "ayd_ss", "report", "--out", os.path.join(tmp, "r"),
                "--jobs", "1", "--no-progress"] + (["--quick"] if quick else [])
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        proc = subprocess.run(argv, capture_output=True, text=True, check=True)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    m = re.search(r" in ([0-9.]+) s;", proc.stdout)
    return float(m.group(1)) if m else float("nan"), wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2)
    n = ap.parse_args().repeats
    runs: dict[bool, list[tuple[float, float, float]]] = {False: [], True: []}
    for _ in range(n):
        for quick in (True, False):
            runs[quick].append(one_run(quick))
    med = {q: [statistics.median(r[i] for r in runs[q]) for i in range(3)] for q in runs}
    print(f"load average {os.getloadavg()[0]:.2f}, {n} run(s) each, medians")
    print(f"{'mode':6s} {'report s':>9s} {'wall s':>8s} {'cpu s':>7s}")
    for q, name in ((False, "full"), (True, "quick")):
        rep, wall, cpu = med[q]
        print(f"{name:6s} {rep:9.2f} {wall:8.2f} {cpu:7.2f}")
    ratio = [100.0 * a / b for a, b in zip(med[True], med[False])]
    print(f"{'quick/full %':12s} report {ratio[0]:.0f} %, wall {ratio[1]:.0f} %, "
          f"cpu {ratio[2]:.0f} %  (target <= 25 %)")


if __name__ == "__main__":
    main()
