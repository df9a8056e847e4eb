"""Renamed keywords: the former name keeps working with a warning that names the new one."""

from __future__ import annotations

import inspect
import warnings

import pytest

from ayd_ss._deprecation import renamed_keywords


@renamed_keywords(workers="jobs")
def _count(n, *, jobs=1):
    return (n, jobs)


def test_old_keyword_warns_at_the_caller_and_is_passed_on():
    with pytest.warns(DeprecationWarning,
                      match=r"^_count\(workers=\.\.\.\) is deprecated and will be removed: "
                            r"use _count\(jobs=\.\.\.\)$") as rec:
        assert _count(3, workers=2) == (3, 2)
    assert rec[0].filename == __file__  # the user's line, not the decorator's


def test_new_keyword_and_default_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _count(3, jobs=2) == (3, 2)
        assert _count(3) == (3, 1)


def test_both_names_are_refused():
    with pytest.raises(ValueError, match=r"^workers=2 is not allowed together with jobs=1: "
                                         r"expected jobs only"):
        _count(3, workers=2, jobs=1)


def test_the_signature_shows_the_new_name_only():
    params = inspect.signature(_count).parameters
    assert "jobs" in params and "workers" not in params
