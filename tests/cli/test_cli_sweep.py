"""``ayd-ss sweep``: lists and ranges, damper forms, output file, one-line errors."""

import numpy as np
import pytest
import xarray as xr

from ayd_ss import Zener
from ayd_ss.cli import main
from ayd_ss.cli.sweep import parse_list
from ayd_ss.dampers import save_damper_file
from ayd_ss.studies.sweep import load_sweep, sweep

from .conftest import fails as _fails


def _run(capsys, argv):
    assert main(argv) == 0, capsys.readouterr().err
    return capsys.readouterr()


def test_issue_example_writes_the_grid(capsys, tmp_path):
    out = tmp_path / "results.nc"
    res = _run(capsys, ["sweep", "--speed", "50", "100", "150", "--k", "1e7", "--c", "1e5",
                        "5e5", "--alpha", "10", "--jobs", "1", "--out", str(out)])
    assert f"wrote {out}" in res.out and "0 failed" in res.out
    ds = load_sweep(out)
    assert ds.nmv.dims == ("speed_kmh", "k", "c", "alpha_deg", "point")
    assert list(ds.speed_kmh.values) == [50.0, 100.0, 150.0]
    xr.testing.assert_identical(ds, sweep([50, 100, 150], k=[1e7], c=[1e5, 5e5],
                                          alpha_deg=[10.0], jobs=1))


def test_ranges_are_inclusive():
    assert parse_list("--speed", ["20:30:5", "40"]) == [20.0, 25.0, 30.0, 40.0]
    np.testing.assert_allclose(parse_list("--x", ["0.1:0.3:0.1"]), [0.1, 0.2, 0.3])
    assert parse_list("--x", ["5:5:1"]) == [5.0]


def test_no_ayd_and_damper_forms(capsys, tmp_path):
    _run(capsys, ["sweep", "--speed", "300", "--no-ayd", "--jobs", "1",
                  "--out", str(tmp_path / "n.nc")])
    n = load_sweep(tmp_path / "n.nc")
    assert "k" not in n.dims and n.attrs["damper"] == "none"
    _run(capsys, ["sweep", "--speed", "300", "--damper", "zener", "--damper-param", "k0=1e6",
                  "k=1e7,2e7", "c=5e5", "--jobs", "1", "--out", str(tmp_path / "z.nc")])
    z = load_sweep(tmp_path / "z.nc")
    assert z.nmv.dims == ("speed_kmh", "k", "alpha_deg", "point")
    ref = sweep([300.0], damper=Zener(k0=1e6, k=2e7, c=5e5), jobs=1)
    np.testing.assert_allclose(z.nmv.sel(k=2e7).values, ref.nmv.values, rtol=1e-12)
    path = tmp_path / "d.json"
    save_damper_file(Zener(k0=1e6, k=2e7, c=5e5), path)
    _run(capsys, ["sweep", "--speed", "300", "--damper-file", str(path), "--jobs", "1",
                  "--out", str(tmp_path / "f.nc")])
    f = load_sweep(tmp_path / "f.nc")
    np.testing.assert_allclose(f.nmv.values, ref.nmv.values, rtol=1e-12)


def test_psd_and_modal_options(capsys, tmp_path):
    out = tmp_path / "p.nc"
    _run(capsys, ["sweep", "--speed", "300", "--psd", "0.5:2:0.5", "--modal", "--jobs", "1",
                  "--out", str(out), "--track", "low", "high"])
    ds = load_sweep(out)
    assert list(ds.f_hz.values) == [0.5, 1.0, 1.5, 2.0]
    assert ds.frequency_hz.dims == ("k", "c", "alpha_deg", "mode")
    assert ds.sizes["track"] == 2


@pytest.mark.parametrize("argv, pattern", [
    (["--speed", "10:0:1"], "--speed '10:0:1' is not allowed"),
    (["--speed", "abc"], "--speed 'abc' is not allowed"),
    (["--speed", "-5"], "--speed=-5 is not allowed"),
    (["--speed", "100", "--alpha", "95"], "--alpha=95 is not allowed"),
    (["--speed", "100", "--k", "0"], "k=0 N/m is not allowed"),
    (["--speed", "100", "--no-ayd", "--k", "1e7"], "--k is not allowed with --no-ayd"),
    (["--speed", "100", "--damper", "zener", "--k", "1e7"], "--k is not allowed with --damper"),
    (["--speed", "100", "--damper-param", "k=1"], "--damper-param is not allowed without"),
    (["--speed", "100", "--damper", "nope"], "--damper 'nope' is not allowed"),
    (["--speed", "100", "--jobs", "0"], "--jobs=0 is not allowed"),
])
def test_bad_input_is_one_line(capsys, tmp_path, argv, pattern):
    _fails(capsys, ["sweep", *argv, "--out", str(tmp_path / "x.nc")], pattern)
    assert not (tmp_path / "x.nc").exists()


def test_a_finished_sweep_of_other_options_is_not_replaced_without_force(capsys, tmp_path):
    out = tmp_path / "big.nc"
    first = ["sweep", "--speed", "100", "200", "300", "--k", "5e6", "1e7", "--jobs", "1",
             "--no-progress", "--out", str(out)]
    _run(capsys, first)
    before = out.read_bytes()
    other = ["sweep", "--speed", "100", "--k", "1e7", "--jobs", "1", "--no-progress",
             "--out", str(out)]
    line = _fails(capsys, other, f"--out={out} is not allowed")
    assert "finished sweep" in line and "--force" in line
    assert out.read_bytes() == before  # untouched
    # the same options reuse the finished file; --fresh recomputes the same sweep
    _run(capsys, first)
    _run(capsys, [*first, "--fresh"])
    xr.testing.assert_identical(load_sweep(out), sweep([100, 200, 300], k=[5e6, 1e7], c=5e5,
                                                       jobs=1))
    # --force replaces it
    _run(capsys, [*other, "--force"])
    assert load_sweep(out).sizes["speed_kmh"] == 1


def test_library_refuses_to_replace_with_overwrite_false(tmp_path):
    from ayd_ss.studies.sweep import SweepExistsError

    out = tmp_path / "s.nc"
    sweep([100, 200], k=1e7, c=5e5, jobs=1, out=out, progress=False).close()
    with pytest.raises(SweepExistsError, match="holds a finished sweep of another grid"):
        sweep([100], k=1e7, c=5e5, jobs=1, out=out, progress=False, overwrite=False)
    ds = sweep([100, 200], k=1e7, c=5e5, jobs=1, out=out, progress=False, overwrite=False)
    assert ds.sizes["speed_kmh"] == 2
    ds.close()
