"""The sweep's batched closed form (Maxwell k/c grids) against one ComfortModel per vehicle;
the modes of any carbody."""

import warnings

import numpy as np
import pytest
import xarray as xr

import ayd_ss.studies.sweep as sweep_module
import ayd_ss.studies.sweep.tasks as sweep_tasks
from ayd_ss import Carbody, Maxwell, Vehicle
from ayd_ss.excitation.fra import fra_spectrum
from ayd_ss.model.modal import modal_analysis
from ayd_ss.studies.sweep import sweep

FLOATS = ("nmv", "rms", "wz", "rms_wz", "rms_unweighted", "psd")


def _both(monkeypatch, **kw):
    """The sweep with the batched closed form and with one ComfortModel per vehicle."""
    calls = []
    real = sweep_tasks._grid_variances

    def counting(job, configs, s0, s1):
        calls.append(len(configs))
        return real(job, configs, s0, s1)

    monkeypatch.setattr(sweep_tasks, "_grid_variances", counting)
    fast = sweep(**kw, jobs=1)
    monkeypatch.setattr(sweep_module, "BATCHED", False)
    slow = sweep(**kw, jobs=1)
    return fast, slow, calls


def _same(fast, slow, rtol=1e-9):
    assert set(fast.data_vars) == set(slow.data_vars)
    for name in fast.data_vars:
        if name in FLOATS:
            a, b = fast[name].values, slow[name].values
            assert np.array_equal(np.isnan(a), np.isnan(b)), name
            np.testing.assert_allclose(a, b, rtol=rtol, err_msg=name)
        else:
            xr.testing.assert_identical(fast[name], slow[name])
    # the grid hash names the path (checkpoints of one are not resumed by the other)
    assert {**fast.attrs, "grid_hash": 0} == {**slow.attrs, "grid_hash": 0}


def test_batched_grid_equals_per_vehicle(monkeypatch):
    kw = dict(speed_kmh=[40.0, 120.0, 200.0, 280.0, 350.0], k=[1e6, 5e6, 2e7, 1e8],
              c=[1e4, 2e5, 1e6, 5e6], alpha_deg=[0.0, 12.0, 35.0], track=["low", "high"],
              index=["nmv", "wz"], chunk_size=7)
    fast, slow, calls = _both(monkeypatch, **kw)
    assert sum(calls) == 4 * 4 * 3  # every vehicle went through the batch, a call per task
    assert len(calls) == -(-48 // 7)
    _same(fast, slow)
    assert bool((fast.status == "ok").all())


def test_fallback_configurations_equal_per_vehicle(monkeypatch):
    # c = 0.05 N s/m: k/c >= 1e9 1/s, the assembly residualises the law, the template does
    # not apply and the batch falls back; with modes and PSDs (per vehicle in both)
    from ayd_ss.comfort.batched import grid_variances

    g = grid_variances(None, [30.0], [5e7, 5e7], [0.05, 5e5], np.radians([10.0, 10.0]))
    assert g.fallback[:, 0].tolist() == [True, False]
    kw = dict(speed_kmh=[100.0, 250.0], k=[5e7, 1e8], c=[0.05, 5e5], alpha_deg=[10.0],
              modal=True, psd_f_hz=[0.5, 1.0, 8.0])
    fast, slow, calls = _both(monkeypatch, **kw)
    assert calls
    _same(fast, slow)


def test_track_without_the_ore_form_falls_back_whole(monkeypatch):
    kw = dict(speed_kmh=[150.0, 300.0], k=[1e7, 5e7], c=[5e5], track=fra_spectrum(3))
    fast, slow, _ = _both(monkeypatch, **kw)
    _same(fast, slow)


def test_a_list_of_maxwell_dampers_goes_through_the_batch(monkeypatch):
    kw = dict(speed_kmh=[100.0, 300.0], damper={"soft": Maxwell(5e6, 5e5),
                                                "stiff": Maxwell(5e7, 2e5)},
              alpha_deg=[5.0, 10.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fast, slow, calls = _both(monkeypatch, **kw)
    assert calls
    _same(fast, slow)


@pytest.mark.parametrize("modes, names", [(0, ["bounce", "pitch"]),
                                          (2, ["bounce", "pitch", "bending", "bending_2"])])
def test_modes_come_from_the_vehicle(modes, names):
    veh = Vehicle(carbody=Carbody(bending_modes=modes))
    ds = sweep([200.0], k=[1e7, 5e7], c=5e5, vehicle=veh, modal=True, jobs=1)
    assert ds.mode.values.tolist() == names
    assert ds.frequency_hz.dims == ("k", "c", "alpha_deg", "mode")
    assert bool((ds.modal_status == "ok").all()) and bool((ds.status == "ok").all())
    for k in (1e7, 5e7):  # independent: the modal analysis of that configuration
        ma = modal_analysis(Vehicle(damper=Maxwell(k, 5e5), alpha_deg=10.0,
                                    carbody=Carbody(bending_modes=modes)))
        got = ds.frequency_hz.sel(k=k, c=5e5, alpha_deg=10.0)
        assert got.values.tolist() == [ma[m].frequency_hz for m in names]
