"""The operating point: the one conversion of user input (speeds, track, weighting) at the
public edge, and nothing checked again below it."""

import dataclasses
import math
import re
import sys

import numpy as np
import pytest
import xarray  # noqa: F401 - imported by the first sweep: at collection, not in a test

import ayd_ss
from ayd_ss import _units
from ayd_ss.comfort.batched import nmv_many, nmv_many_result
from ayd_ss.comfort.grid import grid_variances
from ayd_ss.comfort.model import ComfortModel
from ayd_ss.comfort.operating_point import OperatingPoint
from ayd_ss.excitation.track import TrackSpectrum
from ayd_ss.lateral.comfort import lateral_comfort
from ayd_ss.studies.design_map import design_map
from ayd_ss.studies.design_optimum import optimal_design
from ayd_ss.studies.optimum import optimal_damping
from ayd_ss.studies.sweep import sweep

MESSAGE = "is not allowed: expected a speed in (0, 600] km/h"


def _units_message(fn, value, name):
    with pytest.raises(ValueError) as exc:
        fn(value, name)
    return str(exc.value)


# -- the constructors check exactly as ayd_ss._units does --------------------------------

@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, 700.0, "fast", None])
def test_from_kmh_of_one_speed_gives_the_message_of_kmh_to_ms(value):
    expected = _units_message(_units.kmh_to_ms, value, "speed_kmh")
    assert expected.startswith(f"speed_kmh={value!r} ")
    with pytest.raises(ValueError) as exc:
        OperatingPoint.from_kmh(value)
    assert str(exc.value) == expected and "\n" not in expected


@pytest.mark.parametrize("values", [[100.0, 700.0], [0.0], [-1.0, 50.0], [math.nan],
                                    [[100.0, 200.0]], []])
def test_from_kmh_of_many_speeds_gives_the_message_of_speeds_kmh_to_ms(values):
    expected = _units_message(_units.speeds_kmh_to_ms, values, "speeds_kmh")
    with pytest.raises(ValueError) as exc:
        OperatingPoint.from_kmh(values)
    assert str(exc.value) == expected and "\n" not in expected


@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, 700.0 / 3.6])
def test_from_ms_gives_the_messages_of_speed_ms_and_speeds_ms(value):
    with pytest.raises(ValueError) as exc:
        OperatingPoint.from_ms(value)
    assert str(exc.value) == _units_message(_units.speed_ms, value, "speed")
    with pytest.raises(ValueError) as exc:
        OperatingPoint.from_ms([50.0, value])
    assert str(exc.value) == _units_message(_units.speeds_ms, [50.0, value], "speeds")


def test_the_bound_itself_and_the_unit_conversion():
    op = OperatingPoint.from_kmh(600.0)
    assert op.speeds.tolist() == [600.0 / 3.6] and op.speeds_kmh.tolist() == [600.0]
    # m/s are kept as given, km/h divided by 3.6 (the definition of the unit)
    assert OperatingPoint.from_ms([10.0, 50.0]).speeds.tolist() == [10.0, 50.0]
    assert OperatingPoint.from_kmh([36.0, 360.0]).speeds.tolist() == [10.0, 100.0]


def test_one_refuses_a_sequence_in_the_one_speed_message():
    with pytest.raises(ValueError, match=r"^speed_kmh=\[100\.0, 200\.0\] " + re.escape(MESSAGE)):
        OperatingPoint.from_kmh([100.0, 200.0], one=True)


@pytest.mark.parametrize("bad", ["medium", -1.0, math.nan, None])
def test_a_bad_track_names_the_parameter(bad):
    with pytest.raises(ValueError, match=r"^track=.* is not allowed: expected"):
        OperatingPoint.from_kmh(300.0, track=bad)


@pytest.mark.parametrize("bad", ["en-12299", "", 3])
def test_a_bad_weighting_names_the_parameter(bad):
    with pytest.raises(ValueError, match=rf"^weighting={re.escape(repr(bad))} is not allowed: "
                       "expected one of 'en12299'"):
        OperatingPoint.from_ms(50.0, weighting=bad)


def test_the_track_is_resolved_once():
    assert OperatingPoint.from_kmh(300.0).spectrum is OperatingPoint.from_kmh(200.0).spectrum
    spec = TrackSpectrum(A=2e-7)
    op = OperatingPoint.from_kmh(300.0, track=spec)
    assert op.spectrum is spec and op.A == 2e-7  # a resolved spectrum is taken as it is
    assert OperatingPoint.from_kmh(300.0, track=3e-7).A == 3e-7
    fra = ayd_ss.fra_spectrum(4)
    assert OperatingPoint.from_kmh(300.0, track=fra).A is None  # no ORE coefficient


# -- frozen and read-only -----------------------------------------------------------------

