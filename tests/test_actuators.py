"""A real LRA identified from its datasheet, checked against physics it was not fitted to."""
import json
from pathlib import Path

import numpy as np
import pytest

from lra_lib import LRAParameters, energy_ledger, networks
from lra_lib.analysis.actuators import (G1040003D, G1040003D_POINT, STANDARD_GRAVITY,
                               actuator, datasheet_check, envelope, identify, jig_report)
from lra_lib.cli import main
from lra_lib.analysis.drives import time_grid
from lra_lib.analysis.model import modes
from lra_lib.analysis.simulate import simulate
from lra_lib.analysis.steady import steady_state


@pytest.fixture(scope="module")
def real():
    return actuator("g1040003d")


@pytest.fixture(scope="module")
def report(real):
    return jig_report(real, G1040003D.voltage_rms, G1040003D.f0)


def test_identified_point_holds_in_the_time_domain():
    # The identification fits the steady state; a simulation is another method.
    # Driven at f0 with the rated voltage until steady, the accelerometer's rms
    # acceleration and the coil's rms current over the last 20 periods are the
    # documented point's targets (1.9 G, 145 mA) ...
    real = identify(**G1040003D_POINT)
    system = networks.jig(real).system("voltage")
    f0, v = G1040003D.f0, G1040003D.voltage_rms
    t = time_grid(0.6, 1e-5)
    traj = simulate(system, t, v * np.sqrt(2) * np.sin(2 * np.pi * f0 * t))
    last = t > t[-1] - 20 / f0
    a_rms = np.sqrt(np.mean(traj["a_block_sensor"][last] ** 2)) / STANDARD_GRAVITY
    assert a_rms == pytest.approx(G1040003D_POINT["acceleration_grms"], rel=2e-3)
    i_rms = np.sqrt(np.mean(traj["current"][last] ** 2))
    assert i_rms == pytest.approx(G1040003D_POINT["current_arms"], rel=2e-3)
    # ... and left to ring, the stroke's envelope decays as a mode of quality
    # Q_total: its amplitude falls by exp(-pi n / Q) in n periods
    ring = simulate(system, t, np.where(t < 0.3, v * np.sqrt(2) * np.sin(2 * np.pi * f0 * t),
                                        0.0))
    x = np.abs(ring["stroke"])
    f_mode = modes(system).lra_frequency_hz
    def peak_after(t0):
        sel = (t >= t0) & (t < t0 + 1 / f_mode)
        return x[sel].max()
    n = 5
    q = np.pi * n / np.log(peak_after(0.305) / peak_after(0.305 + n / f_mode))
    assert q == pytest.approx(jig_report(real, v, f0).q_total, rel=0.03)


def test_every_datasheet_line_is_met(real):
    rows = datasheet_check(real)
    assert len(rows) >= 8
    assert all(r["met"] for r in rows), [r for r in rows if not r["met"]]


def test_rise_and_fall_follow_the_modes_time_constant(real, report):
    # A single resonance's envelope at its mode is 1 - exp(-t/tau) switched
    # on and exp(-t/tau) switched off, tau = 2Q/omega: 50 % at tau ln 2,
    # 10 % at tau ln 10. The report measures them from a simulation.
    tau = 2 * report.q_total / (2 * np.pi * report.mode_hz)
    assert report.half_rise_time == pytest.approx(tau * np.log(2), rel=0.03)
    assert report.fall_time == pytest.approx(tau * np.log(10), rel=0.03)


def _effective_mass(p):
    """The block's mass at the LRA's point, from its dimensions: M / (1 + d^2 M / I)."""
    inertia = p.m_jig * (p.jig_length**2 + p.jig_thickness**2) / 12
    return p.m_jig / (1 + p.jig_arm**2 * p.m_jig / inertia)


