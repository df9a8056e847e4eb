"""Cost of the equivalent-linear NMV against a linear one, and (``--simulate``) its error
against the nonlinear simulation, the source of ``ERROR_TABLE``.

    python benchmarks/bench_nonlinear.py              # cost (a few seconds)
    python benchmarks/bench_nonlinear.py --simulate   # accuracy (minutes)
    python benchmarks/bench_nonlinear.py --simulate --ratio 0.3 --v0 0.02 0.005 0.002
        # accuracy of another law, c2 = ratio * c1, at chosen blow-off velocities
    python benchmarks/bench_nonlinear.py --sweep      # a sweep and an optimum (a minute)

The accuracy lines print, beside the measured error ``EL/sim - 1``, the estimate of
:func:`ayd_ss.comfort.equivalent_linear.estimated_error` for the same damper (``est %``;
the linearisation reads low by about that much): it holds where
``|EL/sim - 1 + est| <= 2 se + 1 %`` (two Monte Carlo standard errors and a point, the
criterion of the slow tests in ``tests/comfort/test_simulate_nonlinear.py``).
"""

from __future__ import annotations

import argparse
import time
import warnings

from ayd_ss import Vehicle
from ayd_ss.comfort.equivalent_linear import equivalent_linear_nmv
from ayd_ss.dampers import BlowOffDamper

SPEED = 250.0
V0S = (0.05, 0.02, 0.01, 0.005, 0.003, 0.002)


def cost(repeat: int = 30) -> None:
    """Minimum over ``repeat`` interleaved calls of ``ayd_ss.nmv(250)`` (linear Maxwell) and
    of the equivalent-linear NMV (interleaved: the machine's load hits both alike)."""
    import numpy as np

    from ayd_ss import nmv

    warnings.simplefilter("ignore")
    print(f"{'v0 (m/s)':>9} {'iter':>5} {'EL ms':>7} {'nmv ms':>7} {'ratio':>6} "
          f"{'max sigma_v/v0':>15}")
    for v0 in V0S:
        veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, v0))
        t_el, t_lin = [], []
        for _ in range(repeat):
            t = time.perf_counter()
            nmv(SPEED)
            t_lin.append(time.perf_counter() - t)
            t = time.perf_counter()
            res = equivalent_linear_nmv(veh, SPEED)
            t_el.append(time.perf_counter() - t)
        el = res.info["equivalent_linear"]
        worst = max(d["sigma_v_over_v0"] for d in el["dampers"].values())
        a, b = float(np.min(t_el)), float(np.min(t_lin))
        print(f"{v0:>9g} {el['iterations']:>5d} {1e3 * a:>7.2f} {1e3 * b:>7.2f} {a / b:>6.2f} "
              f"{worst:>15.3g}")



