"""EN 12299 time-domain pieces: hold discretisation, standard-method NMV, Cc(t), weighting."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from ayd_ss.weighting import en12299
from ayd_ss.weighting.en12299 import (
    comfort_from_acceleration,
    comfort_from_weighted,
    continuous_comfort,
    discretise,
    standard_nmv,
    weight_acceleration,
)

Z95 = 1.6448536269514722


def wab_closed_form(f, f1=0.4, f2=100.0, Q1=0.71, f3=16.0, f4=16.0, Q4=0.63, f5=2.5, Q5=0.8,
                    f6=4.0, Q6=0.8, K=0.4):
    """model-spec §7 written out (EN 12299 set), independent of ayd_ss.weighting.filters."""
    s = 2j * math.pi * np.asarray(f, dtype=float)
    w1, w2, w3, w4, w5, w6 = (2 * math.pi * x for x in (f1, f2, f3, f4, f5, f6))
    Ha = s**2 * w2**2 / ((s**2 + w1 / Q1 * s + w1**2) * (s**2 + w2 / Q1 * s + w2**2))
    Hb = ((s + w3) * (s**2 + w5 / Q5 * s + w5**2)
          / ((s**2 + w4 / Q4 * s + w4**2) * (s**2 + w6 / Q6 * s + w6**2))
          * 2 * math.pi * K * f4**2 * f6**2 / (f3 * f5**2))
    return Ha * Hb


def _random_stable(rng, n=5, m=1, p=2):
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    A = Q @ np.diag(-rng.uniform(0.5, 20.0, n)) @ Q.T + 0.3 * rng.standard_normal((n, n))
    assert np.all(np.linalg.eigvals(A).real < 0)
    return A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m))


@pytest.mark.parametrize("method, interp", [("foh", True), ("zoh", False)])
def test_discretisation_matches_scipy_lsim(method, interp):
    rng = np.random.default_rng(0)
    A, B, C, D = _random_stable(rng)
    t = np.arange(400) * 0.01
    u = np.sin(3.0 * t) + 0.3 * rng.standard_normal(t.size)
    _, y_ref, _ = signal.lsim((A, B, C, D), u, t, interp=interp)
    y = en12299._run_discrete(*discretise(A, B, C, D, 0.01, method), u)
    np.testing.assert_allclose(y.T, y_ref, rtol=0, atol=1e-10 * np.max(np.abs(y_ref)))


def test_modal_recursion_equals_plain_loop():
    rng = np.random.default_rng(1)
    A, B, C, D = _random_stable(rng)
    Ad, B0, B1, C, D = discretise(A, B, C, D, 0.005)
    u = rng.standard_normal(300)
    y = en12299._run_discrete(Ad, B0, B1, C, D, u)
    x = np.zeros(A.shape[0])
    ref = np.zeros_like(y)
    for i in range(u.size - 1):
        x = Ad @ x + B0[:, 0] * u[i] + B1[:, 0] * u[i + 1]
        ref[:, i + 1] = C @ x
    ref += np.outer(D[:, 0], u)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))


def _blocky(values, fs=100.0):
    # block i holds +-r_i alternating: its RMS is exactly r_i
    n = int(5 * fs)
    sign = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    return np.concatenate([r * sign for r in values])


def test_standard_nmv_is_six_times_95th_percentile_of_block_rms():
    r = 0.01 * np.arange(1, 61)
    np.random.default_rng(2).shuffle(r)
    w = _blocky(r)
    # sorted r_(i) = 0.01 (i+1); rank 0.95 * 59 = 56.05 -> 0.01 * (57 + 0.05)
    assert standard_nmv(w, 100.0) == pytest.approx(6 * 0.5705, rel=1e-12)
    res = comfort_from_weighted(np.concatenate([w, 2 * w]), 100.0)
    # headline: the worst 5-minute zone (the second, twice the first)
    assert res.nmv == pytest.approx(12 * 0.5705, rel=1e-12)
    assert res.headline_zone == 1
    assert res.nmv_zones == pytest.approx((6 * 0.5705, 12 * 0.5705), rel=1e-12)
    np.testing.assert_allclose(np.sort(res.block_rms), 0.02 * np.arange(1, 61), rtol=1e-12)
    # RMS over both zones: mean square (1 + 4)/2 times that of the first
    assert res.rms == pytest.approx(math.sqrt(2.5 * np.mean(r**2)), rel=1e-12)
    assert res.nmv_gaussian == pytest.approx(6 * Z95 * res.rms, rel=1e-12)
    z0, z1 = res.zones
    assert z0.rms == pytest.approx(math.sqrt(np.mean(r**2)), rel=1e-12)
    assert z1.rms == pytest.approx(2 * z0.rms, rel=1e-12)


def test_gaussian_white_noise_percentile_exceeds_rms_by_block_scatter_only():
    # Independent N(0, s^2) samples: a 5-s mean square of N samples has variance 2 s^4/N,
    # so the block RMS has coefficient of variation cv = 1/sqrt(2N) and is close to normal;
    # its 95th percentile is ~ s (1 + Z95 cv).
    fs, s = 100.0, 0.2
    rng = np.random.default_rng(3)
    w = s * rng.standard_normal(int(300 * fs))
    N = 5 * fs
    cv = 1 / math.sqrt(2 * N)
    expected = 6 * s * (1 + Z95 * cv)
    # sd of a sample 95th percentile of 60 values: cv s sqrt(p(1-p)/n) / phi(Z95)
    sd = 6 * s * cv * math.sqrt(0.95 * 0.05 / 60) / (math.exp(-Z95**2 / 2) / math.sqrt(2 * math.pi))
    got = standard_nmv(w, fs)
    assert abs(got - expected) < 4 * sd
    assert got < 0.7 * 6 * Z95 * s  # far below the Gaussian shortcut


def test_continuous_comfort_closed_form_for_amplitude_step():
    fs = 100.0
    a = np.concatenate([np.full(1000, 0.1), np.full(1000, -0.3)])  # 10 s then 10 s
    cc = continuous_comfort(a, fs, step_s=0.5)
    t = cc.t
    # window (t-5, t]: the part after 10 s has amplitude 0.3
    late = np.clip(t - 10.0, 0.0, 5.0)
    expected = np.sqrt((0.01 * (5.0 - late) + 0.09 * late) / 5.0)
    np.testing.assert_allclose(cc.cc, expected, rtol=1e-10)
    assert t[0] == 5.0 and t[-1] == 20.0
    summ = cc.summary()
    assert summ["max"] == pytest.approx(0.3) and summ["unit"] == "m/s^2"


@pytest.mark.parametrize("f", [0.8, 2.0, 6.3, 12.0])
def test_weighted_sinusoid_rms_follows_wab_magnitude(f):
    fs, amp = 500.0, 0.7
    t = np.arange(int(40 * fs)) / fs
    aw = weight_acceleration(amp * np.sin(2 * math.pi * f * t) + 9.81, fs)  # with gravity
    settle = int(20 * fs)  # 0.4 Hz high-pass start-up is long gone after 20 s
    ncyc = int((t.size - settle) / fs * f)
    seg = aw[settle:settle + int(round(ncyc * fs / f))]
    expected = amp / math.sqrt(2) * abs(wab_closed_form(f))
    # FOH gain error (pi f / fs)^2 / 3 plus sub-sample truncation of whole cycles
    tol = (math.pi * f / fs) ** 2 / 3 + 2 / seg.size
    assert np.sqrt(np.mean(seg**2)) == pytest.approx(expected, rel=tol)


def _steady_gain(fs, f, weighting="en12299", seconds=40.0):
    """|a_w| / |a| of a sinusoid at f through weight_acceleration, by least squares."""
    t = np.arange(int(seconds * fs)) / fs
    aw = weight_acceleration(np.sin(2 * math.pi * f * t), fs, weighting=weighting)
    keep = t > 15.0  # 0.4 Hz high-pass start-up long gone
    M = np.c_[np.sin(2 * math.pi * f * t[keep]), np.cos(2 * math.pi * f * t[keep])]
    coef = np.linalg.lstsq(M, aw[keep], rcond=None)[0]
    return complex(coef[0], coef[1])


@pytest.mark.parametrize("fs", [100.0, 117.3, 250.0, 1000.0])
@pytest.mark.parametrize("frac", [0.1, 0.17, 0.25])
def test_sinusoid_gain_within_half_percent_up_to_quarter_fs(fs, frac):
    # issue 13.2: the plain first-order hold read 3.3 % low at fs/10 and ~20 % at fs/4
    f = frac * fs
    H = _steady_gain(fs, f)
    W = wab_closed_form(f)
    assert abs(abs(H) / abs(W) - 1) < 5e-3
    # phase too: sin(wt) -> Im(W e^{jwt}) = Re(W) sin + Im(W) cos, so H = W
    assert abs(H - W) < 5e-3 * abs(W)


@pytest.mark.parametrize("fs", [100.0, 133.0, 200.0, 512.0, 2000.0])
@pytest.mark.parametrize("weighting", ["en12299", "iso8041"])
def test_digital_response_matches_analog_wab_on_dense_grid(fs, weighting):
    from ayd_ss.weighting.filters import wab

    f = np.linspace(0.002, 0.25, 2000) * fs
    H = en12299.digital_wab_response(f, fs, weighting=weighting)
    W = wab(weighting)(2j * math.pi * f)
    assert np.max(np.abs(H / W - 1)) < en12299.WAB_TOLERANCE
    if weighting == "en12299":  # independent closed form too
        assert np.max(np.abs(H / wab_closed_form(f) - 1)) < en12299.WAB_TOLERANCE


def test_comfort_from_acceleration_sinusoid_known_nmv():
    fs, f, amp = 200.0, 4.0, 0.5
    t = np.arange(int(310 * fs)) / fs
    res = comfort_from_acceleration(amp * np.sin(2 * math.pi * f * t), fs)
    a_w = amp / math.sqrt(2) * abs(wab_closed_form(f))
    # steady sinusoid: every 5-s block (20 whole cycles) has RMS a_w, except the first,
    # which holds the start-up; the 95th percentile is therefore a_w
    assert res.nmv == pytest.approx(6 * a_w, rel=2e-3)
    assert res.cc.summary()["p50"] == pytest.approx(a_w, rel=2e-3)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: standard_nmv(np.zeros(299 * 100), 100.0), r"^len\(weighted\)=29900"),
        (lambda: standard_nmv(np.r_[np.zeros(10), np.nan, np.zeros(30000)], 100.0),
         r"^weighted\[10\]=nan"),
        (lambda: weight_acceleration(np.zeros(1000), 50.0), r"^fs=50 Hz"),
        (lambda: weight_acceleration(np.zeros(1000), 200.0, method="tustin"), r"^method="),
        (lambda: comfort_from_acceleration(np.zeros(1000), 200.0), r"^len\(accel\)=1000"),
        (lambda: weight_acceleration(np.zeros(1000), 200.0, weighting="din"), r"^weighting="),
        (lambda: comfort_from_acceleration(np.zeros(60000), 200.0, weighting="x"),
         r"^weighting="),
        (lambda: continuous_comfort(np.zeros(10), 100.0), r"^len\(weighted\)=10"),
        (lambda: standard_nmv(np.zeros(30000), 100.0, percentile=100), r"^percentile="),
    ],
)
def test_bad_input_one_line_errors(call, match):
    with pytest.raises(ValueError, match=match) as info:
        call()
    assert "\n" not in str(info.value)


# -- issue 14: the digital realisation of the other indices' weightings ----------------------
@pytest.mark.parametrize("fs", [100.0, 500.0])
def test_digital_sperling_and_wk_follow_their_published_magnitudes(fs):
    from ayd_ss.weighting.en12299 import digital_wab_response
    from ayd_ss.weighting.iso2631 import wk_response
    from ayd_ss.weighting.sperling import sperling_response

    f = np.linspace(0.5, fs / 4, 200)
    Hs = digital_wab_response(f, fs, weighting="sperling")
    # the published |B_s|^2 formula, independent of the poles (its rounding is 1.6e-5)
    assert np.max(np.abs(np.abs(Hs) / sperling_response(f) - 1)) < 5e-3
    Hk = digital_wab_response(f, fs, weighting="iso2631")
    assert np.max(np.abs(np.abs(Hk) / np.abs(wk_response(f)) - 1)) < 5e-3


def test_index_from_acceleration_bad_index_is_one_line():
    from ayd_ss.weighting.en12299 import index_from_acceleration

    with pytest.raises(ValueError, match="index='comfort' is not allowed") as info:
        index_from_acceleration(np.zeros(1000), 200.0, index="comfort")
    assert "\n" not in str(info.value)


def test_standard_method_lives_in_comfort_and_old_paths_still_work():
    # the digital realisation stays in weighting/, the standard method is in comfort/
    from ayd_ss.comfort import standard_method as sm

    for name in ("standard_nmv", "continuous_comfort", "comfort_from_acceleration",
                 "comfort_from_weighted", "index_from_acceleration", "RecordIndex",
                 "StandardComfort", "ZoneComfort", "ContinuousComfort", "BLOCK_S",
                 "N_BLOCKS", "check_record_length"):
        assert getattr(en12299, name) is getattr(sm, name), name
        assert name in dir(en12299)
    assert weight_acceleration.__module__ == "ayd_ss.weighting.en12299"
    with pytest.raises(AttributeError, match="no_such_name"):
        en12299.no_such_name  # noqa: B018


@pytest.mark.parametrize(("nmv", "label"), [
    (0.0, "very comfortable"), (0.999, "very comfortable"), (1.0, "comfortable"),
    (1.999, "comfortable"), (2.0, "medium"), (3.999, "medium"), (4.0, "uncomfortable"),
    (4.999, "uncomfortable"), (5.0, "very uncomfortable"), (1e6, "very uncomfortable"),
])
def test_one_comfort_scale(nmv, label):
    # EN 12299 / UIC 513 bands: < 1, [1, 2), [2, 4), [4, 5), >= 5
    from ayd_ss.comfort.model import comfort_class as model_class
    from ayd_ss.weighting.scales import NMV_SCALE, comfort_class

    assert comfort_class(nmv) == label
    assert NMV_SCALE.classify(nmv) == label
    assert model_class(nmv) == label
    # a zone of the standard method is classed on the same scale
    zone = comfort_from_weighted(np.full(30000, nmv / 6.0), 100.0).zones[0]
    assert zone.comfort == comfort_class(zone.nmv)


@pytest.mark.parametrize("bad", [-0.1, math.nan, math.inf])
def test_comfort_class_refuses_non_values(bad):
    from ayd_ss.weighting.scales import comfort_class

    with pytest.raises(ValueError, match=r"^nmv=.* is not allowed: expected a finite value >= 0"):
        comfort_class(bad)
