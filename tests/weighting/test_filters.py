"""Comfort weightings: the state-space cascades against independently expanded polynomials."""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest
from scipy import integrate, linalg

from ayd_ss.weighting.filters import (
    EN12299_WB,
    ISO8041_WB,
    WEIGHTINGS,
    WbConstants,
    wa,
    wa_matrices,
    wab,
    wab_matrices,
    wb,
    wb_matrices,
    weighting_response,
)

TWO_PI = 2 * math.pi
F_TABLE = np.array([0.1, 0.2, 0.4, 0.5, 1, 2, 2.5, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 31.5, 40, 63,
                    80])


def _en_polys():
    """model-spec §7 (EN 12299) as expanded numerator/denominator coefficient arrays."""
    w1, w2, w3, w4, w5, w6 = (TWO_PI * f for f in (0.4, 100.0, 16.0, 16.0, 2.5, 4.0))
    Q1, Q4, Q5, Q6, K = 0.71, 0.63, 0.8, 0.8, 0.4
    g = TWO_PI * K * 16.0**2 * 4.0**2 / (16.0 * 2.5**2)
    na = np.array([w2**2, 0.0, 0.0])
    da = np.polymul([1, w1 / Q1, w1**2], [1, w2 / Q1, w2**2])
    nb = g * np.polymul([1, w3], [1, w5 / Q5, w5**2])
    db = np.polymul([1, w4 / Q4, w4**2], [1, w6 / Q6, w6**2])
    return (na, da), (nb, db)


def _iso_wb_polys():
    """ISO 8041 form: (1 + s/w3)/(1 + s/(Q4 w4) + s^2/w4^2) * step normalised to 1 at HF."""
    w3, w4, w5, w6 = (TWO_PI * f for f in (16.0, 16.0, 2.5, 4.0))
    Q4, Q5, Q6, K = 0.55, 0.9, 0.95, 1.024
    nb = K * np.polymul([1 / w3, 1], np.array([1 / w5**2, 1 / (Q5 * w5), 1]) * w5**2 / w6**2)
    db = np.polymul([1 / w4**2, 1 / (Q4 * w4), 1], [1 / w6**2, 1 / (Q6 * w6), 1])
    return nb, db


def _poly_response(num, den, f):
    s = 1j * TWO_PI * np.asarray(f, dtype=float)
    return np.polyval(num, s) / np.polyval(den, s)


def _ss_response(mats, f):
    A, B, C, D = mats
    n = A.shape[0]
    return np.array([(C @ np.linalg.solve(1j * TWO_PI * fk * np.eye(n) - A, B) + D)[0, 0]
                     for fk in np.atleast_1d(f)])


def test_magnitudes_and_phases_on_table_en():
    (na, da), (nb, db) = _en_polys()
    ref_a = _poly_response(na, da, F_TABLE)
    ref_b = _poly_response(nb, db, F_TABLE)
    np.testing.assert_allclose(_ss_response(wa_matrices(), F_TABLE), ref_a, rtol=1e-10)
    np.testing.assert_allclose(_ss_response(wb_matrices(), F_TABLE), ref_b, rtol=1e-10)
    np.testing.assert_allclose(_ss_response(wab_matrices(), F_TABLE), ref_a * ref_b, rtol=1e-10)
    np.testing.assert_allclose(weighting_response(F_TABLE), ref_a * ref_b, rtol=1e-12)
    np.testing.assert_allclose(weighting_response(F_TABLE, "wa"), ref_a, rtol=1e-12)
    np.testing.assert_allclose(weighting_response(F_TABLE, "wb"), ref_b, rtol=1e-12)


def _iso_wa_polys():
    """ISO 8041-1 band limitation: two Butterworth pairs, Q1 = 1/sqrt(2) exactly."""
    w1, w2, q1 = TWO_PI * 0.4, TWO_PI * 100.0, 1 / math.sqrt(2)
    return np.array([w2**2, 0.0, 0.0]), np.polymul([1, w1 / q1, w1**2], [1, w2 / q1, w2**2])


def test_iso_alternative_against_iso_form():
    na, da = _iso_wa_polys()
    nb, db = _iso_wb_polys()
    ref_b = _poly_response(nb, db, F_TABLE)
    np.testing.assert_allclose(_ss_response(wb_matrices("iso8041"), F_TABLE), ref_b, rtol=1e-10)
    ref = _poly_response(na, da, F_TABLE) * ref_b
    np.testing.assert_allclose(_ss_response(wab_matrices("iso8041"), F_TABLE), ref, rtol=1e-10)
    np.testing.assert_allclose(weighting_response(F_TABLE, "wab", "iso8041"), ref, rtol=1e-12)


