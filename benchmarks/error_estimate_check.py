"""The exact method's own error estimate against the frequency method, on hard vehicles.

Run from the repository root::

    python benchmarks/error_estimate_check.py          # about 1 min

For each configuration (parameters at the edges of their ranges, stiff and soft damper
laws) and speed, both routes of the exact method are run with the refusal turned off
(``accuracy_limit=inf``): the closed form (default policy) and the Gramian + ``expm``
route (``cond_limit=0``). Each line prints the route's error estimate
(:func:`ayd_ss.comfort.closed_form.error_estimate`), the largest relative difference of
its weighted and unweighted variances from frequency integration (an independent route:
no eigendecomposition, no Lyapunov equation), their ratio and whether the estimate bounds
the difference.

The reference is the frequency method's quadrature (``integrate_variances``) on a grid
that resolves every pole, also those far above the method's own grid (which ends near
6e4 rad/s and refines its uniform part only: on a light carbody or bogie its result is
off by up to 1e-1, while both exact routes agree with each other and with this grid), up
to ``1e3 max|lambda|``; the grid is then halved and the change printed (``ref``): a
difference below it says nothing.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ayd_ss import ComfortModel, KelvinVoigt, Maxwell, Vehicle
from ayd_ss.comfort.closed_form import error_estimate
from ayd_ss.comfort.methods.frequency import _split, integrate_variances
from ayd_ss.model.parameters import VehicleParameters
from ayd_ss.options import set_options

DEFAULT = Maxwell(k=1e7, c=5e5)

CASES = {
    "paper vehicle": ({}, DEFAULT),
    "Jb = 10": ({"Jb": 10.0}, DEFAULT),
    "Jc = 1e3": ({"Jc": 1e3}, DEFAULT),
    "mb = 1e2": ({"mb": 1e2}, DEFAULT),
    "mm = 1e2": ({"mm": 1e2}, DEFAULT),
    "EI = 1e17": ({"EI": 1e17}, DEFAULT),
    "km = 1e11, mm = 1e2": ({"km": 1e11, "mm": 1e2}, DEFAULT),
    "km = 1e13, mm = 1e2": ({"km": 1e13, "mm": 1e2}, DEFAULT),
    "km = 1e15, mm = 1e2": ({"km": 1e15, "mm": 1e2}, DEFAULT),
    "km = 1e15, mm = 1e6": ({"km": 1e15, "mm": 1e6}, DEFAULT),
    "kzb = 1e9, mb = 1e2": ({"k_primary_bogie": 1e9, "mb": 1e2}, DEFAULT),
    "light carbody and bogie": ({"Jc": 1e3, "mc": 1e3, "mb": 1e2, "k_primary_bogie": 1e9},
                                DEFAULT),
    "Maxwell k/c = 1e8": ({}, Maxwell(k=1e8, c=1.0)),
    "Maxwell k/c = 9e8": ({}, Maxwell(k=1e8, c=0.11)),
    "Jb = 10, Maxwell k/c = 1e8": ({"Jb": 10.0}, Maxwell(k=1e10, c=1e2)),
    "dashpot c = 1e6": ({}, KelvinVoigt(0.0, 1e6)),
}
SPEEDS_KMH = (100.0, 300.0)


def resolved_edges(poles: np.ndarray, tau_max: float) -> np.ndarray:
    """Panel edges: width at most ``0.2 / tau_max`` below 400 rad/s (the delay
    oscillation), 0.5 % relative above it, and geometric rings down to ``|Re p| / 8``
    around the peak of every pole."""
    top = 1e3 * float(np.abs(poles).max())
    low = np.arange(0.0, 400.0, min(0.2 / tau_max, 1.0))
    parts = [low, np.geomspace(400.0, max(top, 1e4), int(np.log(max(top, 1e4) / 400) / 5e-3))]
    for p in poles:
        sg, w0 = abs(float(p.real)), abs(float(p.imag))
        if w0 == 0.0:
            continue
        steps = sg * 2.0 ** np.arange(-3, max(1, int(math.ceil(math.log2(w0 / sg)))) + 1)
        ring = np.concatenate([w0 - steps[::-1], [w0], w0 + steps])
        parts.append(ring[ring > 0.0])
    return np.unique(np.concatenate(parts))


def reference_variances(model: ComfortModel, speed: float, track="low"):
    """(weighted then unweighted variances, change when every panel is halved)."""
    from ayd_ss.comfort.model import as_spectrum

    p = model.prepared
    taus = p.plant.delays(speed)
    poles = np.concatenate([np.linalg.eigvals(p.plant.A), np.linalg.eigvals(p.wab[0])])
    edges = resolved_edges(poles, float(np.max(taus)))
    spec = as_spectrum(track)
    coarse = integrate_variances(p, edges, speed, spec, taus)
    fine = integrate_variances(p, _split(edges, 2), speed, spec, taus)
    return fine, float(np.max(np.abs(coarse / fine - 1)))


def variances(model: ComfortModel, speed: float, **options) -> np.ndarray | None:
    """Weighted then unweighted exact variances, or None if refused as non-physical."""
    with set_options(accuracy_limit=math.inf, **options), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return np.concatenate(ComfortModel(model.vehicle).variances(speed))
        except ValueError:
            return None


def main() -> None:
    print(f"{'configuration':28s} {'km/h':>5s} {'route':8s} {'estimate':>9s} "
          f"{'actual':>9s} {'est/act':>8s} {'ref':>8s}  bounds")
    worst = math.inf
    for name, (params, damper) in CASES.items():
        veh = Vehicle(params=VehicleParameters(**params), damper=damper)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = ComfortModel(veh)
        lam, vec = np.linalg.eig(model.plant.A)
        cond = float(np.linalg.cond(vec, 1))
        routes = {"closed": ({}, error_estimate(lam, cond)),
                  "gramian": ({"cond_limit": 0.0}, error_estimate(lam, cond, True))}
        for kmh in SPEEDS_KMH:
            v = kmh / 3.6
            ref, change = reference_variances(model, v)
            for route, (opts, est) in routes.items():
                got = variances(model, v, **opts)
                if got is None:
                    print(f"{name:28s} {kmh:5.0f} {route:8s} {est:9.1e} {'refused':>9s}")
                    continue
                act = float(np.max(np.abs(got / ref - 1)))
                ratio = est / max(act, 1e-300)
                ok = est >= act
                if act > 10 * change:  # else the reference's own error dominates
                    worst = min(worst, ratio)
                print(f"{name:28s} {kmh:5.0f} {route:8s} {est:9.1e} {act:9.1e} "
                      f"{ratio:8.1e} {change:8.1e}  {'yes' if ok else 'NO'}")
    print(f"smallest estimate/actual where actual > 10 x ref: {worst:.3g}")


if __name__ == "__main__":
    main()
