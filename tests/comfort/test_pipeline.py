"""Any vertical vehicle, end to end: hand-built descriptions with 3 and 6 wheelsets and four
points through the plant, every registered method, the Padé chain, the rate form, PSDs
and the time simulation. Oracles: agreement between independent methods."""

import json
import math

import numpy as np
import pytest
from scipy import integrate

import ayd_ss
from ayd_ss import PadeSettings, UnstableSystemError, Vehicle, comfort_chain
from ayd_ss.comfort.chain import chain_matrices, track_transfer
from ayd_ss.comfort.methods import METHODS
from ayd_ss.comfort.methods.exact import closed_form_variances, gramian_variances
from ayd_ss.comfort.model import ComfortModel, evaluate
from ayd_ss.comfort.plant import Plant
from ayd_ss.comfort.psd import acceleration_psd
from ayd_ss.dampers import KelvinVoigt
from ayd_ss.excitation.delays import wheelset_delay_matrices
from ayd_ss.excitation.track import TrackSpectrum, track_spectrum
from ayd_ss.model.elements import Coordinate, Element, OutputPoint, VehicleDescription

from .conftest import rel

LOW = track_spectrum("low")
POINT_XI = {"P1": 10.0, "C": 0.0, "P3": -4.0, "P4": -10.0}


def rigid_vehicle(bogies: list[float], axles: int) -> VehicleDescription:
    """Rigid carbody (bounce, pitch) on bogies at ``bogies`` (m); each bogie carries
    ``axles`` (1 or 2) wheelsets, 2.5 m apart; four carbody points."""
    coords = [Coordinate("zc", 32000.0, body="carbody"),
              Coordinate("thc", 1.6e6, body="carbody")]
    elements, wheelsets, positions = [], [], []
    for i, xb in enumerate(bogies, 1):
        coords.append(Coordinate(f"zb{i}", 2400.0, body=f"bogie{i}"))
        if axles == 2:
            coords.append(Coordinate(f"thb{i}", 1800.0, body=f"bogie{i}"))
        offsets = [0.0] if axles == 1 else [1.25, -1.25]
        for off in offsets:
            w = f"w{len(wheelsets) + 1}"
            wheelsets.append(w)
            positions.append(xb + off)
            G = {f"zb{i}": 1.0} if axles == 1 else {f"zb{i}": 1.0, f"thb{i}": off}
            elements.append(Element(f"primary_{w}", G, {w: 1.0},
                                    KelvinVoigt(k=1.2e6, c=2.0e4), "primary"))
        elements.append(Element(f"secondary_b{i}", {f"zb{i}": 1.0, "zc": -1.0, "thc": -xb},
                                {}, KelvinVoigt(k=4.0e5, c=3.0e4), "secondary"))
    points = tuple(OutputPoint(n, {"zc": 1.0, "thc": xi}, xi) for n, xi in POINT_XI.items())
    return VehicleDescription(tuple(coords), tuple(elements), tuple(wheelsets), points,
                              tuple(positions))


THREE = rigid_vehicle([9.0, 0.5, -9.0], axles=1)  # 3 wheelsets, unequal spacing
SIX = rigid_vehicle([12.0, 0.0, -12.0], axles=2)  # 6 wheelsets


@pytest.fixture(scope="module", params=[THREE, SIX], ids=["3 wheelsets", "6 wheelsets"])
def model(request):
    return ComfortModel(request.param)


def test_plant_takes_wheelsets_and_points_from_the_description(model):
    p = model.plant
    desc = THREE if p.nw == 3 else SIX
    assert p.points == tuple(POINT_XI) and p.wheelsets == desc.wheelsets
    np.testing.assert_allclose(p.distances, desc.wheelset_distances, rtol=0, atol=0)
    np.testing.assert_allclose(p.delays(50.0), desc.delays(50.0), rtol=1e-15)
    assert model.closed_form


