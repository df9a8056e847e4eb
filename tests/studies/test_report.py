"""``ayd-ss report``: every promised file exists and is real; results are deterministic;
the index says where it came from; ``--quick`` is cheap."""

import csv
import dataclasses
import datetime
import importlib.metadata
import re
import sys
import time
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
import xarray as xr

import ayd_ss
from ayd_ss import Vehicle
from ayd_ss._version import __version__
from ayd_ss.cli import main
from ayd_ss.model.modal import modal_analysis
from ayd_ss.model.parameters import VehicleParameters
from ayd_ss.studies.optimum import table3
from ayd_ss.studies.report import (
    BLOW_OFF_FIGURE,
    FIGURES,
    LATERAL_FIGURES,
    LAYOUT_FIGURE,
    ReportSettings,
    build_report,
)
from ayd_ss.studies.sweep import load_sweep, sweep
from tests.studies.conftest import DRAWN


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    t0 = time.perf_counter()
    code = main(["report", "--out", str(out), "--quick", "--jobs", "1", "--no-progress"])
    return out, code, time.perf_counter() - t0


@pytest.fixture(scope="module")
def drawn(drawn_report):
    """Coarse grids with every figure and data file (what --quick leaves out)."""
    return drawn_report[0]


def test_quick_report_runs_in_time(report, capsys):
    out, code, seconds = report
    assert code == 0
    assert seconds < 20.0


def test_quick_is_cheap_it_draws_and_stores_nothing_but_the_tables(report):
    out, _, _ = report
    assert not any(out.glob("*.png")) and not (out / "data").exists()
    for name in ("table3.csv", "table3.md", "eigenfrequencies.csv", "blow_off.csv",
                 "blow_off.md", "report.md", "report.html"):
        assert (out / name).is_file(), name
    assert "Not drawn" in (out / "report.md").read_text()


def test_every_figure_is_a_real_png(drawn):
    out = drawn
    assert len(FIGURES) == 13
    for name in FIGURES:
        img = mpimg.imread(out / name)  # decodes, or raises
        assert img.ndim == 3 and img.shape[0] > 150 and img.shape[1] > 400, name
        gray = img[..., :3].mean(axis=2)
        # not blank: many distinct colours and a fair share of non-white pixels (curves, text)
        rgb = np.round(img[..., :3] * 255).astype(np.uint32)
        codes = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
        assert len(np.unique(codes)) > 50, name
        assert (gray < 0.9).mean() > 0.01, name


