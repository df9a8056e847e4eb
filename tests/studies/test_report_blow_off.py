"""The report's model drawing and its blow-off section (nonlinear anti-yaw dampers): present,
equal to a direct computation, in the manifest."""

import csv
import html
import json
import math

import matplotlib.image as mpimg
import numpy as np
import pytest

from ayd_ss import Vehicle
from ayd_ss.studies.blow_off_study import blow_off_study
from ayd_ss.studies.report import (
    BLOW_OFF_FIGURE,
    LAYOUT_FIGURE,
    MANIFEST,
    ReportSettings,
    build_report,
)
from tests.studies.conftest import DRAWN

V0 = DRAWN.blow_off_v0  # one on each side of the knee: hunting below / above 400 km/h
LAYOUT = next(iter(LAYOUT_FIGURE))


@pytest.fixture(scope="module")
def drawn(drawn_report):
    return drawn_report


@pytest.fixture(scope="module")
def direct():
    # the report's documented defaults, written out here rather than read from the settings
    return blow_off_study(list(V0), k_s=1e7, c1=5e5, c2=5e4, speed_kmh=250.0, track="low",
                          alpha_deg=10.0, nmv_limit=1.6, min_hunting_speed_kmh=400.0,
                          perturbation_mm=3.0, max_blow_off_force_N=15000.0)


def _real_png(path):
    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[0] > 150 and img.shape[1] > 300, path
    assert (img[..., :3].mean(axis=2) < 0.9).mean() > 0.005, path  # not blank
    return img


def test_blow_off_numbers_equal_a_direct_call(drawn, direct):
    out, res = drawn
    with open(out / "blow_off.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["v0_m_per_s"]) for r in rows] == list(V0)
    for i, r in enumerate(rows):
        for p in ("C", "B1", "B2"):
            assert float(r[f"nmv_{p}"]) == direct.nmv[p][i]
        assert float(r["estimated_error"]) == direct.estimated_error[i]
        h = float(r["hunting_speed_kmh"])
        assert h == direct.hunting_speed_kmh[i] or (math.isnan(h) and
                                                    math.isnan(direct.hunting_speed_kmh[i]))
        assert float(r["blow_off_force_N"]) == pytest.approx(5e5 * V0[i], rel=1e-15)
        assert (r["feasible"] == "True") == bool(direct.feasible[i])
    saved = json.loads((out / "data" / "blow_off_study.json").read_text())
    assert saved == json.loads(json.dumps(direct.to_dict()))
    assert res.blow_off.design_range == direct.design_range


def test_blow_off_section_is_in_both_pages_with_readable_headers(drawn, direct):
    out, _ = drawn
    page = (out / "report.html").read_text()
    md = (out / "report.md").read_text()
    for text in (html.unescape(page), md):
        for head in ("Blow-off velocity v0 (m/s)", "NMV_z at B2 (-)",
                     "Hunting speed, 3 mm perturbation (km/h)", "Blow-off force c1 v0 (kN)"):
            assert head in text, head
        assert f"{direct.nmv['B2'][0]:.3f}" in text
        assert "Design range (NMV_z <= 1.6" in text
        rng = direct.design_range
        assert (f"v0 from {rng[0]:.4g} to {rng[1]:.4g} m/s" if rng else "none on this grid") \
            in text
    assert "id=\"blow-off-velocity\"" in page and "## Blow-off velocity" in md
    for name in BLOW_OFF_FIGURE:
        _real_png(out / name)
        assert f"src='{name}'" in page and f"]({name})" in md
    # its section holds its figures: after the table, before the paper's figures
    assert page.index("Blow-off velocity v0 (m/s)") < page.index("fig19_blow_off.png") \
        < page.index('id="figures"')


def test_blow_off_files_are_in_the_manifest(drawn):
    out, _ = drawn
    owned = set(json.loads((out / MANIFEST).read_text())["files"])
    assert {"blow_off.csv", "blow_off.md", "data/blow_off_study.json", *BLOW_OFF_FIGURE,
            LAYOUT} <= owned


def test_layout_figure_is_near_the_top_with_a_caption(drawn):
    out, res = drawn
    _real_png(out / LAYOUT)
    page = (out / "report.html").read_text()
    assert page.index(f"src='{LAYOUT}'") < page.index('id="eigenfrequencies"')
    assert "alpha = 10 deg" in res.captions[LAYOUT]


def test_layout_is_of_the_reports_own_vehicle(tmp_path):
    import matplotlib.pyplot as plt

    veh = Vehicle(alpha_deg=30.0)
    st = ReportSettings(speed_step_kmh=100.0, f_step_hz=1.0, n_c=3, dpi=50, data=False)
    res = build_report(tmp_path, settings=st, jobs=1, progress=False, vehicle=veh)
    assert "alpha = 30 deg" in res.captions[LAYOUT]
    # the same pixels as the vehicle's own drawing saved at the report's resolution
    ax = veh.plot_layout()
    ax.figure.savefig(tmp_path / "direct.png", dpi=st.dpi)
    plt.close(ax.figure)
    got = _real_png(tmp_path / LAYOUT)
    np.testing.assert_array_equal(got, mpimg.imread(tmp_path / "direct.png"))
    ref = ax = Vehicle().plot_layout()
    ref.figure.savefig(tmp_path / "ref.png", dpi=st.dpi)
    plt.close(ref.figure)
    assert not np.array_equal(got, mpimg.imread(tmp_path / "ref.png"))  # alpha is drawn
    # the blow-off study models the paper's coach only: said, not computed for another
    assert res.blow_off is None and not (tmp_path / "blow_off.csv").exists()
    assert "Not computed: the blow-off study models the paper's coach" in \
        (tmp_path / "report.md").read_text()


def test_quick_blow_off_is_cheap_and_full_is_the_studys_default_grid():
    q, full = ReportSettings.quick(), ReportSettings()
    assert len(q.blow_off_v0) == 2
    assert np.allclose(full.blow_off_v0, np.geomspace(0.002, 0.1, 9), rtol=1e-15)
