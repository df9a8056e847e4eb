"""Caches are owned by objects or keyed by value: equal inputs built anew share one entry,
no module-level cache keeps a caller's object alive, and clear_caches empties them.

A module-level cache keyed by an object holds a strong reference to it, so "keyed by
identity" shows as an object that outlives its last user reference (checked with a weak
reference); a cache keyed by value finds the entry from an equal object built anew."""

from __future__ import annotations

import dataclasses
import functools
import gc
import math
import warnings
import weakref

import numpy as np
import pytest

import ayd_ss
from ayd_ss import Maxwell, Vehicle, nmv_many
from ayd_ss.comfort import layouts, template
from ayd_ss.comfort.batched import as_layout, maxwell_batch, reduced_batch
from ayd_ss.comfort.caches import owned
from ayd_ss.dampers import DamperModel
from ayd_ss.dampers._base import LawMatrices, law_matrices
from ayd_ss.dampers.passivity import PassivityWarning, warn_if_not_passive
from ayd_ss.model import assembly
from ayd_ss.model.parameters import VehicleParameters
from tests.comfort.test_batched_vehicles import three_bogies


def _counting(describe):
    """A fresh callable layout (a closure: a new object per call) counting its calls."""
    calls = []

    def layout(law, alpha):
        calls.append(1)
        return describe(law, alpha)

    return layout, calls


def _gone(ref) -> bool:
    gc.collect()
    return ref() is None


def test_equal_vehicles_built_anew_share_one_template():
    a = Vehicle(VehicleParameters(mc=30e3), Maxwell(1e7, 5e5))
    b = Vehicle(VehicleParameters(mc=30e3), Maxwell(3e7, 2e5), alpha_deg=40.0)
    assert a is not b and a.params is not b.params
    assert maxwell_batch(a) is maxwell_batch(b)
    assert reduced_batch(a) is reduced_batch(VehicleParameters(mc=30e3))
    assert as_layout(a) is as_layout(b)  # one layout object (the owner) per value
    other = Vehicle(VehicleParameters(mc=31e3))
    assert maxwell_batch(other) is not maxwell_batch(a)
    assert not np.array_equal(maxwell_batch(other).A0, maxwell_batch(a).A0)  # another mass


def test_no_module_cache_keeps_a_vehicle_alive():
    v = Vehicle(VehicleParameters(mc=29e3))
    nmv_many(200.0, [1e7, 2e7], 5e5, vehicle=v)
    nmv_many(200.0, 1e7, 5e5, anti_yaw=False, vehicle=v)
    maxwell_batch(v), reduced_batch(v), template.plant_family(v)
    ref = weakref.ref(v)
    del v
    assert _gone(ref)


def test_a_callable_layout_owns_its_template_and_reuses_it():
    describe, calls = _counting(three_bogies)
    first = nmv_many(150.0, [1e7, 2e7], 5e5, vehicle=describe)
    n = len(calls)
    assert n > 0
    again = nmv_many(150.0, [1e7, 2e7], 5e5, vehicle=describe)
    assert len(calls) == n  # the template was not rebuilt: no description asked for
    np.testing.assert_array_equal(first, again)
    fam = maxwell_batch(describe)
    assert maxwell_batch(template.DescribedLayout(describe)) is fam  # the callable's own
    ref = weakref.ref(fam)
    del fam, describe
    assert _gone(ref)  # it went with the callable: no module-level cache held it


def test_a_lambda_layouts_template_is_reused():
    f = lambda law, alpha: three_bogies(law, alpha)  # noqa: E731
    assert reduced_batch(f) is reduced_batch(f)
    g = lambda law, alpha: three_bogies(law, alpha)  # noqa: E731
    assert reduced_batch(g) is not reduced_batch(f)  # another callable: its own


def test_bound_methods_own_their_templates_per_object():
    class Train:
        def __init__(self, law_scale):
            self.law_scale = law_scale

        def describe(self, law, alpha):
            return three_bogies(law, alpha)

    one, two = Train(1.0), Train(2.0)
    assert maxwell_batch(one.describe) is maxwell_batch(one.describe)  # a new method each
    assert maxwell_batch(two.describe) is not maxwell_batch(one.describe)


def test_a_wrapped_callable_does_not_take_the_layout_of_what_it_wraps():
    describe, _ = _counting(three_bogies)
    fam = maxwell_batch(describe)

    @functools.wraps(describe)  # copies describe.__dict__, the layout it keeps included
    def wrapper(law, alpha):
        return describe(law, alpha)

    assert as_layout(wrapper).describe is wrapper
    assert maxwell_batch(wrapper) is not fam
    assert maxwell_batch(describe) is fam


def test_the_no_damper_model_is_owned_by_the_family():
    a, b = Vehicle(VehicleParameters(mc=32e3)), Vehicle(VehicleParameters(mc=32e3))
    x = nmv_many(120.0, 1e7, 5e5, anti_yaw=False, vehicle=a)
    y = nmv_many(120.0, 1e7, 5e5, anti_yaw=False, vehicle=b)
    np.testing.assert_array_equal(x, y)
    store = maxwell_batch(a).__dict__["_no_damper"]
    assert len(store) == 1  # equal vehicles: one model
    with ayd_ss.options.set_options(cond_limit=1e9):  # another policy: its own model
        nmv_many(120.0, 1e7, 5e5, anti_yaw=False, vehicle=a)
    assert len(store) == 2


