"""Analytic gradients (adjoint Lyapunov + adjoint Fréchet) against central finite
differences of the robust path (ayd_ss.nmv / ComfortModel), which shares no code with
the gradient beyond the vehicle assembly."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import Vehicle, VehicleParameters, nmv, nmv_gradient
from ayd_ss.comfort.batched import maxwell_batch
from ayd_ss.comfort.gradients import AFFINE_FIELDS, chain_gradient

from ..conftest import point_nmv

POINTS3 = ("center", "front", "rear")


def _nmv(speed, k, c, a, params=None):
    return point_nmv(Vehicle.from_paper(k, c, a, params=params), speed, POINTS3)


def _central(f, x, h):
    return (f(x + h) - f(x - h)) / (2 * h)


@pytest.mark.parametrize("speed, k, c, a", [(250.0, 2e7, 3e5, 12.0), (120.0, 3e6, 2e6, 25.0)])
def test_damper_gradient_matches_central_differences(speed, k, c, a):
    g = nmv_gradient(speed, k=k, c=c, alpha_deg=a)
    assert np.max(np.abs(g.nmv / _nmv(speed, k, c, a) - 1)) < 1e-9
    # steps: 1e-4 relative (truncation ~1e-8, rounding of ~1e-13 values ~1e-9)
    fd = np.stack([
        _central(lambda x: _nmv(speed, x, c, a), k, 1e-4 * k),
        _central(lambda x: _nmv(speed, k, x, a), c, 1e-4 * c),
        _central(lambda x: _nmv(speed, k, c, x), a, 1e-3),
    ], axis=1)
    scale = np.abs(fd).max(axis=0)  # per parameter: a point's derivative may pass zero
    assert np.all(np.abs(g.d_nmv - fd) <= 1e-5 * scale)
    # variance and NMV gradients are consistent: dNMV = NMV/(2 var) dvar
    assert np.allclose(g.d_nmv, g.nmv[:, None] / (2 * g.variance[:, None]) * g.d_variance,
                       rtol=1e-12, atol=0)


def test_suspension_gradient_matches_central_differences():
    p0 = VehicleParameters()
    speed, k, c, a = 200.0, 1e7, 5e5, 10.0
    g = nmv_gradient(speed, k=k, c=c, alpha_deg=a, wrt=AFFINE_FIELDS)
    for i, name in enumerate(AFFINE_FIELDS):
        th = getattr(p0, name)
        fd = _central(lambda x, n=name: _nmv(speed, k, c, a, p0.with_(**{n: x})), th, 1e-4 * th)
        assert np.all(np.abs(g.d_nmv[:, i] - fd) <= 1e-5 * np.abs(fd).max()), name


def test_template_derivatives_match_the_assembly():
    k, c, a = 2e7, 4e5, math.radians(15.0)
    d = maxwell_batch().derivatives(k, c, a)

    def A(kk, cc, aa):
        return Vehicle(VehicleParameters(), __import__("ayd_ss").Maxwell(kk, cc),
                       alpha_deg=math.degrees(aa)).matrices.A

    for name, x, f in (("k", k, lambda x: A(x, c, a)), ("c", c, lambda x: A(k, x, a)),
                       ("alpha", a, lambda x: A(k, c, x))):
        fd = _central(f, x, 1e-5 * x)
        assert np.abs(d[name][0] - fd).max() <= 1e-6 * np.abs(fd).max(), name


def test_chain_gradient_first_order_closed_form():
    """One delayed pair through 1/(s+p): var = (1 + e^{-p D}) / p (unit white noise,
    two copies D apart), so dvar/dp = -(1 + e^{-pD})/p^2 - D e^{-pD}/p."""
    p, D = 1.7, 0.4
    A = np.array([[-p]])
    var, dv = chain_gradient(A, [np.ones(1), np.ones(1)], np.ones(1), [0.0, D],
                             [np.array([[-1.0]])])
    assert var == pytest.approx((1 + math.exp(-p * D)) / p, rel=1e-13)
    ref = -(1 + math.exp(-p * D)) / p ** 2 - D * math.exp(-p * D) / p
    assert dv[0] == pytest.approx(ref, rel=1e-12)


def test_value_equals_nmv_default():
    g = nmv_gradient(300.0, wrt=("c",))
    r = nmv(300.0)
    assert g.nmv[0] == pytest.approx(r.center, rel=1e-9)
    assert g.points == ("C", "B1", "B2") and g.wrt == ("c",)


@pytest.mark.parametrize("kw, name", [({"wrt": ("mass",)}, "wrt"), ({"k": 0.0}, "k"),
                                      ({"alpha_deg": -1.0}, "alpha_deg"),
                                      ({"params": 3}, "params")])
def test_bad_input(kw, name):
    with pytest.raises(ValueError, match=rf"^{name}=.* is not allowed"):
        nmv_gradient(200.0, **kw)


def test_point_subset_equals_the_full_gradient():
    full = nmv_gradient(180.0, k=4e6, c=7e5, alpha_deg=8.0)
    rear = nmv_gradient(180.0, k=4e6, c=7e5, alpha_deg=8.0, points=("rear", "C"))
    assert rear.points == ("B2", "C")
    assert np.allclose(rear.d_nmv, full.d_nmv[[2, 0]], rtol=1e-12, atol=0)
    with pytest.raises(ValueError, match="^points='roof' is not allowed"):
        nmv_gradient(180.0, points=("roof",))
