"""Optimal anti-yaw damping and Table 3: each optimum checked by independent NMV evaluations."""

import csv

import pytest

from ayd_ss import nmv
from ayd_ss._validation import ConvergenceError
from ayd_ss.studies.optimum import optimal_damping, table3


def _nmv(point, k, c, speed=300.0, alpha=10.0):
    return nmv(speed, k=k, c=c, alpha_deg=alpha)[point].nmv


@pytest.fixture(scope="module")
def table():
    return table3()


def test_table_has_nine_rows_in_order(table):
    assert [(r.k, r.point) for r in table.rows] == [
        (k, p) for k in (5e6, 1e7, 5e7) for p in ("C", "B1", "B2")]
    assert all(isinstance(r.c, float) and isinstance(r.nmv, float) for r in table.rows)


def test_each_optimum_is_a_true_minimum(table):
    for r in table.rows:
        here = _nmv(r.point, r.k, r.c)
        assert here == pytest.approx(r.nmv, rel=1e-10)
        assert _nmv(r.point, r.k, 0.8 * r.c) > here
        assert _nmv(r.point, r.k, 1.25 * r.c) > here


def test_optimum_converged_to_one_percent_in_c(table):
    # If c were off by more than ~1 %, one of the neighbours 1 % away would be lower.
    for r in table.rows:
        here = _nmv(r.point, r.k, r.c)
        assert _nmv(r.point, r.k, 1.01 * r.c) >= here
        assert _nmv(r.point, r.k, r.c / 1.01) >= here


def test_reduction_is_against_the_vehicle_without_dampers(table):
    base = nmv(300.0, anti_yaw=False)
    for r in table.rows:
        assert r.nmv_no_ayd == pytest.approx(base[r.point].nmv, rel=1e-12)
        assert r.reduction_percent == pytest.approx(
            100 * (1 - r.nmv / base[r.point].nmv), rel=1e-12)


def test_trends_of_the_paper(table):
    # Section 6: a stiffer damper needs more damping and reaches a lower NMV.
    for p in ("C", "B1", "B2"):
        rows = [r for r in table.rows if r.point == p]
        assert rows[0].c < rows[1].c < rows[2].c
        assert rows[0].nmv > rows[1].nmv > rows[2].nmv


def test_single_call_matches_table(table):
    opt = optimal_damping(1e7, point="rear")  # an alias: the result names the point B2
    row = next(r for r in table.rows if r.k == 1e7 and r.point == "B2")
    assert opt.point == "B2"
    assert opt.c == pytest.approx(row.c, rel=1e-9)
    # another operating point moves the optimum
    other = optimal_damping(1e7, point="rear", speed_kmh=200.0, alpha_deg=5.0)
    assert other.speed_kmh == 200.0 and abs(other.c / opt.c - 1) > 0.01


def test_csv_and_markdown(table, tmp_path):
    path = table.to_csv(tmp_path / "t3.csv")
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 9
    assert float(rows[4]["c_opt_Ns_per_m"]) == table.rows[4].c
    md = table.to_markdown()
    assert md.count("\n| ") == 9 + 1  # header + nine rows (separator starts with "|---")


def test_optimum_on_a_bound_is_an_error():
    with pytest.raises(ConvergenceError, match="do not bracket the optimum"):
        optimal_damping(5e6, bounds=(1e6, 1e7))


@pytest.mark.parametrize("kw, msg", [
    (dict(k=-1.0), "k=-1 N/m is not allowed"),
    (dict(k=1e7, point="middle"), "point='middle' is not allowed"),
    (dict(k=1e7, bounds=(1e6, 1e5)), "bounds=(1000000.0, 100000.0) is not allowed"),
    (dict(k=1e7, alpha_deg=100.0), "alpha_deg=100 deg is not allowed"),
    (dict(k=1e7, speed_kmh=0.0), "speed_kmh=0.0 is not allowed: expected a speed in (0, 600] km/h"),
])
def test_bad_input_is_one_line(kw, msg):
    with pytest.raises(ValueError) as info:
        optimal_damping(**kw)
    assert msg in str(info.value) and "\n" not in str(info.value)
