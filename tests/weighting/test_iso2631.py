"""ISO 2631-1 Wk against the standard's table; the comfort-reaction scale."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss.weighting.filters import ISO2631_WK, WEIGHTINGS, wab_matrices
from ayd_ss.weighting.iso2631 import ISO2631_COMFORT_SCALE, awz_from_rms, wk_response
from ayd_ss.weighting.scales import NMV_SCALE, ComfortScale

# ISO 2631-1:1997 Table 3, Wk x 1000 at the nominal one-third-octave frequencies. The standard
# itself is not public; these 30 values (0.1-80 Hz) agree entry for entry with two independent
# public transcriptions of Table 3 found by code search (an ISO2631Analyzer class, "Exact
# frequency weightings from ISO 2631-1 Tables 3 and 4", and an overall_aw_value() helper that
# lists Wk 0.1-400 Hz). The filter parameters the values are checked against (f1 = 0.4,
# f2 = 100, f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91,
# K = 1) are those of ISO 8041 Table 3.1 as reproduced in the Larson Davis HVM200 Reference
# Manual, p. 3-14 (https://www.easymanua.ls/larson-davis/hvm200/manual/686640?p=30), and in
# the Wk listing of GOST R 59701.1-2022, Fig. C.1 (https://ajdocs.ru/gsp/43353/72).
ISO_TABLE_WK = {
    0.1: 31.2, 0.125: 48.6, 0.16: 79.0, 0.2: 121, 0.25: 182, 0.315: 263, 0.4: 352, 0.5: 418,
    0.63: 459, 0.8: 477, 1.0: 482, 1.25: 484, 1.6: 494, 2.0: 531, 2.5: 631, 3.15: 804,
    4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988, 12.5: 902, 16.0: 768, 20.0: 636,
    25.0: 513, 31.5: 405, 40.0: 314, 50.0: 246, 63.0: 186, 80.0: 132,
}


def test_wk_matches_iso_2631_1_table_3():
    f = np.array(list(ISO_TABLE_WK))
    table = np.array(list(ISO_TABLE_WK.values())) / 1000
    got = np.abs(wk_response(f))
    # with ISO's exact Q1 = 1/sqrt(2) at the nominal frequencies, 28 of the 30 three-digit
    # entries round to the table value and none is a full unit of the last digit away (with
    # EN 12299's rounded Q1 = 0.71 only 16 do, 1.8 units off at 0.4-0.5 Hz and 80 Hz)
    unit = 10 ** (np.floor(np.log10(table)) - 2)
    assert np.all(np.abs(got - table) < unit)
    assert abs(complex(wk_response(1.0))) == pytest.approx(0.482, abs=5e-4)


def test_wd_at_the_iso_8041_reference_frequency():
    # ISO 8041 gives each weighting's value at its reference frequency, 100 rad/s for Wd:
    # 0.1261 (as listed by ZETLAB, https://zetlab.com/en/shop/virtual-devices/
    # frequency-weighting-functions); 4 digits
    from ayd_ss.weighting.wd import wd_response

    assert abs(complex(wd_response(100 / (2 * math.pi)))) == pytest.approx(0.1261, abs=5e-5)


def test_wk_state_space_and_constants():
    assert WEIGHTINGS["iso2631"] is ISO2631_WK
    k = ISO2631_WK
    assert (k.f3, k.f4, k.Q4, k.f5, k.Q5, k.f6, k.Q6) == (12.5, 12.5, 0.63, 2.37, 0.91, 3.35,
                                                         0.91)
    A, B, C, D = wab_matrices("iso2631")
    f = np.array([0.5, 1.0, 6.3, 40.0])
    H = [(C @ np.linalg.solve(2j * math.pi * x * np.eye(8) - A, B))[0, 0] for x in f]
    np.testing.assert_allclose(H, wk_response(f), rtol=1e-12)
    # upward step normalised at high frequency: Wb(0) = (f5/f6)^2
    assert k.dc_gain == pytest.approx((2.37 / 3.35) ** 2, rel=1e-15)


def test_comfort_reactions_annex_c():
    s = ISO2631_COMFORT_SCALE
    assert s.classify(0.2) == "not uncomfortable"
    assert s.classify(0.4) == "a little uncomfortable"
    assert s.classify(0.55) == "a little uncomfortable / fairly uncomfortable"
    assert s.classify(0.9) == "fairly uncomfortable / uncomfortable"
    assert s.classify(2.2) == "very uncomfortable / extremely uncomfortable"
    assert s.classify(5.0) == "extremely uncomfortable"
    assert awz_from_rms(0.3) == 0.3
    with pytest.raises(ValueError, match=r"^a_rms="):
        awz_from_rms(-1)


def test_nmv_scale_agrees_with_the_model_scale():
    from ayd_ss.comfort.model import comfort_class

    for v in (0.0, 0.5, 1.0, 1.99, 2.0, 3.9, 4.0, 4.99, 5.0, 7.0):
        assert NMV_SCALE.classify(v) == comfort_class(v)


def test_scale_validation():
    with pytest.raises(ValueError, match=r"^bands=\(\) is not allowed"):
        ComfortScale(())
    with pytest.raises(ValueError, match=r"is not allowed"):
        ComfortScale(((1.0, 0.5, "x"),))
    gap = ComfortScale(((0.0, 1.0, "a"), (2.0, math.inf, "b")), name="gap")
    with pytest.raises(ValueError, match=r"^value=1.5 is not allowed: outside every band"):
        gap.classify(1.5)
