"""Cold ``ayd_ss.nmv`` of two source trees, interleaved in one process (a fair A/B test on a
shared machine: a burst of another user's work slows both alike).

Run from anywhere::

    OPENBLAS_NUM_THREADS=1 python benchmarks/compare_trees.py OLD_TREE NEW_TREE [rounds]

Each tree is a directory holding the package ``ayd_ss`` (e.g. ``git worktree add --detach
/tmp/old e56510b``). Both are imported once, under their own ``sys.modules`` entries, then
called alternately in blocks of 100 calls, each with a new Maxwell damper (no cache hits),
at 300 km/h; the order of the two blocks alternates between rounds. Prints per tree the
median, lower quartile and minimum of the thread CPU time of one call, the ratio of the
medians (new / old), the median and quartiles of the ratio of each round's two block
medians (robust to the machine's speed drifting between rounds) and the load average.

Then the same for ``ayd_ss.nmv_many``: alternate calls of 2000 random configurations
each (speeds 20-600 km/h), and the throughput (configurations per CPU second, from the
median call) of each tree and its ratio (new / old), with the median over rounds of each
round's ratio; and for the design grid
(``ayd_ss.comfort.grid.grid_variances``, the sweeps' kernel): 500 configurations at 40
speeds with two weightings, in (configuration, speed) points per CPU second.
"""

from __future__ import annotations

import importlib
import os
import sys
import time

import numpy as np


def load(tree: str):
    """Import ``ayd_ss`` from ``tree`` and take its modules out of ``sys.modules``."""
    sys.path.insert(0, tree)
    try:
        pkg = importlib.import_module("ayd_ss")
        pkg.nmv(300.0)  # import everything the call needs
        grid_module(pkg)
    finally:
        sys.path.remove(tree)
    mods = {k: v for k, v in sys.modules.items() if k == "ayd_ss" or k.startswith("ayd_ss.")}
    for k in mods:
        del sys.modules[k]
    return pkg, mods


def grid_module(pkg):
    """The module of ``grid_variances`` (``ayd_ss.comfort.grid``; in 0.2,
    ``ayd_ss.comfort.batched``)."""
    try:
        return importlib.import_module("ayd_ss.comfort.grid")
    except ModuleNotFoundError:
        return importlib.import_module("ayd_ss.comfort.batched")


def main() -> None:
    if len(sys.argv) < 3:
        raise SystemExit("usage: compare_trees.py OLD_TREE NEW_TREE [rounds]")
    trees = sys.argv[1:3]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 30
    loaded = [load(t) for t in trees]
    rng = np.random.default_rng(2020)
    block = 100
    n = rounds * 2 * block
    ks, cs, als = 10 ** rng.uniform(6, 8, n), 10 ** rng.uniform(4, 6, n), rng.uniform(0, 30, n)
    times: list[list[float]] = [[], []]
    rounds_med: list[list[float]] = [[], []]  # each block's median, per tree
    j = 0
    clock = time.thread_time
    for r in range(rounds):
        for which in ((0, 1) if r % 2 == 0 else (1, 0)):
            pkg, mods = loaded[which]
            sys.modules.update(mods)  # a lazy import inside the package finds its own tree
            t_block = []
            for _ in range(block):
                t0 = clock()
                pkg.nmv(300.0, k=ks[j], c=cs[j], alpha_deg=als[j])
                t_block.append(clock() - t0)
                j += 1
            times[which] += t_block
            rounds_med[which].append(float(np.median(t_block)))
            for k in mods:
                del sys.modules[k]
    for tree, t in zip(trees, times):
        a = 1e3 * np.array(t)
        print(f"{tree}: median {np.median(a):.4f} ms, p25 {np.percentile(a, 25):.4f}, "
              f"min {a.min():.4f} (n={a.size})")
    per_round = np.array(rounds_med[1]) / np.array(rounds_med[0])
    print(f"new / old (medians): {np.median(times[1]) / np.median(times[0]):.3f}; "
          f"per round (the two trees' blocks of one round, back to back): median "
          f"{np.median(per_round):.3f}, quartiles {np.percentile(per_round, 25):.3f} to "
          f"{np.percentile(per_round, 75):.3f}; load average {os.getloadavg()[0]:.2f}")
    many_times: list[list[float]] = [[], []]
    nb = 2000
    for r in range(max(4, rounds // 3)):
        v, k = rng.uniform(20, 600, nb), 10 ** rng.uniform(6, 8, nb)
        c, a = 10 ** rng.uniform(4, 6, nb), rng.uniform(0, 30, nb)
        for which in ((0, 1) if r % 2 == 0 else (1, 0)):
            pkg, mods = loaded[which]
            sys.modules.update(mods)
            t0 = clock()
            pkg.nmv_many(v, k, c, a)
            many_times[which].append(clock() - t0)
            for m in mods:
                del sys.modules[m]
    rate = [nb / np.median(t) for t in many_times]
    for tree, x, t in zip(trees, rate, many_times):
        print(f"{tree}: nmv_many {x:.0f} configurations/s (median of {len(t)} calls of {nb})")
    pr = np.array(many_times[0]) / np.array(many_times[1])
    print(f"nmv_many throughput new / old: {rate[1] / rate[0]:.3f}; per round: median "
          f"{np.median(pr):.3f}; load average {os.getloadavg()[0]:.2f}")
    grid_times: list[list[float]] = [[], []]
    nv, sp = 500, np.linspace(20.0, 600.0, 40) / 3.6
    for r in range(max(4, rounds // 3)):
        k, c = 10 ** rng.uniform(6, 8, nv), 10 ** rng.uniform(4, 6, nv)
        a = np.radians(rng.uniform(0, 30, nv))
        for which in ((0, 1) if r % 2 == 0 else (1, 0)):
            pkg, mods = loaded[which]
            sys.modules.update(mods)
            grid = grid_module(pkg).grid_variances
            t0 = clock()
            grid(None, sp, k, c, a, weightings=("en12299", "sperling"))
            grid_times[which].append(clock() - t0)
            for m in mods:
                del sys.modules[m]
    grate = [nv * len(sp) / np.median(t) for t in grid_times]
    for tree, x in zip(trees, grate):
        print(f"{tree}: grid {x:.0f} points/s (median of {len(grid_times[0])} calls)")
    pr = np.array(grid_times[0]) / np.array(grid_times[1])
    print(f"grid throughput new / old: {grate[1] / grate[0]:.3f}; per round: median "
          f"{np.median(pr):.3f}; load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