def test_the_point_is_frozen_and_its_speeds_read_only():
    op = OperatingPoint.from_kmh([100.0, 200.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        op.speeds = np.array([1.0])
    with pytest.raises(ValueError, match="read-only"):
        op.speeds[0] = 1.0
    one = OperatingPoint.from_kmh(100.0)
    with pytest.raises(ValueError, match="read-only"):
        one.speeds[0] = 1.0
    for part in (op[1:], op[1], op[[0, 1]]):  # a view, a scalar, a copy
        assert not part.speeds.flags.writeable and part.weighting == op.weighting
    assert op[-1].speeds.tolist() == [200.0 / 3.6]


def test_the_callers_array_is_neither_frozen_nor_shared():
    given = np.array([10.0, 20.0])
    op = OperatingPoint.from_ms(given)
    given[0] = 99.0  # the caller's array stays writeable; the point keeps its value
    assert op.speeds.tolist() == [10.0, 20.0]


# -- a result from a point is the result of the plain arguments ---------------------------

def test_results_from_a_point_equal_those_of_the_plain_arguments():
    op = OperatingPoint.from_kmh(250.0, track="high")
    a, b = ayd_ss.nmv(op, c=2e5), ayd_ss.nmv(250.0, c=2e5, track="high")
    assert a.to_dict() == b.to_dict()
    m = ComfortModel(ayd_ss.Vehicle())
    assert m.nmv(op).to_dict() == m.nmv(250.0, "high").to_dict()
    assert (ayd_ss.evaluate(ayd_ss.Vehicle(), op).to_dict()
            == ayd_ss.evaluate(ayd_ss.Vehicle(), 250.0, track="high").to_dict())
    ms = OperatingPoint.from_ms([30.0, 60.0], track="high")
    for x, y in zip(m.variances_batch(ms), m.variances_batch([30.0, 60.0], "high")):
        assert np.array_equal(x, y)
    one = OperatingPoint.from_ms(60.0, track="high")
    for x, y in zip(m.variances(one), m.variances(60.0, "high")):
        assert np.array_equal(x, y)
    f = np.array([0.5, 2.0, 8.0])
    assert np.array_equal(m.psd(f, one, weighted=True), m.psd(f, 60.0, "high", weighted=True))
    g1 = ayd_ss.nmv_gradient(op, wrt=("c",))
    g2 = ayd_ss.nmv_gradient(250.0, wrt=("c",), track="high")
    assert np.array_equal(g1.d_nmv, g2.d_nmv) and np.array_equal(g1.nmv, g2.nmv)


def test_a_point_with_a_track_or_weighting_beside_it_is_refused():
    op = OperatingPoint.from_kmh(250.0)
    with pytest.raises(ValueError, match="^track='high' is not allowed with an OperatingPoint"):
        ayd_ss.nmv(op, track="high")
    with pytest.raises(ValueError, match="^weighting='sperling' is not allowed with an "):
        ayd_ss.evaluate(ayd_ss.Vehicle(), op, weighting="sperling")
    m = ComfortModel(ayd_ss.Vehicle(), weighting="sperling")
    with pytest.raises(ValueError, match="of weighting 'sperling'"):
        m.nmv(op)  # the point's weighting is not the model's
    with pytest.raises(ValueError, match="one speed"):
        ayd_ss.nmv(OperatingPoint.from_kmh([100.0, 200.0]))


def test_the_weighting_of_the_point_reaches_the_result():
    op = OperatingPoint.from_kmh(200.0, weighting="sperling")
    res = ayd_ss.nmv(op)
    assert res.weighting == "sperling"
    vw, _ = ComfortModel(ayd_ss.Vehicle(), weighting="sperling").variances(200 / 3.6)
    assert res.rms["C"] == math.sqrt(vw[0])


# -- each public entry converts once, nothing below converts again ------------------------

class _Counter:
    """Counts the speed checks of ayd_ss._units wherever a module imported them, and the
    operating-point constructors."""

    CHECKS = ("kmh_to_ms", "speeds_kmh_to_ms", "speed_ms", "speeds_ms")

    def __init__(self, monkeypatch):
        self.checks: list[str] = []
        self.points = 0
        originals = {n: getattr(_units, n) for n in self.CHECKS}
        for mod in [m for k, m in list(sys.modules.items()) if k.startswith("ayd_ss")]:
            for name, fn in originals.items():
                if getattr(mod, name, None) is fn:
                    monkeypatch.setattr(mod, name, self._wrap(name, fn))
        for name in ("from_kmh", "from_ms"):
            fn = getattr(OperatingPoint, name).__func__
            monkeypatch.setattr(OperatingPoint, name, classmethod(self._count_point(fn)))

    def _wrap(self, name, fn):
        def wrapped(*args, **kwargs):
            self.checks.append(name)
            return fn(*args, **kwargs)
        return wrapped

    def _count_point(self, fn):
        def wrapped(cls, *args, **kwargs):
            self.points += 1
            return fn(cls, *args, **kwargs)
        return wrapped

    def reset(self):
        self.checks.clear()
        self.points = 0


def _entries():
    m = ComfortModel(ayd_ss.Vehicle())
    return {
        "nmv": lambda: ayd_ss.nmv(300.0),
        "nmv_pade": lambda: ayd_ss.nmv(300.0, method="pade"),
        "evaluate": lambda: ayd_ss.evaluate(ayd_ss.Vehicle(), 300.0, track="high"),
        "ComfortModel.nmv": lambda: m.nmv(300.0),
        "ComfortModel.variances": lambda: m.variances(80.0),
        "ComfortModel.variances_batch": lambda: m.variances_batch([40.0, 80.0]),
        "ComfortModel.psd": lambda: m.psd([1.0, 2.0], 80.0),
        "nmv_many": lambda: nmv_many([[200.0, 300.0]], k=[[1e7], [2e7]],
                                     anti_yaw=[[True], [False]]),
        "nmv_many_result": lambda: nmv_many_result(300.0, k=[1e7, 2e7]),
        "nmv_many_fra": lambda: nmv_many(300.0, k=[1e7], track=ayd_ss.fra_spectrum(4)),
        "grid_variances": lambda: grid_variances(None, [30.0, 60.0], [1e7, 2e7], [5e5, 5e5],
                                                 np.radians([10.0, 10.0])),
        "sweep": lambda: sweep([200.0, 300.0], k=[1e7], c=[5e5, 1e6], jobs=1),
        "sweep_psd": lambda: sweep([200.0], k=[1e7], c=[5e5], psd_f_hz=[1.0], jobs=1,
                                   method="pade"),
        "design_map": lambda: design_map([1e7], [5e5], speed_kmh=300.0, max_speed_kmh=150.0,
                                         step_kmh=50.0),
        "optimal_design": lambda: optimal_design(vary=("c",), k=1e7, speeds_kmh=[200.0, 300.0]),
        "optimal_damping": lambda: optimal_damping(k=1e7, speed_kmh=300.0, grid_points=5,
                                                   rtol=0.2),
        "nmv_gradient": lambda: ayd_ss.nmv_gradient(300.0, wrt=("c",)),
        "equivalent_linear": lambda: ayd_ss.evaluate(
            ayd_ss.Vehicle(damper=ayd_ss.BlowOffDamper(1e7, 5e5, 5e4, 0.05)), 250.0),
        "acceleration_psd": lambda: ayd_ss.acceleration_psd(ayd_ss.Vehicle(), 300.0, [1.0]),
        "lateral_comfort": lambda: lateral_comfort(200.0),
    }


ENTRIES = list(_entries())


@pytest.mark.parametrize("entry", ENTRIES)
def test_each_public_entry_converts_its_input_once(entry, monkeypatch):
    call = _entries()[entry]
    counter = _Counter(monkeypatch)
    call()
    assert len(counter.checks) == 1, counter.checks
    # one operating point from user input (the lateral system's speed goes through the
    # vertical point's speeds)
    assert counter.points == 1


def test_the_counter_sees_a_second_conversion(monkeypatch):
    """The spy of the test above can fail: converting the speed again is counted."""
    counter = _Counter(monkeypatch)
    from ayd_ss.comfort import operating_point

    op = OperatingPoint.from_kmh(300.0)
    operating_point.kmh_to_ms(300.0)
    assert op.speeds.size == 1 and counter.checks == ["kmh_to_ms", "kmh_to_ms"]
    assert counter.points == 1


def test_below_the_edge_nothing_is_checked(monkeypatch):
    """The methods, the kernel and the fallbacks take the point: no speed check, no
    operating-point constructor, even for a speed the edge would refuse."""
    m = ComfortModel(ayd_ss.Vehicle())
    ok = OperatingPoint.from_ms([40.0, 80.0])
    counter = _Counter(monkeypatch)
    for method in ("exact", "pade"):
        m.variances_at(ok, method)
    ComfortModel(ayd_ss.Vehicle(damper=None)).variances_at(ok[1:], "frequency")  # (slow)
    m.result_at(ok[1:])
    assert counter.checks == [] and counter.points == 0


def test_lateral_comfort_has_the_one_speed_bound():
    """Lateral comfort took any positive speed: now (0, 600] km/h, the one message."""
    from ayd_ss.lateral import LateralVehicle
    from ayd_ss.lateral.comfort import lateral_variances

    with pytest.raises(ValueError, match=r"^speed_kmh=700\.0 " + re.escape(MESSAGE) + "$"):
        lateral_comfort(700.0)
    expected = _units_message(_units.speed_ms, 700 / 3.6, "speed")
    with pytest.raises(ValueError) as exc:
        lateral_variances(LateralVehicle(), 700 / 3.6)
    assert str(exc.value) == expected
