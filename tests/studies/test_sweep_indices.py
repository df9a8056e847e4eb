"""sweep(index=...): one variable per ride index, each from its own weighting (issue 14)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from ayd_ss.comfort.indices import RIDE_INDICES
from ayd_ss.studies.sweep import parts_dir, sweep
from ayd_ss.weighting.sperling import sperling_response

KW = dict(speed_kmh=[120.0, 300.0], k=1e7, c=[2e5, 1e6], jobs=1)


@pytest.fixture(scope="module")
def multi():
    return sweep(index=["wz", "nmv", "iso2631"], **KW)


def test_default_dataset_is_unchanged_and_equals_index_nmv(multi):
    d0 = sweep(**KW)
    assert sorted(d0.data_vars) == ["nmv", "rms", "rms_unweighted", "status"]
    assert "indices" not in d0.attrs and d0.attrs["weighting"] == "en12299"
    d1 = sweep(index="nmv", **KW)
    xr.testing.assert_identical(d0, d1)
    # the NMV part of a multi-index sweep is the NMV sweep
    for name in ("nmv", "rms", "rms_unweighted"):
        np.testing.assert_allclose(multi[name].values, d0[name].values, rtol=1e-12)


def test_every_index_has_its_variable_units_and_formula(multi):
    assert multi.attrs["indices"] == "wz nmv iso2631"
    for name in RIDE_INDICES:
        assert multi[name].dims == ("speed_kmh", "k", "c", "alpha_deg", "point")
        assert "units" in multi[name].attrs and "long_name" in multi[name].attrs
    assert multi.wz.attrs["units"] == "1" and multi.iso2631.attrs["units"] == "m s-2"
    # Sperling's formula W_z = (2e4 a^2)^0.15 and a_wz = a, written out here
    np.testing.assert_allclose(multi.wz.values, (2e4 * multi.rms_wz.values**2) ** 0.15,
                               rtol=1e-12)
    np.testing.assert_allclose(multi.iso2631.values, multi.rms_iso2631.values, rtol=0)
    # three weightings, three different RMS values
    assert not np.allclose(multi.rms_wz.values, multi.rms.values, rtol=1e-3)
    assert not np.allclose(multi.rms_iso2631.values, multi.rms.values, rtol=1e-3)


def test_sperling_rms_is_the_bs_weighted_integral_of_the_psd():
    # independent route: the unweighted PSD times the published |B_s(f)|^2, integrated
    f = np.linspace(0.0, 80.0, 16001)
    ds = sweep([300.0], k=1e7, c=5e5, psd_f_hz=f, index=["wz"], jobs=1)
    G = ds.psd.squeeze().values
    var = np.trapezoid(G * sperling_response(f)[:, None] ** 2, f, axis=0)
    np.testing.assert_allclose(var, ds.rms_wz.squeeze().values ** 2, rtol=2e-3)
    assert "nmv" not in ds and "rms" not in ds


def test_index_values_match_ride_index(multi):
    from ayd_ss import ride_index

    for name in ("wz", "iso2631"):
        res = ride_index(300.0, index=name, c=2e5)
        got = multi[name].sel(speed_kmh=300.0, c=2e5).squeeze().values
        np.testing.assert_allclose(got, [res.values[p] for p in ("center", "front", "rear")],
                                   rtol=1e-8)


def test_checkpoint_hash_includes_the_indices(tmp_path):
    out = tmp_path / "r.nc"
    a = sweep([300.0], k=1e7, c=5e5, jobs=1, out=out)
    b = sweep([300.0], k=1e7, c=5e5, jobs=1, out=out, index=["nmv", "wz"])
    assert a.attrs["grid_hash"] != b.attrs["grid_hash"]
    assert "wz" in b and not parts_dir(out).exists()


@pytest.mark.parametrize("index, msg", [
    ("comfort", "index='comfort' is not allowed"),
    (["nmv", "nmv"], "expected distinct names"),
    ([], "index=[] is not allowed"),
])
def test_bad_index_is_one_line(index, msg):
    with pytest.raises(ValueError) as info:
        sweep(300.0, index=index, jobs=1)
    assert msg in str(info.value) and "\n" not in str(info.value)


def test_a_failed_configuration_is_a_status_for_every_index(monkeypatch):
    # Sperling's formula refuses non-finite RMS values: a failed configuration (NaN) must
    # stay a NaN and a status, not stop the sweep when the dataset is assembled
    import ayd_ss.studies.sweep.tasks as tasks
    from ayd_ss.dampers import Zener

    real = tasks.ComfortModel.variances_at  # what a task calls, at its checked speeds

    def fails_at_300(self, point, *args, **kwargs):
        if len(point) > 1:
            raise ValueError("one by one")  # no batch: the speeds one at a time
        if abs(point.speeds[0] * 3.6 - 300.0) < 1e-9:
            raise ValueError("not physical")
        return real(self, point, *args, **kwargs)

    monkeypatch.setattr(tasks.ComfortModel, "variances_at", fails_at_300)
    ds = sweep([120.0, 300.0], damper=Zener(1e7, 1e7, 5e5), index=["wz", "nmv", "iso2631"],
               jobs=1, progress=False)
    bad, good = ds.sel(speed_kmh=300.0), ds.sel(speed_kmh=120.0)
    assert str(bad.status.item()) == "error: ValueError: not physical"
    for name in ("wz", "nmv", "iso2631"):
        assert bad[name].isnull().all() and good[name].notnull().all(), name
