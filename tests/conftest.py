"""Shared pytest configuration: single-thread BLAS, the hypothesis profiles, shared helpers.

BLAS threads: the matrices here are small (tens of states). A threaded BLAS on a machine
with few cores only adds contention, enough to make timings of whole suites vary by a
factor of several. The environment variables are set before numpy is first imported (for
libraries loaded later in the session), and a session fixture limits the already loaded
libraries with threadpoolctl when it is installed.

The ``ci`` profile (loaded by default) is deterministic and bounded: a fixed number of
examples per property, derandomised generation (the same examples on every run, so a CI
failure reproduces locally), no example database written to the working tree, and no
per-example deadline: the properties are numerical, and their run time measures the
machine they share, not a slow path (speed is checked by the scripts in ``benchmarks/``).
``HYPOTHESIS_PROFILE=dev`` runs a wider, randomised search for local bug hunting.

Tests marked ``slow`` (registered in ``pyproject.toml``) are left out of the fast tier,
``pytest -m "not slow"``.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import warnings  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

# On a failure, hypothesis's pytest plugin imports its patch writer, which (through libcst)
# imports mypy_extensions and triggers a DeprecationWarning; under `filterwarnings = error`
# that turns a readable falsifying example into an INTERNALERROR. Import it once, quietly.
with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    try:
        import hypothesis.extra._patching  # noqa: F401
    except ImportError:  # pragma: no cover - optional dependency chain
        pass

settings.register_profile(
    "ci",
    max_examples=25,
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    # Vehicle strategies build several floats and filter geometry; data generation is not
    # what these suites test.
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.register_profile(
    "dev",
    max_examples=300,
    deadline=None,
    derandomize=False,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture(scope="session", autouse=True)
def _single_thread_blas():
    """One BLAS/OpenMP thread for the whole session (see the module docstring)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # the environment variables above still apply
        yield
        return
    with threadpool_limits(limits=1):
        yield


def point_nmv(vehicle, speed_kmh: float = 300.0,
              points=("center", "front", "rear")) -> np.ndarray:
    """NMV_z of ``vehicle`` at ``speed_kmh`` at ``points``, by the default (exact) method."""
    from ayd_ss.comfort.model import ComfortModel

    res = ComfortModel(vehicle).nmv(speed_kmh)
    return np.array([getattr(res, p) for p in points])
