"""nmv_many: the batch template equals the per-configuration assembly, and the batched
closed form agrees with the robust per-configuration path (ayd_ss.nmv)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import Vehicle, VehicleParameters, nmv, nmv_many
from ayd_ss.comfort import batched
from ayd_ss.comfort.batched import maxwell_batch, nmv_many_result, reduced_batch
from ayd_ss.options import set_options

POINTS3 = ("center", "front", "rear")


def _draw(n, seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(40.0, 350.0, n), 10 ** rng.uniform(6, 8, n),
            10 ** rng.uniform(4, math.log10(5e6), n), rng.uniform(0.0, 30.0, n))


def _ref(v, k, c, a, **kw):
    r = nmv(float(v), k=float(k), c=float(c), alpha_deg=float(a), **kw)
    return np.array([getattr(r, p) for p in POINTS3])


def _close(x, ref, tol):
    return float(np.max(np.abs(x - ref))) <= tol * float(np.max(np.abs(ref)))


@pytest.mark.parametrize("params", [None, VehicleParameters(k_secondary_bogie=2e6, h=1.2)])
def test_template_equals_assembly(params):
    _, k, c, a = _draw(12, 1)
    a = np.concatenate([a, [0.0, 90.0]])
    k = np.concatenate([k, [1e6, 1e8]])
    c = np.concatenate([c, [1e4, 5e6]])
    t = maxwell_batch(params)
    y = reduced_batch(params)
    A, Ca = t.matrices(k, c, np.radians(a))
    Ay, Cay = y.matrices(k, c, np.radians(a))
    T = y.transform
    for i in range(len(k)):
        m = Vehicle.from_paper(k[i], c[i], a[i], params=params).matrices
        npt = Ca.shape[1]
        assert _close(A[i], m.A, 1e-12)
        assert _close(Ca[i], m.C[:npt], 1e-12)
        assert _close(t.B, m.B, 1e-12) and _close(t.Da, m.D[:npt], 1e-12)
        # the mirror coordinates of the fast path, transformed back
        assert _close(T @ Ay[i] @ T.T, m.A, 1e-12)
        assert _close(Cay[i] @ T.T, m.C[:npt], 1e-12)
        assert _close(T @ y.B, m.B, 1e-12)


def test_blocks_are_independent_and_cover_the_observable_states():
    y = reduced_batch()
    A, Ca = y.matrices([2e7], [3e5], [0.3])
    blocks = y.blocks
    assert sorted(len(b) for b in blocks) == [6, 8]  # symmetric / antisymmetric
    kept = np.concatenate(blocks)
    for b in blocks:
        others = np.setdiff1d(np.arange(y.n), b)
        assert np.all(A[0][np.ix_(b, others)] == 0)  # nothing else drives a block
    dropped = np.setdiff1d(np.arange(y.n), kept)
    assert np.all(Ca[0][:, dropped] == 0)
    assert np.all(A[0][np.ix_(kept, dropped)] == 0)


def test_agreement_set_with_nmv():
    v, k, c, a = _draw(40, 2)
    res = nmv_many_result(v, k, c, a)
    ref = np.array([_ref(*x) for x in zip(v, k, c, a)])
    assert res.values.shape == (40, 3)
    assert np.max(np.abs(res.values / ref - 1)) < 1e-9
    assert res.points == ("C", "B1", "B2")


def test_no_damper_and_mixed_batches():
    v = np.array([40.0, 120.0, 350.0])
    ref = np.array([_ref(x, 1e7, 5e5, 10.0, anti_yaw=False) for x in v])
    out = nmv_many(v, anti_yaw=False)
    assert np.max(np.abs(out / ref - 1)) < 1e-9
    mixed = nmv_many(v, k=2e7, c=2e5, anti_yaw=np.array([True, False, True]))
    assert np.max(np.abs(mixed[1] / ref[1] - 1)) < 1e-9
    assert np.max(np.abs(mixed[0] / _ref(40.0, 2e7, 2e5, 10.0) - 1)) < 1e-9


def test_independent_method_frequency():
    """The batched closed form against frequency integration (another method)."""
    from ayd_ss.comfort.model import ComfortModel, nmv_from_rms

    v, k, c, a = 220.0, 3e7, 8e5, 20.0
    vw, _ = ComfortModel(Vehicle.from_paper(k, c, a)).variances(v / 3.6, method="frequency")
    out = nmv_many(v, k, c, a)
    assert np.max(np.abs(out / nmv_from_rms(np.sqrt(vw)) - 1)) < 1e-6


def test_broadcasting_and_threads():
    v = np.array([[100.0], [300.0]])
    k = np.array([5e6, 1e7, 5e7])
    out = nmv_many(v, k, 5e5, 10.0)
    assert out.shape == (2, 3, 3)
    assert np.max(np.abs(out[1, 2] / _ref(300.0, 5e7, 5e5, 10.0) - 1)) < 1e-9
    v2, k2, c2, a2 = _draw(2500, 3)
    one = nmv_many(v2, k2, c2, a2)
    two = nmv_many(v2, k2, c2, a2, jobs=2)
    assert np.array_equal(one, two)


def test_fallback_is_counted_and_agrees():
    """Refuse the closed form everywhere: every configuration takes the robust path."""
    v, k, c, a = _draw(4, 4)
    with set_options(cond_limit=0.0):
        res = nmv_many_result(v, k, c, a)
    assert res.n_fallback == 4 and res.fallback.all()
    ref = np.array([_ref(*x) for x in zip(v, k, c, a)])
    assert np.max(np.abs(res.values / ref - 1)) < 1e-9


def test_no_fallback_on_the_agreement_set():
    v, k, c, a = _draw(300, 5)
    assert nmv_many_result(v, k, c, a).n_fallback <= 3


@pytest.mark.parametrize("kw, name", [
    ({"speed_kmh": 0.0}, "speed_kmh"), ({"speed_kmh": 700.0}, "speed_kmh"),
    ({"k": -1.0}, "k"), ({"c": np.nan}, "c"), ({"alpha_deg": 95.0}, "alpha_deg"),
    ({"anti_yaw": 1}, "anti_yaw"), ({"jobs": 0}, "jobs"),
    ({"vehicle": {"mc": 1.0}}, "vehicle"),
])
def test_bad_input(kw, name):
    args = {"speed_kmh": 200.0, **kw}
    sp = args.pop("speed_kmh")
    with pytest.raises(ValueError, match=rf"^{name}=.* is not allowed"):
        nmv_many(sp, **args)


def test_unknown_index():
    with pytest.raises(ValueError, match="index='nope' is not allowed"):
        nmv_many(200.0, index="nope")


def test_user_page_examples_run(capsys):
    """The code blocks of docs/guide/performance-at-scale.md run as written."""
    import re
    from pathlib import Path

    page = Path(__file__).resolve().parents[2] / "docs" / "guide" / "performance-at-scale.md"
    blocks = re.findall(r"```python\n(.*?)```", page.read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) >= 4
    for i, block in enumerate(blocks):
        exec(compile(block, f"performance-at-scale.md[{i}]", "exec"), {})
    out = capsys.readouterr().out
    assert "(2, 3, 3)" in out and "(3, 4)" in out


def test_reads_an_index_registry_when_installed(monkeypatch):
    """With ayd_ss.comfort.indices present, its indices (and their weightings) are used."""
    import sys
    import types
    from dataclasses import dataclass

    from ayd_ss.comfort.model import ComfortModel

    @dataclass(frozen=True)
    class Ix:
        weighting: str
        from_rms: object

    fake = types.ModuleType("ayd_ss.comfort.indices")
    fake.RIDE_INDICES = {"nmv": Ix("en12299", lambda a: 6.0 * 1.6448536269514722 * a),
                         "twice_iso": Ix("iso8041", lambda a: 2.0 * a)}
    monkeypatch.setitem(sys.modules, "ayd_ss.comfort.indices", fake)
    import ayd_ss.comfort as pkg

    monkeypatch.setattr(pkg, "indices", fake, raising=False)
    assert batched.index_names() == ("nmv", "twice_iso")
    out = nmv_many_result(200.0, 1e7, 5e5, 10.0, index="twice_iso")
    vw, _ = ComfortModel(Vehicle.from_paper(1e7, 5e5, 10.0), weighting="iso8041").variances(
        200.0 / 3.6)
    assert np.max(np.abs(out.values / (2 * np.sqrt(vw)) - 1)) < 1e-9
    assert out.weighting == "iso8041"
    with pytest.raises(ValueError, match="index='wz' is not allowed"):
        nmv_many(200.0, index="wz")


@pytest.mark.parametrize("delta, fallback", [(6e-4, 0), (3e-4, 0), (5e-5, 1)])
def test_track_pole_near_a_vehicle_pole(delta, fallback):
    """Speed chosen so that the track pole V Omega_r sits a relative ``delta`` from a
    slow real vehicle pole (ComfortModel refuses its closed form below 1e-3): the batch
    keeps the closed form down to 2e-4 and still agrees with the robust path."""
    from ayd_ss.excitation.track import track_spectrum

    k, c, a = 3e6, 2e6, 25.0
    lam = np.linalg.eigvals(Vehicle.from_paper(k, c, a).matrices.A)
    real = lam[(lam.imag == 0) & (np.abs(lam) > 0.3)].real
    p = real[np.argmin(np.abs(real + 0.75))]  # about -0.71 rad/s
    v_kmh = -p * (1 + delta) / track_spectrum("low").omega_r * 3.6
    res = nmv_many_result(v_kmh, k, c, a)
    assert res.n_fallback == fallback
    assert np.max(np.abs(res.values / _ref(v_kmh, k, c, a) - 1)) < 1e-9


def test_a_law_the_assembly_residualises_goes_to_the_robust_path():
    """k/c above the assembly's FAST_RATE: the vehicle has no Maxwell state there, so the
    batch template does not apply; the value must still equal ``nmv``."""
    from ayd_ss import nmv
    from ayd_ss.dampers.reduction import FAST_RATE

    k, c = 1e13, 1e13 / (10 * FAST_RATE)
    got = nmv_many_result(300.0, k, c, 10.0)
    assert bool(np.all(got.fallback))
    ref = nmv(300.0, k=k, c=c, alpha_deg=10.0)
    np.testing.assert_allclose(np.ravel(got.values), [ref.center, ref.front, ref.rear],
                               rtol=1e-9)
