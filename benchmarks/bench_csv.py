"""Peak memory (and time) of reading a 1-hour, 1 kHz acceleration CSV.

Writes the record (3.6 million rows, ``time_s,accel_z_m_per_s2``) to a temporary
directory, then reads it in a fresh interpreter and prints that process's peak resident
set size (``resource.getrusage``, Linux ``ru_maxrss`` in KiB). ``--comfort`` also runs the
whole ``comfort_from_acceleration`` chain on it; ``--baseline`` prints the peak of the
imports alone. Run from the repository root::

    python benchmarks/bench_csv.py [--hours 1] [--fs 1000] [--comfort]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

CHILD = """
import resource, sys, time
from ayd_ss.io.signals import read_acceleration_csv
from ayd_ss.weighting.en12299 import comfort_from_acceleration
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.perf_counter()
rec = read_acceleration_csv(sys.argv[1])
t_read = time.perf_counter() - t
if sys.argv[2] == "1":
    res = comfort_from_acceleration(rec.accel, rec.fs)
t_all = time.perf_counter() - t
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(rec.accel.size, base, peak, t_read, t_all)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--fs", type=float, default=1000.0)
    ap.add_argument("--comfort", action="store_true", help="also weight and evaluate")
    args = ap.parse_args()
    n = int(round(args.hours * 3600 * args.fs))
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "record.csv"
        rng = np.random.default_rng(0)
        with path.open("w") as fh:
            fh.write("time_s,accel_z_m_per_s2\n")
            for start in range(0, n, 500_000):
                k = np.arange(start, min(n, start + 500_000))
                a = 0.3 * rng.standard_normal(k.size)
                np.savetxt(fh, np.c_[k / args.fs, a], fmt=("%.6f", "%.6e"), delimiter=",")
        size_mb = path.stat().st_size / 1e6
        out = subprocess.run([sys.executable, "-c", CHILD, str(path),
                              "1" if args.comfort else "0"],
                             capture_output=True, text=True, check=True).stdout.split()
    rows, base, peak = int(out[0]), int(out[1]) / 1024, int(out[2]) / 1024
    what = "read + comfort_from_acceleration" if args.comfort else "read_acceleration_csv"
    print(f"{rows} rows ({args.hours:g} h at {args.fs:g} Hz, {size_mb:.0f} MB file): "
          f"{what}: peak RSS {peak:.0f} MB (imports alone {base:.0f} MB), "
          f"read {float(out[3]):.1f} s, total {float(out[4]):.1f} s")


if __name__ == "__main__":
    main()
