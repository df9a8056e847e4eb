"""Nonlinear dampers: laws, their equivalent dampings, registry and files, the rig fit."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import integrate

from ayd_ss.dampers import (
    BlowOffDamper,
    Maxwell,
    TableDamper,
    damper_from_params,
    is_nonlinear,
    load_damper_file,
    save_damper_file,
)
from ayd_ss.dampers.blow_off_fit import fit_blow_off

LAW = BlowOffDamper(k_s=1e7, c1=5e5, c2=5e4, v0=0.02)


def test_force_is_odd_monotone_and_inverse():
    v = np.linspace(-0.5, 0.5, 2001)
    f = LAW.force(v)
    assert np.allclose(f, -LAW.force(-v))
    assert np.all(np.diff(f) > 0)
    assert np.allclose(LAW.velocity(f), v, atol=1e-15)
    # the knee: c1 v0 at v0, slope c2 beyond
    assert LAW.force(0.02) == pytest.approx(1e4)
    assert LAW.force(0.12) == pytest.approx(1e4 + 5e4 * 0.1)


def test_gaussian_damping_is_expectation_of_slope():
    """E[f'(v)] by quadrature over the Gaussian density, against the closed form."""
    for sigma in (0.005, 0.02, 0.1):
        def integrand(v, sigma=sigma):
            slope = 5e5 if abs(v) < 0.02 else 5e4
            return slope * math.exp(-v * v / (2 * sigma**2)) / (sigma * math.sqrt(2 * math.pi))
        q = 2 * sum(integrate.quad(integrand, a, b)[0]
                    for a, b in ((0, 0.02), (0.02, 20 * sigma + 0.02)))
        assert float(LAW.gaussian_damping(sigma)) == pytest.approx(q, rel=1e-8)
        # the closed form
        ref = 5e4 + (5e5 - 5e4) * math.erf(0.02 / (sigma * math.sqrt(2)))
        assert float(LAW.gaussian_damping(sigma)) == pytest.approx(ref, rel=1e-13)


def test_harmonic_damping_is_the_describing_function():
    """(1/(pi A)) int_0^{2pi} f(A cos t) cos t dt by quadrature."""
    for A in (0.01, 0.04, 0.2, 2.0):
        q = integrate.quad(lambda t, A=A: float(LAW.force(A * math.cos(t))) * math.cos(t),
                           0, 2 * math.pi, limit=200, points=[1.0, 2.0, 4.0, 5.0])[0]
        assert float(LAW.harmonic_damping(A)) == pytest.approx(q / (math.pi * A), rel=1e-7)
    assert float(LAW.harmonic_damping(1e6)) == pytest.approx(5e4, rel=1e-5)


def test_linear_limit_is_exactly_maxwell():
    for law in (BlowOffDamper(1e7, 5e5, 5e4, 1e6), BlowOffDamper(1e7, 5e5, 5e5, 0.01)):
        assert float(law.gaussian_damping(0.3)) == 5e5
        assert float(law.harmonic_damping(0.3)) == 5e5
        w = np.logspace(-1, 3, 9)
        assert np.array_equal(law.dynamic_stiffness(w), Maxwell(1e7, 5e5).dynamic_stiffness(w))
        assert np.array_equal(law.matrices().A, Maxwell(1e7, 5e5).matrices().A)


def test_table_law_matches_bilinear():
    tab = TableDamper(k_s=1e7, v=(0.02, 0.2), f=(1e4, 1e4 + 5e4 * 0.18))
    v = np.linspace(-1, 1, 101)
    assert np.allclose(tab.force(v), LAW.force(v))
    for s in (0.01, 0.05, 0.3):
        assert float(tab.gaussian_damping(s)) == pytest.approx(float(LAW.gaussian_damping(s)))
        assert float(tab.harmonic_damping(s)) == pytest.approx(float(LAW.harmonic_damping(s)))
    three = TableDamper(k_s=1e7, v=(0.01, 0.05), f=(5e3, 7e3), c_end=1e4)
    assert three.slopes == pytest.approx((5e5, 5e4, 1e4))


@pytest.mark.parametrize("kw, match", [
    (dict(c1=-5e5), "c1=-500000"), (dict(c2=0.0), "c2=0"), (dict(v0=0.0), "v0=0"),
    (dict(v0=-0.01), "v0=-0.01"), (dict(k_s=0.0), "k_s=0"), (dict(v0=math.inf), "v0=inf"),
])
def test_bad_bilinear_laws_are_refused(kw, match):
    args = dict(k_s=1e7, c1=5e5, c2=5e4, v0=0.02) | kw
    with pytest.raises(ValueError, match=match) as exc:
        BlowOffDamper(**args)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("v, f, match", [
    ((0.02, 0.01), (1e4, 2e4), r"v\[1\]"),
    ((0.02, 0.1), (1e4, 9e3), r"non-monotone"),
    ((0.02,), (1e4, 2e4), "one force per velocity"),
    ((0.0, 0.1), (0.0, 1e4), r"v\[0\]=0"),
])
def test_bad_tables_are_refused(v, f, match):
    with pytest.raises(ValueError, match=match):
        TableDamper(k_s=1e7, v=v, f=f)


def test_registry_and_files(tmp_path):
    law = damper_from_params("bilinear", k_s=1e7, c1=5e5, c2=5e4, v0=0.02)
    assert law == LAW and is_nonlinear(law) and not is_nonlinear(Maxwell(1e7, 5e5))
    assert damper_from_params("blow_off", k_s=1e7, c1=5e5, c2=5e4, v0=0.02) == LAW
    save_damper_file(law, tmp_path / "d.json")
    assert load_damper_file(tmp_path / "d.json") == LAW
    tab = TableDamper(k_s=1e7, v=(0.02, 0.1), f=(1e4, 1.4e4))
    save_damper_file(tab, tmp_path / "t.json")
    doc = json.loads((tmp_path / "t.json").read_text())
    assert doc["model"] == "damper_table" and doc["params"]["v"] == [0.02, 0.1]
    assert load_damper_file(tmp_path / "t.json") == tab


def test_vehicle_file_accepts_the_law(tmp_path):
    from ayd_ss import load_vehicle

    p = tmp_path / "v.toml"
    p.write_text('[anti_yaw_damper]\nmodel = "bilinear"\nk_s = 1e7\nc1 = 5e5\nc2 = 5e4\n'
                 'v0 = 0.02\n')
    assert load_vehicle(p).damper == LAW
    p.write_text('[anti_yaw_damper]\nmodel = "bilinear"\nk_s = 1e7\nc1 = 5e5\nc2 = 5e4\n'
                 'v0 = -1\n')
    with pytest.raises(ValueError, match="v0=-1"):
        load_vehicle(p)


def test_fit_recovers_parameters_with_noise():
    rng = np.random.default_rng(3)
    v = np.array([0.005, 0.01, 0.015, 0.025, 0.04, 0.06, 0.1, 0.15, 0.2, 0.3])
    F = LAW.force(v) * (1 + 0.01 * rng.standard_normal(v.size))
    fit = fit_blow_off(v, F, k_s=1e7)
    assert fit.ok, fit.warnings
    for name, true in (("c1", 5e5), ("c2", 5e4), ("v0", 0.02)):
        assert abs(fit.params[name] - true) < 4 * fit.stderrs[name]
    assert fit.model == BlowOffDamper(1e7, *fit.values)


def test_fit_flags_suspect_data():
    v = np.array([0.005, 0.01, 0.015, 0.02])  # all below the knee: c2 is not seen
    assert not fit_blow_off(v, LAW.force(v), k_s=1e7).ok
    v = np.array([0.01, 0.02, 0.05, 0.1, 0.2])
    bad = fit_blow_off(v, np.array([5e3, 1e4, 9e3, 1.4e4, 1.9e4]), k_s=1e7)
    assert any("does not increase" in w for w in bad.warnings)
    with pytest.raises(ValueError, match=r"velocity\[1\]"):
        fit_blow_off([0.01, -0.02, 0.03, 0.04], [1, 2, 3, 4], k_s=1e7)