@pytest.mark.parametrize("speed_kmh", [60.0, 250.0])
def test_exact_frequency_and_pade_agree(model, speed_kmh):
    v = speed_kmh / 3.6
    ew, eu = model.variances(v, LOW)
    fw, fu = model.variances(v, LOW, method="frequency")
    assert rel(ew, fw) < 1e-6 and rel(eu, fu) < 1e-6
    pw, pu = model.variances(v, LOW, method="pade", pade=PadeSettings(order=8, phase_tol=1e-4))
    assert rel(pw, ew) < 1e-4 and rel(pu, eu) < 1e-4
    # the closed form and the Gramian + expm route are two exact routes
    taus = model.plant.delays(v)
    cw, cu = closed_form_variances(model, v, LOW, taus)
    gw, gu = gramian_variances(model, v, LOW, taus)
    assert rel(cw, gw) < 1e-9 and rel(cu, gu) < 1e-9


def test_results_are_keyed_by_the_points(model):
    res = model.nmv(200.0)
    assert list(res.points) == list(POINT_XI)
    assert res["P4"] is res.points["P4"] and res["center"] is res["C"]
    assert res.center == res["C"].nmv
    with pytest.raises(AttributeError, match="no point 'B1'"):
        _ = res.front
    d = json.loads(json.dumps(res.to_dict()))
    assert set(d["points"]) == set(POINT_XI) and "center" in d and "front" not in d
    assert d["points"]["P1"]["nmv"] == pytest.approx(6 * ayd_ss.comfort.model.Z95
                                                      * d["points"]["P1"]["rms"], rel=1e-14)
    f = np.linspace(0.0, 30.0, 3001)
    G = acceleration_psd(model, 200.0, f, weighted=True)
    assert list(G) == list(POINT_XI)
    for name in POINT_XI:  # the PSD integrates to the variance
        var = integrate.simpson(G[name], x=f)
        assert var == pytest.approx(res[name].rms ** 2, rel=2e-3)


def test_symmetric_six_wheelset_vehicle_has_symmetric_ends():
    """Mirror symmetry: running a symmetric vehicle backwards (every delay reversed,
    tau -> tau_max - tau) swaps its points at +xi and -xi."""
    m = ComfortModel(SIX)
    taus = m.plant.delays(40.0)
    a = gramian_variances(m, 40.0, LOW, taus)
    b = gramian_variances(m, 40.0, LOW, taus.max() - taus)
    i1, i4 = list(POINT_XI).index("P1"), list(POINT_XI).index("P4")
    assert a[0][i1] == pytest.approx(b[0][i4], rel=1e-9)
    assert a[1][i4] == pytest.approx(b[1][i1], rel=1e-9)


def test_numpy_chain_equals_python_control_interconnect(model):
    desc = THREE if model.plant.nw == 3 else SIX
    settings = PadeSettings(order=6)
    sys = comfort_chain(desc, 150.0, pade=settings)
    A, B, C, D, states = chain_matrices(model, 150.0 / 3.6, LOW, settings)
    assert sys.output_labels == [f"aw_{p}" for p in POINT_XI] + [f"a_{p}" for p in POINT_XI]
    for mine, theirs in ((A, sys.A), (B, sys.B), (C, sys.C), (D, sys.D)):
        theirs = np.asarray(theirs)
        assert mine.shape == theirs.shape
        assert np.max(np.abs(mine - theirs)) <= 1e-12 * max(np.max(np.abs(mine)), 1e-300)
    assert len(states) == sys.nstates


@pytest.mark.parametrize("taus", [(0.0, 0.03, 0.2, 0.23, 0.4, 0.43),
                                  (0.2, 0.0, 0.43, 0.03, 0.4, 0.23),
                                  (0.0, 0.1, 0.1)])
def test_pade_chain_for_any_number_of_wheelsets_in_any_order(taus):
    """Each tap is e^{-s tau_j} (and s e^{-s tau_j}) in band, whatever the order."""
    A, B, C, D = wheelset_delay_matrices(taus)
    nw = len(taus)
    assert C.shape == (2 * nw, A.shape[0])
    w = 2 * np.pi * np.array([0.5, 5.0, 20.0])
    for wk in w:
        X = np.linalg.solve(1j * wk * np.eye(A.shape[0]) - A, B)
        H = C @ X + D  # inputs eta, eta_dot
        Hz = H[:, 0] + 1j * wk * H[:, 1]
        exact = np.exp(-1j * wk * np.array(taus))
        np.testing.assert_allclose(Hz[:nw], exact, atol=2e-2)
        np.testing.assert_allclose(Hz[nw:], 1j * wk * exact, atol=2e-2 * wk)


