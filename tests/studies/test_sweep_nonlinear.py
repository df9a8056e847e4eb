"""Sweeps of nonlinear anti-yaw dampers: every point is the Gaussian equivalent-linear result
of that vehicle (the one of ``ayd_ss.evaluate``), with each damper's ``c_eq`` and
``sigma_v``; in the linear limit the Maxwell sweep."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from ayd_ss import Vehicle, evaluate, ride_index
from ayd_ss.comfort.equivalent_linear import WARN_ERROR, EquivalentLinearWarning
from ayd_ss.dampers import BlowOffDamper, Maxwell
from ayd_ss.studies.sweep import load_sweep, parts_dir, sweep

K_S, C1, C2 = 1e7, 5e5, 5e4
SPEEDS = [150.0, 250.0]
V0S = [0.002, 0.01, 0.05]  # sigma_v / v0 from about 4 (a warning) to below 0.2
POINTS = ("C", "B1", "B2")


def _evaluate(law, speed, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EquivalentLinearWarning)
        return evaluate(Vehicle(damper=law), speed, **kw)


@pytest.fixture(scope="module")
def grid():
    return sweep(SPEEDS, damper="bilinear",
                 damper_params={"k_s": K_S, "c1": C1, "c2": C2, "v0": V0S},
                 index=["nmv", "wz"], jobs=1, progress=False)


def test_each_point_is_the_equivalent_linear_evaluation(grid):
    assert grid.attrs["method"] == "equivalent-linear"
    assert grid.c_eq.dims == ("speed_kmh", "v0", "alpha_deg", "damper_element")
    assert grid.c_eq.attrs["units"] == "N s/m" and grid.sigma_v.attrs["units"] == "m s-1"
    for speed in SPEEDS:
        for v0 in V0S:
            law = BlowOffDamper(K_S, C1, C2, v0)
            ref = _evaluate(law, speed)
            at = grid.sel(speed_kmh=speed, v0=v0).isel(alpha_deg=0)
            assert ref.method == "equivalent-linear"
            for p in POINTS:
                assert at.rms.sel(point=p).item() == ref[p].rms
                assert at.nmv.sel(point=p).item() == ref[p].nmv
                assert at.rms_unweighted.sel(point=p).item() == ref[p].rms_unweighted
            info = ref.info["equivalent_linear"]
            for name, d in info["dampers"].items():
                assert at.c_eq.sel(damper_element=name).item() == d["c_eq"]
                assert at.sigma_v.sel(damper_element=name).item() == d["sigma_v"]
            assert at.estimated_error.item() == info["estimated_error"]
            status = str(at.status.item())
            # the warning exactly where the evaluation warns, naming sigma_v / v0
            assert status.startswith("warning: equivalent-linear") == ("warning" in ref.info)
            assert ("warning" in ref.info) == (info["estimated_error"] > WARN_ERROR)
            if "warning" in ref.info:
                assert status == "warning: " + ref.info["warning"]
            # another index: the route of ride_index (the linearised vehicle, its weighting)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", EquivalentLinearWarning)
                wz = ride_index(speed, index="wz", vehicle=Vehicle(damper=law))
            for p in POINTS:
                assert at.wz.sel(point=p).item() == pytest.approx(wz.values[p], rel=1e-12)
    # the grid spans both sides of the knee: a warned point and a quiet one
    assert (grid.estimated_error > WARN_ERROR).any() and (grid.estimated_error == 0).any()


def test_c_eq_is_the_gaussian_damping_of_the_reported_sigma_v(grid):
    # the fixed point's own relation (independent of the iteration): the bilinear law's
    # closed form E[f'(v)] = c2 + (c1 - c2) erf(v0 / (sigma_v sqrt 2)), to its tolerance
    for v0 in V0S:
        at = grid.sel(v0=v0)
        g = C2 + (C1 - C2) * np.vectorize(math.erf)(v0 / (at.sigma_v.values * math.sqrt(2)))
        np.testing.assert_allclose(at.c_eq.values, g, rtol=2e-5)
    # a lower blow-off velocity: less damping at every damper
    assert (grid.c_eq.sel(v0=0.002) < grid.c_eq.sel(v0=0.05)).all()


@pytest.mark.parametrize("make", [lambda c: BlowOffDamper(K_S, c, c, 0.002),
                                  lambda c: BlowOffDamper(K_S, c, 0.1 * c, 1e3)],
                         ids=["c1=c2", "v0->inf"])
def test_linear_limit_is_the_maxwell_sweep(make):
    cs = [1e5, 5e5, 2e6]
    speeds = [100.0, 250.0, 400.0]
    nl = sweep(speeds, damper={f"{c:g}": make(c) for c in cs}, jobs=1, progress=False)
    mx = sweep(speeds, k=K_S, c=cs, jobs=1, progress=False)
    assert nl.attrs["method"] == "equivalent-linear" and mx.attrs["method"] == "exact"
    for c in cs:
        a = nl.sel(damper=f"{c:g}").isel(alpha_deg=0)
        b = mx.sel(k=K_S, c=c).isel(alpha_deg=0)
        for name in ("nmv", "rms", "rms_unweighted"):
            np.testing.assert_allclose(a[name].values, b[name].values, rtol=1e-12, atol=0)
        # the linearised dashpot is the law's one slope
        assert (a.c_eq == c).all() and (a.estimated_error == 0).all()
        assert (a.status == "ok").all()


def test_a_mixed_list_keeps_the_linear_dampers_linear():
    law = BlowOffDamper(K_S, C1, C2, 0.01)
    ds = sweep(SPEEDS, damper={"maxwell": Maxwell(K_S, C1), "bilinear": law}, jobs=1,
               progress=False)
    mx = sweep(SPEEDS, k=K_S, c=C1, jobs=1, progress=False)
    np.testing.assert_allclose(ds.rms.sel(damper="maxwell").values,
                               mx.rms.isel(k=0, c=0).values, rtol=1e-12)
    assert ds.c_eq.sel(damper="maxwell").isnull().all()
    assert ds.c_eq.sel(damper="bilinear").notnull().all()
    ref = _evaluate(law, SPEEDS[1])
    assert ds.rms.sel(damper="bilinear", speed_kmh=SPEEDS[1], point="C").item() == ref["C"].rms


def test_psd_is_that_of_the_linearised_vehicle():
    from ayd_ss.comfort.equivalent_linear import linearise
    from ayd_ss.comfort.model import ComfortModel

    law = BlowOffDamper(K_S, C1, C2, 0.005)
    f = [0.5, 1.2, 8.0]
    ds = sweep([250.0], damper=law, psd_f_hz=f, jobs=1, progress=False)
    lin = linearise(Vehicle(damper=law), 250.0)
    G = ComfortModel(lin.description).psd(np.array(f), 250.0 / 3.6, "low")
    np.testing.assert_allclose(ds.psd.isel(speed_kmh=0, alpha_deg=0).values, G, rtol=1e-12)
    # not the small-amplitude tangent's
    G0 = ComfortModel(Vehicle(damper=Maxwell(K_S, C1))).psd(np.array(f), 250.0 / 3.6, "low")
    assert np.max(np.abs(G / G0 - 1)) > 0.01


def test_file_and_resume_keep_the_linearisation(tmp_path):
    out = tmp_path / "nl.nc"
    kw = dict(damper="bilinear", damper_params={"k_s": K_S, "c1": C1, "c2": C2, "v0": V0S},
              jobs=1, progress=False, chunk_size=1)
    mem = sweep(SPEEDS, **kw)
    ds = sweep(SPEEDS, out=out, **kw)
    for name in ("rms", "c_eq", "sigma_v", "estimated_error", "status"):
        assert (ds[name].values == mem[name].values).all(), name
    assert ds.c_eq.attrs["units"] == "N s/m" and ds.attrs["method"] == "equivalent-linear"
    ds.close()
    # a run stopped after its first task resumes from that task's checkpoint: doctor it
    # and the resumed dataset must keep the doctored c_eq
    import ayd_ss.studies.sweep.api as api

    out2 = tmp_path / "again.nc"
    real = api._execute

    def first_only(job, plan, chunks, todo, n_done, finish, failed, *rest):
        real(job, plan, chunks, todo[:1], n_done, finish, failed, *rest)
        raise KeyboardInterrupt

    api._execute = first_only
    try:
        with pytest.raises(KeyboardInterrupt):
            sweep(SPEEDS, out=out2, **kw)
    finally:
        api._execute = real
    parts = sorted(parts_dir(out2).glob("chunk-*.npz"))
    assert len(parts) == 1
    with np.load(parts[0]) as z:
        data = {key: z[key] for key in z.files}
    data["c_eq"] = data["c_eq"] * 0 + 1.0
    np.savez(parts[0], **data)
    sweep(SPEEDS, out=out2, **kw).close()
    resumed = load_sweep(out2)
    ones = resumed.c_eq.values == 1.0
    assert ones.any() and not ones.all()
    np.testing.assert_array_equal(resumed.c_eq.values[~ones], mem.c_eq.values[~ones])
    np.testing.assert_array_equal(resumed.rms.values, mem.rms.values)


@pytest.mark.parametrize("kw, pattern", [
    ({"method": "pade"}, "method='pade' is not allowed with a nonlinear damper (bilinear)"),
    ({"damper_params": {"k_s": K_S, "c1": C1, "c2": C2, "v0": [0.01, -0.01]}},
     "v0=-0.01 m/s is not allowed"),
    ({"damper_params": {"k_s": K_S, "c1": C1, "c2": [5e4, 0.0], "v0": 0.01}},
     "c2=0 N s/m is not allowed"),
])
def test_bad_laws_and_methods_are_one_line(kw, pattern):
    args = {"damper": "bilinear", "damper_params": {"k_s": K_S, "c1": C1, "c2": C2, "v0": 0.01},
            **kw}
    with pytest.raises(ValueError) as info:
        sweep([250.0], jobs=1, progress=False, **args)
    assert pattern in str(info.value) and "\n" not in str(info.value)


def test_a_linearisation_that_fails_is_a_status_not_a_number(monkeypatch):
    import ayd_ss.comfort.equivalent_linear as el
    from ayd_ss._validation import ConvergenceError

    real = el.linearise_at  # what a task calls, at its checked operating point

    def fails_at_250(vehicle, point, *args, **kw):
        if point.speed_kmh == 250.0:
            raise ConvergenceError("equivalent linearisation did not converge in 40 iterations")
        return real(vehicle, point, *args, **kw)

    monkeypatch.setattr(el, "linearise_at", fails_at_250)
    ds = sweep(SPEEDS, damper=BlowOffDamper(K_S, C1, C2, 0.01), index=["nmv", "wz"], jobs=1,
               progress=False)
    bad, good = ds.sel(speed_kmh=250.0), ds.sel(speed_kmh=150.0)
    assert str(bad.status.item()).startswith("error: ConvergenceError: equivalent linear")
    for name in ("nmv", "rms", "wz", "rms_unweighted", "c_eq", "sigma_v", "estimated_error"):
        assert bad[name].isnull().all() and good[name].notnull().all(), name
    assert good.status.item() == "ok"


def test_report_captions_say_a_nonlinear_damper_is_equivalent_linear():
    """Figs 16-17 of a report with a nonlinear user damper say how it was computed; a
    linear one's captions do not."""
    from ayd_ss.studies.report.figures import linearisation_note

    law = {"k_s": 1e7, "c1": 5e5, "c2": 5e4, "v0": 0.01}
    nonlinear = sweep([300.0], damper="bilinear", damper_params=law, psd_f_hz=[1.0],
                      nmv=False, jobs=1)
    linear = sweep([300.0], k=[1e7], c=[5e5], alpha_deg=[10.0], psd_f_hz=[1.0], nmv=False,
                   jobs=1)
    assert "equivalent linearisation" in linearisation_note(nonlinear)
    assert linearisation_note(linear) == ""
