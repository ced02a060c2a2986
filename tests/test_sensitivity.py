"""Sobol' indices: the wiring against a known answer, and physics they must show."""
import json
from pathlib import Path

import numpy as np
import pytest

from lra_lib import sensitivity
from lra_lib.cli import main
from lra_lib.studies.sensitivity import CASES, FACTORS, OUTPUTS, sobol_indices


def test_indices_of_a_known_function(monkeypatch):
    # log10 of each output is one factor, linearly: that factor's indices are 1,
    # every other factor's 0
    def fake(case, values, params=None, report=None, network=None):
        out = {"ee": 10 ** values["m2"],
               "supply_to_skin_efficiency": 10 ** (values["k_skin"] / 1000),
               "click_energy": 10 ** (values["m2"] + values["k_skin"] / 1000)}
        out["mode_hz"] = np.ones_like(values["m2"])
        return out

    monkeypatch.setattr(sensitivity, "evaluate", fake)
    ds = sobol_indices("draft", n=256)
    st = ds["ST"].to_pandas()
    assert st.loc["ee", "m2"] == pytest.approx(1.0, abs=0.05)
    assert st.loc["supply_to_skin_efficiency", "k_skin"] == pytest.approx(1.0, abs=0.05)
    others = st.loc["ee"].drop("m2")
    assert np.all(np.abs(others) < 0.02)
    # two factors adding: their first-order indices share the variance by their ranges
    var_m2 = (0.45 - 0.10) ** 2 / 12
    var_k = (1.2 - 0.3) ** 2 / 12
    s1 = ds["S1"].to_pandas().loc["click_energy"]
    assert s1["m2"] == pytest.approx(var_m2 / (var_m2 + var_k), abs=0.06)
    assert s1["k_skin"] == pytest.approx(var_k / (var_m2 + var_k), abs=0.06)


@pytest.mark.slow
def test_physics_the_indices_must_show():
    real = sobol_indices("g1040003d", n=64).to_dataframe()
    # a force drive knows no coil: the coil's resistance moves ee not at all
    assert real.loc[("ee", "r_e"), "ST"] == 0.0
    draft = sobol_indices("draft", n=64)
    st = draft["ST"].to_pandas()
    # the threshold is per contact and the skin's motion per contact does not
    # depend on how many there are: the click's energy ignores the count
    assert abs(st.loc["click_energy", "n_contact"]) < 0.01
    assert st.loc["ee", "n_contact"] > 0.05
    assert st.loc["ee", "zeta"] == st.loc["ee"].max()


@pytest.mark.slow
def test_the_same_seed_gives_the_same_indices():
    a = sobol_indices("kelvin_voigt", n=16, seed=3)
    b = sobol_indices("kelvin_voigt", n=16, seed=3)
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values)


@pytest.mark.parametrize("kwargs, match", [
    (dict(case="glove"), "case must be one of draft, kelvin_voigt, g1040003d"),
    (dict(n=100), "power of two"),
    (dict(n=4), "power of two >= 8"),
])
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sobol_indices(**kwargs)


def test_every_case_ranges_are_sourced():
    for case, spec in CASES.items():
        for name in spec["factors"]:
            factor = spec.get("ranges", {}).get(name, FACTORS[name])
            assert factor.low < factor.high and factor.source, (case, name)


def test_cli_sensitivity(capsys):
    assert main(["sensitivity", "--case", "g1040003d", "--n", "16", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["outputs"] == list(OUTPUTS)
    assert set(out["indices"]["click_energy"]) == set(CASES["g1040003d"]["factors"])
    assert {"S1", "S1_conf", "ST", "ST_conf"} == set(out["indices"]["ee"]["m2"])
    assert main(["sensitivity", "--n", "100"]) == 2
    assert "power of two" in capsys.readouterr().err


def test_a_network_file_through_the_command(capsys):
    # the four-body file: its actuator takes the study's LRA (the case's actuator
    # factors), its element values are factors of one's own; the skin's and the
    # case's sourced factors are not its parameters and are left out, and said so
    wrist = str(Path(__file__).resolve().parents[1] / "examples" / "wrist.toml")
    assert main(["sensitivity", "--network", wrist, "--range", "wrist.m=0.02:0.2",
                 "--range", "skin_damper.b=geom:2:12", "--n", "8", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["network"] == "wrist"
    assert set(out["indices"]["ee"]) == {"f_n", "zeta", "m1", "r_e", "bl", "wrist.m",
                                         "skin_damper.b"}
    assert set(out["left_out"]) == {"k_skin", "b_skin", "n_contact", "m2"}
    assert out["units"]["wrist.m"] == "kg" and out["units"]["skin_damper.b"] == "N s/m"
    for output in OUTPUTS:
        assert all(np.isfinite(v["ST"]) for v in out["indices"][output].values())
    # the damper the skin's energy is counted on moves ee more than the wrist's mass
    ee = out["indices"]["ee"]
    assert ee["skin_damper.b"]["ST"] > ee["wrist.m"]["ST"]


@pytest.mark.parametrize("args, match", [
    (["--set", "zeta=0.05"], "zeta is varied (its range) and set with --set or --zeta"),
    (["--range", "k_foam=1:2"], "network 'draft' has no parameter 'k_foam'"),
    (["--range", "m2=0.1:0.4", "--set", "case.m=0.2"], "m2 and case.m both set case.m"),
    (["--range", "frequency=100:200"], "frequency is the drive's"),
])
def test_the_command_refuses_what_the_sample_would_override(capsys, args, match):
    assert main(["sensitivity", "--n", "8", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0], err
