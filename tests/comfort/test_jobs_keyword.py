"""``jobs`` is the worker count of every batched entry; ``workers`` is its former name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import nmv_many, nmv_many_result
from ayd_ss.comfort.batched import batch_variances
from ayd_ss.comfort.grid import grid_variances


def _draw(n):
    rng = np.random.default_rng(21)
    # more configurations than one block of get_options().chunk: two threads share them
    return (rng.uniform(40.0, 350.0, n), 10 ** rng.uniform(6, 8, n),
            10 ** rng.uniform(4, math.log10(5e6), n), rng.uniform(0.0, 30.0, n))


V, K, C, A = _draw(2100)
SPEEDS = np.linspace(12.0, 95.0, 5)


def _values(x):
    if hasattr(x, "weighted"):  # GridVariances
        return np.concatenate([x.weighted.ravel(), x.unweighted.ravel()])
    if hasattr(x, "values"):  # BatchResult
        return np.concatenate([x.values.ravel(), x.rms.ravel()])
    return np.concatenate([np.ravel(p) for p in x]) if isinstance(x, tuple) else x


CALLS = {
    "nmv_many": lambda **kw: nmv_many(V, K, C, A, **kw),
    "nmv_many_result": lambda **kw: nmv_many_result(V, K, C, A, **kw),
    "batch_variances": lambda **kw: batch_variances(V / 3.6, K, C, np.radians(A), **kw),
    "grid_variances": lambda **kw: grid_variances(None, SPEEDS, K[:300], C[:300],
                                                  np.radians(A[:300]), **kw),
}


@pytest.mark.parametrize("name", list(CALLS))
def test_workers_warns_and_gives_the_result_of_jobs(name):
    call = CALLS[name]
    new = _values(call(jobs=2))
    with pytest.warns(DeprecationWarning, match=rf"^{name}\(workers=\.\.\.\) is deprecated "
                                                rf"and will be removed: use {name}\(jobs=") as w:
        old = _values(call(workers=2))
    assert w[0].filename == __file__
    assert np.array_equal(old, new)
    # threads split the blocks, not the arithmetic: the same numbers on one thread
    assert np.array_equal(_values(call(jobs=1)), new)


@pytest.mark.parametrize("name", ["nmv_many", "nmv_many_result", "grid_variances"])
def test_bad_jobs_names_jobs(name):  # (batch_variances is the unchecked kernel)
    with pytest.raises(ValueError, match=r"^jobs=0 is not allowed"):
        CALLS[name](jobs=0)


def test_nmv_many_full_warns_at_the_callers_line():
    with pytest.warns(DeprecationWarning, match="nmv_many_result") as w:
        res = nmv_many(200.0, k=[1e7, 2e7], full=True)
    assert w[0].filename == __file__
    assert np.array_equal(res.values, nmv_many(200.0, k=[1e7, 2e7]))