def test_iso_differs_from_en_but_shares_dc_level():
    en = np.abs(weighting_response(F_TABLE, "wb", "en12299"))
    iso = np.abs(weighting_response(F_TABLE, "wb", "iso8041"))
    assert np.max(np.abs(iso / en - 1)) > 0.05
    # both conventions put Wb(0) at 0.4: EN by K = 0.4, ISO by 1.024 (2.5/4)^2
    assert ISO8041_WB.dc_gain == pytest.approx(1.024 * (2.5 / 4) ** 2, rel=1e-15)
    assert ISO8041_WB.dc_gain == pytest.approx(0.4, rel=1e-12)
    assert not np.allclose(wab_matrices("iso8041")[0], wab_matrices("en12299")[0])


@pytest.mark.parametrize("standard", ["en12299", "iso8041"])
def test_dc_gains(standard):
    A, B, C, D = wb_matrices(standard)
    dc = float((D - C @ np.linalg.solve(A, B))[0, 0])
    assert dc == pytest.approx(0.4, rel=1e-12)
    for mats in (wa_matrices(), wab_matrices(standard)):
        A, B, C, D = mats
        assert abs(float((D - C @ np.linalg.solve(A, B))[0, 0])) < 1e-14


def test_low_frequency_asymptote():
    # Wab ~ (j w)^2 / w1^2 * Wb(0) as w -> 0, with a relative correction O(w / (Q1 w1))
    w1 = TWO_PI * 0.4
    for f in (1e-3, 1e-4, 1e-5):
        w = TWO_PI * f
        ratio = _ss_response(wab_matrices(), f)[0] / ((1j * w) ** 2 / w1**2 * 0.4)
        assert abs(ratio - 1) < 3 * w / (0.71 * w1)


def test_high_frequency_asymptote():
    # Wa ~ w2^2 / s^2, Wb ~ g / s: Wab ~ g w2^2 / s^3 (-60 dB/decade)
    w2 = TWO_PI * 100.0
    g = TWO_PI * 0.4 * 16.0**2 * 4.0**2 / (16.0 * 2.5**2)
    for f in (1e5, 1e6):
        s = 1j * TWO_PI * f
        ratio = _ss_response(wab_matrices(), f)[0] * s**3 / (g * w2**2)
        assert abs(ratio - 1) < 10 * 100.0 / f
    m = np.abs(_ss_response(wab_matrices(), [1e5, 1e6]))
    assert 20 * math.log10(m[0] / m[1]) == pytest.approx(60.0, abs=0.01)


def _h2_by_quadrature(num, den):
    # (1/pi) int_0^inf |H(jw)|^2 dw, split at the corners
    edges = [0.0] + [TWO_PI * f for f in (0.1, 0.4, 1, 2.5, 4, 8, 16, 40, 100, 400)] + [np.inf]
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        total += integrate.quad(
            lambda w: abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w)) ** 2, lo, hi,
            epsabs=0, epsrel=1e-12, limit=400,
        )[0]
    return total / math.pi


@pytest.mark.parametrize("driven", [False, True])
def test_h2_norm_lyapunov_equals_frequency_integral(driven):
    (na, da), (nb, db) = _en_polys()
    num, den = np.polymul(na, nb), np.polymul(da, db)
    A, B, C, D = wab_matrices()
    assert np.all(D == 0)
    if driven:
        # drive Wab by a lightly damped 8 Hz mode (a carbody-like resonance), as in the chain
        wn, z = TWO_PI * 8.0, 0.02
        Ar = np.array([[0.0, wn], [-wn, -2 * z * wn]])
        Br = np.array([[0.0], [wn]])
        Cr = np.array([[1.0, 0.0]])
        A = np.block([[Ar, np.zeros((2, 8))], [B @ Cr, A]])
        B = np.vstack([Br, np.zeros((8, 1))])
        C = np.hstack([np.zeros((1, 2)), C])
        num, den = np.polymul(num, [wn**2]), np.polymul(den, [1, 2 * z * wn, wn**2])
    P = linalg.solve_continuous_lyapunov(A, -B @ B.T)
    P = 0.5 * (P + P.T)
    var = float((C @ P @ C.T)[0, 0])
    assert var == pytest.approx(_h2_by_quadrature(num, den), rel=1e-9)


