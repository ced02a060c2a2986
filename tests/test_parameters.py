"""Table 1 as a validated dataclass."""
import math

import pytest

from lra_lib import LRAParameters
from lra_lib.parameters import DRAFT_B_SKIN


def test_defaults_are_the_drafts_table_1():
    p = LRAParameters()
    assert p.f_n == 150.0 and p.zeta == 0.01 and p.m1 == 0.005 and p.m2 == 0.225
    assert p.n_contact == 4 and p.k_skin == 300.0
    assert p.b_skin == pytest.approx(1.565, abs=1e-15)   # (0.75 + 2.38) / 2, erratum 2
    assert p.m_skin == pytest.approx(0.01 * 0.005, rel=1e-15)
    # the coil: a vendor model's defaults (parameters.md)
    assert (p.r_e, p.l_e, p.bl) == (8.0, 4e-5, 1.0)


def test_derived_values():
    p = LRAParameters()
    k1 = (2 * math.pi * 150) ** 2 * 0.005          # K1 = omega_n^2 M1
    assert p.k1 == pytest.approx(k1, rel=1e-15)
    assert p.k1 == pytest.approx(4441.3219, rel=1e-7)
    assert p.b1 == pytest.approx(2 * 0.01 * math.sqrt(k1 * 0.005), rel=1e-15)
    assert p.k2 == 1200.0
    assert p.b3 == pytest.approx(4 * DRAFT_B_SKIN, rel=1e-15)
    assert p.m3 == pytest.approx(4 * 5e-5, rel=1e-15)


def test_replace_and_differences():
    p = LRAParameters().replace(n_contact=2, m2=0.18)
    assert p.k2 == 600.0
    assert p.differences() == {"n_contact": (2, 4), "m2": (0.18, 0.225)}
    assert LRAParameters().differences() == {}


def test_replace_unknown_name():
    with pytest.raises(ValueError, match="unknown parameter 'mass'"):
        LRAParameters().replace(mass=1.0)


@pytest.mark.parametrize("name, value, match", [
    ("m1", 0.0, r"m1 must be > 0 kg, got 0.0"),
    ("m2", -0.1, r"m2 must be > 0 kg, got -0.1"),
    ("m_skin", -1e-5, r"m_skin must be > 0 kg"),
    ("f_n", 0.0, r"f_n must be > 0 Hz, got 0.0"),
    ("k_skin", -300.0, r"k_skin must be > 0 N/m, got -300.0"),
    ("zeta", -0.01, r"zeta must be >= 0, got -0.01"),
    ("r_e", 0.0, r"r_e must be > 0 ohm, got 0.0"),
    ("l_e", -1e-5, r"l_e must be > 0 H, got -1e-05"),
    ("bl", 0.0, r"bl must be > 0 N/A, got 0.0"),
    ("b_skin", -1.0, r"b_skin must be >= 0 N s/m, got -1.0"),
    ("n_contact", 0, r"n_contact must be an integer >= 1, got 0"),
    ("n_contact", 2.5, r"n_contact must be an integer >= 1, got 2.5"),
    ("m1", float("nan"), r"m1 must be finite, got nan"),
    ("k_skin", float("inf"), r"k_skin must be finite, got inf"),
    ("zeta", "0.1", r"zeta must be a real number, got '0.1'"),
    ("n_contact", True, r"n_contact must be a real number, got True"),
])
def test_bad_values_are_named(name, value, match):
    with pytest.raises(ValueError, match=match):
        LRAParameters(**{name: value})


def test_zero_damping_is_allowed():
    p = LRAParameters(zeta=0.0, b_skin=0.0)
    assert p.b1 == 0.0 and p.b3 == 0.0


def test_frozen():
    with pytest.raises(AttributeError):
        LRAParameters().m1 = 1.0
