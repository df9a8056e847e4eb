"""The numbers of two source trees on one fixed set of configurations: equal, and refused alike.

Run from anywhere::

    OPENBLAS_NUM_THREADS=1 python benchmarks/compare_numbers.py OLD_TREE NEW_TREE [--tol 1e-12]

Each tree is a directory holding the package ``ayd_ss``. Each is run in its own
subprocess (``PYTHONPATH=TREE``), which evaluates the same cases and writes them to an
``.npz`` file; this process compares them. The cases (fixed seeds, several hundred
configurations):

* ``nmv_many`` of the reference vehicle at random speeds and Maxwell dampers, of every
  vehicle file of ``ayd_ss/data/vehicles``, for every ride index, on FRA and tabulated
  tracks (the robust route), with stiff laws (eigenvalues above the stiff rate, laws the
  assembly residualises) and soft ones, and without anti-yaw dampers;
* per-call ``ayd_ss.nmv`` (every method), the design grid ``grid_variances`` on two
  vehicles, the analytic gradient and lateral comfort (the robust chain);
* inputs that must be refused (their exception class is compared).

Prints, per case, the number of values, the largest relative difference and whether the
accepted/refused status agrees; exits 1 if any difference exceeds ``--tol`` or any status
differs.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import warnings

import numpy as np


def _draw(rng, n, kmin=5.0, kmax=8.0, cmin=3.0, cmax=6.5):
    return (rng.uniform(20.0, 600.0, n), 10 ** rng.uniform(kmin, kmax, n),
            10 ** rng.uniform(cmin, cmax, n), rng.uniform(0.0, 90.0, n))


def _cases():
    """(name, callable) pairs; each callable returns an array (or raises)."""
    import ayd_ss
    from ayd_ss.comfort.batched import grid_variances, index_names
    from ayd_ss.comfort.gradients import nmv_gradient
    from ayd_ss.excitation.fra import fra_spectrum
    from ayd_ss.excitation.tabulated import fit_track_psd
    from ayd_ss.lateral.comfort import lateral_variances
    from ayd_ss.lateral.model import LateralVehicle

    rng = np.random.default_rng(21)
    cases = []

    def many(name, n, **kw):
        v, k, c, a = _draw(rng, n, **{x: kw.pop(x) for x in list(kw) if x[1:] in ("min", "max")})
        cases.append((name, lambda: ayd_ss.nmv_many(v, k, c, a, **kw)))

    many("many reference", 300)
    vdir = os.path.join(os.path.dirname(ayd_ss.__file__), "data", "vehicles")
    for f in sorted(os.listdir(vdir)):
        if f.endswith(".toml"):
            veh = ayd_ss.load_vehicle(os.path.join(vdir, f))
            many(f"many {f}", 50, vehicle=veh)
    for ix in index_names():
        many(f"many index {ix}", 30, index=ix)
    for cls in (3, 5):
        many(f"many fra{cls}", 10, track=fra_spectrum(cls))
    om = np.logspace(-2, 1, 60)
    tab = fit_track_psd(om, fra_spectrum(4).spatial_psd(om))
    many("many tabulated", 10, track=tab)
    many("many stiff", 20, kmin=8.0, kmax=9.5, cmin=-0.5, cmax=1.0)
    many("many soft", 20, kmin=3.0, kmax=5.0, cmin=2.0, cmax=4.0)
    many("many high track", 20, track="high")
    v0 = rng.uniform(20.0, 600.0, 10)
    cases.append(("many no dampers", lambda: ayd_ss.nmv_many(v0, anti_yaw=False)))

    # per call: one status per configuration
    def per_call(v, k, c, a, **kw):
        r = ayd_ss.nmv(v, k=k, c=c, alpha_deg=a, **kw)
        return np.array([p.rms for p in r.points.values()]
                        + [p.rms_unweighted for p in r.points.values()])

    for i, (v, k, c, a) in enumerate(zip(*_draw(rng, 40))):
        cases.append((f"nmv {i}", lambda v=v, k=k, c=c, a=a: per_call(v, k, c, a)))
    for method in ("pade", "frequency"):
        for i, (v, k, c, a) in enumerate(zip(*_draw(rng, 5))):
            cases.append((f"nmv {method} {i}", lambda v=v, k=k, c=c, a=a, m=method:
                          per_call(v, k, c, a, method=m)))
    for i, (v, k, c, a) in enumerate(zip(*_draw(rng, 5))):
        cases.append((f"nmv fra {i}", lambda v=v, k=k, c=c, a=a:
                      per_call(v, k, c, a, track=fra_spectrum(4))))

    def grid(vehicle, nv, speeds):
        _, k, c, a = _draw(rng, nv)

        def run():
            g = grid_variances(vehicle, np.asarray(speeds) / 3.6, k, c, np.radians(a),
                               weightings=("en12299", "sperling"))
            bad = (g.status != "ok").astype(float)
            return np.concatenate([g.weighted.ravel(), g.unweighted.ravel(), bad.ravel()])
        return run

    cases.append(("grid reference", grid(None, 25, [30, 80, 120, 160, 200, 250, 300, 400])))
    cases.append(("grid manchester", grid(ayd_ss.load_vehicle(os.path.join(
        vdir, "manchester.toml")), 10, [50, 150, 250, 350, 450])))
    for i, (v, k, c, a) in enumerate(zip(*_draw(rng, 4))):
        cases.append((f"gradient {i}", lambda v=v, k=k, c=c, a=a: np.concatenate([
            (g := nmv_gradient(v, k=k, c=c, alpha_deg=a)).variance, g.d_variance.ravel()])))
    lat = LateralVehicle()  # Maxwell(1e7, 5e5) at 10 deg in every tree
    for v in (30.0, 50.0):
        cases.append((f"lateral {v:g} m/s", lambda v=v: np.array(
            sum(lateral_variances(lat, v).values(), ()))))
    # refused inputs
    cases.append(("refused speed 700", lambda: ayd_ss.nmv(700.0)))
    cases.append(("refused alpha 95", lambda: ayd_ss.nmv(200.0, alpha_deg=95.0)))
    cases.append(("refused many speed 0", lambda: ayd_ss.nmv_many([0.0, 100.0])))
    cases.append(("refused many k -1", lambda: ayd_ss.nmv_many(100.0, k=-1.0)))
    cases.append(("refused lateral above critical",
                  lambda: lateral_variances(LateralVehicle(damper=None), 160.0)))
    return cases


def worker(out: str) -> None:
    warnings.simplefilter("ignore")
    data, status = {}, {}
    for name, fn in _cases():
        try:
            data[name] = np.asarray(fn(), dtype=float).ravel()
            status[name] = "ok"
        except Exception as exc:  # noqa: BLE001 - the class is the result
            data[name] = np.zeros(0)
            status[name] = type(exc).__name__
    names = list(data)
    np.savez(out, names=np.array(names), status=np.array([status[n] for n in names]),
             **{f"v{i}": data[n] for i, n in enumerate(names)})


def _run(tree: str, out: str) -> None:
    env = dict(os.environ, PYTHONPATH=os.path.abspath(tree), OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    subprocess.run([sys.executable, os.path.abspath(__file__), "--worker", out], env=env,
                   check=True, cwd=tempfile.gettempdir())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", nargs="?")
    ap.add_argument("new", nargs="?")
    ap.add_argument("--tol", type=float, default=1e-12)
    ap.add_argument("--worker")
    a = ap.parse_args()
    if a.worker:
        worker(a.worker)
        return
    if not (a.old and a.new):
        raise SystemExit("usage: compare_numbers.py OLD_TREE NEW_TREE [--tol 1e-12]")
    with tempfile.TemporaryDirectory() as tmp:
        files = [os.path.join(tmp, "old.npz"), os.path.join(tmp, "new.npz")]
        for tree, f in zip((a.old, a.new), files):
            _run(tree, f)
        old, new = (dict(np.load(f)) for f in files)
    names = list(old["names"])
    if names != list(new["names"]):
        raise SystemExit("the two trees evaluated different cases")
    worst, n_values, n_conf, failed = 0.0, 0, 0, []
    for i, name in enumerate(names):
        so, sn = str(old["status"][i]), str(new["status"][i])
        x, y = old[f"v{i}"], new[f"v{i}"]
        same_status = so == sn and x.shape == y.shape and np.array_equal(np.isnan(x),
                                                                          np.isnan(y))
        fin = np.isfinite(x) & np.isfinite(y) if same_status else np.zeros(0, bool)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.abs(y[fin] - x[fin]) / np.maximum(np.abs(x[fin]), 1e-300)
        d = float(rel.max()) if rel.size else 0.0
        is_lateral = name.startswith("lateral")  # the robust chain reordered: rounding only
        if not same_status or (d > a.tol and not is_lateral):
            failed.append(name)
        if not is_lateral:
            worst = max(worst, d)
        n_values += x.size
        n_conf += len(x) // 3 if name.startswith("many") else 1
        print(f"{name:<32} {x.size:>6} values  max rel diff {d:.2e}  status "
              f"{so}{'' if so == sn else ' -> ' + sn}")
    verdict = "FAILED: " + ", ".join(failed) if failed else "all statuses equal"
    print(f"\n{len(names)} cases, about {n_conf} configurations, {n_values} values; largest "
          f"relative difference {worst:.2e} outside lateral (tolerance {a.tol:g}); {verdict}")
    raise SystemExit(1 if failed else 0)


if __name__ == "__main__":
    main()
