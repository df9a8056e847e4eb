"""Batched NMV (``ayd_ss.nmv_many``) and analytic gradients against per-call baselines.

Run from the repository root, once per BLAS thread count::

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_batched.py     # ~3 min on a loaded box
    OPENBLAS_NUM_THREADS=2 python benchmarks/bench_batched.py

Every figure is printed beside its baseline, measured in the same run, and beside the
1-minute load average at the time (the machine is shared). Each configuration is
different (random ``k`` in [1e6, 1e8] N/m, ``c`` in [1e4, 5e6] N s/m, ``alpha`` in
[0, 30] deg, speed in [40, 350] km/h, one speed each), NMV at three points.

Rates are given two ways: per wall-clock second and per CPU second of this process
(``time.process_time``). On a machine loaded by other users the wall rate is what this
process got, the CPU rate what it would get on idle cores (``jobs`` threads share the
same CPU budget, so their CPU rate shows the threading overhead, their wall rate the gain
when a second core is free).

Baselines: the per-call path (``ayd_ss.nmv`` in a loop, a new vehicle each call) and the
tuned frequency integration of ``bench_perf.py`` (eigen-based responses on the smallest
Gauss-Legendre grid within 1e-6 of exact, built per vehicle).

The design grid (``grid_variances``: 10,000 random Maxwell configurations x 50 speeds,
one eigendecomposition per configuration) is given in (configuration, speed) points per
second beside the per-vehicle loop ``ComfortModel(vehicle).variances_batch(speeds)``
(timed on the first 100 configurations of the same draw), with the largest relative
difference between the two on those configurations.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

import ayd_ss
from ayd_ss import Vehicle, nmv_gradient, nmv_many
from ayd_ss.comfort.batched import batch_variances, grid_variances, nmv_many_result
from ayd_ss.comfort.model import ComfortModel

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_perf import FrequencyIntegration, tuned_grid  # noqa: E402

RNG = np.random.default_rng(15)
P3 = ("center", "front", "rear")


def load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def draw(n):
    return (RNG.uniform(40.0, 350.0, n), 10 ** RNG.uniform(6, 8, n),
            10 ** RNG.uniform(4, math.log10(5e6), n), RNG.uniform(0.0, 30.0, n))


def timed(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


def ref_nmv(v, k, c, alpha_deg, anti_yaw=True):
    r = ayd_ss.nmv(float(v), k=float(k), c=float(c), alpha_deg=float(alpha_deg),
                   anti_yaw=anti_yaw)
    return np.array([getattr(r, p) for p in P3])


def line(name, value, unit, base=None, base_name="", note=""):
    b = "" if base is None else f"   vs {base_name} {base:.4g} {unit} (x{value / base:.3g})"
    print(f"{name:<40}{value:>12.4g} {unit}{b}   [{load()}]{note}")


def main() -> None:
    print(f"bench_batched: OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}, "
          f"{os.cpu_count()} cores, {load()}")
    nmv_many(200.0, 1e7, 5e5, 10.0)  # build the templates once
    # -- baselines -------------------------------------------------------------------
    v, k, c, a = draw(200)
    _, w_loop, c_loop = timed(lambda: [ref_nmv(*x) for x in zip(v, k, c, a)])
    base_wall, base_cpu = 200 / w_loop, 200 / c_loop
    line("per-call nmv loop, wall", base_wall, "cfg/s")
    line("per-call nmv loop, CPU", base_cpu, "cfg/CPU-s")
    sample = [ComfortModel(Vehicle.from_paper(k[i], c[i], a[i])) for i in range(5)]
    panels = tuned_grid(sample, lambda m, _v=v: np.array([_v[sample.index(m)] / 3.6]))

    def freq_loop():
        for i in range(60):
            veh = Vehicle.from_paper(k[i], c[i], a[i])
            FrequencyIntegration(veh, panels).variances(np.array([v[i] / 3.6]))

    _, w_f, c_f = timed(freq_loop)
    line("tuned frequency integration, wall", 60 / w_f, "cfg/s",
         note=f"  ({panels} panels, within 1e-6 of exact)")
    line("tuned frequency integration, CPU", 60 / c_f, "cfg/CPU-s")
    # -- throughput of nmv_many ------------------------------------------------------
    for n in (10_000, 100_000):
        v, k, c, a = draw(n)
        for jobs in (1, 2):
            res, wall, cpu = timed(lambda w=jobs, x=(v, k, c, a): nmv_many_result(
                *x, jobs=w))
            line(f"nmv_many N={n} jobs={jobs}, wall", n / wall, "cfg/s", base_wall,
                 "per-call")
            line(f"nmv_many N={n} jobs={jobs}, CPU", n / cpu, "cfg/CPU-s", base_cpu,
                 "per-call", f"  fallbacks {res.n_fallback}")
    # -- the design grid: one eigendecomposition per configuration, 50 speeds each ---------
    speeds = np.linspace(40.0, 350.0, 50) / 3.6
    _, k, c, a = draw(10_000)
    nb = 100
    ref = np.empty((nb, len(speeds), 3))

    def per_vehicle():
        for i in range(nb):
            ref[i] = ComfortModel(Vehicle.from_paper(k[i], c[i], a[i])).variances_batch(
                speeds)[0]

    _, w_pv, c_pv = timed(per_vehicle)
    pv_wall, pv_cpu = nb * len(speeds) / w_pv, nb * len(speeds) / c_pv
    line("per-vehicle variances_batch loop, wall", pv_wall, "pt/s")
    line("per-vehicle variances_batch loop, CPU", pv_cpu, "pt/CPU-s")
    npts = len(k) * len(speeds)
    for jobs in (1, 2):
        g, wall, cpu = timed(lambda w=jobs: grid_variances(None, speeds, k, c, np.radians(a),
                                                           jobs=w))
        line(f"grid_variances 1e4 x 50 jobs={jobs}, wall", npts / wall, "pt/s", pv_wall,
             "per-vehicle")
        line(f"grid_variances 1e4 x 50 jobs={jobs}, CPU", npts / cpu, "pt/CPU-s",
             pv_cpu, "per-vehicle", f"  fallbacks {g.n_fallback}, errors {g.n_error}")
    line("grid_variances vs per-vehicle, 100 configs", float(np.max(np.abs(
        g.weighted[0, :nb] / ref - 1))), "max rel")
    # split of the time: the closed form alone (configurations that do not fall back,
    # timed on their own) and the robust fallbacks
    v, k, c, a = draw(20_000)
    _, fb = batch_variances(v / 3.6, k, c, np.radians(a))
    ok = ~fb
    _, _, cpu_cf = timed(lambda: batch_variances(v[ok] / 3.6, k[ok], c[ok], np.radians(a[ok])))
    idx = np.flatnonzero(fb)
    _, _, cpu_fb = timed(lambda: batch_variances(v[idx] / 3.6, k[idx], c[idx],
                                                 np.radians(a[idx])))
    line("closed form alone (no fallbacks), CPU", ok.sum() / cpu_cf, "cfg/CPU-s")
    line("one robust fallback, CPU", cpu_fb / max(len(idx), 1) * 1e3, "ms",
         note=f"  ({len(idx)} of 20000 fell back)")
    # -- agreement -------------------------------------------------------------------
    v, k, c, a = draw(300)
    fast = nmv_many(v, k, c, a)
    ref = np.array([ref_nmv(*x) for x in zip(v, k, c, a)])
    vs = np.linspace(40.0, 350.0, 12)
    fast0 = nmv_many(vs, anti_yaw=False)
    ref0 = np.array([ref_nmv(x, 1e7, 5e5, 10.0, anti_yaw=False) for x in vs])
    line("agreement, 300 random configs", float(np.max(np.abs(fast / ref - 1))), "max rel")
    line("agreement, no dampers, 12 speeds", float(np.max(np.abs(fast0 / ref0 - 1))),
         "max rel")
    # -- gradients -------------------------------------------------------------------
    pt = dict(k=2e7, c=3e5, alpha_deg=12.0)
    speed = 250.0
    g, w_g, c_g = timed(lambda: nmv_gradient(speed, **pt))
    steps = {"k": 1e-4 * pt["k"], "c": 1e-4 * pt["c"], "alpha_deg": 1e-3}

    def fd():
        out = []
        for name, h in steps.items():
            hi = dict(pt, **{name: pt[name] + h})
            lo = dict(pt, **{name: pt[name] - h})
            out.append((ref_nmv(speed, **hi) - ref_nmv(speed, **lo)) / (2 * h))
        return np.stack(out, axis=1)

    d, w_fd, c_fd = timed(fd)
    err = float(np.max(np.abs(g.d_nmv - d) / np.abs(d).max(axis=0)))
    line("gradient (k, c, alpha) vs central FD", err, "max rel err")
    line("one gradient (k, c, alpha), wall", w_g * 1e3, "ms", w_fd * 1e3, "central FD")
    line("one gradient (k, c, alpha), CPU", c_g * 1e3, "ms", c_fd * 1e3, "central FD")
    from ayd_ss.comfort.gradients import AFFINE_FIELDS

    wrt = ("k", "c", "alpha_deg") + AFFINE_FIELDS
    _, w_g8, c_g8 = timed(lambda: nmv_gradient(speed, wrt=wrt, **pt))
    line(f"one gradient ({len(wrt)} parameters), CPU", c_g8 * 1e3, "ms",
         c_fd / 3 * len(wrt) * 1e3, "central FD (est. 2 calls/param)")


if __name__ == "__main__":
    main()
