"""The report takes any damper model (issue: every model is the anti-yaw damper everywhere)."""


import numpy as np
import pytest

from ayd_ss import Vehicle, Zener, evaluate
from ayd_ss.cli import main
from ayd_ss.studies.report import ReportSettings, build_report
from ayd_ss.studies.sweep import load_sweep

# coarse grids with figures and data (quick draws no figures)
DRAWN = ReportSettings(speed_step_kmh=30.0, f_step_hz=0.2, n_c=7, dpi=50, blow_off_v0=())


def test_quick_report_with_a_user_damper(tmp_path):
    pytest.importorskip("PIL")
    from PIL import Image

    damper = Zener(k0=3e5, k=2e7, c=4e5)
    res = build_report(tmp_path, settings=DRAWN, jobs=1, progress=False, damper=damper)
    for name in ("fig16_user_damper_nmv.png", "fig17_user_damper_psd.png"):
        img = np.asarray(Image.open(tmp_path / name).convert("L"))
        assert img.shape[0] > 100 and (img < 250).mean() > 0.01
        assert name in res.captions and "zener" in res.captions[name]
    ds = load_sweep(tmp_path / "data" / "nmv_speed_user_damper.nc")
    v = float(ds.speed_kmh[len(ds.speed_kmh) // 2])
    ref = evaluate(Vehicle(damper=damper, alpha_deg=10.0), v)
    got = ds.nmv.sel(speed_kmh=v, point="B2").item()
    assert got == pytest.approx(ref.rear, rel=1e-9)
    assert "fig16_user_damper_nmv.png" in (tmp_path / "report.html").read_text()


def test_report_refuses_a_bad_damper_before_working(tmp_path, capsys):
    code = main(["report", "--out", str(tmp_path / "r"), "--quick", "--damper", "zener",
                 "--damper-param", "k0=-1", "k=1e7", "c=5e5"])
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "k0" in err
    assert not (tmp_path / "r" / "report.html").exists()


def test_a_rerun_removes_the_stale_files_it_owns(tmp_path):
    nodraw = ReportSettings(speed_step_kmh=50.0, f_step_hz=0.5, n_c=5, figures=False)
    build_report(tmp_path, settings=nodraw, jobs=1, progress=False,
                 damper=Zener(k0=3e5, k=2e7, c=4e5))
    user = tmp_path / "data" / "nmv_speed_user_damper.nc"
    assert user.is_file()
    (tmp_path / "data" / "mine.nc").write_text("not the report's")
    res = build_report(tmp_path, settings=nodraw, jobs=1, progress=False)
    assert not user.exists() and user in res.removed
    assert not (tmp_path / "data" / "psd_user_damper.nc").exists()
    assert (tmp_path / "data" / "mine.nc").read_text() == "not the report's"
    assert (tmp_path / "data" / "nmv_speed_no_ayd.nc").is_file()
    assert "user damper" not in (tmp_path / "report.md").read_text()
