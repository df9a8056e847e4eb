"""nmv_many and its batch template on vehicles other than the reference: the Manchester
coach (vehicle file), a rigid carbody, two bending modes with an extra point, four modes,
and a three-bogie, three-wheelset layout given as describe(law, alpha).

Oracles: the layout's own assembly (``Vehicle(...).matrices`` / ``assemble``) for the
template, and ComfortModel on the vehicle with that Maxwell damper for the values."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ayd_ss import Carbody, Maxwell, Point, Vehicle, load_vehicle, nmv_many
from ayd_ss.comfort.batched import (
    DescribedLayout,
    VehicleLayout,
    as_layout,
    grid_variances,
    maxwell_batch,
    nmv_many_result,
    reduced_batch,
)
from ayd_ss.comfort.model import ComfortModel, nmv_from_rms
from ayd_ss.model.assembly import assemble
from ayd_ss.model.elements import Element, VehicleDescription
from tests.comfort.test_pipeline import rigid_vehicle

BOGIES = (9.0, 0.5, -9.0)
THREE = rigid_vehicle(list(BOGIES), axles=1)  # 3 wheelsets, unequal spacing, 4 points


def three_bogies(law, alpha):
    """THREE with two anti-yaw dampers per bogie, brackets 2 m either side of the pivot
    at 1.1 m above the neutral fibre: delta = sin(a) (w(xi) - zb) + sg h cos(a) thc."""
    if law is None:
        return THREE
    sa, ca = math.sin(alpha), math.cos(alpha)
    extra = []
    for i, xb in enumerate(BOGIES, 1):
        for side in (+1, -1):
            xi = xb + 2.0 * side
            G = {"zc": sa, "thc": xi * sa + side * 1.1 * ca, f"zb{i}": -sa}
            extra.append(Element(f"ayd_b{i}_{'front' if side > 0 else 'rear'}", G, {}, law,
                                 "anti_yaw"))
    return VehicleDescription(THREE.coordinates, THREE.elements + tuple(extra),
                              THREE.wheelsets, THREE.points, THREE.wheelset_positions)


VEHICLES = {
    "manchester": load_vehicle("manchester"),
    "rigid": Vehicle(carbody=Carbody(bending_modes=0)),
    "2 modes + point": Vehicle(carbody=Carbody(bending_modes=2),
                               points=[Point("C", 0.0), Point("B1", 9.5), Point("B2", -9.5),
                                       Point("door", 11.0)]),
    "4 modes": Vehicle(carbody=Carbody(bending_modes=4), damper=None),
    "3 wheelsets": three_bogies,
}


def _desc(vehicle, law, alpha):
    if callable(vehicle) and not isinstance(vehicle, Vehicle):
        return vehicle(law, alpha)
    return dataclasses.replace(vehicle, damper=law, alpha_deg=math.degrees(alpha)).description


def _draw(n, seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(40.0, 350.0, n), 10 ** rng.uniform(6, 8, n),
            10 ** rng.uniform(4, math.log10(5e6), n), rng.uniform(0.0, 30.0, n))


def _close(x, ref, tol):
    return float(np.max(np.abs(x - ref))) <= tol * float(np.max(np.abs(ref)))


@pytest.mark.parametrize("name", list(VEHICLES))
def test_template_equals_assembly(name):
    veh = VEHICLES[name]
    _, k, c, a = _draw(8, 1)
    k, c = np.append(k, [1e6, 1e8]), np.append(c, [1e4, 5e6])
    alpha = np.radians(np.append(a, [0.0, 90.0]))
    t, y = maxwell_batch(veh), reduced_batch(veh)
    A, Ca = t.matrices(k, c, alpha)
    Ay, Cay = y.matrices(k, c, alpha)
    T = y.transform
    for i in range(len(k)):
        desc = _desc(veh, Maxwell(k[i], c[i]), alpha[i])
        m = assemble(desc)
        npt = len(desc.points)
        assert Ca.shape[1] == npt == len(t.points)
        assert _close(A[i], m.A, 1e-12) and _close(Ca[i], m.C[:npt], 1e-12)
        assert _close(t.B, m.B, 1e-12) and _close(t.Da, m.D[:npt], 1e-12)
        assert _close(T @ Ay[i] @ T.T, m.A, 1e-12) and _close(Cay[i] @ T.T, m.C[:npt], 1e-12)
    assert t.points == tuple(p.name for p in _desc(veh, None, 0.0).points)
    assert len(t.wheelsets) == (3 if name == "3 wheelsets" else 4)


@pytest.mark.parametrize("name", list(VEHICLES))
def test_agreement_with_comfort_model(name):
    veh = VEHICLES[name]
    v, k, c, a = _draw(12, 2)
    res = nmv_many_result(v, k, c, a, vehicle=veh)
    assert res.n_fallback <= 1  # the batched closed form, not the robust path, is tested
    desc = _desc(veh, Maxwell(1.0, 1.0), 0.0)
    assert res.points == tuple(p.name for p in desc.points)
    assert res.values.shape == (12, len(desc.points))
    for i in range(12):
        vw, _ = ComfortModel(_desc(veh, Maxwell(k[i], c[i]), math.radians(a[i]))).variances(
            v[i] / 3.6)
        np.testing.assert_allclose(res.values[i], nmv_from_rms(np.sqrt(vw)), rtol=1e-9,
                                   atol=0)


def test_the_vehicles_own_damper_is_replaced():
    """A Vehicle with another damper law and angle gives the same batch as without."""
    from ayd_ss import Zener

    base = VEHICLES["2 modes + point"]
    other = dataclasses.replace(base, damper=Zener(k0=1e5, k=1e7, c=5e5), alpha_deg=40.0)
    assert as_layout(other) == as_layout(base)
    assert isinstance(as_layout(base), VehicleLayout)
    assert isinstance(as_layout(three_bogies), DescribedLayout)
    assert maxwell_batch(other) is maxwell_batch(base)  # one cached template per layout
    one = nmv_many(200.0, 2e7, 3e5, 12.0, vehicle=other)
    ref = evaluate_nmv(base, 200.0, 2e7, 3e5, 12.0)
    np.testing.assert_allclose(one, ref, rtol=1e-9)


def evaluate_nmv(base, v_kmh, k, c, alpha_deg):
    veh = dataclasses.replace(base, damper=Maxwell(k, c), alpha_deg=alpha_deg)
    vw, _ = ComfortModel(veh).variances(v_kmh / 3.6)
    return nmv_from_rms(np.sqrt(vw))


def test_no_dampers_on_another_vehicle():
    veh = VEHICLES["manchester"]
    v = np.array([80.0, 250.0])
    out = nmv_many(v, anti_yaw=np.array([False, True]), vehicle=veh)
    vw, _ = ComfortModel(veh).variances(80.0 / 3.6)  # the file has no anti-yaw dampers
    np.testing.assert_allclose(out[0], nmv_from_rms(np.sqrt(vw)), rtol=1e-9)
    np.testing.assert_allclose(out[1], evaluate_nmv(veh, 250.0, 1e7, 5e5, 10.0), rtol=1e-9)


def test_grid_on_the_three_wheelset_layout():
    k, c = np.array([3e6, 4e7]), np.array([2e5, 1e6])
    alpha = np.radians([5.0, 25.0])
    speeds = np.array([25.0, 60.0, 90.0])
    g = grid_variances(three_bogies, speeds, k, c, alpha, weightings=("en12299", "iso2631"))
    assert g.points == ("P1", "C", "P3", "P4")
    for i in range(2):
        for w, name in enumerate(g.weightings):
            vw, vu = ComfortModel(three_bogies(Maxwell(k[i], c[i]), alpha[i]),
                                  weighting=name).variances_batch(speeds)
            np.testing.assert_allclose(g.weighted[w, i], vw, rtol=1e-9, atol=0)
            np.testing.assert_allclose(g.unweighted[i], vu, rtol=1e-9, atol=0)


def test_a_layout_the_template_cannot_describe_is_refused():
    """Rows linear in alpha (not sin/cos): the template would differ from the assembly."""
    def linear(law, alpha):
        if law is None:
            return THREE
        e = Element("ayd", {"zc": alpha, "zb1": -1.0}, {}, law, "anti_yaw")
        return VehicleDescription(THREE.coordinates, THREE.elements + (e,), THREE.wheelsets,
                                  THREE.points, THREE.wheelset_positions)

    with pytest.raises(RuntimeError, match="not sin"):
        maxwell_batch(linear)
    with pytest.raises(ValueError, match="^vehicle=.* is not allowed"):
        nmv_many(200.0, vehicle="manchester")
