"""The sweep engine: values by independent routes, labels and units, NetCDF, failures, pools."""

import dataclasses
import math
from functools import cached_property

import control as ct
import numpy as np
import pytest
import xarray as xr

from ayd_ss import ComfortModel, Maxwell, Vehicle, Zener
from ayd_ss.comfort.model import Z95
from ayd_ss.excitation.track import TRACK_QUALITY
from ayd_ss.model.elements import OutputPoint
from ayd_ss.studies.sweep import load_sweep, parts_dir, sweep
from tests.studies._compare import assert_same_sweep

SPEEDS = [80.0, 200.0, 300.0]
KS = [5e6, 5e7]
CS = [1e5, 1e6]


@pytest.fixture(scope="module")
def grid():
    return sweep(SPEEDS, k=KS, c=CS, alpha_deg=[0.0, 10.0], jobs=1, modal=True)


def test_dims_coords_and_units(grid):
    assert grid.nmv.dims == ("speed_kmh", "k", "c", "alpha_deg", "point")
    assert grid.status.dims == ("speed_kmh", "k", "c", "alpha_deg")
    # the points of the vehicle description (C at xi = 0, B1/B2 above the bogies at +-ac)
    assert list(grid.point.values) == ["C", "B1", "B2"]
    np.testing.assert_allclose(grid.point_xi.values, [0.0, 9.5, -9.5])
    assert grid.frequency_hz.dims == ("k", "c", "alpha_deg", "mode")
    units = {n: grid[n].attrs.get("units") for n in ("speed_kmh", "k", "c", "alpha_deg",
                                                     "rms", "rms_unweighted", "nmv",
                                                     "frequency_hz", "track_A")}
    assert units == {"speed_kmh": "km/h", "k": "N/m", "c": "N s/m", "alpha_deg": "deg",
                     "rms": "m s-2", "rms_unweighted": "m s-2", "nmv": "1",
                     "frequency_hz": "Hz", "track_A": "rad m"}
    assert float(grid.track_A) == TRACK_QUALITY["low"]
    assert bool((grid.status == "ok").all())


def test_values_equal_single_point_variances(grid):
    # Independent route: one ComfortModel.variances call per point (not variances_batch).
    for k, c, a, v in [(5e6, 1e5, 10.0, 80.0), (5e7, 1e6, 0.0, 300.0), (5e7, 1e5, 10.0, 200.0)]:
        vw, vu = ComfortModel(Vehicle.from_paper(k, c, a)).variances(v / 3.6, "low")
        sel = grid.sel(k=k, c=c, alpha_deg=a, speed_kmh=v)
        np.testing.assert_allclose(sel.nmv.values, 6 * Z95 * np.sqrt(vw), rtol=1e-8)
        np.testing.assert_allclose(sel.rms_unweighted.values, np.sqrt(vu), rtol=1e-8)


def test_frequency_method_agrees():
    # The paper's route (frequency integration) is independent of the residue form.
    a = sweep([250.0], k=1e7, c=5e5, jobs=1)
    b = sweep([250.0], k=1e7, c=5e5, jobs=1, method="frequency")
    np.testing.assert_allclose(a.nmv.values, b.nmv.values, rtol=1e-6)


def test_nmv_scales_with_sqrt_track_A():
    ds = sweep([150.0, 300.0], k=1e7, c=5e5, track=["low", "high"], jobs=1)
    assert ds.nmv.dims[-2:] == ("track", "point")
    ratio = ds.nmv.isel(track=0) / ds.nmv.isel(track=1)
    np.testing.assert_allclose(ratio.values, math.sqrt(TRACK_QUALITY["low"]
                                                       / TRACK_QUALITY["high"]), rtol=1e-10)
    assert ds.track.attrs["units"] == "rad m"


def test_no_damper_eigenfrequencies_are_the_published_ones():
    ds = sweep([300.0], anti_yaw=False, nmv=False, modal=True, jobs=1)
    assert "k" not in ds.dims and "c" not in ds.dims
    f = ds.frequency_hz.isel(alpha_deg=0)
    assert abs(float(f.sel(mode="bounce")) - 1.17) < 0.01
    assert abs(float(f.sel(mode="pitch")) - 1.46) < 0.015
    assert abs(float(f.sel(mode="bending")) - 8.0) < 0.05