def test_momentum_ties_the_accelerometers_reading_to_the_stroke(real, report):
    # The actuator's force is internal to the LRA and the block: away from the
    # foam's modes, momentum m1 x1 + M x_c ~ 0 and angular momentum about the
    # block's centre m1 d x1 + I theta ~ 0, so the LRA's point moves
    # x_c + d theta = -m1 x1 / M_eff and m1 |stroke| ~ (M_eff + m1) |a| / omega^2.
    w = 2 * np.pi * report.frequency
    a_peak = report.acceleration_grms * STANDARD_GRAVITY * np.sqrt(2)
    predicted = (_effective_mass(real) + real.m1) * a_peak / w**2 / real.m1
    assert report.stroke_peak == pytest.approx(predicted, rel=0.01)


def test_the_accelerometer_reads_the_turning_block(real):
    # parameters.md: for d = 39.5 mm the effective mass is about 37.5 g, and the
    # accelerometer reads about 2.7 times the block's translational acceleration
    net = networks.jig(real).with_drive("voltage")
    assert float(net.effective_mass("block.lra")) == pytest.approx(0.0375, rel=2e-3)
    assert float(net.effective_mass("block.lra")) == pytest.approx(_effective_mass(real),
                                                                   rel=1e-12)
    s = steady_state(net.system(), G1040003D.f0)
    ratio = float(s.amplitude("a_block_sensor") / s.amplitude("a_block"))
    expected = 1 + real.jig_arm**2 * real.m_jig / real.i_jig
    assert expected == pytest.approx(2.66, abs=0.01)
    assert ratio == pytest.approx(expected, rel=2e-3)   # the foam's modes are 20x below


def test_a_centred_lra_makes_the_block_only_translate(real):
    # jig_arm = 0: the rotation is not driven, the accelerometer reads the centre,
    # and the mode is the two-mass one on the whole 100 g
    p = real.replace(jig_arm=0.0)
    s = steady_state(networks.jig(p).system("voltage"), G1040003D.f0)
    np.testing.assert_allclose(s.amplitude("a_block_sensor"), s.amplitude("a_block"),
                               rtol=1e-12)
    assert float(s.amplitude("theta_block")) == 0.0
    f = modes(networks.jig(p).system("force")).lra_frequency_hz
    assert f == pytest.approx(p.f_n * np.sqrt(1 + p.m1 / p.m_jig), rel=5e-3)


def test_the_response_has_the_shape_of_an_lra_on_the_jig(real):
    # one broad peak at the mode, falling away on both sides across 100-250 Hz
    f = np.linspace(100.0, 250.0, 301)
    a = steady_state(networks.jig(real).system("voltage"), f,
                     2.5 * np.sqrt(2)).amplitude("a_block_sensor")
    peak = int(np.argmax(a))
    assert abs(f[peak] - G1040003D.f0) <= 5.0
    assert np.all(np.diff(a[:peak]) > 0) and np.all(np.diff(a[peak:]) < 0)


def test_the_jig_ledger_closes_under_voltage_drive(real):
    system = networks.jig(real).system("voltage")
    t = time_grid(0.1, 2e-5)
    u = 2.5 * np.sqrt(2) * np.sin(2 * np.pi * 170.0 * t)
    led = energy_ledger(simulate(system, t, u))
    assert led.relative_residual < 1e-11


def test_the_draft_lra_is_far_narrower(real):
    draft = jig_report(LRAParameters(), 2.5)
    assert draft.q_total > 3 * jig_report(real, 2.5).q_total
    assert draft.half_rise_time > G1040003D.rise_max and draft.fall_time > G1040003D.fall_max


def test_envelope_of_a_known_burst():
    dt, f = 1e-5, 170.0
    t = time_grid(0.4, dt)
    amplitude = np.where((t > 0.1) & (t < 0.3), 1.0, 0.0)
    env = envelope(amplitude * np.sin(2 * np.pi * f * t), dt, f)
    middle = (t > 0.15) & (t < 0.25)
    np.testing.assert_allclose(env[middle], 1.0, atol=1e-3)
    assert env[t < 0.05].max() < 1e-2 and env[t > 0.35].max() < 1e-2


