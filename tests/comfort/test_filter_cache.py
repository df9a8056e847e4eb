"""The closed form's per-speed factors are cached: a warm cache changes no bit,
and a batch of other speeds or another track never gets a stale entry."""

import numpy as np

import ayd_ss
from ayd_ss import Vehicle
from ayd_ss.comfort.methods.exact import closed_form_variances, gramian_variances
from ayd_ss.comfort.model import ComfortModel, as_spectrum
from ayd_ss.dampers import Maxwell

from .conftest import rel as _rel


def test_a_warm_cache_gives_the_bits_of_a_cold_one():
    speeds = np.array([30.0, 55.5, 83.3])
    ayd_ss.clear_caches()
    cold = ComfortModel(Vehicle(damper=Maxwell(2e7, 3e5))).variances_batch(speeds)
    cold1 = ayd_ss.nmv(300.0, k=2e7, c=3e5).points["B1"].rms
    for k in (1e6, 5e7):  # other vehicles fill the caches at the same speeds
        ComfortModel(Vehicle(damper=Maxwell(k, 3e5))).variances_batch(speeds)
        ayd_ss.nmv(300.0, k=k, c=3e5)
    warm = ComfortModel(Vehicle(damper=Maxwell(2e7, 3e5))).variances_batch(speeds)
    assert all(np.array_equal(a, b) for a, b in zip(cold, warm))
    assert ayd_ss.nmv(300.0, k=2e7, c=3e5).points["B1"].rms == cold1


def test_each_speed_and_track_gets_its_own_factors():
    """Against the Gramian route (Lyapunov + expm, no shared code with the closed form's
    factors), after the cache has seen other speeds and tracks."""
    m = ComfortModel(Vehicle(damper=Maxwell(1e7, 5e5), alpha_deg=15.0))
    taus = lambda v: m.plant.delays(v)  # noqa: E731
    for track in ("low", "high"):
        m.variances_batch(np.array([20.0, 40.0]), track)
    for v, track in ((40.0, "high"), (20.0, "low"), (61.0, "low"), (61.0, 3e-7)):
        spec = as_spectrum(track)
        w, u = closed_form_variances(m, v, spec, taus(v))
        gw, gu = gramian_variances(m, v, spec, taus(v))
        assert max(_rel(w, gw), _rel(u, gu)) < 1e-8, (v, track)


def test_a_batch_equals_its_speeds_one_at_a_time():
    m = ComfortModel(Vehicle(damper=Maxwell(3e7, 2e5)))
    speeds = np.array([25.0, 50.0, 75.0, 100.0])
    bw, bu = m.variances_batch(speeds)
    for i, v in enumerate(speeds):
        w, u = m.variances(v)
        assert max(_rel(bw[i], w), _rel(bu[i], u)) < 1e-13


def test_speed_batch_cache_is_bounded_in_bytes():
    """Distinct 20,000-speed batches (about 12 MB of factors each) do not pile up beyond
    the cache's byte bound; repeating one batch still hits."""
    from ayd_ss.comfort.methods import exact

    m = ComfortModel(Vehicle())
    exact._speed_parts.cache_clear()
    base = np.linspace(10.0, 160.0, 20_000)
    for i in range(8):
        m.variances_batch(base + 1e-3 * i)
    held = exact._speed_parts.cache_bytes()
    assert 0 < held <= exact.SPEED_PARTS_BYTES
    again = m.variances_batch(base + 7e-3)
    assert exact._speed_parts.cache_bytes() == held  # a hit adds nothing
    assert np.array_equal(again[0], m.variances_batch(base + 7e-3)[0])