class _RateOnly:
    """ORE B176 offered only through the rate protocol (white noise -> eta_dot)."""

    def __init__(self, spec):
        self.spec = spec

    def spatial_psd(self, Omega):
        return self.spec.spatial_psd(Omega)

    def rate_shaping_matrices(self, speed):
        A, B, C, D = self.spec.shaping_matrices(speed)
        return A, B, C[1:], D[1:]


class _MatricesOnly:
    """ORE B176 without shaping_coefficients: the Gramian route must be taken."""

    def __init__(self, spec):
        self.spec = spec

    def spatial_psd(self, Omega):
        return self.spec.spatial_psd(Omega)

    def shaping_matrices(self, speed):
        return self.spec.shaping_matrices(speed)


@pytest.mark.parametrize("veh", [Vehicle(), THREE, SIX], ids=["reference", "3", "6"])
def test_rate_form_equals_displacement_form(veh):
    m = ComfortModel(veh)
    for speed in (30.0, 90.0):
        dw, du = m.variances(speed, LOW)
        rw, ru = m.variances(speed, _RateOnly(LOW))
        assert rel(rw, dw) < 1e-9 and rel(ru, du) < 1e-9
        sw, su = m.variances(speed, _MatricesOnly(LOW))
        assert rel(sw, dw) < 1e-9 and rel(su, du) < 1e-9
    # the Padé chain through the rate form: the same transfer function (P(s) s = s P(s)),
    # another realisation; the large Lyapunov solves agree to ~1e-8
    pw, _ = m.variances(90.0, _RateOnly(LOW), method="pade")
    qw, _ = m.variances(90.0, LOW, method="pade")
    assert rel(pw, qw) < 1e-6
    r = m.plant.rate_form()
    assert r.residual < 1e-12


def test_rate_form_refuses_outputs_that_are_not_accelerations():
    p = Plant.from_description(THREE)
    Da = np.array(p.Da)
    Da[0, 0] += 1.0  # a constant track displacement would now accelerate point P1
    bad = Plant(p.A, p.B, p.Ca, Da, p.points, p.wheelsets, p.distances, p.states)
    with pytest.raises(UnstableSystemError, match="Ca S \\+ Da_z = 0"):
        bad.rate_form()


def test_a_spectrum_with_a_pole_at_the_origin_by_frequency_and_rate_form():
    """S = A_r / Omega^2 (1 / (1 + (Omega/Omc)^2)): non-stationary displacement.

    Rate: eta_dot = V dEta/dx, G_rate(omega) = omega^2 S(omega/V)/V = A_r V^2 Omc^2/V /
    (Omc^2 + (omega/V)^2) ... a first-order filter sqrt(A_r V) V Omc / (s + V Omc)."""

    class OneOverOmega2:
        A_r, oc = 1e-7, 0.8

        def spatial_psd(self, Omega):
            O2 = np.asarray(Omega, dtype=float) ** 2
            return self.A_r / O2 / (1.0 + O2 / self.oc ** 2)

        def rate_shaping_matrices(self, speed):
            a = speed * self.oc
            return (np.array([[-a]]), np.array([[math.sqrt(self.A_r * speed) * a]]),
                    np.array([[1.0]]), np.zeros((1, 1)))

    m = ComfortModel(SIX)
    ew, eu = m.variances(50.0, OneOverOmega2())
    fw, fu = m.variances(50.0, OneOverOmega2(), method="frequency")
    assert rel(ew, fw) < 1e-6 and rel(eu, fu) < 1e-6
    assert m.nmv(180.0, OneOverOmega2()).track_A is None


