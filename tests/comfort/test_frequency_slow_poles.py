"""Frequency integration resolves the slow pole of a soft Maxwell law (k/c down to 2e-6
1/s) and agrees with the exact closed form, an independent route."""

import pytest

import ayd_ss


@pytest.mark.parametrize("kw", [dict(k=1e3), dict(c=1e9), dict(k=1e4, c=1e7)])
def test_frequency_method_converges_where_the_exact_method_answers(kw):
    freq = ayd_ss.nmv(200.0, method="frequency", **kw)
    exact = ayd_ss.nmv(200.0, **kw)
    for name, p in exact.points.items():
        assert freq.points[name].rms == pytest.approx(p.rms, rel=1e-8)
        assert freq.points[name].rms_unweighted == pytest.approx(p.rms_unweighted, rel=1e-8)