def test_tables(report):
    out, _, _ = report
    with open(out / "table3.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 9
    assert {(float(r["k_N_per_m"]), r["point"]) for r in rows} == {
        (k, p) for k in (5e6, 1e7, 5e7) for p in ("C", "B1", "B2")}
    assert {r["point_label"] for r in rows} == {"center", "front", "rear"}
    md = (out / "table3.md").read_text()
    assert sum(line.startswith("| ") and "e+0" in line for line in md.splitlines()) == 9
    with open(out / "eigenfrequencies.csv") as fh:
        eig = {r["mode"]: float(r["damped_frequency_hz"]) for r in csv.DictReader(fh)}
    # the published eigenfrequencies without anti-yaw dampers
    assert eig["bounce"] == pytest.approx(1.17, abs=0.01)
    assert eig["pitch"] == pytest.approx(1.46, abs=0.015)
    assert eig["bending"] == pytest.approx(8.0, abs=0.05)
    assert (out / "eigenfrequencies.md").read_text().count("\n| ") >= 4


class _Imgs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.src, self.captions = [], 0

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.src.append(dict(attrs)["src"])
        if tag == "figcaption":
            self.captions += 1


def test_index_shows_everything_with_captions(drawn):
    out = drawn
    md = (out / "report.md").read_text()
    for name, label in FIGURES.items():
        assert f"]({name})" in md
        cap = next(line for line in md.splitlines() if line.startswith(f"*{label}.*"))
        assert ("km/h" in cap or "N s/m" in cap) and ("N/m" in cap), cap
    assert "Optimal damping c_opt (N s/m)" in md and "bounce" in md
    parser = _Imgs()
    parser.feed((out / "report.html").read_text())
    expected = {**LAYOUT_FIGURE, **FIGURES, **LATERAL_FIGURES, **BLOW_OFF_FIGURE}
    assert sorted(parser.src) == sorted(expected) and parser.captions == len(expected) == 17
    assert all((out / s).is_file() for s in parser.src)


def test_results_are_deterministic(drawn, report):
    # the saved sweep data equal a fresh computation with the same grid
    again = sweep([300.0], k=[5e6, 1e7, 5e7], c=np.logspace(4, 7, DRAWN.n_c), alpha_deg=10.0,
                  jobs=1)
    xr.testing.assert_identical(load_sweep(drawn / "data" / "nmv_vs_c_300kmh.nc"), again)
    out, _, _ = report
    fresh = out / "t3_again.csv"
    table3().to_csv(fresh)
    assert fresh.read_bytes() == (out / "table3.csv").read_bytes()


def test_provenance_header(report):
    out, _, _ = report
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    command = f"ayd-ss report --out {out} --quick --no-progress --jobs 1"
    p = VehicleParameters()
    for name in ("report.md", "report.html"):
        text = (out / name).read_text()
        assert __version__ in text, name
        assert today in text, name
        assert command in text, name
        assert "reference vehicle" in text, name
        # the software behind the numbers: commit (this is a git checkout) and versions
        if (Path(ayd_ss.__file__).parents[1] / ".git").exists():
            assert re.search(r"git commit( \| |</td><td[^>]*>)[0-9a-f]{40}", text), name
        for lib in ("numpy", "scipy", "control"):
            version = importlib.metadata.version(lib)
            assert f"{lib} {version}" in text, (name, lib)
        assert f"Python {sys.version.split()[0]}" in text, name
        # the vehicle's parameter table: every field with its value
        for field in dataclasses.fields(p):
            value = getattr(p, field.name)
            shown = "-" if value is None else f"{value:.6g}"
            assert re.search(rf"\b{field.name}\b.{{0,60}}{re.escape(shown)}", text), \
                (name, field.name)


def test_report_for_another_vehicle(tmp_path):
    heavy = VehicleParameters(mc=1.2 * VehicleParameters().mc)
    st = ReportSettings(speed_step_kmh=50.0, f_step_hz=0.5, n_c=5, figures=False)
    res = build_report(tmp_path, settings=st, jobs=1, progress=False,
                       vehicle=Vehicle(params=heavy))
    text = (tmp_path / "report.md").read_text()
    assert "user vehicle" in text and f"{heavy.mc:.6g}" in text
    with open(tmp_path / "eigenfrequencies.csv") as fh:
        eig = {r["mode"]: float(r["damped_frequency_hz"]) for r in csv.DictReader(fh)}
    expected = modal_analysis(Vehicle(params=heavy, damper=None))
    assert eig["bounce"] == pytest.approx(expected["bounce"].frequency_hz, rel=1e-12)
    assert eig["bounce"] < 1.17 * 0.97  # a heavier carbody bounces lower
    ds = load_sweep(tmp_path / "data" / "nmv_speed_no_ayd.nc")
    assert list(ds.point.values) == ["C", "B1", "B2"]
    assert res.table3 is not None


def test_full_grids_resolve_the_filtering_dips():
    st = ReportSettings()
    v = st.speeds()
    assert np.all(np.diff(v) <= 2.0) and v[0] <= 20.0 and v[-1] >= 350.0
    f = st.freqs()
    assert f[-1] == pytest.approx(20.0) and np.diff(f).max() <= 0.05


def test_bad_jobs_is_one_line(capsys, tmp_path):
    assert main(["report", "--out", str(tmp_path), "--jobs", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--jobs=0 is not allowed" in err[0]


def test_report_tradeoff_figure(tmp_path):
    """Fig 18: the stability-comfort design map of the anti-yaw damper, as a PNG."""
    from ayd_ss.studies.report import ReportSettings, _tradeoff_figure

    seen = []
    _tradeoff_figure(tmp_path, ReportSettings(), lambda path, caption="": seen.append(path))
    png = tmp_path / "fig18_stability_comfort.png"
    assert seen == [png] and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


class _Tables(HTMLParser):
    def __init__(self):
        super().__init__()
        self.headers, self.links, self.ids, self._th = [], [], set(), False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self._th = tag == "th"
        if tag == "a" and "href" in a:
            self.links.append(a["href"])
        if "id" in a:
            self.ids.add(a["id"])

    def handle_data(self, data):
        if self._th and data.strip():
            self.headers.append(data.strip())

    def handle_endtag(self, tag):
        if tag == "th":
            self._th = False


def test_tables_have_readable_headers_with_units_and_the_files_are_linked(drawn):
    out = drawn
    page = _Tables()
    page.feed((out / "report.html").read_text())
    assert page.headers
    snake = [h for h in page.headers if re.fullmatch(r"[a-z0-9]+(_[a-z0-9]+)+", h)]
    assert not snake, snake
    for unit in ("(N/m)", "(N s/m)", "(Hz)", "(%)"):
        assert any(unit in h for h in page.headers), unit
    assert "Unit" in page.headers  # the parameter table says each parameter's unit
    md = (out / "report.md").read_text()
    assert "| mc | 34000 | kg | carbody mass |" in md
    # every relative link resolves: a file of the report or an anchor of the page
    local = [h for h in page.links if "://" not in h]
    for href in local:
        if href.startswith("#"):
            assert href[1:] in page.ids, href
        else:
            assert (out / href).is_file(), href
    for name in ("table3.csv", "eigenfrequencies.csv", "report.md", "data/nmv_vs_c_300kmh.nc",
                 *FIGURES):
        assert name in local, name
    md_links = re.findall(r"\]\(([^)#][^)]*)\)", md)
    assert "report.html" in md_links and "table3.csv" in md_links
    assert all((out / h).is_file() for h in md_links), md_links


def test_design_map_grid_is_fine_enough_for_smooth_contours():
    from ayd_ss.studies.report.settings import DESIGN_MAP_POINTS

    # 5 x 5 gave jagged contours; the map must resolve the critical-speed contour
    assert DESIGN_MAP_POINTS >= 11
