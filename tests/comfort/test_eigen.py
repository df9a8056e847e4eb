"""One plant's eigendecomposition (``plant_eig``) and the closed form's checks of a stack of
one (at one speed) give what the generic routes give: ``numpy.linalg.eig`` and the checks
of a larger stack."""

from __future__ import annotations

import numpy as np
import pytest

from ayd_ss import Vehicle
from ayd_ss.comfort import closed_form
from ayd_ss.comfort.eigen import plant_eig
from ayd_ss.comfort.plant import as_plant
from ayd_ss.options import Policy


def _same(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)


@pytest.mark.parametrize("seed", range(20))
def test_plant_eig_is_numpy_eig(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 25))
    A = rng.normal(size=(n, n))
    if seed % 4 == 0:  # symmetric: every eigenvalue real, real arrays
        A = A + A.T
    lam, V = plant_eig(A)
    ref = np.linalg.eig(A)
    assert _same(lam, ref.eigenvalues) and _same(V, ref.eigenvectors)


def test_plant_eig_of_the_reference_vehicle_is_numpy_eig():
    A = as_plant(Vehicle()).A
    lam, V = plant_eig(A)
    ref = np.linalg.eig(A)
    assert _same(lam, ref.eigenvalues) and _same(V, ref.eigenvectors)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_plant_eig_refuses_a_non_finite_matrix_as_numpy(bad):
    A = np.eye(3)
    A[1, 2] = bad
    with pytest.raises(np.linalg.LinAlgError):
        plant_eig(A)


def test_a_stack_of_one_is_judged_as_in_a_larger_stack():
    rng = np.random.default_rng(7)
    pol = Policy()
    for t in range(3000):
        lam = -rng.uniform(0, 100, (1, 9)) * 10 ** rng.uniform(-3, 4) \
            + 1j * rng.uniform(0, 300, (1, 9))
        if t % 3 == 0:
            lam = lam.real.copy()
        if t % 7 == 0:  # unstable
            lam[0, 3] = 1e-3
        if t % 11 == 0:
            lam[0, 2] = np.nan
        if t % 19 == 0:
            lam[0, 4] = -np.inf
        cond = np.array([10 ** rng.uniform(0, 10)])
        if t % 13 == 0:
            cond[0] = np.nan
        if t % 17 == 0:
            cond[0] = np.inf
        mu = np.array([-50 + 40j, -50 - 40j, -5.0])
        if t % 5 == 0:  # a vehicle pole near a weighting pole
            mu = np.concatenate([mu, lam[0, :1] * (1 + 10 ** rng.uniform(-6, -2))])
        scale = np.maximum(np.abs(mu), 1.0)
        two, cond2 = np.concatenate([lam, lam[:, ::-1]]), np.concatenate([cond, cond])
        with np.errstate(all="ignore"):
            one_ok, one_err, one_use = closed_form.plant_verdict(lam, cond, [mu], pol, [scale])
            two_ok, two_err, two_use = closed_form.plant_verdict(two, cond2, [mu], pol,
                                                                 [scale])
            # the stack's verdict is the two functions of the policy
            assert np.array_equal(two_ok, closed_form.vehicle_ok(two, cond2, [mu], pol, [scale]))
            assert np.array_equal(two_err, closed_form.error_estimate(two, cond2),
                                  equal_nan=True)
        assert one_ok.shape == one_err.shape == one_use.shape == (1,)
        assert one_use[0] == two_use[0] == two_use[1], t
        assert two_use[0] == (two_ok[0] and two_err[0] <= pol.accuracy_limit), t
        assert one_ok[0] == two_ok[0] == two_ok[1], t
        assert one_err[0] == two_err[0] or (np.isnan(one_err[0]) and np.isnan(two_err[0])), t
        # the track filter's poles against the paths' poles, one speed
        a1 = np.array([[10 ** rng.uniform(-1, 3)]])
        a2 = a1 * (1 + 10 ** rng.uniform(-5, 1)) if t % 4 else a1.copy()
        if t % 9 == 0:  # a track pole on a path pole
            a1 = np.array([[-lam[0, 0].real * (1 + 10 ** rng.uniform(-5, -2))]])
        poles = np.concatenate([lam, mu[None]], axis=1)
        with np.errstate(all="ignore"):
            one_tr = closed_form.track_ok(poles, a1, a2, pol)
            two_tr = closed_form.track_ok(np.concatenate([poles, poles]),
                                          np.concatenate([a1, a1]), np.concatenate([a2, a2]),
                                          pol)
        assert one_tr.shape == (1, 1) and one_tr[0, 0] == two_tr[0, 0] == two_tr[1, 0], t


def test_plant_eig_without_the_gufunc_is_numpy_eig(monkeypatch):
    from ayd_ss.comfort import eigen

    monkeypatch.setattr(eigen, "_EIG", None)  # another numpy layout: the public function
    A = as_plant(Vehicle()).A
    lam, V = plant_eig(A)
    ref = np.linalg.eig(A)
    assert _same(lam, ref.eigenvalues) and _same(V, ref.eigenvectors)