@pytest.mark.parametrize("kwargs, match", [
    (dict(m1=0.0015, q_total=0.5, acceleration_grms=1.9), "raise m1 or Q"),
    (dict(m1=0.0015, q_total=None, acceleration_grms=1.9, current_arms=0.19),
     "no positive mechanical damping"),
    (dict(m1=0.0015, q_total=None, acceleration_grms=1.9), "exactly one of"),
    (dict(m1=0.0015, q_total=4.0, acceleration_grms=1.9, current_arms=0.145), "exactly one of"),
    (dict(m1=0.0015, q_total=None, acceleration_grms=-1.0, current_arms=0.145),
     "acceleration_grms must be finite and > 0"),
    (dict(m1=0.0015, q_total=None, acceleration_grms=1.9, current_arms=float("nan")),
     "current_arms must be finite and > 0"),
])
def test_impossible_targets_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        identify(**kwargs)


def test_actuator_presets_change_only_the_actuator():
    p = LRAParameters(m2=0.3, n_contact=2, k_foam=300.0)
    real = actuator("g1040003d", p)
    for name in LRAParameters.field_names():
        group = LRAParameters.describe(name)["group"]
        if group != "actuator":
            assert getattr(real, name) == getattr(p, name), name
    assert real.r_e != p.r_e and real.m1 != p.m1
    # a preset is data, identified once on the datasheet's jig: the rest of the
    # parameters (a foam of one's own here) does not change it
    assert all(getattr(real, k) == getattr(actuator("g1040003d"), k)
               for k in ("f_n", "zeta", "m1", "r_e", "l_e", "bl", "stroke_limit"))
    with pytest.raises(ValueError, match="actuator must be one of draft, g1040003d"):
        actuator("g1040003x")


@pytest.mark.parametrize("kwargs, match", [
    (dict(voltage_rms=0.0), "voltage_rms must be finite and > 0"),
    (dict(voltage_rms=float("nan")), "voltage_rms must be finite and > 0"),
    (dict(frequency=-1.0), "frequency must be finite and > 0"),
])
def test_jig_report_refuses_bad_drives(kwargs, match):
    with pytest.raises(ValueError, match=match):
        jig_report(LRAParameters(), **kwargs)


