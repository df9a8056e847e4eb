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


def _arrays(x):
    """Every array of a (nested) tuple of speed parts, in order."""
    if isinstance(x, np.ndarray):
        return [x]
    if isinstance(x, (tuple, list)):
        return [a for item in x for a in _arrays(item)]
    return []


def test_the_ore_spectrum_keyed_by_its_numbers_gives_the_parts_of_its_coefficients():
    """The ORE track's speed parts, cached under its three numbers with the coefficients
    computed inside, are those of its coefficients computed outside (bit for bit), and
    two tracks at the same speeds do not share an entry."""
    from ayd_ss.comfort.methods import exact
    from ayd_ss.excitation.track import TrackSpectrum

    m = ComfortModel(Vehicle(damper=Maxwell(2e7, 4e5)))
    p = m.prepared
    speeds = np.array([[20.0, 47.5, 83.3, 140.0]])
    d = p.plant.distances
    parts = {}
    exact._speed_parts.cache_clear()
    for A in (1.08e-6, 4.032e-7):  # the second finds the first's entry if A is not in the key
        spec = TrackSpectrum(A=A)
        keyed = exact._spectrum_parts(p, speeds, spec, d)
        direct = exact._parts(p, speeds, *exact._coefficients(spec, speeds.ravel()), d)
        a, b = _arrays(tuple(vars(keyed).values())), _arrays(tuple(vars(direct).values()))
        assert len(a) == len(b) > 10
        assert all(x.shape == y.shape and np.array_equal(x, y) for x, y in zip(a, b))
        parts[A] = exact._spectrum_parts(p, speeds, spec, d)
    # gain^2 is proportional to A: the two entries are distinct
    assert np.allclose(parts[1.08e-6].g ** 2 / parts[4.032e-7].g ** 2, 1.08e-6 / 4.032e-7,
                       rtol=1e-14)
