"""``nmv``, ``nmv_many``, the design grid and ``sweep`` compute the closed form by one kernel
function and decide its acceptance by one pair of functions, with the one policy object in
force, and the options object validates and restores itself."""

from __future__ import annotations

import numpy as np
import pytest

from ayd_ss import nmv, nmv_many
from ayd_ss.comfort import closed_form
from ayd_ss.comfort.batched import grid_variances, nmv_many_result
from ayd_ss.options import DEFAULT_POLICY, Policy, get_options, set_options
from ayd_ss.studies.sweep import sweep


@pytest.fixture
def spy(monkeypatch):
    """Record (function name, policy) of every acceptance decision."""
    calls = []
    for name in ("plant_verdict", "track_ok"):
        real = getattr(closed_form, name)

        def wrapped(*args, _real=real, _name=name):
            calls.append((_name, next(a for a in args if isinstance(a, Policy))))
            return _real(*args)

        monkeypatch.setattr(closed_form, name, wrapped)
    return calls


ENTRIES = {
    "nmv": lambda: nmv(300.0, k=2e7, c=4e5),
    "nmv_many": lambda: nmv_many([100.0, 300.0], k=[1e7, 3e7], c=5e5),
    "grid": lambda: grid_variances(None, [30.0, 80.0], [1e7, 2e7], [5e5, 5e5],
                                   np.radians([10.0, 20.0])),
    "sweep": lambda: sweep(speed_kmh=[100.0, 200.0], k=[1e7], c=[5e5], alpha_deg=[10.0],
                           jobs=1),
}


@pytest.mark.parametrize("entry", list(ENTRIES))
def test_every_entry_reaches_the_acceptance_functions_with_the_policy_in_force(spy, entry):
    with set_options(track_pole_sep=3e-4) as policy:  # a new instance, not the default
        ENTRIES[entry]()
    names = {n for n, _ in spy}
    assert names == {"plant_verdict", "track_ok"}, entry
    assert all(p is policy for _, p in spy), entry


@pytest.fixture
def kernel_spy(monkeypatch):
    """Record (stack size, speeds shape, policy) of every call of the one kernel."""
    from ayd_ss.comfort import kernel

    calls = []
    real = kernel._delayed_variances

    def wrapped(stack, sp):
        calls.append((stack.rho_h.shape[0], sp.g.shape, stack.policy))
        return real(stack, sp)

    monkeypatch.setattr(kernel, "_delayed_variances", wrapped)
    return calls


@pytest.mark.parametrize("entry", list(ENTRIES))
def test_every_entry_computes_through_the_one_kernel_with_the_policy_in_force(kernel_spy,
                                                                              entry):
    with set_options(track_pole_sep=3e-4) as policy:
        ENTRIES[entry]()
    assert kernel_spy, entry
    assert all(p is policy for *_, p in kernel_spy), entry
    shapes = {(b, g) for b, g, _ in kernel_spy}
    if entry == "nmv":  # a stack of one plant at its speed
        assert shapes == {(1, (1, 1))}
    elif entry == "nmv_many":  # two plants, one speed each
        assert shapes == {(2, (2, 1))}
    elif entry == "grid":  # two plants at two shared speeds
        assert shapes == {(2, (1, 2))}
    else:  # the sweep, on the grid: its one configuration at its two speeds
        assert shapes == {(1, (1, 2))}


def test_one_policy_changes_every_route():
    """cond_limit = 0 refuses the closed form everywhere: the robust route gives the same
    numbers (independent method: Gramian + expm)."""
    fast = nmv_many_result([120.0, 250.0], k=[1e7, 4e7], c=[3e5, 8e5])
    with set_options(cond_limit=0.0):
        slow = nmv_many_result([120.0, 250.0], k=[1e7, 4e7], c=[3e5, 8e5])
        one = nmv(120.0, k=1e7, c=3e5)
    assert fast.n_fallback == 0 and slow.fallback.all()
    np.testing.assert_allclose(slow.values, fast.values, rtol=1e-9)
    assert one.points["C"].nmv == pytest.approx(fast.values[0, 0], rel=1e-9)


def test_the_block_sizes_change_only_the_rounding():
    """nmv_many and the grid in one block, in several and in blocks of the small path
    agree to rounding, and each configuration agrees with its own per-call nmv."""
    rng = np.random.default_rng(21)
    n = 300
    v, k = rng.uniform(40.0, 400.0, n), 10 ** rng.uniform(6, 8, n)
    c, a = 10 ** rng.uniform(4, 6, n), rng.uniform(0.0, 30.0, n)
    ref = nmv_many(v, k, c, a)  # the default blocks
    for chunk in (1024, 100, 40):
        with set_options(chunk=chunk):
            np.testing.assert_allclose(nmv_many(v, k, c, a), ref, rtol=1e-12)
    for i in (0, 150, 299):
        assert nmv(v[i], k=k[i], c=c[i], alpha_deg=a[i]).points["C"].nmv == pytest.approx(
            ref[i, 0], rel=1e-11)
    sp = np.array([30.0, 70.0, 110.0])
    g = grid_variances(None, sp, k[:60], c[:60], np.radians(a[:60])).weighted
    for points in (10_000, 90, 15):
        with set_options(grid_points=points):
            np.testing.assert_allclose(
                grid_variances(None, sp, k[:60], c[:60], np.radians(a[:60])).weighted, g,
                rtol=1e-12)


def test_set_options_restores_and_validates():
    before = get_options()
    with set_options(chunk=7):
        assert get_options().chunk == 7
        with pytest.raises(ValueError, match=r"^pole_sep=-1 is not allowed"):
            set_options(pole_sep=-1)
        assert get_options().chunk == 7  # a refused change changes nothing
    assert get_options() is before
    with pytest.raises(ValueError, match=r"^option 'cond' is not allowed"):
        set_options(cond=1.0)
    with pytest.raises(ValueError, match=r"^chunk=0 is not allowed"):
        Policy(chunk=0)
    assert DEFAULT_POLICY == Policy()


def test_former_module_constants_warn():
    from ayd_ss.comfort import batched

    with pytest.warns(DeprecationWarning, match="get_options"):
        assert batched.COND_LIMIT == DEFAULT_POLICY.cond_limit


def test_nmv_many_full_is_deprecated_and_gives_the_result():
    with pytest.warns(DeprecationWarning, match="nmv_many_result"):
        old = nmv_many([100.0, 200.0], k=2e7, full=True)
    new = nmv_many_result([100.0, 200.0], k=2e7)
    assert np.array_equal(old.values, new.values)
    assert np.array_equal(nmv_many([100.0, 200.0], k=2e7), new.values)


def test_results_are_keyed_by_point_names_and_accept_the_aliases():
    res = nmv(200.0)
    assert list(res.rms) == list(res.points) == ["C", "B1", "B2"]
    assert list(res.rms_unweighted) == ["C", "B1", "B2"]
    for alias, name in (("center", "C"), ("front", "B1"), ("rear", "B2")):
        assert res.rms[alias] == res.rms[name] == res.points[name].rms
        assert getattr(res, alias) == res.points[name].nmv
