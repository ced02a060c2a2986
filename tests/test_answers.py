"""The study's headline numbers, against the chapters' own definitions, and the docs' examples."""
import doctest
import importlib
import pkgutil
from pathlib import Path

import numpy as np
import pytest

import lra_lib
from lra_lib import LRAParameters
from lra_lib.book.answers import ZETA_DAMPED, ZETA_RESONANT, Number, key_numbers
from lra_lib.analysis.closed_forms import three_mass_response


@pytest.fixture(scope="module")
def numbers():
    return key_numbers()


@pytest.mark.slow
def test_every_number_names_its_chapter_and_unit(numbers):
    chapters = {p.stem for p in (Path(lra_lib.__file__).parents[1] / "notebooks").glob("*.md")}
    for name, n in numbers.items():
        assert isinstance(n, Number) and np.isfinite(n.value), name
        assert n.chapter in chapters, (name, n.chapter)
        assert n.label and n.text


@pytest.mark.slow
def test_numbers_against_the_closed_form(numbers):
    # by the draft's model solved by hand (closed_forms), not by the steady state the
    # key numbers are computed with
    p = LRAParameters()
    f = numbers["f_mode"].value
    w = 2 * np.pi * f
    # the mode is the reduced mass's resonance; the skin moves it by under 0.1 %
    assert f == pytest.approx(p.f_n * np.sqrt(1 + p.m1 / p.m2), rel=1e-3)
    cost = {}
    for key, zeta in (("ee_resonant", ZETA_RESONANT), ("ee_damped", ZETA_DAMPED)):
        q = p.replace(zeta=zeta)
        h1, h2, h3 = three_mass_response(q, f)           # per newton of the force pair
        skin = 0.5 * q.b3 * w**2 * abs(h3) ** 2
        source = 0.5 * np.real(1j * w * (h2 - h1))       # f (v_case - v_lra)
        assert numbers[key].value == pytest.approx(float(skin / source), rel=1e-9)
        # a voltage drive at 1 A: V = (R + j w L) + j w Bl^2 (h2 - h1), P = Re(V) / 2
        supply = 0.5 * np.real(q.r_e + 1j * w * q.l_e + 1j * w * q.bl**2 * (h2 - h1))
        cost[zeta] = supply / (q.bl * abs(h3)) ** 2
    assert numbers["same_frequency_ratio"].value == pytest.approx(
        float(cost[ZETA_DAMPED] / cost[ZETA_RESONANT]), rel=1e-9)


def test_the_answers_physics(numbers):
    n = numbers
    # ee scales as 1/zeta at small shares; the K1-independence is exact
    assert n["ee_resonant"].value / n["ee_damped"].value == pytest.approx(100, rel=0.05)
    assert n["ee_k1_spread"].value < 1e-12
    assert abs(n["eta_peak_offset"].value) < 1e-3
    assert n["detuning_draft"].value > n["detuning_real"].value > 1
    assert n["click_damped"].value > n["click_resonant"].value
    assert n["skin_reactance"].value > n["skin_resistance"].value > 0


@pytest.mark.slow
def test_numbers_follow_the_parameters():
    light = key_numbers(LRAParameters(m2=0.1))
    heavy = key_numbers(LRAParameters(m2=0.45))
    # the skin's share goes as 1/M2^2 through the case's velocity
    ratio = light["ee_resonant"].value / heavy["ee_resonant"].value
    assert ratio == pytest.approx((0.45 / 0.1) ** 2, rel=0.1)


def test_text_formats():
    assert Number(0.00125, "-", "x", "q2", 100.0, "%", ".3f").text == "0.125\u00a0%"
    assert Number(151.666, "Hz", "x", "q1", digits=".2f").text == "151.67\u00a0Hz"
    assert Number(9.03e-16, "-", "x", "q4", digits=".0e").text == "9 × 10⁻¹⁶"
    assert Number(4348.2, "-", "x", "q1", digits=",.0f").text == "4,348"


#: Deprecated aliases: their docstrings are their new homes'.
ALIASES = ("lra_lib.study", "lra_lib.answers")


def _modules():
    return sorted(m.name for m in pkgutil.walk_packages(lra_lib.__path__, "lra_lib.")
                  if not m.name.endswith("__main__") and m.name not in ALIASES)


@pytest.mark.slow
@pytest.mark.parametrize("name", _modules())
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0


def test_detuning_cost_is_least_at_the_mode_and_smaller_for_a_broader_resonance():
    from lra_lib.book.answers import detuning_cost
    p = LRAParameters()
    detune = np.array([-0.05, -0.01, 0.0, 0.01, 0.05])
    narrow, q_narrow = detuning_cost(p, "draft", detune)
    broad, q_broad = detuning_cost(p, "g1040003d", detune)
    assert narrow[2] == pytest.approx(1.0, abs=1e-12) and broad[2] == pytest.approx(1.0, abs=1e-12)
    assert q_narrow > 3 * q_broad > 3
    # the narrow resonance: dearer off the mode on both sides, and far dearer than the broad one
    assert np.all(narrow[[0, 1, 3, 4]] > 1) and np.all(narrow[[0, 4]] > 3 * broad[[0, 4]])
    with pytest.raises(ValueError, match="actuator"):
        detuning_cost(p, "ERM", 0.05)


def test_the_fair_non_resonant_rival_keeps_the_lras_damper():
    from lra_lib.book.answers import same_damper

    p = LRAParameters()
    for f_n in (50.0, 1.0):
        q = same_damper(p, f_n)
        assert q.f_n == f_n and q.b1 == pytest.approx(p.b1, rel=1e-12)
        assert q.m1 == p.m1 and q.bl == p.bl and q.r_e == p.r_e


@pytest.mark.slow
def test_the_headline_spread_covers_both_skins(numbers):
    from lra_lib.book.answers import key_ranges

    spread = key_ranges()
    for key in ("ee_resonant", "eta_resonant", "click_resonant", "same_frequency_ratio"):
        low, high = spread[key]
        assert low <= numbers[key].value <= high, key
    # the Kelvin-Voigt skin's headline lies inside too: both skins are in the spread
    assert spread["ee_resonant"][0] <= numbers["ee_resonant_kv"].value <= spread["ee_resonant"][1]
    assert spread["same_frequency_ratio"][0] > 100