def test_psd_integrates_to_the_variance():
    # int_0^inf G_a df = var (one-sided PSD convention), weighted and unweighted.
    f = np.linspace(0.0, 80.0, 16001)
    ds = sweep([300.0], k=1e7, c=5e5, psd_f_hz=f, jobs=1)
    dw = sweep([300.0], k=1e7, c=5e5, psd_f_hz=f, psd_weighted=True, nmv=False, jobs=1)
    assert ds.psd.dims == ("speed_kmh", "k", "c", "alpha_deg", "f_hz", "point")
    G = ds.psd.squeeze().values
    var = np.trapezoid(G, f, axis=0)
    np.testing.assert_allclose(var, ds.rms_unweighted.squeeze().values ** 2, rtol=2e-3)
    Gw = dw.psd.squeeze().values
    np.testing.assert_allclose(np.trapezoid(Gw, f, axis=0), ds.rms.squeeze().values ** 2,
                               rtol=1e-3)


def test_damper_forms_reach_the_same_vehicle():
    ref = sweep([200.0, 300.0], k=[5e6, 1e7], c=[1e5, 5e5], jobs=1)
    named = sweep([200.0, 300.0], damper="maxwell", damper_params={"k": [5e6, 1e7],
                                                                   "c": [1e5, 5e5]}, jobs=1)
    xr.testing.assert_allclose(ref.nmv, named.nmv, rtol=1e-12)
    # Zener with no parallel spring is the Maxwell law
    z = sweep([300.0], damper="zener", damper_params={"k0": 0.0, "k": [5e6, 1e7], "c": 5e5},
              jobs=1)
    assert z.nmv.dims == ("speed_kmh", "k", "alpha_deg", "point")
    np.testing.assert_allclose(z.nmv.values, ref.nmv.sel(c=5e5, speed_kmh=[300.0]).values,
                               rtol=1e-9)
    lst = sweep([300.0], damper=[Maxwell(1e7, 5e5), Zener(k0=2e6, k=1e7, c=5e5), None],
                jobs=1)
    assert lst.nmv.dims == ("speed_kmh", "damper", "alpha_deg", "point")
    assert list(lst.damper.values)[-1] == "none"
    np.testing.assert_allclose(lst.nmv.isel(damper=0).values,
                               ref.nmv.sel(k=[1e7], c=5e5, speed_kmh=[300.0]).values[:, 0],
                               rtol=1e-9)
    none = sweep([300.0], anti_yaw=False, jobs=1)
    np.testing.assert_allclose(lst.nmv.isel(damper=2).values, none.nmv.values, rtol=1e-12)
    # the parallel spring changes the answer (the parameters do reach the vehicle)
    assert not np.allclose(lst.nmv.isel(damper=1).values, lst.nmv.isel(damper=0).values)


def test_a_failing_configuration_is_recorded_not_dropped():
    # negative damping: unstable by flutter, its carbody modes stay oscillatory (a negative
    # spring would make them divergent, and modal analysis then refuses to name them)
    neg = ct.ss([], [], [], [[0.0, -3e5]], inputs=["delta", "delta_dot"], outputs=["F"])
    ds = sweep([100.0, 300.0], damper={"good": Maxwell(1e7, 5e5), "negative damper": neg},
               jobs=1, modal=True)
    bad = ds.sel(damper="negative damper")
    assert all(str(s).startswith("error: UnstableSystemError") for s in bad.status.values.ravel())
    assert np.isnan(bad.nmv.values).all()
    good = ds.sel(damper="good")
    assert (good.status == "ok").all() and np.isfinite(good.nmv.values).all()
    # eigenfrequencies of the unstable vehicle are still reported
    assert np.isfinite(bad.frequency_hz.values).all()


def test_netcdf_round_trip_and_reuse(tmp_path, grid):
    out = tmp_path / "g.nc"
    ds = sweep(SPEEDS, k=KS, c=CS, alpha_deg=[0.0, 10.0], jobs=1, modal=True, out=out,
               chunk_size=3)
    assert_same_sweep(ds, grid)  # chunking does not change the result (beyond rounding)
    assert out.is_file() and not parts_dir(out).exists()
    back = load_sweep(out)
    xr.testing.assert_identical(back, ds)
    assert back.nmv.attrs["units"] == "1"
    # a finished file of the same grid is returned without computing
    again = sweep(SPEEDS, k=KS, c=CS, alpha_deg=[0.0, 10.0], jobs=1, modal=True, out=out,
                  chunk_size=3)
    xr.testing.assert_identical(again, ds)
    assert not list(tmp_path.glob(".*tmp*"))  # no temporary file left behind


