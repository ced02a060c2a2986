"""The headline answers' propagation: central values against the book's key numbers,
the sample's intervals, the inputs each answer includes, and the ERM's per-point
unbalance against motors of their own."""

import numpy as np
import pytest

from lra_lib import erm, networks
from lra_lib.analysis.actuators import actuator
from lra_lib.elements.parameters import LRAParameters
from lra_lib.studies import uncertainty
from lra_lib.studies.sensitivity import evaluate


@pytest.fixture(scope="module")
def answers():
    return uncertainty.headline_answers(n=16)


@pytest.mark.slow
def test_central_values_are_the_books_key_numbers(answers):
    from lra_lib.book.answers import key_numbers

    n = key_numbers()
    pairs = {("draft", "ee"): "ee_resonant", ("kelvin_voigt", "ee"): "ee_resonant_kv",
             ("draft", "supply_to_skin_efficiency"): "eta_resonant",
             ("kelvin_voigt", "supply_to_skin_efficiency"): "eta_resonant_kv",
             ("draft", "click_energy"): "click_resonant", ("g1040003d", "ee"): "real_ee",
             ("g1040003d", "supply_to_skin_efficiency"): "real_eta",
             ("draft", "erm_ratio"): "erm_ratio", ("g1040003d", "erm_ratio"): "real_erm_ratio"}
    for key, name in pairs.items():
        # a click's envelope peak is read on the batch's samples here and on the single
        # event's there: they agree to 1e-4, the steady answers to round-off
        rel = 1e-4 if key[1] == "click_energy" else 1e-9
        assert answers[key].central == pytest.approx(n[name].value, rel=rel), key


def test_every_answer_has_an_ordered_interval_and_its_inputs(answers):
    assert set(answers) == {(c, a) for c in uncertainty.CASES for a in uncertainty.ANSWERS}
    for (case, name), a in answers.items():
        assert 0 < a.least <= a.low < a.high <= a.most, (case, name)
        names = [text.split(":")[0] for text in a.includes]
        assert [d for d, _ in a.dominant] and set(d for d, _ in a.dominant) == set(names)
        indices = [v for _, v in a.dominant]
        assert indices == sorted(indices, reverse=True)
        # the threshold bears on the click alone, the unbalance on the ERM's ratio alone
        assert ("threshold" in names) == (name == "click_energy")
        assert ("unbalance" in names) == (name == "erm_ratio")
        assert ("identification" in names) == (case == "g1040003d")
        if case != "g1040003d":
            assert {"zeta", "r_e", "bl", "m1", "f_n", "k_skin", "b_skin", "n_contact",
                    "m2"} <= set(names)


def test_the_click_spans_both_thresholds(answers):
    # the contactor curve's click is some 36 times the grasp's at the mode: the sample's
    # top reaches past the central (grasp) value by more than the threshold's ratio alone
    from lra_lib.analysis.perception import threshold_displacement

    for case in uncertainty.CASES:
        a = answers[case, "click_energy"]
        ratio = (threshold_displacement(170.0, "contactor")
                 / threshold_displacement(170.0, "grasp")) ** 2
        assert a.most > a.central * ratio / 10 and a.dominant[0][0] == "threshold"


def test_the_erms_unbalance_per_point_is_a_motor_of_its_own():
    motors = erm.calibrated()
    net = networks.draft(actuator("g1040003d", LRAParameters()))
    me = np.array([motors["low"].unbalance, motors["high"].unbalance])
    y = evaluate("g1040003d", {"m2": np.array([0.225, 0.225])}, unbalance=me)
    f = y["mode_hz"][0]
    for k, which in enumerate(("low", "high")):
        assert y["erm_ratio"][k] == pytest.approx(
            float(erm.supply_ratio(motors[which], net, f)), rel=1e-9)


@pytest.mark.slow
def test_identifications_are_the_books_and_the_parts_fits():
    from lra_lib.analysis.identification import identify_part, read_part

    table = uncertainty.identifications()
    assert list(table) == list(uncertainty.IDENTIFICATIONS)
    book = actuator("g1040003d", LRAParameters())
    assert table[uncertainty.IDENTIFICATIONS[0]]["zeta"] == book.zeta
    fit = identify_part(read_part("examples/parts/g1040003d.toml"))
    assert table[uncertainty.IDENTIFICATIONS[0]]["bl"] == pytest.approx(
        fit.fits["jinlong_curve"].params.bl, rel=1e-7)
    assert table["vybronics"]["bl"] == fit.fits["vybronics"].params.bl
    from lra_lib.analysis.actuators import G1040003D_POINT, identify
    assert table[uncertainty.IDENTIFICATIONS[3]]["zeta"] == identify(**G1040003D_POINT).zeta
    # the rocked ones bracket the book's: the sensor reads less with the two on opposite
    # sides, so the curve's fit needs more force constant (and a little less damping)
    opposite, alike = (table[n] for n in uncertainty.IDENTIFICATIONS[1:3])
    assert opposite["zeta"] < book.zeta < alike["zeta"]
    assert alike["bl"] < book.bl < opposite["bl"]
    # they differ: the part's range is carried
    assert len({round(v["zeta"], 6) for v in table.values()}) == 5


def test_refusals():
    with pytest.raises(ValueError, match="power of two"):
        uncertainty.headline_answers(n=10)
    with pytest.raises(ValueError, match="case must be one of"):
        uncertainty.headline_answers(n=8, cases=("wrist",))