@pytest.mark.slow
def test_cli_jig_meets_the_datasheet(capsys):
    assert main(["jig", "--actuator", "g1040003d", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"acceleration_grms", "current_arms", "q_total", "rise_time_s", "fall_time_s",
            "stroke_peak_m", "params"} <= set(out)
    assert out["datasheet_met"] is True
    assert out["acceleration_grms"] >= 1.8 and out["current_arms"] <= 0.170
    # the book's part is the fit to the datasheet's typical curve: the command, at the
    # jig's mode 0.3 Hz from f0, draws what that fit predicts at f0 (about 153 mA, under
    # the 170 mA line) to within the slope of the current there
    from lra_lib.analysis.identification import identify_part, read_part
    from lra_lib.studies.uncertainty import PART_FILE

    fit = identify_part(read_part(PART_FILE)).fits["jinlong_curve"]
    assert out["current_arms"] == pytest.approx(fit.predicted["current_arms"], rel=1e-3)
    assert out["rise_time_s"] <= 0.010 and out["fall_time_s"] <= 0.050
    assert out["params"]["r_e"] == 13.8
    assert out["frequency_hz"] == pytest.approx(out["mode_hz"])


def test_cli_jig_frequency_and_ratio(capsys):
    assert main(["jig", "--actuator", "g1040003d", "--frequency", "150", "--json"]) == 0
    at_150 = json.loads(capsys.readouterr().out)
    assert at_150["frequency_hz"] == 150.0 and at_150["acceleration_grms"] >= 0.9
    assert main(["jig", "--ratio", "1.05", "--voltage", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["frequency_hz"] == pytest.approx(1.05 * out["mode_hz"])
    assert out["voltage_rms_v"] == 1.0 and "datasheet" not in out


def test_actuator_option_on_other_commands(capsys):
    assert main(["steady", "--actuator", "g1040003d", "--voltage", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["params"]["r_e"] == 13.8 and out["params"]["m1"] == 0.0015


@pytest.mark.parametrize("args, fragment", [
    (["jig", "--network", "hand"], "lra jig uses the jig network; leave out --network"),
    (["jig", "--voltage", "0"], "must be > 0"),
    (["jig", "--actuator", "erm"], "invalid choice"),
    (["jig", "--jig", "jig.txt"], "invalid jig: 'jig.txt'"),
    (["jig", "--jig", "missing.toml"], "cannot read the network file 'missing.toml'"),
])
def test_cli_jig_bad_arguments(capsys, args, fragment):
    assert main(args) == 2
    out, err = capsys.readouterr()
    assert fragment in err and len(err.strip().splitlines()) == 1 and out == ""


def test_cli_jig_of_ones_own(capsys):
    # a file of the shipped jig gives the shipped jig's report; element values apply
    shipped = json.loads((main(["jig", "--actuator", "g1040003d", "--json"]),
                          capsys.readouterr().out)[1])
    jig_file = str(Path(__file__).resolve().parents[1] / "examples" / "jig.toml")
    mine = json.loads((main(["jig", "--actuator", "g1040003d", "--json", "--jig", jig_file]),
                       capsys.readouterr().out)[1])
    for key in ("mode_hz", "acceleration_grms", "current_arms", "q_total", "stroke_peak_m"):
        assert mine[key] == pytest.approx(shipped[key], rel=1e-9), key
    assert mine["datasheet_met"] is True
    assert main(["jig", "--json", "--set", "block.i=1e-2"]) == 0     # the block nearly
    stiff = json.loads(capsys.readouterr().out)                        # only translates
    assert main(["jig", "--json"]) == 0
    turning = json.loads(capsys.readouterr().out)
    assert stiff["acceleration_grms"] < 0.5 * turning["acceleration_grms"]


def test_cli_jig_warns_beyond_the_stroke(capsys):
    # the draft's LRA at the rated 2.5 V needs about 2 mm against its 0.5 mm
    assert main(["jig", "--json"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["exceeds_stroke_limit"] is True
    assert any("beyond the actuator's stroke limit" in w for w in out["warnings"])
    assert "beyond the actuator's stroke limit" in captured.err



@pytest.mark.slow
def test_the_least_moving_mass_is_where_the_lines_start_to_hold():
    # by another path than the bisection: identified just above and just below it,
    # the first meets every line but the stroke, the second fails a band line
    from lra_lib.analysis.actuators import least_moving_mass

    m1 = least_moving_mass(tol=1e-7)
    point = {k: G1040003D_POINT[k] for k in ("acceleration_grms", "inductance", "stroke_limit")}

    def failing(mass):
        p = identify(mass, None, current_arms=0.145, **point)
        return {r["line"] for r in datasheet_check(p)[:-1] if not r["met"]}

    assert failing(m1 * 1.001) == set()
    assert failing(m1 * 0.999) & {"acceleration at 150 Hz", "acceleration at 200 Hz"}
    with pytest.raises(ValueError, match="widen the bounds"):
        least_moving_mass(bounds=(0.002, 0.003))


def test_lines_met_leaves_out_only_the_stroke_when_asked():
    from lra_lib.analysis.actuators import STROKE_LINE, actuator, datasheet_check, lines_met

    rows = datasheet_check(actuator("g1040003d").replace(stroke_limit=1e-5))
    failed = {r["line"] for r in rows if not r["met"]}
    assert failed == {STROKE_LINE}                   # a 10 µm limit: only the stroke fails
    assert not lines_met(rows) and lines_met(rows, stroke=False)
    rows[0]["met"] = False                           # a band line failing counts either way
    assert not lines_met(rows, stroke=False)
