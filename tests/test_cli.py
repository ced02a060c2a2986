"""The `lra` command's contract: JSON keys, values, and one-line errors (in-process)."""
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lra_lib import LRAParameters, drives, energy_ledger, metrics, networks
from lra_lib.cli import main
from lra_lib.analysis.haptics import haptic_event
from lra_lib.analysis.model import modes
from lra_lib.analysis.simulate import simulate
from lra_lib.analysis.steady import steady_state

from tests.cli import run, run_json

LRA = Path(sys.executable).with_name("lra")


@pytest.mark.slow
def test_console_script_is_installed():
    proc = subprocess.run([str(LRA), "modes", "--json"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "modes" in json.loads(proc.stdout)


def test_modes(capsys):
    out = run_json(capsys, "modes")
    assert len(out["modes"]) == 6
    lra = [m for m in out["modes"] if m["is_lra_mode"]]
    assert lra[0]["frequency_hz"] == pytest.approx(
        modes(networks.draft().system()).lra_frequency_hz)
    assert out["two_mass_estimate_hz"] == pytest.approx(150 * np.sqrt(1 + 0.005 / 0.225))


@pytest.mark.parametrize("network, n", [("draft", 6), ("kelvin_voigt", 4), ("hand", 8),
                                        ("jig", 6), ("adapter", 8),
                                        ("kelvin_voigt_adapter", 6)])
def test_modes_of_every_network(capsys, network, n):
    out = run_json(capsys, "modes", "--network", network)
    assert len(out["modes"]) == n and out["network"] == network
    out = run_json(capsys, "modes", "--network", network, "--voltage", "1")
    assert len(out["modes"]) == n + 1


def test_modes_with_overrides(capsys):
    out = run_json(capsys, "modes", "--set", "m2=1e6", "--set", "k_skin=1e-9", "--zeta", "0.05")
    assert out["lra_mode_frequency_hz"] == pytest.approx(150.0, rel=1e-5)


def test_steady(capsys):
    out = run_json(capsys, "steady", "--zeta", "0.05", "--ratio", "1.02", "--force", "0.5",
                   "--set", "n_contact=2")
    s = steady_state(networks.draft(LRAParameters(zeta=0.05, n_contact=2)).system(),
                     1.02 * 150, 0.5)
    assert out["source_power_w"] == pytest.approx(float(s["source"]), rel=1e-12)
    assert out["x_skin_amplitude_m"] == pytest.approx(float(s.amplitude("x_skin")), rel=1e-12)
    assert out["gain"] == pytest.approx(float(metrics.gain(s)), rel=1e-12)
    assert out["ee"] == pytest.approx(float(metrics.ee(s)), rel=1e-12)
    assert "supply_power_w" not in out            # a force drive has no coil


@pytest.mark.parametrize("network", list(networks.NETWORKS))
@pytest.mark.parametrize("drive", [("--force", "1"), ("--current", "0.2"), ("--voltage", "2")])
def test_steady_every_network_and_drive(capsys, network, drive):
    out = run_json(capsys, "steady", "--network", network, *drive, "--frequency", "170")
    system = networks.build(network, None).system(drive[0][2:])
    # --voltage is the sine's rms: its amplitude is sqrt(2) times it
    amplitude = float(drive[1]) * (np.sqrt(2) if drive[0] == "--voltage" else 1.0)
    s = steady_state(system, 170.0, amplitude)
    assert out["amplitude"] == pytest.approx(amplitude, rel=1e-15)
    assert ("voltage_rms_v" in out) == (drive[0] == "--voltage")
    assert out["source_power_w"] == pytest.approx(float(s["source"]), rel=1e-12)
    assert abs(out["residual_power_w"]) < 1e-9 * out["source_power_w"] + 1e-18
    assert ("ee" in out) == (not network.startswith("jig"))
    assert ("supply_power_w" in out) == (drive[0] != "--force")


def test_steady_voltage_drive(capsys):
    out = run_json(capsys, "steady", "--voltage", "2", "--set", "r_e=12", "--ratio", "1.01")
    s = steady_state(networks.draft(LRAParameters(r_e=12.0)).system("voltage"), 1.01 * 150,
                     2.0 * np.sqrt(2))             # 2 V rms
    assert out["supply_power_w"] == pytest.approx(float(s["supply"]), rel=1e-12)
    assert out["copper_loss_power_w"] == pytest.approx(float(s["copper_loss"]), rel=1e-12)
    assert out["supply_to_skin_efficiency"] == pytest.approx(
        float(metrics.supply_to_skin_efficiency(s)), rel=1e-12)


@pytest.mark.parametrize("method", ["exact", "trapezoid"])
def test_simulate(capsys, method):
    out = run_json(capsys, "simulate", "--zeta", "1", "--ratio", "1", "--waveform", "pulse",
                   "--cycles", "100", "--method", method)
    t = drives.time_grid(100 / 150)
    led = energy_ledger(simulate(networks.draft(LRAParameters(zeta=1.0)).system(), t,
                                 drives.pulse_train(t, 150.0)), method=method)
    assert out["source_energy_j"] == pytest.approx(led["source"], rel=1e-12)
    assert out["leak_percent"] == pytest.approx(led.leak_percent, rel=1e-9)
    assert out["stroke_peak_m"] == pytest.approx(led.peaks["stroke"], rel=1e-12)
    if method == "exact":
        assert abs(out["residual_j"]) < 1e-9 * out["source_energy_j"]


@pytest.mark.parametrize("network", list(networks.NETWORKS))
def test_simulate_every_network(capsys, network):
    out = run_json(capsys, "simulate", "--network", network, "--voltage", "2", "--cycles", "60")
    assert out["relative_residual"] < 1e-9 and out["supply_energy_j"] > 0


@pytest.mark.parametrize("network", ["draft", "kelvin_voigt", "hand"])
def test_burst(capsys, network):
    out = run_json(capsys, "burst", "--network", network, "--cycles", "4", "--brake", "2",
                   "--voltage", "2", "--zeta", "0.05", "--ratio", "1")
    system = networks.build(network, LRAParameters(zeta=0.05)).system("voltage")
    e = haptic_event(system, 150.0, n_cycles=4, brake_cycles=2, amplitude=2.0 * np.sqrt(2))
    assert out["input_energy_j"] == pytest.approx(e.input_energy, rel=1e-12)
    assert out["peak_skin_displacement_m"] == pytest.approx(e.peak_skin_displacement, rel=1e-12)
    assert out["just_perceptible_energy_j"] < out["input_energy_j"]


@pytest.mark.slow
@pytest.mark.parametrize("suffix", [".nc", ".csv"])
def test_sweep_then_plot(capsys, tmp_path, suffix):
    data, png = tmp_path / f"s{suffix}", tmp_path / "s.png"
    out = run_json(capsys, "sweep", "--nratio", "3", "--nzeta", "3", "--waveform", "pulse",
                   "--method", "trapezoid", "--cycles", "50", "--out", str(data))
    assert out["points"] == 9 and data.exists()
    out = run_json(capsys, "plot", str(data), "--quantity", "leak_percent", "--out", str(png))
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_sweep_every_network(capsys, tmp_path):
    for network in ("kelvin_voigt", "hand", "jig"):
        out = run_json(capsys, "sweep", "--network", network, "--method", "steady",
                       "--voltage", "2", "--out", str(tmp_path / f"{network}.nc"))
        assert out["max_relative_residual"] < 1e-9


def test_human_output(capsys):
    _, out, _ = run(capsys, "steady", "--ratio", "1")
    lines = dict(line.split(None, 1) for line in out.splitlines() if line.strip())
    assert "{" not in out
    # units scaled for people: the draft's 1 N at f_n moves the skin by tens of µm
    assert lines["x_skin_amplitude"].endswith("µm") and lines["ee"].endswith("%")
    assert lines["frequency"] == "150\u00a0Hz"
    _, out, _ = run(capsys, "modes")
    assert "damping_ratio" in out and "oscillatory" in out and "yes" in out


def test_at_mode_drives_at_the_coupled_mode(capsys):
    out = run_json(capsys, "steady", "--at-mode", "--voltage", "1")
    assert out["frequency_hz"] == pytest.approx(modes(networks.draft().system()).lra_frequency_hz)
    assert main(["steady", "--at-mode", "--ratio", "1"]) == 2
    assert "not allowed with argument" in capsys.readouterr().err


@pytest.mark.slow
def test_bench_small(capsys):
    out = run_json(capsys, "bench", "--npar", "2", "--cycles", "20", "--steady-grid", "50")
    assert {"seed_method_s", "library_s", "speedup", "seed_max_leak_percent",
            "library_max_relative_residual"} <= set(out)
    assert out["library_max_relative_residual"] < 1e-9
    # the draft's loop steps with control.forced_response's exponential, the library with
    # its own (lra_lib.core.linalg.expm): two exponentials a few ulps apart, whose
    # difference the leak (a small difference of large sums) carries to about 1e-8 points
    assert out["trapezoid_vs_seed_max_leak_difference"] < 1e-6


@pytest.mark.parametrize("args, fragment", [
    (["steady", "--zeta", "-1"], "zeta must be >= 0"),
    (["steady", "--ratio", "0"], "must be > 0"),
    (["steady", "--ratio", "abc"], "is not a number"),
    (["steady", "--force", "1", "--voltage", "2"], "not allowed with argument"),
    (["modes", "--set", "m2"], "--set: expected NAME=VALUE"),
    (["modes", "--set", "mass=1"], "network 'draft' has no parameter 'mass'"),
    (["modes", "--set", "m2=heavy"], "'heavy' is not a number"),
    (["modes", "--set", "n_contact=2.5"], "n_contact must be an integer"),
    (["modes", "--set", "m1=-1"], "m1 must be > 0 kg"),
    (["modes", "--network", "glove"], "invalid choice"),
    (["simulate", "--waveform", "square"], "invalid choice"),
    (["simulate", "--window", "2"], "must be in (0, 1]"),
    (["sweep", "--method", "steady", "--waveform", "pulse", "--out", "x.nc"],
     "needs the sine waveform"),
    (["sweep", "--out", "x.txt"], "must end in .nc or .csv"),
    (["sweep", "--out", "/no/such/folder/x.nc"], "no such folder"),
    (["sweep"], "required: --out"),
    (["plot", "missing.nc", "--quantity", "ee", "--out", "x.png"], "no such file"),
    (["burst", "--network", "jig"], "has no skin"),
    (["burst", "--brake", "-1"], "--brake must be >= 0"),
    (["frobnicate"], "invalid choice"),
    ([], "required: command"),
])
def test_bad_arguments_give_one_line(capsys, args, fragment):
    assert main(args) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert fragment in lines[0]
    assert "Traceback" not in err and out == ""


@pytest.mark.slow
def test_plot_unknown_quantity(capsys, tmp_path):
    data = tmp_path / "s.nc"
    run(capsys, "sweep", "--nratio", "2", "--nzeta", "2", "--method", "steady", "--out", str(data))
    code, _, err = run(capsys, "plot", str(data), "--quantity", "power", "--out",
                       str(tmp_path / "p.png"), ok=False)
    assert code == 2 and "unknown quantity 'power'" in err


def test_stroke_is_flagged(capsys):
    out = run_json(capsys, "steady", "--zeta", "0.01", "--set", "stroke_limit=1e-3")
    assert out["stroke_amplitude_m"] > 1e-3 and out["exceeds_stroke_limit"] is True
    out = run_json(capsys, "steady", "--zeta", "1", "--set", "stroke_limit=1e-3")
    assert out["exceeds_stroke_limit"] is False


def test_options_that_no_longer_apply_are_accepted_with_a_note(capsys):
    # lra jig --network draft was accepted (and did nothing): still, with a note
    assert main(["jig", "--network", "draft", "--json"]) == 0
    out, err = capsys.readouterr()
    assert "--network is deprecated for lra jig" in err
    assert any("deprecated" in w for w in json.loads(out)["warnings"])
    # and its help no longer offers it
    code = main(["jig", "--help"])
    assert code == 0 and "--network" not in capsys.readouterr().out


def test_the_startup_bench_times_the_command_against_numpy_and_scipy(monkeypatch):
    # what it runs, in fresh interpreters, interleaved (its times are the README's)
    import subprocess

    from lra_lib import bench

    ran = []
    monkeypatch.setattr(subprocess, "run", lambda command, **kw: ran.append(command[1:]))
    out = bench.run_startup_bench(runs=3)
    assert ran == [["-c", "import numpy, scipy.linalg, scipy.signal"],
                   ["-m", "lra_lib", "--help"], ["-m", "lra_lib", "steady", "--help"]] * 3
    assert out["runs"] == 3 and out["help_ratio"] == out["help_s"] / out["baseline_s"]


@pytest.mark.slow
def test_busy_processes_spin_while_the_bench_runs_and_stop_after(capsys):
    import os
    import time

    from lra_lib.studies.bench import busy

    def cpu_seconds(pid):
        with open(f"/proc/{pid}/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    with busy(2) as load:
        pids = [p.pid for p in load.procs]
        before = [cpu_seconds(pid) for pid in pids]
        time.sleep(0.5)
        assert all(cpu_seconds(pid) > b for pid, b in zip(pids, before))   # they spin
    assert all(p.poll() is not None for p in load.procs)                      # and stopped
    assert main(["bench", "--load", "-1"]) == 2
    assert "--load must be from 0 to" in capsys.readouterr().err


def test_a_stroke_beyond_the_limit_is_a_named_warning(capsys):
    # the draft's 1 N at the mode swings the LRA's mass far beyond its 0.5 mm
    code = main(["steady", "--json"])
    out, err = capsys.readouterr()
    result = json.loads(out)
    assert code == 0 and result["exceeds_stroke_limit"] is True
    note = result["warnings"][0]
    assert "11.1 mm" in note and "0.5 mm" in note and note in err
    # within the limit: no warning
    out = run_json(capsys, "steady", "--force", "0.04")
    assert out["exceeds_stroke_limit"] is False and out["warnings"] == []


def test_every_voltage_steady_result_reports_the_efficiency_limit(capsys):
    for network in networks.NETWORKS:
        out = run_json(capsys, "steady", "--network", network, "--voltage", "0.1")
        assert out["efficiency_limit"] == pytest.approx(
            float(metrics.efficiency_limit(networks.build(network, None).system("voltage"))))
        if "supply_to_skin_efficiency" in out:
            assert out["supply_to_skin_efficiency"] < out["efficiency_limit"]
    assert "efficiency_limit" not in run_json(capsys, "steady", "--force", "0.05")


@pytest.mark.slow
def test_plot_says_which_value_it_took(capsys, tmp_path):
    data = tmp_path / "m.nc"
    assert main(["sweep", "--param", "m2=0.1,0.2,0.3", "--param", "ratio=0.9,1.1",
                 "--out", str(data)]) == 0
    capsys.readouterr()
    out = run_json(capsys, "plot", str(data), "--quantity", "ee", "--x", "ratio",
                   "--sel", "m2=0.225", "--out", str(tmp_path / "p.png"))
    assert out["selected"] == {"m2": 0.2}
    assert "m2=0.225: the sweep has no such value; the nearest, m2 = 0.2 kg" in out["warnings"][0]
    out = run_json(capsys, "plot", str(data), "--quantity", "ee", "--x", "ratio",
                   "--sel", "m2=0.2", "--out", str(tmp_path / "q.png"))
    assert out["warnings"] == []


def test_sensitivity_prints_a_table_with_units_and_progress(capsys, monkeypatch):
    from lra_lib.cli import common

    monkeypatch.setattr(common.time, "perf_counter", iter(range(0, 1000, 5)).__next__)
    assert main(["sensitivity", "--n", "8"]) == 0
    out, err = capsys.readouterr()
    assert "f_n        150 to 240 Hz" in out and "N," not in out
    assert "S1" in out and "±" in out and len(out.splitlines()) < 60
    assert "% (88/88 points)" in err
    # the JSON is the nested record it was
    result = run_json(capsys, "sensitivity", "--n", "8")
    assert set(result["indices"]["ee"]["m2"]) == {"S1", "S1_conf", "ST", "ST_conf"}
    assert result["ranges"]["f_n"] == [150.0, 240.0]


def test_human_output_reads_at_a_glance(capsys):
    assert main(["steady", "--voltage", "0.2"]) == 0
    out = capsys.readouterr()[0]
    rows = {k: v.strip().replace("\u00a0", " ")
            for k, v in (line.split(None, 1) for line in out.splitlines())}
    assert rows["amplitude"] == "282.8 mV peak" and "amplitude_unit" not in rows
    assert rows["voltage_rms"] == "200 mV"
    assert rows["x_lra_phase"].endswith("°")
    assert rows["a_case_amplitude"].endswith(" g)")
    assert "residual" not in rows
    assert main(["burst"]) == 0
    rows = dict(line.split(None, 1) for line in capsys.readouterr()[0].splitlines()
                if not line.startswith(" "))
    assert "input_energy" not in rows and "supply_energy" in rows   # the same energy once
    assert main(["jig"]) == 0
    out = capsys.readouterr()[0].replace("\u00a0", " ")
    assert re.search(r"^  m1 +5 g$", out, re.M) and re.search(r"^  l_e +40 µH$", out, re.M)
    assert "0.0005" not in out


def test_a_voltage_sweep_carries_its_rms(capsys, tmp_path):
    from lra_lib.studies.io import load_dataset

    path = tmp_path / "v.nc"
    run_json(capsys, "sweep", "--param", "zeta=0.01,0.05", "--voltage", "2", "--out", str(path))
    ds = load_dataset(path)
    assert ds.attrs["amplitude"] == pytest.approx(2 * np.sqrt(2), rel=1e-15)
    assert ds.attrs["voltage_rms"] == pytest.approx(2.0, rel=1e-15)
    one = steady_state(networks.draft(LRAParameters(zeta=0.05)).system("voltage"),
                       float(ds["frequency"].values) if "frequency" in ds else 150.0,
                       2 * np.sqrt(2))
    assert float(ds["supply_power"].sel(zeta=0.05)) == pytest.approx(float(one["supply"]),
                                                                     rel=1e-12)


@pytest.mark.parametrize("network, touched", [("draft", "x_case"), ("kelvin_voigt", "x_case"),
                                              ("adapter", "x_adapter")])
def test_burst_reports_what_the_finger_feels(capsys, network, touched):
    """The perceived displacement is the envelope of the surface the finger touches;
    the threshold is compared with it."""
    out = run_json(capsys, "burst", "--network", network)
    assert out["perceived_displacement_m"] == out["peak_envelope_m"]
    assert out[f"{touched}_peak_m"] > 0.9 * out["perceived_displacement_m"]
    assert out["perceptible"] == (out["perceived_displacement_m"] >= out["threshold_displacement_m"])
    assert out["just_perceptible_energy_j"] == pytest.approx(
        out["input_energy_j"] * (out["threshold_displacement_m"]
                                 / out["perceived_displacement_m"]) ** 2, rel=1e-12)


@pytest.mark.parametrize("waveform", ["open-loop", "min-energy"])
def test_click_is_the_library_and_never_beats_the_limit(capsys, waveform):
    from lra_lib.analysis.waveforms import click

    out = run_json(capsys, "click", "--waveform", waveform, "--duration", "0.02",
                   "--target", "1e-7")
    one = click(networks.draft(LRAParameters()), waveform, 0.02, 1e-7)
    assert out["supply_energy_j"] == pytest.approx(one.supply_energy, rel=1e-12)
    assert out["copper_loss_limit_j"] == pytest.approx(one.copper_loss_limit, rel=1e-12)
    assert out["copper_loss_j"] >= out["copper_loss_limit_j"] * (1 - 1e-6)
    assert out["perceived_displacement_m"] == pytest.approx(1e-7, rel=1e-9)
    assert out["charge_uah"] == pytest.approx(out["supply_energy_j"] / 3.6 / 3600 * 1e6)
    assert {"rise_time_s", "stop_time_s", "drive_frequency_hz", "params", "warnings"} <= set(out)


def test_click_refuses_what_does_not_apply(capsys):
    for args, fragment in ((["--network", "jig"], "has no skin"),
                           (["--waveform", "min-energy", "--frequency", "150"],
                            "overdrive-brake and closed-loop waveforms only")):
        base = ["click", "--waveform", "open-loop", "--duration", "0.02", "--target", "1e-7"]
        code = main(base + args)
        err = capsys.readouterr()[1]
        assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1


def test_erm_against_the_library(capsys):
    from lra_lib import erm
    from lra_lib.analysis.actuators import actuator

    out = run_json(capsys, "erm", "--actuator", "g1040003d")
    net = networks.draft(actuator("g1040003d"))
    f = modes(net.system()).lra_frequency_hz
    assert out["frequency_hz"] == pytest.approx(f)
    # by default the unbalance is the calibrated one, the ratio given over its interval
    motors = erm.calibrated()
    assert out["counterweight"] == "calibrated"
    assert out["unbalance_kg_m"] == pytest.approx(motors["calibrated"].unbalance)
    assert out["supply_ratio"] == pytest.approx(
        float(erm.supply_ratio(motors["calibrated"], net, f)))
    low, high = out["supply_ratio_interval"]
    assert low == pytest.approx(float(erm.supply_ratio(motors["high"], net, f)))
    assert high == pytest.approx(float(erm.supply_ratio(motors["low"], net, f)))
    assert low < out["supply_ratio"] < high
    assert out["unbalance_interval_kg_m"] == pytest.approx([motors["low"].unbalance,
                                                            motors["high"].unbalance])
    # the LRA the command names, driven at its voltage, moves the case as the ERM does
    lra = steady_state(net.system("voltage"), f,
                       out["lra_voltage_rms_v"] * np.sqrt(2))
    assert lra.amplitude("x_case") == pytest.approx(out["perceived_displacement_m"], rel=1e-9)
    assert lra.amplitude("stroke") == pytest.approx(out["lra_stroke_amplitude_m"], rel=1e-9)
    assert out["warnings"] == []             # 10,000 rpm is within the datasheet's spread
    # the counterweight's size as assumed: a larger one moves the case more, and the LRA's
    # advantage shrinks; no calibration, so no interval
    nominal = run_json(capsys, "erm", "--actuator", "g1040003d", "--counterweight", "nominal")
    assert nominal["supply_ratio"] == pytest.approx(
        float(erm.supply_ratio(erm.DEV_3408E03, net, f)))
    assert "supply_ratio_interval" not in nominal and "unbalance_interval_kg_m" not in nominal
    high = run_json(capsys, "erm", "--actuator", "g1040003d", "--counterweight", "high")
    assert high["perceived_displacement_m"] > nominal["perceived_displacement_m"]
    assert high["supply_ratio"] < nominal["supply_ratio"]


def test_erm_on_the_jig_and_its_warnings(capsys):
    out = run_json(capsys, "erm", "--network", "jig", "--actuator", "g1040003d", "--rated")
    assert out["speed_rpm"] == pytest.approx(9000.0)
    assert out["sensor_acceleration_m_s2"] > 0 and out["skin_power_w"] == 0
    assert "supply_ratio" not in out
    fast = run_json(capsys, "erm", "--frequency", "300")
    assert any("above its rated 3.6 V" in w for w in fast["warnings"])
    code, _, err = run(capsys, "erm", "--frequency", "1e5", ok=False)
    assert code == 2 and err.count("\n") == 1 and "over ten times its rated" in err


def test_erm_human_output(capsys):
    _, out, _ = run(capsys, "erm", "--rated")
    assert re.search(r"speed\s+9,000\s+rpm", out)             # \s: a no-break space too
    assert re.search(r"unbalance\s+8\.987 × 10⁻⁷\s+kg m", out)         # no "e-07"
    assert re.search(r"unbalance_interval\s+4\.910 × 10⁻⁷\s+kg m to 1\.369 × 10⁻⁶\s+kg m",
                     out)
    assert re.search(r"resistance\s+24\s+Ω", out)


def test_rates_print_per_second_not_as_times():
    """A key ending in _per_s is a rate: 'events/s 23,910', not '23.91 ks' (the
    suffix _s read as seconds)."""
    from lra_lib.cli.output import human

    assert human("events_per_s", 23910.5) == ("events/s", "23,910")
    assert human("clicks_per_s", 17.42) == ("clicks/s", "17.4")
    assert human("seed_method_s", 27.2) == ("seed_method", "27.2\u00a0s")
    assert human("peak_rss_bytes", 347283456.0) == ("peak_rss", "331 MiB")


def test_human_numbers_have_no_exponent_letters(capsys):
    # a number for people is 1.01 × 10³ or 76.1 pAh, never 1.01e+03 or 7.61e-05 µAh
    for args in (["erm"], ["steady", "--set", "m2=0.0001"],
                 ["click", "--waveform", "min-energy", "--duration", "0.02", "--target", "1e-7"],
                 ["jig", "--actuator", "g1040003d"], ["sensitivity", "--n", "8"]):
        _, out, _ = run(capsys, *args)
        assert not re.search(r"\d[eE][+-]\d", out), (args, out)
        assert "-0.00" not in out and " ohm" not in out


@pytest.mark.slow
def test_answers_prints_each_headline_with_its_interval(capsys):
    from lra_lib.cli.answers import CASES
    from lra_lib.studies.uncertainty import ANSWERS, CASES as LIBRARY_CASES

    assert CASES == tuple(LIBRARY_CASES)
    out = run_json(capsys, "answers", "--n", "8", "--case", "g1040003d")
    assert list(out["cases"]) == ["g1040003d"]
    named = {i["name"]: i for i in out["inputs"]["g1040003d"]}
    assert named["identification"]["values"][0].startswith("the book's")
    assert named["unbalance"]["log"] and named["unbalance"]["low"] < named["unbalance"]["high"]
    assert [a["answer"] for a in out["answers"]] == list(ANSWERS)
    for a in out["answers"]:
        assert a["least"] <= a["low"] < a["high"] <= a["most"]
        assert a["includes"] and a["dominant"][0]["total_index"] >= a["dominant"][-1][
            "total_index"]
    _, text, _ = run(capsys, "answers", "--n", "8", "--case", "draft")
    assert "5 to 95 %" in text and "dominated by" in text and "zeta" in text
    assert not re.search(r"\d[eE][+-]\d", text) and " ohm" not in text
    code, _, err = run(capsys, "answers", "--n", "12", ok=False)
    assert code == 2 and "power of two" in err and err.count("\n") == 1
    # a sample too large is refused before it is drawn, here and in the sensitivity
    for command in ("answers", "sensitivity"):
        code, _, err = run(capsys, command, "--n", str(2 ** 30), ok=False)
        assert code == 2 and "points would need about" in err and err.count("\n") == 1
    code, _, err = run(capsys, "bench", "--peers", "--cycles", "1e5", ok=False)
    assert code == 2 and "would take about" in err and "lower --cycles" in err


@pytest.mark.slow
def test_the_peers_bench_reports_each_tools_time_and_residual(capsys):
    # the library's exact ledger against python-control, scipy.signal.lsim (trapezoid
    # energies) and solve_ivp (energies as states), each with its own residual
    out = run_json(capsys, "bench", "--peers", "--cycles", "10")
    lib = out["library"]
    assert lib["residual"] < 1e-11 and lib["time_s"] > 0
    names = {r["peer"] for r in out["peers"]}
    assert any("forced_response" in n for n in names) and any("lsim" in n for n in names)
    assert any("solve_ivp" in n for n in names)
    for r in out["peers"]:
        assert r["library_ratio"] == pytest.approx(r["time_s"] / lib["time_s"])
    for name in [n for n in names if "trapezoid" in n]:
        rows = [r for r in out["peers"] if r["peer"] == name]
        residuals = [r["residual"] for r in rows]
        assert residuals == sorted(residuals, reverse=True)     # a finer step, a smaller one
        assert residuals[-1] > lib["residual"]                  # but not the library's
        reach = out["to_library_residual"][name]
        assert reach["order"] > 0.5 and reach["step_s"] < rows[-1]["step_s"]
    ivp = [r for r in out["peers"] if "solve_ivp" in r["peer"]]
    assert ivp[-1]["residual"] < ivp[0]["residual"]
