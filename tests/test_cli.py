"""The `lra` command's contract: JSON keys, values, and one-line errors."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lra_lib import LRAParameters, drives
from lra_lib.ledger import energy_ledger
from lra_lib.model import modes
from lra_lib.simulate import simulate
from lra_lib.steady import steady_state

LRA = Path(sys.executable).with_name("lra")


def run(*args, ok=True):
    proc = subprocess.run([sys.executable, "-m", "lra_lib", *args],
                          capture_output=True, text=True, timeout=300)
    if ok:
        assert proc.returncode == 0, proc.stderr
    return proc


def run_json(*args):
    return json.loads(run(*args, "--json").stdout)


def test_console_script_is_installed():
    proc = subprocess.run([str(LRA), "modes", "--json"], capture_output=True, text=True)
    assert proc.returncode == 0
    assert "modes" in json.loads(proc.stdout)


def test_modes():
    out = run_json("modes")
    assert len(out["modes"]) == 6
    for m in out["modes"]:
        assert {"frequency_hz", "damping_ratio"} <= set(m)
    lra = [m for m in out["modes"] if m["is_lra_mode"]]
    assert lra[0]["frequency_hz"] == pytest.approx(modes(LRAParameters()).lra_frequency_hz)


def test_modes_with_overrides():
    out = run_json("modes", "--set", "m2=1e6", "--set", "k_skin=1e-9", "--zeta", "0.05")
    f = [m["frequency_hz"] for m in out["modes"] if m["is_lra_mode"]][0]
    assert f == pytest.approx(150.0, rel=1e-5)


STEADY_KEYS = {"source_power_w", "lra_damper_power_w", "skin_damper_power_w",
               "skin_input_power_w", "x1_amplitude_m", "x2_amplitude_m", "x3_amplitude_m",
               "ee", "gain"}


def test_steady():
    out = run_json("steady", "--zeta", "0.05", "--ratio", "1.02", "--force", "0.5",
                   "--set", "n_contact=2")
    assert STEADY_KEYS <= set(out)
    s = steady_state(LRAParameters(zeta=0.05, n_contact=2), 1.02 * 150, 0.5)
    assert out["source_power_w"] == pytest.approx(float(s.source_power), rel=1e-12)
    assert out["x3_amplitude_m"] == pytest.approx(float(s.amplitude("x3")), rel=1e-12)
    assert out["gain"] == pytest.approx(float(s.gain), rel=1e-12)


SIM_KEYS = {"source_energy_j", "lra_damper_energy_j", "skin_damper_energy_j",
            "skin_input_energy_j", "stored_energy_change_j", "residual_j", "leak_percent"}


@pytest.mark.parametrize("method", ["exact", "trapezoid"])
def test_simulate(method):
    out = run_json("simulate", "--zeta", "1", "--ratio", "1", "--drive", "pulse",
                   "--cycles", "100", "--method", method)
    assert SIM_KEYS <= set(out)
    t = drives.time_grid(100 / 150)
    led = energy_ledger(simulate(LRAParameters(zeta=1.0), t, drives.pulse_train(t, 150.0)),
                        method=method)
    assert out["source_energy_j"] == pytest.approx(led.source, rel=1e-12)
    assert out["leak_percent"] == pytest.approx(led.leak_percent, rel=1e-9)
    if method == "exact":
        assert abs(out["residual_j"]) < 1e-9 * out["source_energy_j"]


def test_sweep_then_plot(tmp_path):
    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    out = run_json("sweep", "--nratio", "3", "--nzeta", "3", "--drive", "pulse",
                   "--method", "trapezoid", "--cycles", "50", "--out", str(csv))
    assert out["rows"] == 9 and csv.exists()
    out = run_json("plot", str(csv), "--quantity", "leak_percent", "--out", str(png))
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_human_output():
    proc = run("steady", "--ratio", "1")
    assert "source_power_w:" in proc.stdout and "{" not in proc.stdout


def test_bench_small():
    out = run_json("bench", "--npar", "2", "--cycles", "20", "--steady-grid", "50")
    assert {"seed_method_s", "library_s", "speedup", "seed_max_leak_percent",
            "library_max_relative_residual"} <= set(out)
    assert out["library_max_relative_residual"] < 1e-9
    assert out["trapezoid_vs_seed_max_leak_difference"] < 1e-9
    assert out["speedup"] > 1


@pytest.mark.parametrize("args, fragment", [
    (["steady", "--zeta", "-1"], "zeta must be >= 0"),
    (["steady", "--ratio", "0"], "must be > 0"),
    (["steady", "--ratio", "abc"], "is not a number"),
    (["modes", "--set", "m2"], "--set: expected NAME=VALUE"),
    (["modes", "--set", "mass=1"], "unknown parameter 'mass'"),
    (["modes", "--set", "m2=heavy"], "'heavy' is not a number"),
    (["modes", "--set", "n_contact=2.5"], "n_contact must be an integer"),
    (["modes", "--set", "m1=-1"], "m1 must be > 0 kg"),
    (["simulate", "--drive", "square"], "invalid choice"),
    (["simulate", "--window", "2"], "must be in (0, 1]"),
    (["sweep", "--method", "steady", "--drive", "pulse", "--out", "x.csv"], "needs the sine drive"),
    (["sweep"], "required: --out"),
    (["plot", "missing.csv", "--quantity", "ee", "--out", "x.png"], "no such file"),
    (["frobnicate"], "invalid choice"),
    ([], "required: command"),
])
def test_bad_arguments_give_one_line(args, fragment):
    proc = run(*args, ok=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert fragment in lines[0]
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_plot_unknown_quantity(tmp_path):
    csv = tmp_path / "s.csv"
    run("sweep", "--nratio", "2", "--nzeta", "2", "--method", "steady", "--out", str(csv))
    proc = run("plot", str(csv), "--quantity", "power", "--out", str(tmp_path / "p.png"), ok=False)
    assert proc.returncode == 2 and "unknown quantity 'power'" in proc.stderr


ELECTRICAL_KEYS = {"supply_power_w", "copper_loss_w", "supply_to_skin_efficiency"}


def test_steady_voltage_drive():
    from lra_lib.electrical import electrical_steady_state
    out = run_json("steady", "--drive-mode", "voltage", "--voltage", "2", "--set", "r_e=12",
                   "--ratio", "1.01")
    assert STEADY_KEYS | ELECTRICAL_KEYS <= set(out)
    s = electrical_steady_state(LRAParameters(r_e=12.0), 1.01 * 150, "voltage", 2.0)
    assert out["supply_power_w"] == pytest.approx(float(s.supply_power), rel=1e-12)
    assert out["copper_loss_w"] == pytest.approx(float(s.copper_loss_power), rel=1e-12)
    assert out["supply_to_skin_efficiency"] == pytest.approx(
        float(s.supply_to_skin_efficiency), rel=1e-12)


def test_current_drive_is_the_default_and_unchanged():
    out = run_json("steady", "--ratio", "1.0")
    assert out["drive_mode"] == "current"
    s = steady_state(LRAParameters(), 150.0, 1.0)
    assert out["source_power_w"] == pytest.approx(float(s.source_power), rel=1e-12)
    assert out["current_amplitude_a"] == pytest.approx(1.0 / LRAParameters().bl)


def test_simulate_voltage_drive():
    out = run_json("simulate", "--drive-mode", "voltage", "--voltage", "2", "--cycles", "60")
    assert SIM_KEYS <= set(out)
    assert {"supply_energy_j", "copper_loss_j", "supply_to_skin_efficiency"} <= set(out)
    assert abs(out["electrical_residual_j"]) < 1e-9 * out["supply_energy_j"]


def test_burst():
    from lra_lib.haptics import haptic_event
    out = run_json("burst", "--cycles", "4", "--brake", "2", "--amplitude", "2", "--zeta", "0.05")
    e = haptic_event(LRAParameters(zeta=0.05), 150.0, n_cycles=4, brake_cycles=2, amplitude=2.0)
    assert out["energy_per_event_j"] == pytest.approx(e.supply_energy_j, rel=1e-12)
    assert out["peak_skin_displacement_m"] == pytest.approx(e.peak_skin_displacement_m, rel=1e-12)
    assert {"rise_time_s", "decay_time_s", "peak_skin_velocity_m_s", "exceeds_stroke_limit",
            "just_perceptible_energy_j", "threshold_condition"} <= set(out)
    assert out["just_perceptible_energy_j"] < out["energy_per_event_j"]


def test_stroke_is_flagged():
    out = run_json("steady", "--zeta", "0.01", "--set", "stroke_limit=1e-3")
    assert out["x21_amplitude_m"] > 1e-3 and out["exceeds_stroke_limit"] is True
    out = run_json("steady", "--zeta", "1", "--set", "stroke_limit=1e-3")
    assert out["exceeds_stroke_limit"] is False
    out = run_json("simulate", "--zeta", "0.01", "--cycles", "100")
    assert out["exceeds_stroke_limit"] is True and out["peak_stroke_m"] > 5e-4


def test_bad_burst_argument():
    proc = run("burst", "--brake", "-1", ok=False)
    assert proc.returncode == 2 and "--brake must be >= 0" in proc.stderr
