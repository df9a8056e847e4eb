"""Fixtures shared by the study tests."""

from __future__ import annotations

import pytest

from ayd_ss.studies.report import ReportSettings, build_report

# coarse grids with every figure and data file (what --quick leaves out)
DRAWN = ReportSettings(speed_step_kmh=30.0, f_step_hz=0.2, n_c=7, dpi=50,
                       blow_off_v0=(0.005, 0.02))


@pytest.fixture(scope="session")
def drawn_report(tmp_path_factory):
    """``(directory, result)`` of one report built with :data:`DRAWN`, read by several files
    (a report takes tens of seconds; the tests only read its files)."""
    out = tmp_path_factory.mktemp("drawn")
    return out, build_report(out, settings=DRAWN, jobs=1, progress=False)