def test_stale_parts_of_another_grid_are_discarded(tmp_path):
    out = tmp_path / "r.nc"
    parts = parts_dir(out)
    parts.mkdir()
    (parts / "manifest.json").write_text('{"grid_hash": "something else", "runs": []}')
    np.savez(parts / "chunk-00000.npz", vw=np.zeros(1))
    ds = sweep([300.0], k=[1e7, 2e7], c=5e5, jobs=1, out=out, chunk_size=1)
    assert (ds.status == "ok").all() and np.isfinite(ds.nmv.values).all()
    assert not parts.exists()


def test_process_pool_equals_serial():
    kw = dict(speed_kmh=[120.0, 300.0], k=[5e6, 1e7, 5e7], c=[1e5, 5e5], chunk_size=2)
    xr.testing.assert_identical(sweep(**kw, jobs=2), sweep(**kw, jobs=1))


def test_progress_bar_is_shown_on_request(capsys):
    sweep([300.0], k=[1e7, 2e7], c=5e5, jobs=1, chunk_size=1, progress=True)
    assert "sweep" in capsys.readouterr().err


@pytest.mark.parametrize("kw, msg", [
    (dict(speed_kmh=[-1.0]), "speed_kmh[0]=-1.0 is not allowed: expected a speed in (0, 600] km/h"),
    (dict(speed_kmh=[100.0, 100.0]), "expected distinct values"),
    (dict(speed_kmh=300.0, k=[0.0]), "k=0 N/m is not allowed"),
    (dict(speed_kmh=300.0, alpha_deg=95.0), "alpha_deg=95 deg is not allowed"),
    (dict(speed_kmh=300.0, k=1e7, damper=Maxwell(1e7, 5e5)), "k=10000000.0 is not allowed"),
    (dict(speed_kmh=300.0, c=1e5, anti_yaw=False), "is not allowed with anti_yaw=False"),
    (dict(speed_kmh=300.0, method="fast"), "method='fast' is not allowed"),
    (dict(speed_kmh=300.0, jobs=0), "jobs=0 is not allowed"),
    (dict(speed_kmh=300.0, nmv=False), "nmv=False is not allowed"),
    (dict(speed_kmh=300.0, damper="zener", damper_params={"k2": 1.0}), "'k2' is not allowed"),
])
def test_bad_input_is_one_line(kw, msg):
    with pytest.raises(ValueError) as info:
        sweep(**kw)
    assert msg in str(info.value) and "\n" not in str(info.value)


# -- issue 12: any vehicle, grouped arguments, no upward imports -----------------------------
@dataclasses.dataclass(frozen=True, eq=False)
class _TwoPointVehicle(Vehicle):
    """The reference vehicle observed at C and at a point Q of the rigid carbody, xi = 5 m."""

    @cached_property
    def description(self):
        d = super().description
        q = OutputPoint("Q", {"zc": 1.0, "thc": 5.0}, 5.0, "rigid-body point Q")
        return dataclasses.replace(d, points=(d.points[0], q))


def test_points_come_from_the_base_vehicle_description():
    ds = sweep([120.0, 280.0], k=[5e6, 5e7], c=5e5, vehicle=_TwoPointVehicle(), jobs=1)
    assert list(ds.point.values) == ["C", "Q"]
    assert list(ds.point_xi.values) == [0.0, 5.0]
    ref = sweep([120.0, 280.0], k=[5e6, 5e7], c=5e5, jobs=1)
    # C's response does not depend on which other points are observed
    np.testing.assert_allclose(ds.nmv.sel(point="C"), ref.nmv.sel(point="C"), rtol=1e-12)
    # Q by an independent route: one single-speed variance of the configured vehicle
    veh = _TwoPointVehicle(damper=Maxwell(5e7, 5e5), alpha_deg=10.0)
    vw, _ = ComfortModel(veh).variances(280.0 / 3.6, "low")
    got = ds.nmv.sel(k=5e7, speed_kmh=280.0, point="Q").item()
    assert got == pytest.approx(6 * Z95 * math.sqrt(vw[1]), rel=1e-8)


