"""Cost of the equivalent-linear NMV against a linear one, and (``--simulate``) its error
against the nonlinear simulation, the source of ``ERROR_TABLE``.

    python benchmarks/bench_nonlinear.py              # cost (a few seconds)
    python benchmarks/bench_nonlinear.py --simulate   # accuracy (minutes)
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



def accuracy(realisations: int, duration: float) -> None:
    from ayd_ss.comfort.simulate import simulate_nonlinear

    warnings.simplefilter("ignore")
    print(f"{'v0':>7} {'s/v0':>6} {'a_w EL':>8} {'a_w sim':>8} {'se %':>6} {'EL/sim-1 %':>11} "
          f"{'kurt':>5}")
    for v0 in V0S:
        veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, v0))
        el = equivalent_linear_nmv(veh, SPEED)
        sim = simulate_nonlinear(veh, SPEED, realisations=realisations, duration_s=duration)
        ratio = el.info["equivalent_linear"]["dampers"]["ayd_front_outer"]["sigma_v_over_v0"]
        p = sim.points["C"]
        kurt = sim.dampers["ayd_front_outer"].kurtosis
        print(f"{v0:>7g} {ratio:>6.2f} {el['C'].rms:>8.4f} {p.rms:>8.4f} "
              f"{100 * p.rms_se / p.rms:>6.2f} {100 * (el['C'].rms / p.rms - 1):>11.2f} "
              f"{kurt:>5.2f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--simulate", action="store_true")
    ap.add_argument("--realisations", type=int, default=4)
    ap.add_argument("--duration", type=float, default=300.0)
    a = ap.parse_args()
    if a.simulate:
        accuracy(a.realisations, a.duration)
    else:
        cost()