def test_statespace_names_and_wab_is_wa_times_wb():
    W = wab(input="a_C", output="aw_C", prefix="wab_C")
    assert W.input_labels == ["a_C"] and W.output_labels == ["aw_C"]
    assert W.state_labels == [f"wab_C_x{i}" for i in range(8)]
    assert W.name == "wab_C"
    assert wab().input_labels == ["a"] and wab().output_labels == ["a_w"]
    for X, Y in zip((W.A, W.B, W.C, W.D), wab_matrices()):
        np.testing.assert_array_equal(X, Y)
    f = np.array([0.3, 3.0, 30.0])
    prod = np.array([wa(weighting="iso8041")(1j * TWO_PI * x) * wb("iso8041")(1j * TWO_PI * x)
                     for x in f])
    np.testing.assert_allclose(prod, _ss_response(wab_matrices("iso8041"), f), rtol=1e-12)
    assert wa().nstates == 4 and wb().nstates == 4


def test_better_conditioned_than_companion_form():
    A = wab_matrices()[0]
    (na, da), (nb, db) = _en_polys()
    A_tf = ct.tf2ss(ct.tf(np.polymul(na, nb), np.polymul(da, db))).A
    assert np.linalg.cond(A) < 1e4 < np.linalg.cond(A_tf)


def test_constants_tables():
    assert WEIGHTINGS["en12299"] is EN12299_WB
    assert (EN12299_WB.Q4, EN12299_WB.Q5, EN12299_WB.Q6, EN12299_WB.K) == (0.63, 0.8, 0.8, 0.4)
    assert (ISO8041_WB.Q4, ISO8041_WB.Q5, ISO8041_WB.Q6, ISO8041_WB.K) == (0.55, 0.9, 0.95, 1.024)
    assert (ISO8041_WB.f3, ISO8041_WB.f4, ISO8041_WB.f5, ISO8041_WB.f6) == (16, 16, 2.5, 4)
    custom = WbConstants(K=0.8)
    assert abs(complex(weighting_response(0.0, "wb", custom))) == pytest.approx(0.8, rel=1e-14)


@pytest.mark.parametrize("bad", ["EN12299", "iso2631k", "", None, 3])
def test_bad_weighting(bad):
    for f in (wab, wb, wab_matrices, wb_matrices):
        with pytest.raises(ValueError, match=r"^weighting=.* is not allowed: expected one of"):
            f(bad)
    with pytest.raises(ValueError, match=r"^weighting="):
        weighting_response(1.0, "wab", bad)


def test_rational_weighting_has_no_wa_wb_split():
    for f in (wb, wb_matrices):
        with pytest.raises(ValueError, match=r"^weighting='sperling' is not allowed here"):
            f("sperling")
    with pytest.raises(ValueError, match=r"^weighting='sperling' is not allowed here"):
        weighting_response(1.0, "wb", "sperling")


@pytest.mark.parametrize("name", list(WEIGHTINGS))
def test_every_registered_weighting_realises_its_own_formula(name):
    """wab(name) (the state space the comfort model uses) against the closed form."""
    f = np.geomspace(0.05, 200.0, 60)
    A, B, C, D = wab_matrices(name)
    assert float(D[0, 0]) == 0.0 and np.all(np.linalg.eigvals(A).real < 0)
    np.testing.assert_allclose(_ss_response((A, B, C, D), f),
                               weighting_response(f, "wab", name), rtol=1e-12)
    assert wab(name).nstates == A.shape[0]


def test_rational_weighting_sections_and_validation():
    from ayd_ss.weighting.filters import RationalWeighting

    # s/(s+2) * 6/(s^2 + s + 9) * 1.5 at s = j: closed form by hand
    w = RationalWeighting(sections=(((1.0, 0.0), (1.0, 2.0)), ((6.0,), (1.0, 1.0, 9.0))),
                          gain=1.5)
    s = 1j
    expect = 1.5 * s / (s + 2) * 6 / (s**2 + s + 9)
    assert complex(_ss_response(w.matrices(), np.array([1 / TWO_PI]))[0]) == pytest.approx(
        expect, rel=1e-13)
    for bad in [(((1.0,), (2.0, 1.0)),), (((1.0,), (1.0, -1.0)),),
                (((1.0, 0.0, 0.0), (1.0, 1.0)),), ()]:
        with pytest.raises(ValueError, match=r"is not allowed"):
            RationalWeighting(sections=bad)
    with pytest.raises(ValueError, match=r"^gain=0"):
        RationalWeighting(sections=(((1.0,), (1.0, 1.0)),), gain=0.0)


def test_bad_inputs():
    with pytest.raises(ValueError, match=r"^which='wc' is not allowed"):
        weighting_response(1.0, "wc")
    with pytest.raises(ValueError, match=r"^f_hz=.* is not allowed"):
        weighting_response([-1.0, 2.0])
    with pytest.raises(ValueError, match=r"^Q4=-1 is not allowed"):
        WbConstants(Q4=-1.0)
    with pytest.raises(ValueError, match=r"^k_reference='hf' is not allowed"):
        WbConstants(k_reference="hf")


