"""The leading constant elements of a description (the layout's suspension, shared by every
vehicle built on it) keep their stacked rows between assemblies: the matrices are the same
bits with or without that cache, for any run of such elements."""

from __future__ import annotations

import numpy as np
import pytest

from ayd_ss import Vehicle
from ayd_ss.dampers import GeneralizedMaxwell, KelvinVoigt, Maxwell
from ayd_ss.model import assembly
from ayd_ss.model.elements import VehicleDescription


def _forget(desc):
    for e in desc.elements:
        e.__dict__.pop("_assembly_head", None)
        e.__dict__.pop("_dense_rows", None)


def _same(m1, m2):
    return all(a.shape == b.shape and np.array_equal(a, b)
               for a, b in zip((m1.A, m1.B, m1.C, m1.D), (m2.A, m2.B, m2.C, m2.D))) \
        and m1.states == m2.states


@pytest.mark.parametrize("damper", [Maxwell(1e7, 5e5), Maxwell(1e18, 1.01e9), None,
                                    KelvinVoigt(1e6, 1e4),
                                    GeneralizedMaxwell(1e5, (1e7, 2e6), (5e5, 1e5))])
def test_the_same_bits_from_the_cache_and_without_it(damper):
    desc = Vehicle.from_paper(damper=damper, alpha_deg=12.0).description \
        if damper is not None else Vehicle(damper=None).description
    _forget(desc)
    fresh = assembly.assemble(desc)
    head = desc.elements[0].__dict__.get("_assembly_head")
    assert head is not None and len(head.rows) == 6  # 4 primary, 2 secondary
    again = assembly.assemble(desc)
    assert _same(fresh, again)
    # another vehicle on the same layout finds the same run
    other = Vehicle.from_paper(2e7, 3e5, 20.0).description
    assert other.elements[0] is desc.elements[0]
    assert _same(assembly.assemble(other), assembly.assemble(other))


def test_a_longer_run_is_not_cut_at_a_cached_shorter_one():
    base = Vehicle(damper=None).description  # only constant elements: one run of all
    _forget(base)
    full = assembly.assemble(base)
    # the same elements with a dynamic law in the middle: a run of two
    els = list(base.elements)
    cut = VehicleDescription(base.coordinates, (*els[:2], els[2].__class__(
        "extra", dict(els[2].G), {}, Maxwell(1e6, 1e4), "extra"), *els[2:]),
        base.wheelsets, base.points, base.wheelset_positions)
    assembly.assemble(cut)
    assert len(base.elements[0].__dict__["_assembly_head"].rows) == 2
    # the whole description again: its run is all its elements, not the cached two
    again = assembly.assemble(base)
    _forget(base)
    assert _same(again, full)
    assert _same(assembly.assemble(base), full)


def test_a_changed_frame_is_not_served_from_the_cache():
    desc = Vehicle().description
    assembly.assemble(desc)
    heavier = Vehicle(Vehicle().params.__class__(**{**vars(Vehicle().params),
                                                    "mc": 1.1 * Vehicle().params.mc})
                      ).description
    m = assembly.assemble(heavier)
    _forget(heavier)
    assert _same(m, assembly.assemble(heavier))
