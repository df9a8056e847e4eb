"""Gaussian equivalent linearisation of nonlinear anti-yaw dampers (vertical comfort)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from ayd_ss import Vehicle, evaluate
from ayd_ss._validation import ConvergenceError
from ayd_ss.comfort.equivalent_linear import (
    EquivalentLinearWarning,
    equivalent_linear_nmv,
    linearise,
)
from ayd_ss.dampers import BlowOffDamper, Maxwell, TableDamper
from ayd_ss.excitation.track import track_spectrum

SPEED = 250.0


@pytest.mark.parametrize("law", [BlowOffDamper(1e7, 5e5, 5e4, 1e6),
                                 BlowOffDamper(1e7, 5e5, 5e5, 0.01),
                                 TableDamper(1e7, (1e5,), (5e10,))])
def test_linear_limit_equals_maxwell(law):
    ref = evaluate(Vehicle(damper=Maxwell(1e7, 5e5)), SPEED)
    res = equivalent_linear_nmv(Vehicle(damper=law), SPEED)
    for p in ("C", "B1", "B2"):
        assert res[p].rms == pytest.approx(ref[p].rms, rel=1e-12, abs=0)
        assert res[p].rms_unweighted == pytest.approx(ref[p].rms_unweighted, rel=1e-12, abs=0)
        assert res[p].nmv == pytest.approx(ref[p].nmv, rel=1e-12, abs=0)
    for d in res.info["equivalent_linear"]["dampers"].values():
        assert d["c_eq"] == 5e5


def _dashpot_velocity_variance(lin_desc, name, c_eq, k_s, V, spec):
    """Independent: (1/pi) int G(w) |v_d(jw)|^2 dw, v_d = Z(jw) delta / c_eq with the
    exact delays, delta = G q from the vehicle's frequency response."""
    from ayd_ss.model.assembly import assemble

    m = assemble(lin_desc)
    el = {e.name: e for e in lin_desc.elements}[name]
    coords = [c.name for c in lin_desc.coordinates]
    g = np.array([el.G.get(c, 0.0) for c in coords])
    n = m.A.shape[0]
    taus = np.array(lin_desc.delays(V))
    nw = len(taus)
    w = np.concatenate([np.linspace(1e-3, 50, 40001), np.linspace(50, 3000, 20001)[1:]])
    tot = np.zeros(w.size)
    for i, wk in enumerate(w):
        X = np.linalg.solve(1j * wk * np.eye(n) - m.A, m.B)
        q = X[:len(coords)]
        e = np.exp(-1j * wk * taus)
        hz = q[:, :nw] @ e + 1j * wk * (q[:, nw:] @ e)
        delta = g @ hz
        Z = k_s * c_eq * 1j * wk / (c_eq * 1j * wk + k_s)
        tot[i] = abs(Z * delta / c_eq) ** 2
    G = spec.temporal_psd(w, V)
    return np.trapezoid(G * tot, w) / math.pi


def test_sigma_v_is_the_dashpot_velocity_rms_and_a_fixed_point():
    law = BlowOffDamper(1e7, 5e5, 5e4, 0.005)
    lin = linearise(Vehicle(damper=law), SPEED)
    ds = lin.dampers
    # each damper its own c_eq; front and rear differ
    assert ds["ayd_front_outer"].c_eq != pytest.approx(ds["ayd_rear_outer"].c_eq, rel=1e-3)
    assert ds["ayd_front_outer"].c_eq != pytest.approx(ds["ayd_front_inner"].c_eq, rel=1e-3)
    spec = track_spectrum("low")
    for name in ("ayd_front_outer", "ayd_rear_inner"):
        d = ds[name]
        # the fixed point: c_eq = E[f'(v)] at its own sigma_v
        assert float(law.gaussian_damping(d.sigma_v)) == pytest.approx(d.c_eq, rel=lin.tolerance)
        var = _dashpot_velocity_variance(lin.description, name, d.c_eq, 1e7, SPEED / 3.6, spec)
        assert math.sqrt(var) == pytest.approx(d.sigma_v, rel=2e-3)


def test_convergence_error_and_warning():
    veh = Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.002))
    with pytest.raises(ConvergenceError, match="did not converge"):
        linearise(veh, SPEED, max_iterations=2)
    with pytest.warns(EquivalentLinearWarning, match=r"sigma_v/v0 = [0-9.]+.*nonlinear "
                                                      "simulation"):
        res = equivalent_linear_nmv(veh, SPEED)
    assert res.method == "equivalent-linear" and "warning" in res.info
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quiet = equivalent_linear_nmv(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, 0.05)), SPEED)
    assert "warning" not in quiet.info


def test_blow_off_lowers_the_damping_monotonically():
    """Lower v0: more of the velocity beyond the knee, smaller c_eq (physics, not a value)."""
    c = [linearise(Vehicle(damper=BlowOffDamper(1e7, 5e5, 5e4, v0)), SPEED)
         .dampers["ayd_front_outer"].c_eq for v0 in (0.05, 0.01, 0.005, 0.002)]
    assert all(a > b for a, b in zip(c, c[1:])) and 5e4 < c[-1] < 5e5
