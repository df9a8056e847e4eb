"""Maxwell anti-yaw dampers over k in [1e3, 1e20] N/m and c in [1e-12, 1e9] N s/m.

Checked against physics, not against the code: the two limits of a Maxwell element
(``k/c`` far above the band: a dashpot ``c``, and with ``c`` small also no damper at all;
``k/c`` far below: the spring ``k``), and, everywhere, that every eigenvalue in the band
solves the vehicle's nonlinear eigenproblem ``det(M s^2 + C s + K + sum G^T Z(s) G) = 0``
written with the closed-form ``Z(s) = k c s / (c s + k)`` (no state-space realisation).
Only public API of ayd_ss 0.1 is used, so the file also runs against the code before the fix.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

from ayd_ss import Vehicle, modal_analysis
from ayd_ss.dampers import KelvinVoigt, Maxwell

from ..conftest import point_nmv

BAND = 1e3  # rad/s: the vehicle's modes and the comfort band lie below
W_COMFORT = 2 * np.pi * 100.0  # rad/s: above it the weighted response is negligible

k_log = st.floats(3.0, 20.0)
c_log = st.floats(-12.0, 9.0)


def _eigs(veh: Vehicle) -> np.ndarray:
    return np.linalg.eigvals(veh.matrices.A)


def _z(law, s):
    if law is None:
        return 0.0
    if isinstance(law, Maxwell):
        return law.k * law.c * s / (law.c * s + law.k)
    return law.k + law.c * s  # KelvinVoigt


def _backward_error(veh: Vehicle, lam: complex) -> float:
    """sigma_min(K(lam)) relative to the size of K(lam)'s terms (0 for an exact root)."""
    desc = veh.description
    names = desc.coordinate_names
    n = len(names)
    K = np.diag([c.mass * lam**2 + c.damping * lam + c.stiffness
                 for c in desc.coordinates]).astype(complex)
    scale = np.abs(np.diag(K)).copy()
    for e in desc.elements:
        g = np.array([e.G.get(x, 0.0) for x in names])
        z = _z(e.law, lam)
        K += z * np.outer(g, g)
        scale += abs(z) * np.abs(g) ** 2
    sv = np.linalg.svd(K, compute_uv=False)
    assert n == len(sv)
    return float(sv[-1] / scale.max())


def _match(ref: np.ndarray, got: np.ndarray) -> np.ndarray:
    """Relative distance of each eigenvalue in ``ref`` to its partner in ``got``."""
    cost = np.abs(ref[:, None] - got[None, :])
    r, c = linear_sum_assignment(cost)
    return np.abs(ref[r] - got[c]) / np.abs(ref[r])


def _check_against_limits(k: float, c: float) -> None:
    rho = k / c
    lam = _eigs(Vehicle(damper=Maxwell(k, c)))
    band = lam[np.abs(lam) <= BAND]
    # every eigenvalue in the band is a root of the closed-form problem
    veh = Vehicle(damper=Maxwell(k, c))
    for x in band:
        if abs(x + rho) <= 1e-2 * rho:  # the damper's own relaxation: a pole of Z, not a root
            continue
        assert _backward_error(veh, complex(x)) < 1e-6, (k, c, x)
    try:  # the carbody modes are among them, or refused as not oscillatory
        modes = modal_analysis(veh).modes.values()
        assert all(np.min(np.abs(band - m.eigenvalue)) <= 1e-12 * abs(m.eigenvalue)
                   for m in modes)
    except ValueError as exc:
        assert "not oscillatory" in str(exc)
    if rho >= 1e4 * BAND:  # a dashpot; relative eigenvalue shift ~ |lambda| / rho
        ref = _eigs(Vehicle(damper=KelvinVoigt(0.0, c)))
        ref = ref[np.abs(ref) <= BAND]
        err = _match(ref, lam)
        assert np.all(err <= 10 * np.abs(ref[: len(err)]).max() / rho + 1e-9), (k, c, err.max())
        if c <= 1e-3:  # ... and a negligible one: shift ~ c g^2 / (2 m |lambda|) < 1e-3 c
            ref = _eigs(Vehicle(damper=None))
            err = _match(ref, lam)
            assert np.all(err <= 1e-3 * c + 10 * BAND / rho + 1e-9), (k, c, err.max())
    if rho <= 1e-4:  # locked dashpot: the spring k; shift ~ rho / |lambda| for |lambda| >= 1
        ref = _eigs(Vehicle(damper=KelvinVoigt(k, 0.0)))
        ref = ref[(np.abs(ref) >= 1.0) & (np.abs(ref) <= BAND)]
        err = _match(ref, lam)
        assert np.all(err <= 10 * rho + 1e-9), (k, c, err.max())


