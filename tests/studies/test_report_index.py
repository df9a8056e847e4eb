"""build_report(index=...) / ayd-ss report --index: the comfort-versus-speed figures in the
chosen ride index, labelled with its symbol and unit, named in the provenance (issue 14)."""

from __future__ import annotations

import html

import numpy as np
import pytest

from ayd_ss.cli import main
from ayd_ss.comfort.indices import ride_index
from ayd_ss.studies.report import ReportSettings, build_report
from ayd_ss.studies.report import files as report_files
from ayd_ss.studies.report import settings as report_settings
from ayd_ss.studies.sweep import load_sweep

COARSE = ReportSettings(speed_step_kmh=55.0, f_step_hz=0.5, n_c=5, dpi=30)


@pytest.fixture(scope="module")
def wz_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("wz")
    seen = {}
    orig = report_files._save

    def spy(fig, path, dpi):
        seen[path.name] = (fig._suptitle.get_text() if fig._suptitle else "",
                           [ax.get_ylabel() for ax in fig.axes])
        orig(fig, path, dpi)

    mp = pytest.MonkeyPatch()
    mp.setattr(report_files, "_save", spy)
    try:
        res = build_report(out, settings=COARSE, jobs=1, progress=False, index="wz")
    finally:
        mp.undo()
    return out, res, seen


def test_speed_figures_use_the_index_label(wz_report):
    _, res, seen = wz_report
    for name in ("fig10_nmv_speed_C.png", "fig11_nmv_speed_B1.png", "fig13_nmv_reduction.png",
                 "fig15_alpha_effect.png"):
        title, ylabels = seen[name]
        assert "W$_{z}$" in title and "NMV" not in title, (name, title)
        assert all("W$_{z}$" in y for y in ylabels if y), (name, ylabels)
        assert "W_z" in res.captions[name] and "NMV" not in res.captions[name]
    # Fig. 14 stays the paper's NMV_z optimum
    assert "NMV" in seen["fig14_nmv_vs_c.png"][0]


def test_speed_data_hold_the_index_from_its_own_weighting(wz_report):
    out, _, _ = wz_report
    ds = load_sweep(out / "data" / "nmv_speed_k_c_alpha.nc")
    assert "wz" in ds and "nmv" not in ds
    v = float(ds.speed_kmh[-1])
    got = ds.wz.sel(k=1e7, c=5e5, alpha_deg=10.0, speed_kmh=v).values
    ref = ride_index(v, index="wz", k=1e7, c=5e5)
    np.testing.assert_allclose(got, [ref.values[p] for p in ("center", "front", "rear")],
                               rtol=1e-8)


def test_provenance_states_the_index(wz_report):
    out, _, _ = wz_report
    for name in ("report.md", "report.html"):
        text = html.unescape((out / name).read_text())
        assert "ride index" in text and "W_z (wz, weighting sperling)" in text, name
        assert "index='wz'" in text


def test_cli_report_index_in_provenance(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["report", "--out", str(out), "--quick", "--jobs", "1", "--no-progress",
                 "--index", "iso2631"]) == 0
    md = (out / "report.md").read_text()
    assert "--index iso2631" in md and "a_wz (iso2631, weighting iso2631)" in md


def test_default_index_is_nmv_and_bad_index_is_one_line(tmp_path):
    assert report_settings.index_labels("nmv")["text"] == "NMV_z"
    with pytest.raises(ValueError, match="index='comfort' is not allowed") as info:
        build_report(tmp_path / "x", quick=True, index="comfort")
    assert "\n" not in str(info.value) and not (tmp_path / "x").exists()
