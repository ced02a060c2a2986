"""lra identify: a part's datasheet figures in, an identified actuator and its range out."""

import numpy as np
import pytest

from lra_lib import LRAParameters
from lra_lib.analysis.actuators import STANDARD_GRAVITY, identify
from lra_lib.analysis.identification import (CURVE_RMS_LOG_ERROR, check_part, identify_part,
                                             read_part)
from lra_lib.analysis.steady import steady_state
from lra_lib.elements.networks import jig
from lra_lib.elements.presets import load_actuator
from tests import nbref
from tests.cli import run, run_json

PARTS = nbref.ROOT / "examples" / "parts"
HEADER = """
[part]
name = "P"
voltage_rms = 2.5
f0 = 170.0
resistance = 13.8
jig_mass = 0.1

[assumed]
m1 = [0.0015, 0.001, 0.003]
"""


def _write(tmp_path, text, name="part.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _curve_of(params, f, volts=2.5):
    system = jig(params).system("voltage")
    s = steady_state(system, f, volts * np.sqrt(2))
    return s.amplitude(system.roles.sensor_acceleration) / np.sqrt(2) / STANDARD_GRAVITY


TRUTH = LRAParameters().replace(f_n=165.0, zeta=0.07, bl=0.9, m1=0.0015, r_e=13.8, l_e=1e-4,
                                m_jig=0.1, stroke_limit=1e-3)
F = np.arange(100.0, 245.0, 10.0)


def _synthetic(tmp_path, sigma=0.02, extra=""):
    g = _curve_of(TRUTH, F)
    text = HEADER + f"""
[[set]]
name = "curve"
curve_hz = {list(map(float, F))}
curve_grms = {list(map(float, g))}
curve_sigma_grms = {sigma}
curve_sigma_hz = 0.0
""" + extra
    return _write(tmp_path, text)


def test_a_curve_made_by_the_model_gives_back_its_actuator(tmp_path):
    # the fit recovers f_n, zeta and Bl from the curve alone, at the same moving mass
    fit = identify_part(read_part(_synthetic(tmp_path))).fits["curve"]
    for name in ("f_n", "zeta", "bl"):
        assert getattr(fit.params, name) == pytest.approx(getattr(TRUTH, name), rel=1e-6), name
        lo, hi = fit.interval[name]
        assert lo < getattr(TRUTH, name) < hi
    assert fit.curve_rms_log_error < 1e-6
    assert max(abs(r) for r in fit.residuals["typical curve"]) < 1e-4


@pytest.mark.slow
def test_the_interval_scales_with_the_figures_uncertainty(tmp_path):
    # linear propagation of the reading uncertainty: twice the sigma, twice the width
    narrow = identify_part(read_part(_synthetic(tmp_path, 0.02))).fits["curve"].interval
    wide = identify_part(read_part(_synthetic(tmp_path, 0.04))).fits["curve"].interval
    for name in ("f_n", "zeta", "bl"):
        w1 = np.log(narrow[name][1] / narrow[name][0])
        w2 = np.log(wide[name][1] / wide[name][0])
        assert w2 == pytest.approx(2 * w1, rel=1e-3), name


def test_three_figures_at_f0_give_the_point_identification(tmp_path):
    # the least-squares fit of f0, the acceleration and the current at f0 is the
    # exact solve of lra_lib.analysis.actuators.identify at the same point
    path = _write(tmp_path, HEADER + """
[[set]]
name = "point"
current_rms = 0.145
acceleration_grms = 1.9
""")
    fit = identify_part(read_part(path)).fits["point"]
    point = identify(0.0015, None, 1.9, current_arms=0.145, inductance=1e-4,
                     stroke_limit=1e-3)
    for name in ("f_n", "zeta", "bl"):
        assert getattr(fit.params, name) == pytest.approx(getattr(point, name), rel=1e-7)
    assert fit.predicted["current_arms"] == pytest.approx(0.145, rel=1e-9)


def test_the_moving_mass_is_carried_as_an_ensemble(tmp_path):
    # no figure pins m1: the ensemble refits at its range's ends, and it holds the fit
    fit = identify_part(read_part(_synthetic(tmp_path))).fits["curve"]
    for name in ("f_n", "zeta", "bl"):
        lo, hi = fit.ensemble[name]
        assert lo <= getattr(fit.params, name) <= hi
    assert fit.ensemble["f_n"][1] - fit.ensemble["f_n"][0] > 1.0     # the mode's f_n moves


@pytest.mark.slow
def test_the_g1040003d_fits_its_typical_curve_and_meets_its_lines():
    fit = identify_part(read_part(PARTS / "g1040003d.toml"))
    curve = fit.fits["jinlong_curve"]
    assert curve.curve_rms_log_error <= CURVE_RMS_LOG_ERROR
    assert curve.lines_met
    assert 4.0 < curve.q_total < 6.0                      # sharper than the point's 3.5
    # the two sources for one part part ways: both directions are reported
    assert any("vybronics's 1.5 G" in c for c in fit.conflicts)
    assert any("misses jinlong_curve's typical curve" in c for c in fit.conflicts)
    assert fit.spread["zeta"][0] < curve.params.zeta < fit.spread["zeta"][1]
    vyb = fit.fits["vybronics"]
    assert not vyb.lines_met               # 1.5 G at f0 is under the Jinlong minimum of 1.8
    checked = check_part(fit.part, curve.params)
    assert checked["lines_met"] and checked["curves_met"]


@pytest.mark.slow
def test_identify_writes_an_actuator_that_jig_checks_against_the_part(tmp_path, capsys):
    out = tmp_path / "g.toml"
    plot = tmp_path / "g.png"
    result = run_json(capsys, "identify", str(PARTS / "g1040003d.toml"), "--out", str(out),
                      "--plot", str(plot))
    assert result["chosen"] == "jinlong_curve" and result["actuator_file"] == str(out)
    assert plot.stat().st_size > 10_000
    s = result["sets"]["jinlong_curve"]
    assert s["curve_rms_log_error"] <= CURVE_RMS_LOG_ERROR and s["datasheet_met"]
    lo, hi = s["interval_95"]["zeta"]
    assert lo < s["zeta"] < hi
    assert "m1" in result["not_identified"]
    written = load_actuator(out)
    assert written.values["zeta"] == s["zeta"] and written.values["bl"] == s["bl_n_per_a"]
    checked = run_json(capsys, "jig", "--actuator", str(out), "--part", str(PARTS / "g1040003d.toml"))
    assert checked["datasheet_met"] and checked["curves_met"]
    assert checked["curve_rms_log_error"]["jinlong_curve"] == pytest.approx(
        s["curve_rms_log_error"], rel=1e-9)
    # the other set, on request
    other = run_json(capsys, "identify", str(PARTS / "g1040003d.toml"), "--use", "vybronics")
    assert other["chosen"] == "vybronics"


def test_the_second_part_is_identified_from_three_figures(capsys):
    result = run_json(capsys, "identify", str(PARTS / "vg1040003d.toml"))
    s = result["sets"]["vybronics"]
    assert s["predicted_at_f0"]["current_arms"] == pytest.approx(0.145, rel=1e-6)
    assert s["predicted_at_f0"]["acceleration_grms"] == pytest.approx(1.5, rel=1e-6)
    assert result["conflicts"] == []


@pytest.mark.parametrize("text, message", [
    ("", "has no [part] table"),
    ("[part]\nname='x'\n", "[part] has no voltage_rms"),
    (HEADER.replace("f0 = 170.0", "f0 = -1"), "f0 must be finite and > 0"),
    (HEADER.replace("f0 = 170.0", "f0 = 'high'"), "f0 must be a number"),
    (HEADER + "\n[[set]]\nname = 'a'\ncurve_hz = [1, 2, 3, 4]\n",
     "gives one of curve_hz and curve_grms"),
    (HEADER + "\n[[set]]\nname = 'a'\ncurve_hz = [1, 2, 3]\ncurve_grms = [1, 2, 3]\n",
     "4 points or more"),
    (HEADER + "\n[[set]]\nname = 'a'\ncurve_hz = [4, 3, 2, 1]\ncurve_grms = [1, 2, 3, 4]\n",
     "curve_hz must rise"),
    (HEADER + "\n[[set]]\nname = 'a'\ncurrent_rms = 0.1\n", "needs a typical curve"),
    (HEADER, "has no [[set]]"),
    (HEADER + "\n[[set]]\nname = 'a'\ncurrent_rms = 0.1\nacceleration_grms = 1\ncolour = 1\n",
     "unknown key(s) colour"),
    (HEADER.replace("m1 = [0.0015, 0.001, 0.003]", "m1 = [0.004, 0.001, 0.003]")
     + "\n[[set]]\ncurrent_rms = 0.1\nacceleration_grms = 1\n", "must lie between"),
    ("[part\n", "is not valid TOML"),
])
def test_a_bad_part_file_is_refused_with_its_reason(tmp_path, text, message):
    import re
    with pytest.raises(ValueError, match="part file .*" + re.escape(message)):
        read_part(_write(tmp_path, text))


@pytest.mark.slow
def test_the_command_refuses_what_it_cannot_use(tmp_path, capsys):
    code, out, err = run(capsys, "identify", str(tmp_path / "missing.toml"), ok=False)
    assert code == 2 and err.count("\n") == 1 and "cannot read the part file" in err
    code, out, err = run(capsys, "identify", str(PARTS / "g1040003d.toml"), "--use", "nope", ok=False)
    assert code == 2 and "has no set 'nope'; its sets: jinlong_curve, vybronics" in err
    code, out, err = run(capsys, "identify", str(PARTS / "g1040003d.toml"), "--plot", "x.gif", ok=False)
    assert code == 2 and "must end in .png" in err
    code, out, err = run(capsys, "identify", "part.txt", ok=False)
    assert code == 2 and "give a part file NAME.toml" in err
    # a value the fit gives cannot be set; the jig's own can
    code, out, err = run(capsys, "identify", str(PARTS / "vg1040003d.toml"), "--set",
                         "zeta=0.5", ok=False)
    assert code == 2 and "--set zeta: the fit or the part file gives it" in err
    soft = run_json(capsys, "identify", str(PARTS / "vg1040003d.toml"), "--set", "k_foam=100")
    base = run_json(capsys, "identify", str(PARTS / "vg1040003d.toml"))
    assert soft["sets"]["vybronics"]["zeta"] != base["sets"]["vybronics"]["zeta"]


def test_the_human_table_names_what_is_not_identified(capsys):
    code, out, err = run(capsys, "identify", str(PARTS / "vg1040003d.toml"))
    assert "not identified: m1 held at 0.0015 kg" in out
    assert "95 % interval" in out and "fitting VG1040003D" in err


@pytest.mark.slow
def test_a_curve_made_on_a_rocking_block_gives_back_its_actuator(tmp_path):
    # the curve made with the LRA 7.5 mm above the block's mid-height and the sensor 7.5 mm
    # below, fitted with those heights as the part file's values: the actuator comes back;
    # the heights' range refits at its corners, which brackets the central fit
    from lra_lib.elements.networks import jig_rocking

    truth = TRUTH.replace(lra_height=0.0075, sensor_height=-0.0075)
    system = jig_rocking(truth).system("voltage")
    s = steady_state(system, F, 2.5 * np.sqrt(2))
    g = s.amplitude(system.roles.sensor_acceleration) / np.sqrt(2) / STANDARD_GRAVITY
    assert not np.allclose(g, _curve_of(TRUTH, F), rtol=0.05)      # the rocking shows
    heights = ("lra_height = [0.0075, -0.0075, 0.0075]\n"
               "sensor_height = [-0.0075, -0.0075, 0.0075]\n")
    text = HEADER.replace("[assumed]\n", "[assumed]\n" + heights) + f"""
[[set]]
name = "curve"
curve_hz = {list(map(float, F))}
curve_grms = {list(map(float, g))}
curve_sigma_grms = 0.02
curve_sigma_hz = 0.0
"""
    assert "lra_height" in text
    fit = identify_part(read_part(_write(tmp_path, text))).fits["curve"]
    for name in ("f_n", "zeta", "bl"):
        assert getattr(fit.params, name) == pytest.approx(getattr(truth, name), rel=1e-6), name
        lo, hi = fit.rocking[name]
        assert lo <= getattr(fit.params, name) <= hi
    assert fit.rocking["bl"][1] / fit.rocking["bl"][0] > 1.1       # the heights matter
    # a file without heights fits on the flat jig and has no rocking ensemble
    flat = identify_part(read_part(_synthetic(tmp_path))).fits["curve"]
    assert flat.rocking == {}


def test_heights_out_of_reason_are_refused(tmp_path):
    bad = HEADER.replace("[assumed]\n", "[assumed]\nlra_height = [0.0, -1.0, 0.5]\n")
    with pytest.raises(ValueError, match="within 0.1 m of its mid-height"):
        read_part(_write(tmp_path, bad + "\n[[set]]\ncurrent_rms = 0.1\nacceleration_grms = 1\n"))
    bad = HEADER.replace("[assumed]\n", "[assumed]\nsensor_height = [0.01, 0.0, 0.005]\n")
    with pytest.raises(ValueError, match="must lie between low and high"):
        read_part(_write(tmp_path, bad + "\n[[set]]\ncurrent_rms = 0.1\nacceleration_grms = 1\n"))