@given(k_log, c_log)
def test_vehicle_eigenvalues_are_right_over_the_whole_range(lk, lc):
    _check_against_limits(10.0**lk, 10.0**lc)


@pytest.mark.parametrize(("k", "c"), [(1e20, 5e5), (1e7, 1e-12), (1e20, 1e9), (1e3, 1e-12),
                                      (1e3, 1e9), (1e20, 1e-12), (1e18, 1.01e9),
                                      (1e15, 1.1e6)])
def test_vehicle_eigenvalues_at_the_corners(k, c):
    _check_against_limits(k, c)


def _nmv(damper, speed=300.0):
    return point_nmv(Vehicle(damper=damper), speed)


def _check_nmv(k: float, c: float) -> None:
    rho = k / c
    got = _nmv(Maxwell(k, c))  # passive damper on a stable vehicle: never unstable
    assert np.all(np.isfinite(got)) and np.all(got > 0)
    if rho >= 1e4 * W_COMFORT:  # Z within omega/rho of the dashpot over the band
        ref = _nmv(KelvinVoigt(0.0, c))
        assert np.max(np.abs(got / ref - 1)) <= 10 * W_COMFORT / rho + 1e-7, (k, c)
        if c <= 1e-3:
            ref = _nmv(None)
            assert np.max(np.abs(got / ref - 1)) <= 1e-3 * c + 10 * W_COMFORT / rho + 1e-7
    if rho <= 1e-5:  # the spring k, within rho/omega over the band (omega >= 1 rad/s)
        ref = _nmv(KelvinVoigt(k, 0.0))
        assert np.max(np.abs(got / ref - 1)) <= 10 * rho + 1e-6, (k, c)


@given(k_log, c_log)
def test_nmv_is_right_over_the_whole_range(lk, lc):
    _check_nmv(10.0**lk, 10.0**lc)


@pytest.mark.parametrize(("k", "c"), [(1e20, 5e5), (1e7, 1e-12), (1e20, 1e9), (1e3, 1e9),
                                      (1e18, 1.01e9), (1e15, 1.1e6), (1e10, 11.0)])
def test_nmv_at_the_corners(k, c):
    _check_nmv(k, c)


def _cli(*args):
    env = dict(os.environ, PYTHONPATH=os.getcwd() + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "ayd_ss", *args], capture_output=True,
                          text=True, env=env)


def test_cli_eig_of_a_rigid_maxwell_damper_is_the_dashpot():
    a = _cli("eig", "--k", "1e20", "--c", "5e5", "--json")
    b = _cli("eig", "--damper", "kelvin_voigt", "--damper-param", "k=0", "c=5e5", "--json")
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    ma, mb = json.loads(a.stdout)["modes"], json.loads(b.stdout)["modes"]
    for name in mb:
        for key in ("frequency_hz", "damping_ratio"):
            # relative shift ~ |lambda| c / k = 1e-13
            assert ma[name][key] == pytest.approx(mb[name][key], rel=1e-9)


def test_cli_nmv_of_a_vanishing_damper_is_no_damper():
    a = _cli("nmv", "--k", "1e7", "--c", "1e-12", "--speed", "200")
    b = _cli("nmv", "--no-ayd", "--speed", "200")
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    table = [line.split()[:4] for line in a.stdout.splitlines()[-3:]]
    assert table == [line.split()[:4] for line in b.stdout.splitlines()[-3:]]


def test_cli_eig_refuses_a_carbody_mode_that_is_not_oscillatory():
    # c = 1e9 N s/m behind a rigid spring locks the carbody to the bogies: pitch and
    # bending are overdamped, and the bogie modes must not be printed in their place.
    r = _cli("eig", "--k", "1e20", "--c", "1e9")
    assert r.returncode == 2 and r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1 and "not oscillatory" in r.stderr