def test_simulation_is_keyed_by_points_and_shifts_by_the_description():
    from ayd_ss.comfort.simulate import simulate_comfort

    sim = simulate_comfort(150.0, vehicle=THREE, fs=100.0, seed=2, warmup_s=10.0)
    assert list(sim.points) == list(POINT_XI)
    assert sim.info["shifts_m"] == pytest.approx(list(THREE.wheelset_distances))
    h2 = evaluate(THREE, 150.0)
    for name, p in sim.points.items():  # 300 s record: a few percent of scatter
        assert p.rms == pytest.approx(h2[name].rms, rel=0.15)
    with pytest.raises(ValueError, match=r"^weighting='x' is not allowed"):
        simulate_comfort(150.0, weighting="x")


def test_methods_table_drives_the_cli_and_the_optimum(monkeypatch, capsys):
    from ayd_ss.cli import main

    with pytest.raises(SystemExit):
        main(["nmv", "--help"])
    out = capsys.readouterr().out
    for name in METHODS:
        assert name in out
    # a weighting added to the registry is accepted by nmv and optimal_damping alike
    from ayd_ss.weighting import filters

    monkeypatch.setitem(filters.WEIGHTINGS, "en12299_copy", filters.WEIGHTINGS["en12299"])
    a = ayd_ss.optimal_damping(1e7, weighting="en12299_copy", grid_points=7, rtol=0.05)
    b = ayd_ss.optimal_damping(1e7, weighting="en12299", grid_points=7, rtol=0.05)
    assert a.c == b.c and a.nmv == b.nmv
    with pytest.raises(ValueError, match=r"^method='nope' is not allowed"):
        ayd_ss.optimal_damping(1e7, method="nope")


@pytest.mark.parametrize("speed", [1e300, 601.0, -1.0, math.inf])
def test_huge_or_bad_speeds_fail_with_one_line(speed):
    with pytest.raises(ValueError, match=r"^speed_kmh=.* is not allowed: expected a speed in "
                                         r"\(0, 600\] km/h$"):
        ayd_ss.nmv(speed)


def test_track_transfer_error_names_an_existing_option():
    # a dashpot from a wheelset straight to the carbody: rate feed-through
    desc = THREE
    extra = Element("direct", {"zc": 1.0}, {"w1": 1.0}, KelvinVoigt(k=0.0, c=1e4))
    d2 = VehicleDescription(desc.coordinates, desc.elements + (extra,), desc.wheelsets,
                            desc.points, desc.wheelset_positions)
    with pytest.raises(ValueError, match="track_response") as err:
        track_transfer(d2, 100.0)
    assert callable(ComfortModel(d2).track_response)
    assert "\n" not in str(err.value)
    # and that vehicle still runs: no closed form, Gramian route vs frequency integration
    m = ComfortModel(d2)
    assert not m.closed_form
    ew, _ = m.variances(30.0)
    fw, _ = m.variances(30.0, method="frequency")
    assert rel(ew, fw) < 1e-6


def test_clear_caches_keeps_results():
    before = ayd_ss.nmv(250.0).center
    assert ayd_ss.clear_caches() >= 4
    assert ayd_ss.nmv(250.0).center == before


def test_a_trackspectrum_instance_and_a_protocol_object_give_the_same_result():
    spec = TrackSpectrum(A=2e-6, name="x")
    m = ComfortModel(Vehicle())
    a = m.variances(70.0, spec)[0]
    b = m.variances(70.0, _MatricesOnly(spec))[0]
    assert rel(a, b) < 1e-9


def test_every_module_level_cache_is_documented_and_cleared():
    """Every lru_cache of the library is in ``comfort.caches.CACHES`` (so the one table
    documents it and ``clear_caches`` empties it)."""
    import importlib
    import pkgutil

    import ayd_ss
    from ayd_ss.comfort.caches import CACHES

    found = set()
    for m in pkgutil.walk_packages(ayd_ss.__path__, "ayd_ss."):
        if m.name.endswith("__main__") or ".cli" in m.name:
            continue
        mod = importlib.import_module(m.name)
        for name, obj in vars(mod).items():
            if hasattr(obj, "cache_clear") and getattr(obj, "__module__", None) == m.name:
                found.add((m.name, name))
    assert found <= set(CACHES), sorted(found - set(CACHES))
    assert ayd_ss.clear_caches() == len(CACHES)
