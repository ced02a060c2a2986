"""Actuator presets are data: TOML files, read back exactly, checked by their parameters."""
import os

import numpy as np
import pytest

from lra_lib import LRAParameters
from lra_lib.analysis.actuators import ACTUATORS, G1040003D_POINT, actuator, identify
from lra_lib.elements.presets import (FIELDS, PRESETS, ActuatorPreset, actuator_names,
                                      load_actuator, preset, preset_text)

from tests.cli import run, run_json


def test_the_shipped_presets_are_files():
    assert actuator_names() == ("draft", "g1040003d") == tuple(ACTUATORS)
    assert {p.stem for p in PRESETS.glob("*.toml")} == set(actuator_names())


def test_the_drafts_preset_is_table_1():
    p = LRAParameters()
    assert preset("draft").values == {k: getattr(p, k) for k in FIELDS}
    assert actuator("draft") == p


@pytest.mark.slow
def test_the_g1040003d_file_is_its_identification():
    # the file holds the fit of the datasheet's jig to the datasheet's own typical curve
    # (lra identify, set jinlong_curve): fitted again here, it must agree to the solver's
    # tolerance; the documented point (1.9 G and another sheet's 145 mA) is not it
    from lra_lib.analysis.identification import identify_part, read_part
    from lra_lib.studies.uncertainty import PART_FILE

    fresh = identify_part(read_part(PART_FILE)).fits["jinlong_curve"].params
    held = preset("g1040003d")
    for key in FIELDS:
        assert held.values[key] == pytest.approx(getattr(fresh, key), rel=1e-7), key
    assert "identify" in held.source and "G1040003D" in held.description
    assert identify(**G1040003D_POINT).zeta != pytest.approx(held.values["zeta"], rel=0.05)


def test_a_preset_is_read_back_exactly(tmp_path):
    values = {"f_n": 1 / 3 * 500, "zeta": np.nextafter(0.1, 1.0), "m1": 1e-3, "bl": 2 ** 0.5}
    path = tmp_path / "mine.toml"
    path.write_text(preset_text(ActuatorPreset("mine", values, 'a "quoted" part', "a\\b")))
    back = load_actuator(path)
    assert back.values == values and back.name == "mine"
    assert back.description == 'a "quoted" part' and back.source == "a\\b"
    assert actuator(str(path)).m1 == 1e-3 and actuator(str(path)).r_e == 8.0


def test_an_actuator_file_through_the_command(capsys, tmp_path):
    mine = tmp_path / "copy.toml"
    mine.write_text((PRESETS / "g1040003d.toml").read_text())
    by_file = run_json(capsys, "steady", "--actuator", str(mine), "--voltage", "2.5")
    by_name = run_json(capsys, "steady", "--actuator", "g1040003d", "--voltage", "2.5")
    assert by_file["ee"] == by_name["ee"] and by_file["params"] == by_name["params"]
    code, _, err = run(capsys, "steady", "--actuator", "glove", ok=False)
    assert code == 2 and "choose from draft, g1040003d, or give an actuator file" in err


@pytest.mark.parametrize("text, match", [
    ("[values]\nzeta = -1.0\n", r"\[values\]: zeta must be >= 0"),
    ("[values]\nk_skin = 300.0\n", "'k_skin' is not a value of an actuator"),
    ("[values]\nm1 = \"heavy\"\n", "m1 must be a number"),
    ("[actuator]\nname = \"x\"\n", r"needs \[actuator\]"),
    ("[values]\nm1 = 0.001\n[coil]\nr_e = 8.0\n", r"unknown section \[coil\]"),
    ("[actuator]\ncolour = \"red\"\n[values]\nm1 = 0.001\n", "unknown key 'colour'"),
    ("[values\n", "not valid TOML"),
])
def test_a_bad_preset_is_refused_naming_the_file(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=f"{path}.*{match}" if "needs" not in match
                       else match):
        load_actuator(path)


def test_a_preset_must_be_a_small_regular_file(tmp_path):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="is not a regular file"):
        load_actuator(fifo)                       # not opened: a FIFO would block
    with pytest.raises(ValueError, match="is not a regular file"):
        load_actuator(tmp_path)
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * (1 << 20) + "\n[values]\nm1 = 0.001\n")
    with pytest.raises(ValueError, match="is more than 1,048,576 bytes"):
        load_actuator(big)
    with pytest.raises(ValueError, match="cannot read the actuator file"):
        load_actuator(tmp_path / "missing.toml")
    bom = tmp_path / "bom.toml"
    bom.write_bytes("\ufeff[values]\nm1 = 0.002\n".encode("utf-8"))
    assert load_actuator(bom).values == {"m1": 0.002}
