"""Shared pytest configuration: the hypothesis profiles used by the property and fuzz suites.

The ``ci`` profile (loaded by default) is deterministic and bounded: a fixed number of
examples per property, derandomised generation (the same examples on every run, so a CI
failure reproduces locally), no example database written to the working tree, and a
per-example deadline that catches a pathological slow path. ``HYPOTHESIS_PROFILE=dev``
runs a wider, randomised search for local bug hunting.
"""

from __future__ import annotations

import os
import warnings
from datetime import timedelta

from hypothesis import HealthCheck, settings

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
    deadline=timedelta(seconds=5),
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