# -- ISO-named weightings use ISO 8041-1's exact band limitation -----------------------------

def _iso8041_design_goal(f, f3, f4, Q4, f5, Q5, f6, Q6, K):
    """|W| from the ISO 8041-1 defining formulas (band limitation with Q1 = 1/sqrt(2), a-v
    transition and upward step in the ISO form, upward step normalised at high frequency),
    written out here, independent of ayd_ss.weighting."""
    s = 1j * TWO_PI * np.asarray(f, dtype=float)
    w1, w2 = TWO_PI * 0.4, TWO_PI * 100.0
    q1 = 1 / math.sqrt(2)
    hh = 1 / (1 + math.sqrt(2) * w1 / s + (w1 / s) ** 2)  # high-pass, Butterworth
    hl = 1 / (1 + math.sqrt(2) * s / w2 + (s / w2) ** 2)  # low-pass, Butterworth
    assert math.isclose(math.sqrt(2), 1 / q1)
    ht = (1 + s / (TWO_PI * f3)) / (1 + s / (Q4 * TWO_PI * f4) + (s / (TWO_PI * f4)) ** 2) \
        if math.isfinite(f3) else 1.0
    hs = ((1 + s / (Q5 * TWO_PI * f5) + (s / (TWO_PI * f5)) ** 2)
          / (1 + s / (Q6 * TWO_PI * f6) + (s / (TWO_PI * f6)) ** 2) * (f5 / f6) ** 2) \
        if math.isfinite(f5) else 1.0
    return np.abs(hh * hl * ht * hs * K)


# exact one-third-octave centre frequencies 10^(n/10) Hz, 0.1-400 Hz (ISO 8041-1 Annex B)
F_THIRD_OCTAVE = 10 ** (np.arange(-10, 27) / 10)
ISO_SETS = {"iso8041": (16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
            "iso2631": (12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0)}


@pytest.mark.parametrize("name", list(ISO_SETS))
def test_iso_weightings_meet_the_iso_8041_design_goals(name):
    goal = _iso8041_design_goal(F_THIRD_OCTAVE, *ISO_SETS[name])
    got = np.abs(weighting_response(F_THIRD_OCTAVE, "wab", name))
    np.testing.assert_allclose(got, goal, rtol=5e-4)
    ss = np.abs(_ss_response(wab_matrices(name), F_THIRD_OCTAVE))
    np.testing.assert_allclose(ss, goal, rtol=5e-4)
    assert WEIGHTINGS[name].band.Q1 == 1 / math.sqrt(2)


def test_wd_iso_meets_the_design_goal_and_en_keeps_its_constants():
    from ayd_ss.weighting.wd import wd_matrices, wd_response

    goal = _iso8041_design_goal(F_THIRD_OCTAVE, 2.0, 2.0, 0.63, math.inf, 1, math.inf, 1, 1.0)
    np.testing.assert_allclose(np.abs(wd_response(F_THIRD_OCTAVE, "iso2631")), goal, rtol=5e-4)
    np.testing.assert_allclose(np.abs(_ss_response(wd_matrices("iso2631"), F_THIRD_OCTAVE)),
                               goal, rtol=5e-4)
    # EN 12299 keeps its rounded Q1 = 0.71: 0.44 % off the ISO goal at 0.16-1 Hz and 40-250 Hz
    en = np.abs(wd_response(F_THIRD_OCTAVE)) / goal - 1
    assert 3e-3 < np.max(np.abs(en)) < 5e-3
    with pytest.raises(ValueError, match=r"^standard='bad' is not allowed"):
        wd_response(1.0, "bad")


def test_en12299_keeps_the_rounded_band_limitation():
    (na, da), (nb, db) = _en_polys()  # Q1 = 0.71
    ref = _poly_response(na, da, F_THIRD_OCTAVE) * _poly_response(nb, db, F_THIRD_OCTAVE)
    np.testing.assert_allclose(weighting_response(F_THIRD_OCTAVE), ref, rtol=1e-12)
    assert EN12299_WB.band.Q1 == 0.71
    iso_wa = np.abs(weighting_response(F_THIRD_OCTAVE, "wa", "iso8041"))
    en_wa = np.abs(weighting_response(F_THIRD_OCTAVE, "wa", "en12299"))
    band = (F_THIRD_OCTAVE > 0.15) & (F_THIRD_OCTAVE < 1.1) | (F_THIRD_OCTAVE > 38) & (
        F_THIRD_OCTAVE < 260)
    assert np.min(np.abs(en_wa / iso_wa - 1)[band]) > 1e-3
