"""The slow list of tests/conftest.py names tests that exist: a renamed test would
otherwise drop silently from the slow tier into the fast one."""

from __future__ import annotations

import pathlib

from .conftest import COLLECTED, SLOW_FILES, SLOW_TESTS

ROOT = pathlib.Path(__file__).parents[1]


def test_every_file_on_the_slow_list_exists():
    assert not sorted(p for p in set(SLOW_TESTS) | set(SLOW_FILES) if not (ROOT / p).is_file())


def test_every_name_on_the_slow_list_is_a_collected_test():
    """Checked in every file this session collected (all of them in a whole run)."""
    missing = sorted(f"{path}::{name}" for path, names in SLOW_TESTS.items()
                     if path in COLLECTED for name in names if name not in COLLECTED[path])
    assert not missing, missing
