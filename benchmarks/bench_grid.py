"""The million-point design grid through ``sweep``: time, throughput, peak memory, file size.

Run from the repository root::

    python benchmarks/bench_grid.py                 # ~3-5 min, 2 cores
    python benchmarks/bench_grid.py --small         # cluster runs on 1/5
    python benchmarks/bench_grid.py --target-only   # case 1 only (~15 s)

No thread variable is needed: the sweep limits BLAS to one thread in its tasks itself
(:mod:`ayd_ss._threads`), so the figures are those of a user who sets nothing. The
environment's ``OPENBLAS_NUM_THREADS`` and ``OMP_NUM_THREADS`` are printed.

The grid is the design-scale example: 50 k (1e6 to 1e8 N/m) x 50 c (1e4 to 5e6 N s/m) x 8 alpha
(0 to 35 deg) x 50 speeds (50 to 350 km/h), exact method, NMV at three points: 1e6
configuration-speed points (3e6 NMV values). Every case runs in a fresh subprocess, so
each peak memory is that case's own:

1. ``sweep(..., jobs=2, out=FILE)``: the target (<= 60 s on 2 cores). Wall time, points/s,
   peak RSS of the main process (``getrusage``, and psutil samples every 20 ms) and of
   the two pool workers (sum and max of the samples; ``RUSAGE_CHILDREN`` is the largest
   single worker), the file size.
2. The same without ``out`` (the in-memory dataset).
3. Baseline, same run: the per-vehicle path (one ComfortModel per configuration,
   ``ayd_ss.studies.sweep.BATCHED = False``) on a tenth of the grid (5 k values).
4. The grid on a ``distributed.LocalCluster(n_workers=1 and 2, threads_per_worker=1,
   processes=True)``, ``executor=client, out=FILE``: strong scaling 1 -> 2 workers,
   with the workers' peak RSS (``client.run`` of ``getrusage`` in each worker).

The machine is shared: the 1-minute load average is printed before and after each case.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

KIB_MB = 1024 / 1e6  # ru_maxrss is in KiB on Linux; figures are in MB (1e6 bytes)
GRID = {"n_k": 50, "n_c": 50, "n_alpha": 8, "n_speed": 50}


def _grid(n_k: int):
    import numpy as np

    return dict(speed_kmh=np.linspace(50.0, 350.0, GRID["n_speed"]),
                k=np.geomspace(1e6, 1e8, n_k), c=np.geomspace(1e4, 5e6, GRID["n_c"]),
                alpha_deg=np.linspace(0.0, 35.0, GRID["n_alpha"]))


def _points(n_k: int) -> int:
    return n_k * GRID["n_c"] * GRID["n_alpha"] * GRID["n_speed"]


class _Sampler:
    """RSS of this process and of its children, sampled every 20 ms in a thread."""

    def __init__(self):
        import psutil

        self.me = psutil.Process()
        self.main = self.kids_sum = self.kids_max = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            try:
                self.main = max(self.main, self.me.memory_info().rss)
                rss = []
                for c in self.me.children(recursive=True):
                    try:
                        rss.append(c.memory_info().rss)
                    except Exception:  # a child that just exited
                        pass
                if rss:
                    self.kids_sum = max(self.kids_sum, sum(rss))
                    self.kids_max = max(self.kids_max, max(rss))
            except Exception:
                pass
            self._stop.wait(0.02)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()


def _cpu_s() -> float:
    """CPU seconds (user + system) of the calling process."""
    import resource

    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _case(kind: str, n_k: int, workers: int, out: str | None) -> dict:
    """One measurement, in this (fresh) process; returns the figures."""
    import resource

    import psutil
    import xarray as xr

    import ayd_ss.studies.sweep as S
    import ayd_ss.studies.sweep.api as api

    xr.Dataset({"a": ("x", [1.0])})  # xarray's lazy imports (dask) before the baseline
    base = psutil.Process().memory_info().rss
    kw = dict(_grid(n_k), progress=False)
    res: dict = {"kind": kind, "points": _points(n_k), "baseline_rss_mb": base / 1e6}
    client = cluster = None
    if kind == "per_vehicle":
        S.BATCHED = False
    if kind == "cluster":
        import distributed

        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                           processes=True, dashboard_address=None)
        client = distributed.Client(cluster)
        client.run(lambda: __import__("ayd_ss.studies.sweep"))  # warm the workers
        kw["executor"] = client
    else:
        kw["jobs"] = workers
    phases = {"write_s": 0.0}
    real_write = api._write_from_parts

    def timed_write(*a, **k):  # the streaming of the checkpoints into the file
        t = time.perf_counter()
        real_write(*a, **k)
        phases["write_s"] = time.perf_counter() - t

    api._write_from_parts = timed_write
    if client is not None:
        cpu0 = client.run(_cpu_s)
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    c0 = _cpu_s()
    with _Sampler() as s:
        ds = S.sweep(**kw, out=out)
        bad = int((ds.status != "ok").sum())
    wall = time.perf_counter() - t0
    res["main_cpu_s"] = _cpu_s() - c0
    res.update(phases)
    if client is not None:
        cpu1 = client.run(_cpu_s)
        res["workers_cpu_s"] = sum(cpu1[w] - cpu0.get(w, 0.0) for w in cpu1)
    else:
        ch = resource.getrusage(resource.RUSAGE_CHILDREN)  # the pool's workers, reaped
        res["workers_cpu_s"] = ch.ru_utime + ch.ru_stime
    res.update(wall_s=wall, points_per_s=res["points"] / wall, load_before=load0,
               load_after=os.getloadavg()[0], not_ok=bad,
               main_peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * KIB_MB,
               main_peak_sampled_mb=s.main / 1e6, children_sum_peak_mb=s.kids_sum / 1e6,
               children_max_peak_mb=s.kids_max / 1e6)
    if out:
        res["file_mb"] = Path(out).stat().st_size / 1e6
    if client is not None:
        peaks = client.run(lambda: __import__("resource").getrusage(0).ru_maxrss * KIB_MB)
        res["worker_peak_rss_mb"] = sorted(peaks.values())
        client.close()
        cluster.close()
    else:
        res["largest_child_peak_rss_mb"] = \
            resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * KIB_MB
    return res


def _run_case(kind: str, n_k: int, workers: int, with_file: bool) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, __file__, "--case", kind, "--n-k", str(n_k), "--workers",
                str(workers)] + (["--out", str(Path(tmp) / "grid.nc")] if with_file else [])
        proc = subprocess.run(argv, capture_output=True, text=True)
        if proc.returncode:
            raise SystemExit(f"case {kind} failed:\n{proc.stderr}")
        return json.loads(proc.stdout.strip().splitlines()[-1])


def _show(title: str, r: dict) -> None:
    print(f"\n{title}")
    print(f"  points {r['points']:,}  wall {r['wall_s']:.1f} s  "
          f"{r['points_per_s']:,.0f} points/s  load {r['load_before']:.1f} -> "
          f"{r['load_after']:.1f}  status not ok: {r['not_ok']}")
    print(f"  main process: baseline after imports {r['baseline_rss_mb']:.0f} MB, peak "
          f"{r['main_peak_rss_mb']:.0f} MB (getrusage; sampled {r['main_peak_sampled_mb']:.0f} MB)"
          f", so {r['main_peak_rss_mb'] - r['baseline_rss_mb']:.0f} MB for the sweep")
    cpu = r["main_cpu_s"] + r["workers_cpu_s"]
    print(f"  CPU: main {r['main_cpu_s']:.1f} s, workers {r['workers_cpu_s']:.1f} s; "
          f"{r['points'] / cpu:,.0f} points per CPU-second; streaming into the file "
          f"{r['write_s']:.1f} s of the wall time")
    if "worker_peak_rss_mb" in r:
        print("  cluster workers: peak RSS "
              + ", ".join(f"{v:.0f}" for v in r["worker_peak_rss_mb"]) + " MB (getrusage); "
              f"nannies + workers sampled: sum {r['children_sum_peak_mb']:.0f} MB, "
              f"max {r['children_max_peak_mb']:.0f} MB")
    else:
        print(f"  pool workers: sampled peak sum {r['children_sum_peak_mb']:.0f} MB, max "
              f"{r['children_max_peak_mb']:.0f} MB; largest worker peak (getrusage) "
              f"{r['largest_child_peak_rss_mb']:.0f} MB")
    if "file_mb" in r:
        print(f"  file {r['file_mb']:.1f} MB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--n-k", type=int, default=GRID["n_k"], help=argparse.SUPPRESS)
    ap.add_argument("--workers", type=int, default=2, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--small", action="store_true",
                    help="cluster runs on a fifth of the grid (10 k values)")
    ap.add_argument("--no-cluster", action="store_true", help="skip the LocalCluster runs")
    ap.add_argument("--target-only", action="store_true",
                    help="only case 1 (the million-point grid into a file)")
    args = ap.parse_args()
    if args.case:
        print(json.dumps(_case(args.case, args.n_k, args.workers, args.out)))
        return
    import ayd_ss

    print(f"ayd_ss {ayd_ss.__version__}, {os.cpu_count()} cores, OPENBLAS_NUM_THREADS="
          f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}, OMP_NUM_THREADS="
          f"{os.environ.get('OMP_NUM_THREADS', 'unset')}, load average "
          + " ".join(f"{x:.2f}" for x in os.getloadavg()))
    n = GRID["n_k"]
    target = _run_case("pool", n, 2, True)
    _show("1. million-point grid, sweep(jobs=2, out=FILE)  [target <= 60 s]", target)
    if args.target_only:
        return
    _show("2. the same, in memory (no out)", _run_case("pool", n, 2, False))
    base = _run_case("per_vehicle", n // 10, 2, False)
    _show("3. baseline: per-vehicle ComfortModel path, jobs=2, a tenth of the grid", base)
    gain = target["points_per_s"] / base["points_per_s"]
    print(f"  batched sweep / per-vehicle sweep: {gain:.1f} x (points/s)")
    if not args.no_cluster:
        nk = n // 5 if args.small else n
        one = _run_case("cluster", nk, 1, True)
        _show(f"4a. LocalCluster(n_workers=1), out=FILE, {'a fifth of ' if args.small else ''}"
              "the grid", one)
        two = _run_case("cluster", nk, 2, True)
        _show("4b. LocalCluster(n_workers=2), the same grid", two)
        print(f"  scaling 1 -> 2 workers: {one['wall_s'] / two['wall_s']:.2f} x "
              f"(ideal 2 on 2 idle cores)")


if __name__ == "__main__":
    main()