def test_an_equal_frame_built_anew_finds_the_element_rows():
    desc = Vehicle().description
    assembly.assemble(desc)
    e = next(e for e in desc.elements if "_dense_rows" in e.__dict__)
    row = e.__dict__["_dense_rows"][1]
    assembly._frame.cache_clear()  # the next frame is a distinct, equal object
    fr = assembly._frame_of(desc)
    assert assembly._element_row(e, fr) is row
    m = assembly.assemble(desc)
    assert e.__dict__["_dense_rows"][1] is row
    np.testing.assert_array_equal(m.A, Vehicle().matrices.A)


def test_a_frame_of_other_masses_does_not_take_the_rows():
    desc = Vehicle().description
    assembly.assemble(desc)
    e = next(e for e in desc.elements if "_dense_rows" in e.__dict__)
    heavier = tuple(dataclasses.replace(c, mass=2.0 * c.mass) for c in desc.coordinates)
    fr = assembly._frame(heavier, tuple(desc.wheelsets), tuple(desc.points))
    g, _, gsum, gm = assembly._element_row(e, fr)
    want = sum(abs(v) / (2.0 * c.mass) for c in desc.coordinates
               for k, v in e.G.items() if k == c.name)
    assert math.isclose(gm, want, rel_tol=1e-15)
    assert math.isclose(gsum, sum(abs(v) for v in e.G.values()), rel_tol=1e-15)


def test_clear_caches_drops_the_layouts_and_what_they_own():
    v = Vehicle(VehicleParameters(mc=33e3))
    before = nmv_many(180.0, 2e7, 4e5, vehicle=v)
    fam = weakref.ref(maxwell_batch(v))
    ayd_ss.clear_caches()
    assert layouts._interned.cache_info().currsize == 0
    assert _gone(fam)  # nothing else held the family
    np.testing.assert_array_equal(nmv_many(180.0, 2e7, 4e5, vehicle=v), before)


def test_many_distinct_vehicles_hold_a_bounded_number_of_templates():
    ayd_ss.clear_caches()
    refs = []
    for i in range(24):
        v = Vehicle(VehicleParameters(mc=30e3 + 100.0 * i))
        nmv_many(200.0, 1e7, 5e5, vehicle=v)
        refs.append(weakref.ref(maxwell_batch(v)))
    gc.collect()
    alive = sum(r() is not None for r in refs)
    assert alive == layouts._interned.cache_info().maxsize == 16
    assert all(r() is not None for r in refs[-16:])  # the least recently used went first


def test_owned_keeps_the_first_entries_up_to_its_bound():
    class Owner:
        pass

    o = Owner()
    for i in range(5):
        assert owned(o, "_s", i, lambda i=i: i * 10, maxsize=3) == i * 10
    assert list(o.__dict__["_s"]) == [2, 3, 4]
    assert owned(o, "_s", 4, lambda: -1, maxsize=3) == 40  # a hit: not rebuilt
    slotted = object()
    assert owned(slotted, "_s", 0, lambda: 7) == 7  # nothing to own it: built each time


class _Spring(DamperModel):
    """A law whose class inherits DamperModel's equality (no fields: all instances compare
    equal) and keeps its stiffness outside the dataclass fields."""

    def __init__(self, k):
        object.__setattr__(self, "k", k)

    def matrices(self):
        return LawMatrices(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)),
                           np.array([[self.k, 0.0]]), ())

    def dynamic_stiffness(self, omega):
        return self.k + 0.0 * np.asarray(omega)


def test_laws_equal_only_by_an_inherited_equality_do_not_share_cache_entries():
    assert _Spring(1e6) == _Spring(2e6)  # what a cache keyed by the law would see
    assert law_matrices(_Spring(1e6)).D[0, 0] == 1e6
    assert law_matrices(_Spring(2e6)).D[0, 0] == 2e6
    # in the vehicle: the anti-yaw spring's force on the carbody scales with its k
    soft, stiff = (Vehicle(damper=_Spring(k), alpha_deg=0.0).matrices.A for k in (1e6, 2e6))
    base = Vehicle(damper=None, alpha_deg=0.0).matrices.A
    d = soft - base
    assert np.abs(d).max() > 1.0  # the spring is there
    assert np.abs((stiff - base) - 2.0 * d).max() <= 1e-9 * np.abs(d).max()


def test_passivity_of_laws_equal_only_by_an_inherited_equality_is_tested_each():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn_if_not_passive(_Spring(1e6))
    with pytest.warns(PassivityWarning):
        warn_if_not_passive(_Spring(-1e6))  # negative static stiffness


def test_a_layout_is_pickled_without_the_templates_it_owns():
    import pickle

    lay = as_layout(Vehicle(VehicleParameters(mc=34.5e3)))
    fam = maxwell_batch(lay)
    assert layouts.TEMPLATES in lay.__dict__
    back = pickle.loads(pickle.dumps(lay))
    assert back == lay and layouts.TEMPLATES not in back.__dict__
    np.testing.assert_array_equal(maxwell_batch(back).A0, fam.A0)
