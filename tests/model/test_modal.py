import numpy as np
import pytest

from ayd_ss import Vehicle, modal_analysis
from ayd_ss.dampers import Maxwell

PUBLISHED_HZ = {"bounce": 1.17, "pitch": 1.46, "bending": 8.0}  # paper, without dampers


def test_published_frequencies_without_anti_yaw_dampers():
    res = modal_analysis(Vehicle(damper=None))
    for name, f in PUBLISHED_HZ.items():
        assert res[name].frequency_hz == pytest.approx(f, rel=0.01)


def test_frequency_definitions():
    res = modal_analysis(Vehicle())
    for m in res.modes.values():
        lam = m.eigenvalue
        assert m.frequency_hz == pytest.approx(lam.imag / (2 * np.pi))
        assert m.natural_frequency_hz == pytest.approx(abs(lam) / (2 * np.pi))
        assert m.damping_ratio == pytest.approx(-lam.real / abs(lam))
        assert sum(m.participation.values()) == pytest.approx(1.0)


@pytest.mark.parametrize("k, c", [(5e7, 1e6), (1e8, 5e6), (1e6, 1e5), (5e7, 1e4)])
def test_identification_is_one_to_one_and_dominated_by_its_coordinate(k, c):
    res = modal_analysis(Vehicle(damper=Maxwell(k, c)))
    eig = {res[n].eigenvalue for n in res.modes}
    assert len(eig) == 3
    for name, coord in (("bounce", "zc"), ("pitch", "thc"), ("bending", "Tc")):
        part = res[name].participation
        assert part[coord] == max(part[x] for x in ("zc", "thc", "Tc"))


def test_bending_frequency_moves_continuously_with_damping():
    # strongly coupled regime: k = 5e7 N/m, c from 1e4 to 1e7 N s/m
    cs = np.logspace(4, 7, 31)
    f = np.array([modal_analysis(Vehicle(damper=Maxwell(5e7, c)))["bending"].frequency_hz
                  for c in cs])
    assert np.all(np.abs(np.diff(f)) < 0.6)  # no jump to another mode family
    # the dampers stiffen the body: bending rises above 8 Hz between the limits
    assert f.max() > 8.3


def test_limits_in_damping_recover_the_known_systems():
    base = modal_analysis(Vehicle(damper=None))
    weak = modal_analysis(Vehicle(damper=Maxwell(1e7, 1.0)))  # c -> 0: no damper
    for n in base.modes:
        assert weak[n].frequency_hz == pytest.approx(base[n].frequency_hz, rel=1e-4)


def test_repr_html_shows_the_table():
    html = modal_analysis()._repr_html_()
    assert "bounce" in html and "<table" in html and "</table>" in html
