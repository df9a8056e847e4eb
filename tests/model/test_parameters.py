import math
import re
from dataclasses import fields

import pytest

from ayd_ss import VehicleParameters


def test_per_element_values_are_derived_from_the_table():
    p = VehicleParameters()
    # Table 2 gives 4kzb, 4czb per bogie: two wheelsets share it.
    assert p.k_primary == pytest.approx(2.2e6)
    assert p.c_primary == pytest.approx(26.105e3)
    q = p.with_(k_primary_bogie=8.8e6)
    assert q.k_primary == pytest.approx(4.4e6)


def test_wheelset_positions_and_delays():
    p = VehicleParameters()
    assert p.wheelset_positions == pytest.approx((10.78, 8.22, -8.22, -10.78))
    v = 300 / 3.6
    assert p.delays(v) == pytest.approx((0.0, 2.56 / v, 19.0 / v, 21.56 / v))


@pytest.mark.parametrize("field", ["mc", "Jc", "mb", "Jb", "EI", "Lc", "k_primary_bogie"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf])
def test_bad_positive_fields_are_named(field, value):
    with pytest.raises(ValueError, match=rf"^{field}=") as exc:
        VehicleParameters(**{field: value})
    assert "\n" not in str(exc.value)


def test_non_numeric_value_is_refused():
    with pytest.raises(ValueError, match=r"^mc='heavy'"):
        VehicleParameters(mc="heavy")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "changes, name",
    [({"ab": 10.0}, "ab"), ({"ac": 12.5}, "ac\\+ab"), ({"b": 9.6}, "b"), ({"b": 3.8}, "ac\\+b"),
     ({"h": -0.1}, "h"), ({"cm": -1.0}, "cm"), ({"mm": 0.0}, "mm")],
)
def test_bad_geometry_is_refused(changes, name):
    with pytest.raises(ValueError, match=rf"^{name}="):
        VehicleParameters(**changes)


def test_unknown_field_in_with_():
    with pytest.raises(ValueError, match=r"^mass="):
        VehicleParameters().with_(mass=3.0)


def test_frozen():
    with pytest.raises(AttributeError):
        VehicleParameters().mc = 1.0  # type: ignore[misc]


# -- physical ranges ------------------------------------------------------------------------
def test_every_field_has_a_stated_range():
    from ayd_ss.model.parameters import PARAMETER_RANGES

    assert set(PARAMETER_RANGES) == {f.name for f in fields(VehicleParameters)}
    doc = VehicleParameters.__doc__
    for name in PARAMETER_RANGES:
        assert f"``{name}``" in doc  # the Notes table states and justifies it


def _range_cases():
    from ayd_ss.model.parameters import PARAMETER_RANGES

    for name, (lo, hi, _unit) in PARAMETER_RANGES.items():
        yield name, hi * 10.0
        if lo > 0:
            yield name, lo / 10.0


@pytest.mark.parametrize(("field", "value"), list(_range_cases()))
def test_values_outside_the_physical_range_are_refused(field, value):
    # e.g. Jc = 1e-9 kg m^2 gave NMV 44.9 beside a warning; an absurd value is a typing error
    with pytest.raises(ValueError, match=rf"^{field}={re.escape(f'{value:g}')} .*is not allowed: "
                                         r"expected a value in \[") as exc:
        VehicleParameters(**{field: value})
    assert "\n" not in str(exc.value)


def test_the_issue_examples_are_refused():
    with pytest.raises(ValueError, match=r"^Jc=1e-09 kg m\^2 is not allowed: expected a value "
                                         r"in \[1000, 1e\+08\]"):
        VehicleParameters(Jc=1e-9)
    for field, value in (("Jb", 1e-6), ("EI", 1e3), ("mc", 1e9), ("Jc", 1e-3)):
        with pytest.raises(ValueError, match=rf"^{field}="):
            VehicleParameters(**{field: value})


def test_shipped_vehicles_are_inside_the_ranges():
    from ayd_ss import load_vehicle

    for name in ("reference", "manchester"):
        assert isinstance(load_vehicle(name).params, VehicleParameters)