def test_base_vehicle_parameters_reach_every_configuration():
    from ayd_ss.model.parameters import VehicleParameters

    heavy = VehicleParameters(mc=1.2 * VehicleParameters().mc)
    ds = sweep([200.0], k=1e7, c=[1e5, 1e6], vehicle=Vehicle(params=heavy), jobs=1)
    for c in (1e5, 1e6):
        vw, _ = ComfortModel(Vehicle.from_paper(1e7, c, 10.0, params=heavy)).variances(
            200.0 / 3.6, "low")
        np.testing.assert_allclose(ds.nmv.sel(c=c).squeeze(), 6 * Z95 * np.sqrt(vw),
                                   rtol=1e-8)
    with pytest.raises(ValueError, match="params is not allowed with vehicle="):
        sweep([200.0], vehicle=Vehicle(), params=heavy, jobs=1)
    with pytest.raises(ValueError, match="vehicle=.* is not allowed"):
        sweep([200.0], vehicle="reference", jobs=1)


def test_spec_and_execution_objects_equal_the_keyword_call():
    from ayd_ss.studies.sweep import Execution, SweepSpec, run_sweep

    spec = SweepSpec(speed_kmh=[100.0, 250.0], k=[5e6, 1e7], c=5e5, modal=True)
    how = Execution(jobs=1, chunk_size=1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.k = 1.0
    xr.testing.assert_identical(run_sweep(spec, how),
                                sweep([100.0, 250.0], k=[5e6, 1e7], c=5e5, modal=True, jobs=1,
                                      chunk_size=1))


def test_studies_import_nothing_from_the_cli():
    import ast
    from pathlib import Path

    import ayd_ss.studies

    for path in Path(ayd_ss.studies.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                mod = ("." * node.level) + (node.module or "")
                assert "cli" not in mod.split("."), f"{path.name} imports {mod}"


def test_task_size_follows_the_method_cost():
    from ayd_ss.studies.sweep import TASK_SECONDS, chunk_layout

    exact = chunk_layout(40, 331, method="exact")
    freq = chunk_layout(40, 331, method="frequency")
    assert exact[1] == 331 and exact[0] > 1  # cheap: many vehicles, every speed
    assert freq == (1, 1)  # ~0.6 s per speed: one vehicle at one speed per task
    assert chunk_layout(40, 331, method="frequency", chunk_size=3) == (3, 1)
    # the frequency route at 1 s a task checkpoints at least every few seconds
    assert TASK_SECONDS <= 1.0


def test_frequency_sweep_in_speed_blocks_equals_exact(tmp_path):
    out = tmp_path / "f.nc"
    f = sweep([150.0, 300.0], k=[1e7, 5e7], c=5e5, method="frequency", modal=True, jobs=1,
              out=out)
    e = sweep([150.0, 300.0], k=[1e7, 5e7], c=5e5, modal=True, jobs=1)
    np.testing.assert_allclose(f.nmv, e.nmv, rtol=1e-6)
    xr.testing.assert_identical(f.frequency_hz, e.frequency_hz)
    assert bool((f.status == "ok").all()) and bool((f.modal_status == "ok").all())


@pytest.mark.parametrize("bad", ["", ".", "dir"])
def test_out_must_name_a_file_and_nothing_is_written_outside(bad, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "dir").mkdir()
    with pytest.raises(ValueError, match="out=.* is not allowed"):
        sweep([100.0], jobs=1, out=bad)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir"]


def test_the_dataset_names_its_vehicle_as_a_vehicle_file(tmp_path):
    """Provenance: ``ds.attrs["vehicle"]`` reads back as the base vehicle (no damper)."""
    from ayd_ss import load_vehicle
    from ayd_ss.model.vehicle_file import vehicle_from_toml

    base = load_vehicle("manchester")
    ds = sweep([200.0], k=1e7, c=5e5, vehicle=base, jobs=1, out=tmp_path / "m.nc")
    for attrs in (ds.attrs, load_sweep(tmp_path / "m.nc").attrs):
        back = vehicle_from_toml(attrs["vehicle"])
        assert back.params == base.params and back.carbody == base.carbody
        assert [(p.name, p.xi) for p in back.description.points] == \
            [(p.name, p.xi) for p in base.description.points]
        assert back.damper is None  # the grid's dampers are in the coordinates
    assert vehicle_from_toml(sweep([200.0], jobs=1).attrs["vehicle"]).params == Vehicle().params