def sweep_cost() -> None:
    """A sweep of the bilinear law over ``v0`` x speeds (one process) against a Maxwell
    sweep of as many points (``c`` x speeds, one process, the per-vehicle path and the
    batched one), and the nonlinear optimum against the Maxwell one."""
    import numpy as np

    import ayd_ss.studies.sweep as sw
    from ayd_ss.studies.optimum import optimal_damping

    warnings.simplefilter("ignore")
    speeds = np.arange(50.0, 401.0, 25.0)
    v0s = [0.002, 0.003, 0.005, 0.01, 0.02, 0.05]
    cs = [1e5, 2e5, 3e5, 5e5, 7e5, 1e6]

    def best(run, repeat=3):  # minimum of warm runs (the first one pays the imports)
        run()
        times = []
        for _ in range(repeat):
            t = time.perf_counter()
            out = run()
            times.append(time.perf_counter() - t)
        return min(times), out

    t_nl, ds = best(lambda: sw.sweep(speeds, damper="bilinear", jobs=1, progress=False,
                                     damper_params={"k_s": 1e7, "c1": 5e5, "c2": 5e4,
                                                    "v0": v0s}))
    n = ds.status.size
    sw.BATCHED = False
    t_lin, _ = best(lambda: sw.sweep(speeds, k=1e7, c=cs, jobs=1, progress=False))
    sw.BATCHED = True
    t_b, _ = best(lambda: sw.sweep(speeds, k=1e7, c=cs, jobs=1, progress=False))
    warned = int((ds.estimated_error > ds.estimated_error.attrs["warn_threshold"]).sum())
    print(f"sweep of {n} points ({len(v0s)} v0 x {len(speeds)} speeds), jobs=1:")
    print(f"  bilinear (equivalent-linear) {t_nl:6.2f} s  {1e3 * t_nl / n:6.2f} ms/point "
          f"({warned} points warned)")
    print(f"  maxwell, per vehicle         {t_lin:6.2f} s  {1e3 * t_lin / n:6.2f} ms/point")
    print(f"  maxwell, batched             {t_b:6.2f} s  {1e3 * t_b / n:6.2f} ms/point")
    from ayd_ss import nmv

    t_one, _ = best(lambda: nmv(250.0), repeat=30)
    print(f"  ratio bilinear / maxwell per vehicle: {t_nl / t_lin:.1f}; bilinear per point / "
          f"one linear ayd_ss.nmv call ({1e3 * t_one:.2f} ms): {t_nl / n / t_one:.1f}")
    t = time.perf_counter()
    mx = optimal_damping(1e7)
    t_m = time.perf_counter() - t
    t = time.perf_counter()
    nl = optimal_damping(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.015))
    t_n = time.perf_counter() - t
    print(f"optimal_damping at C, 300 km/h: maxwell k=1e7 c={mx.c:.4g} NMV={mx.nmv:.4f} "
          f"({mx.evaluations} evaluations, {t_m:.2f} s); bilinear c2/c1=0.1 v0=0.015 "
          f"c1={nl.c:.4g} NMV={nl.nmv:.4f} ({nl.evaluations} evaluations, {t_n:.2f} s)")


def accuracy(realisations: int, duration: float, c2_over_c1: float = 0.1,
             v0s=V0S) -> None:
    """Equivalent-linear weighted RMS at C against :func:`simulate_nonlinear` for the law
    ``k_s = 1e7, c1 = 5e5, c2 = c2_over_c1 c1`` at each blow-off velocity of ``v0s``."""
    from ayd_ss.comfort.simulate import simulate_nonlinear

    warnings.simplefilter("ignore")
    c1 = 5e5
    print(f"c2/c1 = {c2_over_c1:g}: {realisations} x {duration:g} s per v0")
    print(f"{'v0':>7} {'s/v0':>6} {'a_w EL':>8} {'a_w sim':>8} {'se %':>6} {'EL/sim-1 %':>11} "
          f"{'est %':>6} {'kurt':>5} {'holds':>6}")
    for v0 in v0s:
        veh = Vehicle(damper=BlowOffDamper(1e7, c1, c2_over_c1 * c1, v0))
        el = equivalent_linear_nmv(veh, SPEED, warn=False)
        sim = simulate_nonlinear(veh, SPEED, realisations=realisations, duration_s=duration)
        d = el.info["equivalent_linear"]["dampers"]["ayd_front_outer"]
        est = el.info["equivalent_linear"]["estimated_error"]
        p = sim.points["C"]
        kurt = sim.dampers["ayd_front_outer"].kurtosis
        err, se = el["C"].rms / p.rms - 1, p.rms_se / p.rms
        holds = abs(err + est) <= 2 * se + 0.01
        print(f"{v0:>7g} {d['sigma_v_over_v0']:>6.2f} {el['C'].rms:>8.4f} {p.rms:>8.4f} "
              f"{100 * se:>6.2f} {100 * err:>11.2f} {100 * est:>6.2f} {kurt:>5.2f} "
              f"{'yes' if holds else 'NO':>6}", flush=True)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--simulate", action="store_true")
    ap.add_argument("--realisations", type=int, default=4)
    ap.add_argument("--duration", type=float, default=300.0)
    ap.add_argument("--ratio", type=float, default=0.1, help="c2 / c1 of the law (0.1)")
    ap.add_argument("--v0", type=float, nargs="+", default=list(V0S),
                    help="blow-off velocities, m/s")
    ap.add_argument("--sweep", action="store_true")
    a = ap.parse_args()
    if a.sweep:
        sweep_cost()
    elif a.simulate:
        accuracy(a.realisations, a.duration, a.ratio, a.v0)
    else:
        cost()
