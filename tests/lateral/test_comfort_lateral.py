"""Lateral comfort: Wd weighting, variance routes, NMV combination."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import UnstableSystemError, nmv
from ayd_ss.lateral import LateralVehicle, critical_speed
from ayd_ss.lateral.comfort import (
    Z95,
    lateral_comfort,
    lateral_spectrum,
    lateral_variances,
)
from ayd_ss.weighting.wd import wd, wd_response


@pytest.mark.parametrize("f_hz, table", [(0.5, 0.853), (1.0, 1.011), (2.0, 0.890),
                                          (4.0, 0.512), (16.0, 0.125)])
def test_wd_matches_iso_2631_table(f_hz, table):
    # ISO 2631-1:1997 Table 3, Wd (x1000: 853, 1011, 890, 512, 125); rounded table values
    assert abs(wd_response(f_hz)) == pytest.approx(table, rel=5e-3)


def test_wd_state_space_equals_closed_form():
    G = wd()
    f = np.logspace(-2, 2.5, 60)
    resp = np.array([complex(G(2j * math.pi * fi)) for fi in f])
    np.testing.assert_allclose(resp, wd_response(f), rtol=1e-10)


def test_alignment_spectrum_values():
    # ORE B176 A_a; same cut-offs as the vertical spectrum
    assert lateral_spectrum("low").A == 6.125e-7
    assert lateral_spectrum("high").A == 2.119e-7
    assert lateral_spectrum("low").omega_c == 0.8246
    with pytest.raises(ValueError, match="track='bad' is not allowed"):
        lateral_spectrum("bad")


@pytest.mark.parametrize("speed_kmh", [120.0, 250.0])
def test_exact_variance_matches_frequency_integration_and_pade(speed_kmh):
    veh = LateralVehicle()
    v = speed_kmh / 3.6
    ex = lateral_variances(veh, v, method="exact")
    fr = lateral_variances(veh, v, method="frequency")
    pa = lateral_variances(veh, v, method="pade")
    for p in ("C", "B1", "B2"):
        np.testing.assert_allclose(ex[p], fr[p], rtol=1e-4)
        np.testing.assert_allclose(ex[p], pa[p], rtol=1e-4)


def test_variance_scales_with_track_coefficient():
    veh = LateralVehicle()
    a = lateral_variances(veh, 60.0, "low")["C"][0]
    b = lateral_variances(veh, 60.0, "high")["C"][0]
    assert a / b == pytest.approx(6.125e-7 / 2.119e-7, rel=1e-9)


def test_above_critical_speed_is_refused():
    vc = critical_speed(anti_yaw=False).critical_speed_kmh
    with pytest.raises(UnstableSystemError):
        lateral_comfort(vc + 20.0, anti_yaw=False)


def test_nmv_combination():
    r = lateral_comfort(200.0, point="B1")
    assert r.nmv_z == pytest.approx(nmv(200.0).front, rel=1e-12)
    assert r.nmv == pytest.approx(math.hypot(r.nmv_y, r.nmv_z), rel=1e-12)
    assert r.nmv_y == pytest.approx(6 * Z95 * r.a_yw)


def test_lateral_goes_through_the_method_registry_and_the_kernel(monkeypatch):
    """The lateral plant takes the vertical model's methods: its exact variance is the
    closed-form kernel's (a stack of one), equal to the Gramian route of the same plant and
    to adaptive frequency integration (independent methods) to 1e-9."""
    from ayd_ss.comfort import kernel
    from ayd_ss.comfort.methods.exact import gramian_variances
    from ayd_ss.comfort.prepared import prepare
    from ayd_ss.lateral.comfort import lateral_plant
    from ayd_ss.options import get_options
    from ayd_ss.weighting.wd import wd_matrices

    calls = []
    real = kernel._delayed_variances
    monkeypatch.setattr(kernel, "_delayed_variances",
                        lambda st, sp: calls.append(st.rho_h.shape) or real(st, sp))
    veh = LateralVehicle()
    v = 160.0 / 3.6
    ex = lateral_variances(veh, v, method="exact")
    assert calls and calls[0][0] == 1 and calls[0][2] == 4  # one plant, four wheelsets
    plant = lateral_plant(veh, v)
    prepared = prepare(plant, ("wd", wd_matrices()), get_options())
    gw, gu = gramian_variances(prepared, v, lateral_spectrum("low"), plant.delays(v))
    fr = lateral_variances(veh, v, method="frequency")
    for j, p in enumerate(("C", "B1", "B2")):
        np.testing.assert_allclose(ex[p], (gw[j], gu[j]), rtol=1e-9)
        np.testing.assert_allclose(ex[p], fr[p], rtol=1e-9)
