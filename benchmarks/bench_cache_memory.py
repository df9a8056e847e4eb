"""Memory held by the caches: distinct speed batches and many distinct vehicles stay bounded.

Run from the repository root (about 1 minute)::

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_cache_memory.py [--batches 12] [--vehicles 40]

1. ``ComfortModel(Vehicle()).variances_batch`` on ``--batches`` distinct batches of 20,000
   speeds (about 12 MB of track-filter and delay factors each): after each batch, the
   bytes held by the speed-batch cache (``comfort.methods.exact._speed_parts``, bounded by
   ``SPEED_PARTS_BYTES``) and the memory traced by :mod:`tracemalloc` (current, and the
   peak during that batch).
2. ``nmv_many`` (200 configurations, one speed each) on ``--vehicles`` distinct vehicles
   (each another carbody mass), then on as many distinct callable layouts (a new closure
   each, dropped after its call): how many templates stay alive (weak references), how
   many layouts the value-keyed ``comfort.layouts._interned`` holds (bound: its
   ``maxsize``), and the traced memory.

Figures are printed, not asserted; the byte and count bounds are what to compare them to.
"""

from __future__ import annotations

import argparse
import gc
import math
import tracemalloc
import weakref

import numpy as np

import ayd_ss
from ayd_ss import Vehicle, nmv_many
from ayd_ss.comfort import layouts, template
from ayd_ss.comfort.methods import exact
from ayd_ss.comfort.model import ComfortModel
from ayd_ss.model.parameters import VehicleParameters

MB = 2.0 ** 20


def _traced() -> tuple[float, float]:
    cur, peak = tracemalloc.get_traced_memory()
    return cur / MB, peak / MB


def speed_batches(n: int) -> None:
    print(f"1. variances_batch, {n} distinct batches of 20,000 speeds "
          f"(cache bound {exact.SPEED_PARTS_BYTES / MB:.0f} MB)")
    print(f"{'batch':>6}{'cache MB':>10}{'traced MB':>11}{'peak MB':>9}")
    m = ComfortModel(Vehicle())
    base = np.linspace(10.0, 160.0, 20_000)
    held = []
    for i in range(n):
        tracemalloc.reset_peak()
        m.variances_batch(base + 1e-3 * i)
        cb = exact._speed_parts.cache_bytes() / MB
        cur, peak = _traced()
        held.append(cb)
        print(f"{i + 1:>6}{cb:>10.1f}{cur:>11.1f}{peak:>9.1f}")
    print(f"   largest cache {max(held):.1f} MB <= bound "
          f"{exact.SPEED_PARTS_BYTES / MB:.0f} MB: {max(held) <= exact.SPEED_PARTS_BYTES / MB}")


def _family_mb(fam) -> float:
    import dataclasses

    return sum(getattr(fam, f.name).nbytes for f in dataclasses.fields(fam)
               if isinstance(getattr(fam, f.name), np.ndarray)) / MB


def _row(i: int, n: int, refs) -> None:
    """Every 10th step: templates alive, layouts held by value, traced memory."""
    if i % 10 == 0 or i == n:
        gc.collect()
        alive = sum(r() is not None for r in refs)
        print(f"{i:>9}{alive:>17}{layouts._interned.cache_info().currsize:>14}"
              f"{_traced()[0]:>11.1f}")


def vehicles(n: int) -> None:
    rng = np.random.default_rng(1)
    k, c = 10 ** rng.uniform(6, 8, 200), 10 ** rng.uniform(4, math.log10(5e6), 200)
    maxsize = layouts._interned.cache_info().maxsize
    print(f"\n2. nmv_many (200 configurations) on {n} distinct vehicles, then {n} distinct "
          f"callable layouts (layouts kept by value: at most {maxsize})")
    print(f"{'vehicles':>9}{'templates alive':>17}{'layouts held':>14}{'traced MB':>11}")
    refs = []
    for i in range(n):
        v = Vehicle(VehicleParameters(mc=30e3 + 100.0 * i))
        nmv_many(200.0, k, c, vehicle=v)
        nmv_many(200.0, k[:3], c[:3], anti_yaw=False, vehicle=v)  # the no-damper model too
        refs.append(weakref.ref(template.maxwell_batch(v)))
        refs.append(weakref.ref(template.reduced_batch(v)))
        del v
        _row(i + 1, n, refs)
    fam = template.reduced_batch(Vehicle(VehicleParameters(mc=30e3 + 100.0 * (n - 1))))
    print(f"   one layout's templates: {_family_mb(template.maxwell_batch(fam.layout)):.3f} + "
          f"{_family_mb(fam):.3f} MB of arrays")

    print(f"{'callables':>9}{'templates alive':>17}{'layouts held':>14}{'traced MB':>11}")
    refs = []
    for i in range(n):
        p = VehicleParameters(mc=30e3 + 100.0 * i)

        def describe(law, alpha, p=p):  # a new callable each time
            return Vehicle(p, law, alpha_deg=math.degrees(alpha)).description

        nmv_many(200.0, k[:20], c[:20], vehicle=describe)
        refs.append(weakref.ref(template.maxwell_batch(describe)))
        del describe
        _row(i + 1, n, refs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batches", type=int, default=12)
    ap.add_argument("--vehicles", type=int, default=40)
    args = ap.parse_args()
    ayd_ss.clear_caches()
    tracemalloc.start()
    speed_batches(args.batches)
    ayd_ss.clear_caches()
    gc.collect()
    vehicles(args.vehicles)
    ayd_ss.clear_caches()
    gc.collect()
    print(f"\nafter clear_caches: traced {_traced()[0]:.1f} MB")


if __name__ == "__main__":
    main()
