"""Output points of the lateral model: the vertical model's Point objects and checks,
rigid-body kinematics of the carbody, and points read from and written to vehicle files."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ayd_ss import LateralParameters, LateralVehicle, Point, Vehicle, VehicleParameters
from ayd_ss.io.vehicle_file import load_lateral, load_vehicle, save_vehicle
from ayd_ss.lateral.comfort import lateral_plant, lateral_variances

AC = LateralParameters().ac


def _freq_resp(A, B, C, D, w):
    """``C (jw I - A)^-1 B + D`` at each ``w`` (rad/s): (len(w), ny, nu), by direct solves."""
    n = A.shape[0]
    return np.array([C @ np.linalg.solve(1j * wk * np.eye(n) - A, B) + D for wk in w])


# -- rigid-body kinematics -------------------------------------------------------------------
@pytest.mark.parametrize("x", [5.3, -11.7, 13.2])
def test_a_point_accelerates_as_the_centre_plus_x_times_the_yaw_acceleration(x):
    # the carbody is rigid in the lateral plane: a_y(x) = y_c'' + x psi_c''. The yaw
    # acceleration comes from the psi_c state, not from an output row:
    # psi_c''(jw) = (jw)^2 psi_c(jw)
    veh = LateralVehicle(points=[Point("C", 0.0), Point("P", x)])
    sys = veh.system(speed_kmh=200.0)
    A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    w = 2 * np.pi * np.array([0.3, 1.0, 2.7, 8.0, 20.0])
    H = _freq_resp(A, B, C, D, w)
    ipsi = veh.state_names.index("psi_c")
    sel = np.zeros((1, A.shape[0]))
    sel[0, ipsi] = 1.0
    Hpsi = _freq_resp(A, B, sel, np.zeros((1, B.shape[1])), w)[:, 0]
    out = sys.output_labels
    ay_c, ay_p = H[:, out.index("ay_C")], H[:, out.index("ay_P")]
    y_c, y_p = H[:, out.index("y_C")], H[:, out.index("y_P")]
    expected_a = ay_c + x * (-(w ** 2))[:, None] * Hpsi
    np.testing.assert_allclose(ay_p, expected_a, rtol=1e-9, atol=1e-12 * np.abs(ay_p).max())
    np.testing.assert_allclose(y_p, y_c + x * Hpsi, rtol=1e-9, atol=1e-12 * np.abs(y_p).max())


def test_the_track_system_carries_the_points_through_the_delays():
    veh = LateralVehicle(points=[Point("C", 0.0), Point("P", 7.0)])
    tr = veh.track_system(speed_kmh=160.0)
    assert tr.output_labels == ["ay_C", "ay_P", "y_C", "y_P"]
    A, B, C, D = (np.asarray(m) for m in (tr.A, tr.B, tr.C, tr.D))
    w = 2 * np.pi * np.array([0.5, 2.0, 6.0])
    H = _freq_resp(A, B, C, D, w)[:, :, 0]  # response to the alignment eta
    sel = np.zeros((1, A.shape[0]))
    sel[0, tr.state_labels.index("psi_c")] = 1.0
    Hpsi = _freq_resp(A, B, sel, np.zeros((1, 2)), w)[:, 0, 0]
    np.testing.assert_allclose(H[:, 1], H[:, 0] - 7.0 * w ** 2 * Hpsi, rtol=1e-9)


def test_variances_are_quadratic_in_the_position():
    # a(x) = a_C + x psi'' gives var(x) = var(0) + 2 x cov + x^2 var(psi''): the even part
    # (var(x) + var(-x) - 2 var(0)) / x^2 and the odd part (var(x) - var(-x)) / x do not
    # depend on x, for the weighted and the unweighted acceleration alike
    pts = [Point("C", 0.0)] + [Point(f"{s}{i}", sg * x) for i, x in enumerate((4.0, 11.0))
                                for s, sg in (("p", 1.0), ("m", -1.0))]
    var = lateral_variances(LateralVehicle(points=pts), 200.0 / 3.6)
    for k in (0, 1):
        even = [(var[f"p{i}"][k] + var[f"m{i}"][k] - 2 * var["C"][k]) / x ** 2
                for i, x in enumerate((4.0, 11.0))]
        odd = [(var[f"p{i}"][k] - var[f"m{i}"][k]) / x for i, x in enumerate((4.0, 11.0))]
        assert even[0] > 0  # var(psi'') > 0
        assert even[1] == pytest.approx(even[0], rel=1e-9)
        assert odd[1] == pytest.approx(odd[0], rel=1e-9)


def test_the_front_and_rear_are_not_mirror_images_in_motion():
    # the coach is fore-aft symmetric at rest, but the direction of travel breaks the mirror
    # x -> -x (the lateral creepage y'/V - psi is not even in psi, and the leading bogie
    # meets the track first): B1 and B2 differ, by the odd term 4 x cov(a_C, psi'') of
    # the quadratic law above, which is therefore not zero
    var = lateral_variances(LateralVehicle(), 200.0 / 3.6)
    assert abs(var["B2"][0] / var["B1"][0] - 1.0) > 0.05


# -- a custom point where a default one is -----------------------------------------------
def test_a_custom_point_at_ac_is_the_default_b1_exactly():
    default = LateralVehicle()
    custom = LateralVehicle(points=[Point("C", 0.0), Point("pivot_1", AC), Point("B2", -AC)])
    a, b = default.system(speed_kmh=180.0), custom.system(speed_kmh=180.0)
    for m in ("A", "B", "C", "D"):
        assert np.array_equal(getattr(a, m), getattr(b, m))
    assert b.output_labels == ["ay_C", "ay_pivot_1", "ay_B2", "y_C", "y_pivot_1", "y_B2"]
    va, vb = lateral_variances(default, 50.0), lateral_variances(custom, 50.0)
    assert vb["pivot_1"] == va["B1"] and vb["C"] == va["C"] and vb["B2"] == va["B2"]
    # alone, the point has the same output rows as B1
    alone = LateralVehicle(points=[Point("pivot_1", AC)]).system(speed_kmh=180.0)
    sys_c = np.asarray(a.C)
    assert np.array_equal(np.asarray(alone.C), sys_c[[1, 4]])


def test_points_survive_replace_and_pickling():
    import dataclasses
    import pickle

    from ayd_ss.dampers import Maxwell

    veh = LateralVehicle(points=[Point("s", 3.0, "seat")])
    sys = veh.system(speed_kmh=100.0)  # the cached builds are not pickled, but rebuilt
    other = dataclasses.replace(veh, damper=Maxwell(2e7, 1e5))
    assert other.points == veh.points and other.alpha_deg == veh.alpha_deg
    back = pickle.loads(pickle.dumps(veh))
    assert back.points == veh.points
    assert np.array_equal(np.asarray(back.system(speed_kmh=100.0).C), np.asarray(sys.C))


def test_default_points_follow_ac():
    veh = LateralVehicle(LateralParameters(ac=8.0))
    assert [(p.name, p.xi) for p in veh.description.points] == [
        ("C", 0.0), ("B1", 8.0), ("B2", -8.0)]
    assert veh.points is None and veh.point_names == ("C", "B1", "B2")


def test_the_plant_and_the_variances_are_keyed_by_the_point_names():
    veh = LateralVehicle.from_paper(2e7, 4e5, 10.0, points=[Point("seat_3", 3.0),
                                                            Point("door", -12.5, "rear door")])
    assert veh.system(speed_kmh=160.0).output_labels == ["ay_seat_3", "ay_door", "y_seat_3",
                                                         "y_door"]
    assert lateral_plant(veh, 160.0 / 3.6).points == ("seat_3", "door")
    ex = lateral_variances(veh, 160.0 / 3.6)
    pa = lateral_variances(veh, 160.0 / 3.6, method="pade")
    assert list(ex) == list(pa) == ["seat_3", "door"]
    for p in ex:  # two routes: closed form with exact delays; Pade delays and a Lyapunov solve
        np.testing.assert_allclose(ex[p], pa[p], rtol=1e-5)
    with pytest.raises(KeyError, match="'C'"):
        ex["C"]


# -- validation: the vertical model's rules and messages ---------------------------------
BAD = [
    ([Point("C", 0.0), Point("C", 3.0)],
     r"^points\[1\]\.name='C' is not allowed: point names must be unique$"),
    ([Point("C", 0.0), Point("nose", 14.0)],
     r"^points\[1\]\.x_m=14 m is not allowed: expected a position on the carbody, in "
     r"\[-Lc/2, Lc/2\] = \[-13\.2, 13\.2\] m$"),
    ([Point("tail", -13.3)], r"^points\[0\]\.x_m=-13\.3 m is not allowed"),
    ([], r"^points=\[\] is not allowed: expected at least one output point$"),
    ("C", r"^points='C' is not allowed: expected a sequence of Point$"),
    ([("C", 0.0)], r"^points\[0\]=\('C', 0\.0\) is not allowed: expected a Point$"),
]


@pytest.mark.parametrize("points, message", BAD)
def test_bad_points_give_the_vertical_models_one_line_message(points, message):
    for build in (lambda: LateralVehicle(points=points),
                  lambda: LateralVehicle.from_paper(points=points),
                  lambda: Vehicle(points=points)):
        with pytest.raises(ValueError, match=message):
            build()


@pytest.mark.parametrize("x", [math.nan, math.inf, -math.inf])
def test_a_non_finite_position_is_refused(x):
    with pytest.raises(ValueError, match=r"^x_m=-?(nan|inf) is not allowed: expected a finite "
                                         r"number$"):
        Point("p", x)


def test_points_are_checked_against_the_lateral_carbody_length():
    short = LateralParameters(Lc=22.0)  # half 11 m >= ac + ab = 10.78 m
    assert LateralVehicle(short, points=[Point("end", 11.0)]).point_names == ("end",)
    with pytest.raises(ValueError, match=r"^points\[0\]\.x_m=11\.5 m is not allowed: .*"
                                         r"= \[-11, 11\] m$"):
        LateralVehicle(short, points=[Point("end", 11.5)])


def test_the_carbody_length_is_the_vertical_models_and_bounds_the_wheelsets():
    assert LateralParameters().Lc == VehicleParameters().Lc == 26.4
    with pytest.raises(ValueError, match=r"^ac\+ab=10\.78 m is not allowed: the outer "
                                         r"wheelsets must lie within the carbody, "
                                         r"ac\+ab <= Lc/2=10 m$"):
        LateralParameters(Lc=20.0)
    with pytest.raises(ValueError, match=r"^Lc=60 m is not allowed: expected a value in "
                                         r"\[5, 50\] m$"):
        LateralParameters(Lc=60.0)
    # the same rule as the vertical model's
    with pytest.raises(ValueError, match=r"^ac\+ab=10\.78 m is not allowed"):
        VehicleParameters(Lc=20.0)


# -- vehicle files ------------------------------------------------------------------------
def test_a_file_with_points_round_trips_into_the_lateral_model(tmp_path):
    pts = (Point("C", 0.0, "center"), Point("seat_12", 8.25, "seat 12"), Point("end", -12.0))
    vp = VehicleParameters(mc=40000.0, Lc=25.0)
    lat = LateralParameters(mc=40000.0, conicity=0.2, Lc=25.0)
    path = tmp_path / "coach.toml"
    save_vehicle(Vehicle(vp, points=pts), path, lateral=lat)
    text = path.read_text()
    lines = text.splitlines()
    assert lines.count("[[points]]") == 3 and any(ln.startswith("Lc = 25.0") for ln in lines)
    veh = LateralVehicle.from_file(path)
    assert veh.points == pts == load_vehicle(path).points
    assert veh.params == lat == load_lateral(path)
    direct = LateralVehicle(lat, points=pts)
    a, b = veh.system(speed_kmh=200.0), direct.system(speed_kmh=200.0)
    assert a.output_labels == b.output_labels == [
        "ay_C", "ay_seat_12", "ay_end", "y_C", "y_seat_12", "y_end"]
    for m in ("A", "B", "C", "D"):
        assert np.array_equal(getattr(a, m), getattr(b, m))


def test_a_file_without_points_or_length_keeps_the_defaults(tmp_path):
    # files written before the lateral model had points: Lc from [parameters] (Table 2
    # where omitted), the default points
    path = tmp_path / "old.toml"
    path.write_text("[parameters]\nmc = 36000.0\n\n[lateral]\nconicity = 0.25\n")
    veh = LateralVehicle.from_file(path)
    assert veh.params.Lc == 26.4 and veh.params.mc == 36000.0
    assert veh.point_names == ("C", "B1", "B2")
    assert LateralVehicle.from_file("manchester").params.Lc == 25.0  # its [parameters] Lc


def test_a_file_point_off_the_carbody_and_a_contradicting_length_are_refused(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[parameters]\nLc = 24.0\n\n[[points]]\nname = \"nose\"\nx_m = 12.5\n\n"
                    "[lateral]\n")
    with pytest.raises(ValueError, match=r"bad\.toml: points\[0\]\.x_m=12\.5 m is not "
                                         r"allowed: expected a position on the carbody"):
        LateralVehicle.from_file(path)
    path.write_text("[parameters]\nLc = 24.0\n\n[lateral]\nLc = 26.0\n")
    with pytest.raises(ValueError, match=r"bad\.toml: lateral\.Lc=26\.0 is not allowed: it "
                                         r"contradicts the vehicle's Lc=24\.0"):
        LateralVehicle.from_file(path)
