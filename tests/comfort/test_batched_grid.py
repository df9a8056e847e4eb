"""grid_variances: one eigendecomposition per Maxwell configuration, shared by its speeds.

Oracle: ComfortModel(Vehicle(damper=Maxwell(k, c), alpha_deg=...), weighting=w)
.variances_batch(speeds, track), configuration by configuration (its own assembly, its
own eigendecomposition, closed form or Gramian + expm)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ayd_ss import Carbody, Maxwell, Point, Vehicle, load_vehicle
from ayd_ss.comfort import batched
from ayd_ss.comfort.batched import GridVariances, grid_variances
from ayd_ss.comfort.indices import RIDE_INDICES
from ayd_ss.comfort.model import ComfortModel
from ayd_ss.excitation.fra import fra_spectrum
from ayd_ss.model.layout import reference_description
from ayd_ss.options import set_options

WEIGHTINGS = ("en12299", RIDE_INDICES["wz"].weighting)  # NMV's and Sperling's
TWO_MODES = Vehicle(carbody=Carbody(bending_modes=2),
                    points=[Point("C", 0.0), Point("B1", 9.5), Point("B2", -9.5),
                            Point("seat", 6.0)])


def _draw(n, seed):
    rng = np.random.default_rng(seed)
    return (10 ** rng.uniform(6, 8, n), 10 ** rng.uniform(4, math.log10(5e6), n),
            np.radians(rng.uniform(0.0, 30.0, n)))


def _oracle(base, k, c, alpha, speeds, track, weighting):
    veh = dataclasses.replace(base, damper=Maxwell(k, c), alpha_deg=math.degrees(alpha))
    return ComfortModel(veh, weighting=weighting).variances_batch(speeds, track)


def _check(g, base, k, c, a, speeds, track, weightings, tol=1e-9):
    for i in range(len(k)):
        for w, name in enumerate(weightings):
            vw, vu = _oracle(base, k[i], c[i], a[i], speeds, track, name)
            np.testing.assert_allclose(g.weighted[w, i], vw, rtol=tol, atol=0)
            np.testing.assert_allclose(g.unweighted[i], vu, rtol=tol, atol=0)


@pytest.mark.parametrize("base", [Vehicle(), TWO_MODES, load_vehicle("manchester")],
                         ids=["reference", "two modes + point", "manchester"])
@pytest.mark.parametrize("track", ["low", "high"])
def test_equals_comfort_model_on_ore_tracks(base, track):
    k, c, a = _draw(5, 1)
    speeds = np.array([15.0, 42.0, 70.0, 97.0])
    g = grid_variances(base, speeds, k, c, a, track=track, weightings=WEIGHTINGS)
    assert isinstance(g, GridVariances)
    npt = len(base.description.points)
    assert g.weighted.shape == (2, 5, 4, npt) and g.unweighted.shape == (5, 4, npt)
    assert g.points == tuple(p.name for p in base.description.points)
    assert g.weightings == WEIGHTINGS
    assert (g.status == "ok").all() and g.n_fallback == 0
    _check(g, base, k, c, a, speeds, track, WEIGHTINGS)


def test_a_spectrum_without_the_closed_form_goes_to_the_robust_path():
    """FRA (rate form, Gramian + expm): every point falls back and is still right."""
    k, c, a = _draw(2, 2)
    speeds = np.array([30.0, 80.0])
    track = fra_spectrum(3)
    g = grid_variances(TWO_MODES, speeds, k, c, a, track=track, weightings=WEIGHTINGS)
    assert g.fallback.all() and (g.status == "ok").all()
    _check(g, TWO_MODES, k, c, a, speeds, track, WEIGHTINGS)


def test_forced_fallback_agrees():
    k, c, a = _draw(3, 3)
    speeds = np.array([20.0, 60.0])
    with set_options(cond_limit=0.0):
        g = grid_variances(None, speeds, k, c, a, weightings=("en12299",))
    assert g.fallback.all()
    _check(g, Vehicle(), k, c, a, speeds, "low", ("en12299",))


def test_speed_sharing_matches_one_speed_per_configuration():
    """The grid (one eigendecomposition per configuration) against batch_variances (one
    per configuration and speed): the same numbers."""
    k, c, a = _draw(40, 4)
    speeds = np.linspace(12.0, 95.0, 7)
    g = grid_variances(None, speeds, k, c, a, jobs=2)
    kk, ss = np.meshgrid(np.arange(40), speeds, indexing="ij")
    i = kk.ravel()
    v, _ = batched.batch_variances(ss.ravel(), k[i], c[i], a[i])
    np.testing.assert_allclose(g.weighted[0].reshape(-1, 3), v, rtol=1e-11, atol=0)


def _unstable(law, alpha):
    """The reference layout with a negative bending stiffness: unstable for any damper."""
    d = reference_description(anti_yaw=law, alpha=alpha)
    coords = tuple(dataclasses.replace(co, stiffness=-abs(co.stiffness)) if co.name == "Tc"
                   else co for co in d.coordinates)
    return dataclasses.replace(d, coordinates=coords)


def test_an_unstable_vehicle_is_an_error_status_not_a_number():
    # at 1 m/s exp(lambda tau) of the unstable pole overflows: no warning, a status
    g = grid_variances(_unstable, [1.0, 50.0, 60.0], [1e7, 2e7], [5e5, 1e5], [0.2, 0.3])
    assert g.status.shape == (2, 3)
    assert all(s.startswith("error: ") and "\n" not in s for s in g.status.ravel())
    assert np.isnan(g.weighted).all() and np.isnan(g.unweighted).all()
    assert g.n_error == 6 and g.fallback.all()


@pytest.mark.parametrize("kw, name", [
    ({"c": [5e5, 1e5]}, "c"), ({"alpha": [[0.1]]}, "alpha"),
    ({"speed_ms": [[50.0]]}, "speed_ms"), ({"weightings": ("nope",)}, "weightings"),
    ({"weightings": "en12299"}, "weightings"), ({"jobs": 0}, "jobs"),
    ({"vehicle": 3.0}, "vehicle"),
])
def test_bad_input(kw, name):
    args = {"vehicle": None, "speed_ms": [50.0], "k": [1e7], "c": [5e5], "alpha": [0.2],
            **kw}
    with pytest.raises(ValueError, match=rf"^{name}[= ].* is not allowed"):
        grid_variances(args.pop("vehicle"), args.pop("speed_ms"), args.pop("k"),
                       args.pop("c"), args.pop("alpha"), **args)


@pytest.mark.parametrize("c", [0.11, 0.01])  # k/c = 9e8 (kept), 1e10 (residualised)
def test_stiff_laws_against_frequency_integration(c):
    """An independent method: at k/c = 9e8 1/s the grid's closed form is within 1e-7 of
    frequency integration (measured 1.1e-8; ComfortModel's own closed form is 1.4e-6
    off there); a law the assembly residualises goes to the robust path."""
    import warnings

    k, alpha, v = 1e8, 1.0, 30 / 3.6
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        g = grid_variances(None, [v], [k], [c], [alpha])
    assert bool(g.fallback[0, 0]) == (k / c >= 1e9)
    m = ComfortModel(Vehicle(damper=Maxwell(k, c), alpha_deg=math.degrees(alpha)))
    vf, uf = m.variances(v, method="frequency")
    np.testing.assert_allclose(g.weighted[0, 0, 0], vf, rtol=1e-7)
    np.testing.assert_allclose(g.unweighted[0, 0], uf, rtol=1e-7)


@pytest.mark.parametrize("bad", [[700 / 3.6], [0.0], [-10.0], [np.nan], [[50.0]], []])
def test_grid_speeds_are_checked_like_every_public_speed(bad):
    # the same (0, 600] km/h bound as nmv and sweep, in m/s
    from ayd_ss.comfort.grid import grid_variances

    with pytest.raises(ValueError, match="speed_ms"):
        grid_variances(None, bad, [1e7], [5e5], [0.17])
