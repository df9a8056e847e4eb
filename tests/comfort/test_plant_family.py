"""The plant family: ``at(k, c, alpha)`` gives the frozen stack of plants the one kernel
takes, equal plant by plant to the vehicle assembled with that damper."""

from __future__ import annotations

import numpy as np
import pytest

from ayd_ss import load_vehicle, nmv
from ayd_ss.comfort.kernel import delayed_variances, speed_parts, stack_modal
from ayd_ss.comfort.prepared import weighting_modal
from ayd_ss.comfort.template import PlantFamily, PlantStack, plant_family
from ayd_ss.dampers import Maxwell
from ayd_ss.excitation.track import track_spectrum
from ayd_ss.options import get_options


@pytest.mark.parametrize("vehicle", [None, "manchester"])
def test_at_gives_each_configuration_s_plant(vehicle):
    veh = None if vehicle is None else load_vehicle(vehicle)
    fam = plant_family(veh)
    k, c, a = np.array([5e6, 3e7]), np.array([2e5, 9e5]), np.radians([5.0, 25.0])
    st = fam.at(k, c, a)
    assert isinstance(fam, PlantFamily) and isinstance(st, PlantStack) and len(st) == 2
    assert not st.A.flags.writeable and not st.Ca.flags.writeable
    for i in range(2):
        base = fam.layout.model(Maxwell(k[i], c[i]), a[i])  # the assembled vehicle
        # the same eigenvalues as the assembled vehicle (the family is in other coordinates)
        lam_fam = np.sort_complex(np.concatenate([np.linalg.eigvals(st.A[i][np.ix_(b, b)])
                                                  for b in st.blocks]))
        lam_veh = np.linalg.eigvals(base.matrices.A)
        for x in lam_fam:
            assert np.min(np.abs(lam_veh - x)) <= 1e-9 * max(1.0, abs(x))


def test_a_stack_through_the_kernel_equals_nmv():
    """The family's stack, the kernel and the index formula against the per-call nmv
    (its own assembly, a stack of one)."""
    fam = plant_family()
    k, c, a = np.array([1e7, 4e7]), np.array([5e5, 2e5]), np.array([10.0, 30.0])
    wab = weighting_modal("en12299")[1]
    policy = get_options()
    st = stack_modal(fam.at(k, c, np.radians(a)), (wab,), policy)
    v = np.array([[250.0 / 3.6]])
    g, a1, a2 = (np.array([[x]]) for x in track_spectrum("low").shaping_coefficients(v[0, 0]))
    w, u, ok = delayed_variances(st, speed_parts(v, g, a1, a2, fam.distances, (wab,), policy))
    assert ok.all()
    for i in range(2):
        ref = nmv(250.0, k=k[i], c=c[i], alpha_deg=a[i])
        for j, name in enumerate(fam.points):
            assert np.sqrt(w[0, i, 0, j]) == pytest.approx(ref.points[name].rms, rel=1e-11)
            assert np.sqrt(u[i, 0, j]) == pytest.approx(ref.points[name].rms_unweighted,
                                                        rel=1e-11)


def test_former_name_warns():
    from ayd_ss.comfort import batched, template

    for mod in (template, batched):
        with pytest.warns(DeprecationWarning, match="PlantFamily"):
            assert mod.MaxwellBatch is PlantFamily
