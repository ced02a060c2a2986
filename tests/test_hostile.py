"""Hostile but fair inputs: a one-line error or a flagged, correct result; no file harmed.

Every case runs the ``lra`` command in-process and asserts its exit status,
that stderr is one line naming what is wrong, that nothing is printed on
stdout, and that an existing output file is left as it was.
"""
import json
import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lra_lib import LRAParameters, drives, energy_ledger, metrics, networks
from lra_lib.core.checks import AccuracyWarning
from lra_lib.cli import main
from lra_lib.analysis.drives import time_step
from lra_lib.analysis.haptics import haptic_event
from lra_lib.analysis.simulate import simulate
from lra_lib.analysis.steady import steady_state


def refused(capsys, args, fragment):
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 2, (args, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert fragment in lines[0], lines[0]
    assert "Traceback" not in err and out == ""
    return lines[0]


@pytest.mark.parametrize("args, fragment", [
    # a time step too coarse for the drive
    (["simulate", "--set", "f_n=1e5", "--ratio", "1", "--json"], "sampled 0.1 times a period"),
    (["simulate", "--dt", "0.01", "--ratio", "1", "--json"], "use dt <= 0.000667 s"),
    (["burst", "--dt", "0.002", "--json"], "at least 10 are needed"),
    (["sweep", "--set", "f_n=1e5", "--out", "x.nc"], "sampled"),
    # stiff parameter sets
    (["simulate", "--set", "m_skin=1e-18", "--ratio", "1", "--json"], "discretised model grows"),
    (["simulate", "--set", "m_skin=1e-16", "--voltage", "1", "--ratio", "1", "--json"],
     "does not close"),
    (["simulate", "--set", "k_skin=1e15", "--voltage", "1", "--ratio", "1", "--json"],
     "does not close"),
    (["simulate", "--set", "l_e=1e-15", "--voltage", "1", "--json"], "does not close"),
    # NaN or null, never with exit 0
    (["steady", "--zeta", "0", "--set", "b_skin=0", "--ratio", "1", "--json"], "ee is undefined"),
    (["steady", "--ratio", "1e-300", "--json"], "is outside 0.000001 to 1,000,000 times f_n"),
    (["simulate", "--zeta", "1e300", "--ratio", "1", "--json"], "not finite in double precision"),
    (["simulate", "--force", "1e308", "--json"], "overflow double precision"),
    (["simulate", "--voltage", "1e308", "--json"], "overflow double precision"),
    (["simulate", "--force", "1e-320", "--json"], "underflow double precision"),
    (["burst", "--voltage", "1e-300"], "underflow double precision"),
    (["sweep", "--zeta-range", "1e300", "1e300", "--method", "steady", "--out", "y.csv"],
     "undefined"),
    # tracebacks promised away
    (["burst", "--cycles", "0.001"], "shorter than two time steps"),
    (["steady", "--zeta", "1e300", "--ratio", "1"], "undefined"),
    (["steady", "--ratio", "1e300"], "is outside 0.000001 to 1,000,000 times f_n"),
    (["modes", "--set", "f_n=1e200"], "must be finite"),
    (["steady", "--voltage", "1", "--set", "bl=1e200"], "undefined"),
    (["simulate", "--set", "f_n=1e-3"], "more than 5e+07"),
    (["simulate", "--dt", "1e-9"], "shorten the run or raise dt"),
    (["simulate", "--cycles", "1e7"], "samples"),
    (["burst", "--zeta", "0", "--set", "b_skin=0", "--force", "1"], "no damping"),
    (["sweep", "--nratio", "100000", "--nzeta", "100000", "--method", "steady",
      "--out", "z.nc"], "more than the limit"),
    (["bench", "--steady-grid", "100000", "--npar", "1", "--cycles", "10"],
     "more than the limit"),
    # files
    (["plot", "nothere.nc", "--quantity", "ee", "--out", "p.png"], "no such file"),
    (["plot", "nothere.nc", "--quantity", "ee", "--out", "noext"], "must end in .png"),
])
def test_refused_with_one_line(capsys, tmp_path, monkeypatch, args, fragment):
    monkeypatch.chdir(tmp_path)
    refused(capsys, args, fragment)
    assert not [p for p in os.listdir(tmp_path) if not p.startswith(".")]   # nothing written


def test_out_is_checked_before_any_work(capsys, tmp_path):
    line = refused(capsys, ["sweep", "--out", str(tmp_path / "no" / "x.nc")], "no such folder")
    assert "sweep:" not in line          # the sweep never started
    refused(capsys, ["sweep", "--out", str(tmp_path)], "is a folder")
    refused(capsys, ["plot", "x.nc", "--quantity", "ee", "--out", str(tmp_path)], "is a folder")


@pytest.mark.slow
def test_a_failed_plot_keeps_the_old_image(capsys, tmp_path):
    data, png = tmp_path / "s.nc", tmp_path / "s.png"
    assert main(["sweep", "--nratio", "2", "--nzeta", "2", "--method", "steady",
                 "--out", str(data)]) == 0
    assert main(["plot", str(data), "--quantity", "ee", "--out", str(png)]) == 0
    before = png.read_bytes()
    capsys.readouterr()
    refused(capsys, ["plot", str(data), "--quantity", "heat", "--out", str(png)],
            "unknown quantity 'heat'")
    assert png.read_bytes() == before


@pytest.mark.parametrize("text, fragment", [
    ("n_ratio: 0", "not a sweep"),
    ("", "not a sweep"),
])
def test_broken_sweep_files(capsys, tmp_path, text, fragment):
    bad = tmp_path / "bad.csv"
    bad.write_text(text)
    (tmp_path / "bad.csv.json").write_text("{not json")
    refused(capsys, ["plot", str(bad), "--quantity", "ee", "--out", str(tmp_path / "p.png")],
            fragment)


def test_sweep_csv_with_missing_columns_and_short_rows(capsys, tmp_path):
    data = tmp_path / "s.csv"
    assert main(["sweep", "--nratio", "3", "--nzeta", "2", "--method", "steady",
                 "--out", str(data)]) == 0
    capsys.readouterr()
    lines = data.read_text().splitlines()
    data.write_text("\n".join(lines[:4]) + "\n")
    refused(capsys, ["plot", str(data), "--quantity", "ee", "--out", str(tmp_path / "p.png")],
            "expected 6 complete rows")
    header = lines[0].split(",")
    data.write_text("\n".join(",".join(row.split(",")[1:]) for row in lines) + "\n")
    refused(capsys, ["plot", str(data), "--quantity", "ee", "--out", str(tmp_path / "p.png")],
            f"columns missing: {header[0]}")


def test_outside_the_thresholds_nothing_is_called_perceptible(capsys):
    assert main(["burst", "--ratio", "10", "--json"]) == 0
    out, err = capsys.readouterr()
    result = json.loads(out)
    assert "perceptible" not in result and "just_perceptible_energy_j" not in result
    assert "20 to 300 Hz" in err and result["warnings"]


def test_warnings_are_on_stderr_and_in_the_json(capsys):
    # 20 samples a period: allowed, but the held sine's power is 1.6 % low
    assert main(["simulate", "--dt", "3.3e-4", "--cycles", "100", "--json"]) == 0
    out, err = capsys.readouterr()
    assert "lra: warning:" in err and "below the continuous sine" in err
    assert any("below the continuous sine" in w for w in json.loads(out)["warnings"])


def test_broken_pipe(capsys, monkeypatch):
    import io

    class Closed(io.StringIO):
        def write(self, text):
            raise BrokenPipeError

    monkeypatch.setattr("sys.stdout", Closed())
    code = main(["modes"])
    err = capsys.readouterr().err
    assert code == 2 and "closed before it was all written" in err


def test_full_disk(capsys, monkeypatch):
    import errno
    import io

    class Full(io.StringIO):
        def write(self, text):
            raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("sys.stdout", Full())
    assert main(["modes"]) == 2
    assert "No space left on device" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("t", [drives.time_grid(400 / 150 * 500), drives.time_grid(0.01) + 1000.0])
def test_long_and_offset_grids_are_uniform(t):
    assert time_step(t) == pytest.approx(1e-4, rel=1e-9)


def test_offset_grid_simulates_like_the_plain_one():
    system = networks.draft().system()
    t = drives.time_grid(0.05)
    u = drives.sine(t, 150.0)
    a, b = simulate(system, t + 1000.0, u).x, simulate(system, t, u).x
    # each state to 1e-9 of its largest value: the offset times carry 1e-13 s of round-off
    assert np.all(np.abs(a - b).max(axis=0) <= 1e-9 * np.abs(b).max(axis=0))


@pytest.mark.parametrize("call, match", [
    (lambda: haptic_event(networks.draft(None).system("voltage"), 150.0, n_cycles=np.nan),
     "n_cycles must be finite and > 0, got nan"),
    (lambda: haptic_event(networks.draft(None).system("voltage"), 150.0, brake_cycles=-1),
     "brake_cycles must be finite and >= 0"),
    (lambda: haptic_event(networks.draft(None).system("voltage"), np.float64(-3.0)),
     "frequency must be finite and > 0 Hz, got -3"),
    (lambda: steady_state(networks.draft().system(), -1.0), "frequency_hz must be finite and > 0"),
])
def test_messages_name_the_right_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_helpers_refuse_non_positive_frequencies():
    from lra_lib import closed_forms
    for fn in (closed_forms.case_motion_ratio, closed_forms.skin_transmissibility,
               closed_forms.energy_efficiency_from_momentum):
        with pytest.raises(ValueError, match="frequency_hz must be finite and > 0"):
            fn(LRAParameters(), 0.0)


def test_no_numpy_repr_in_messages():
    with pytest.raises(ValueError) as info:
        haptic_event(networks.draft(None).system("voltage"), 150.0, n_cycles=np.float64(1e-6))
    assert "np.float64" not in str(info.value)


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scales=st.lists(st.floats(-6, 6), min_size=6, max_size=6),
       drive=st.sampled_from(["force", "voltage"]))
def test_random_parameters_over_decades_close_or_are_refused(scales, drive):
    # Parameters spread over twelve decades around the draft's: either the
    # exact ledger closes to its tolerance, or the request is refused with a
    # message; never a result that does not close.
    names = ("m1", "m2", "k_skin", "b_skin", "m_skin", "l_e")
    base = LRAParameters()
    values = {n: getattr(base, n) * 10.0**s for n, s in zip(names, scales)}
    try:
        system = networks.draft(base.replace(**values)).system(drive)
        t = drives.time_grid(0.05)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            led = energy_ledger(simulate(system, t, drives.sine(t, 150.0)))
    except ValueError as exc:
        assert str(exc) and "\n" not in str(exc)
        return
    assert led.closure < 1e-6
    assert np.isfinite(led.residual)
    if any(led[k] != 0 for k in system.losses):
        assert np.isfinite(metrics.ee(led))


# ------------------------------------------------ the steady-state path, guarded
@pytest.mark.parametrize("args, fragment", [
    # the phasor solve cannot represent the model: the balance does not close
    (["steady", "--set", "k_skin=1e20", "--ratio", "1", "--json"],
     "steady state of draft (force drive) does not close"),
    (["sweep", "--param", "k_skin=1e300,1", "--out", "x.nc"], "does not close"),
    (["steady", "--voltage", "1", "--set", "r_e=1e300", "--json"], "steady state"),
    (["sweep", "--param", "r_e=1e300,8", "--voltage", "1", "--out", "x.nc"], "steady state"),
    # the net power is round-off of what the source exchanges
    (["steady", "--zeta", "0", "--set", "b_skin=1e-320", "--json"], "cannot be resolved"),
    (["steady", "--frequency", "1e-10", "--json"], "Hz is outside 0.001 Hz to 1 GHz"),
    # overflow: a named error, never a null in the JSON
    (["steady", "--voltage", "1e200", "--json"], "overflow double precision"),
    # messages that name the input and what to change
    (["burst", "--set", "k_skin=1e20"], "cannot be resolved"),
    (["simulate", "--waveform", "pulse", "--frequency", "3000"], "lower the frequency or dt"),
    (["jig", "--frequency", "1e7"], "drive at most 10000 Hz"),
    (["sweep", "--param", "network=draft,jig", "--out", "x.nc"], "give at least one too"),
    (["steady", "--set", "n_contact=1e20"], "n_contact must be an integer from 1 to"),
    (["steady", "--zeta", "-1"], "--zeta: zeta must be >= 0"),
    # modes of a model double precision cannot resolve
    (["modes", "--set", "k_skin=1e20"], "actuator's mode of draft (force drive) cannot be "
                                        "resolved"),
    (["modes", "--set", "k_skin=1e40"], "cannot be resolved"),
    (["modes", "--set", "m_skin=1e-15"], "cannot be resolved"),
    (["steady", "--at-mode", "--set", "k_skin=1e100"], "cannot be resolved"),
    # a sweep where nothing is dissipated anywhere
    (["sweep", "--param", "zeta=0", "--set", "b_skin=0", "--out", "x.nc"],
     "undefined at every point"),
])
def test_the_steady_state_is_refused_where_it_cannot_be_trusted(capsys, tmp_path, monkeypatch,
                                                               args, fragment):
    monkeypatch.chdir(tmp_path)
    refused(capsys, args, fragment)
    assert not [p for p in os.listdir(tmp_path) if not p.startswith(".")]


def test_the_stiff_skin_is_right_where_it_is_accepted(capsys):
    # up to 1e10 N/m the draft's skin is resolved and its ee converges to the
    # clamped limit; at 1e14 a warning says how far the balance closes
    values = []
    for k in ("1e6", "1e8", "1e10"):
        # 0.04 N at the mode: within the stroke limit, so that no warning is expected
        assert main(["steady", "--set", f"k_skin={k}", "--force", "0.04", "--ratio", "1",
                     "--json"]) == 0
        out, err = capsys.readouterr()
        values.append(json.loads(out)["ee"])
        assert err == ""
    assert values[2] == pytest.approx(values[1], rel=1e-3)
    assert main(["steady", "--set", "k_skin=1e14", "--force", "0.04", "--ratio", "1",
                 "--json"]) == 0
    out, err = capsys.readouterr()
    assert "closes only to" in err and json.loads(out)["warnings"]


def test_a_lossless_model_has_no_growing_or_overdamped_mode(capsys):
    assert main(["modes", "--zeta", "0", "--set", "b_skin=0", "--json"]) == 0
    out = json.loads(capsys.readouterr()[0])
    kinds = {m["kind"] for m in out["modes"]}
    assert kinds == {"rigid-body", "oscillatory"}
    assert all(m["damping_ratio"] is None or m["damping_ratio"] >= 0 for m in out["modes"])
    assert all(m["eigenvalue_real"] <= 0 for m in out["modes"])


@pytest.mark.parametrize("order", [(0.0, 0.1), (0.1, 0.0)])
def test_a_lossless_point_in_a_sweep_is_nan_in_either_order(order):
    from lra_lib.studies.sweep import Model, sweep

    with pytest.warns(AccuracyWarning, match="ee, relative_residual undefined"):
        ds = sweep({"zeta": list(order)}, Model(params=LRAParameters(b_skin=0.0)))
    lossless = int(np.argmin(order))
    assert np.isnan(ds["ee"].values[lossless])
    # the other point dissipates in the LRA's damper only: ee is 0, not undefined
    assert ds["ee"].values[1 - lossless] == 0 and ds["source_power"].values[1 - lossless] > 0


def test_an_undamped_network_at_its_mode_is_refused():
    p = LRAParameters(zeta=0.0, b_skin=0.0)
    system = networks.draft(p).system()
    from lra_lib.analysis.model import modes

    f = modes(system).lra_frequency_hz
    with pytest.raises(ValueError, match="singular"):
        steady_state(system, f)
    # off the mode it is a steady state like any other
    assert np.isfinite(float(steady_state(system, 0.9 * f).amplitude("x_lra")))


# ------------------------------------------------------- interrupted, and files
@pytest.mark.slow
@pytest.mark.parametrize("sig, code, word", [("SIGTERM", 143, "terminated"),
                                             ("SIGINT", 130, "interrupted")])
def test_a_stopped_sweep_leaves_no_file(tmp_path, sig, code, word):
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    lra = str(Path(sys.executable).with_name("lra"))
    out = tmp_path / "big.nc"
    proc = subprocess.Popen([lra, "sweep", "--param", "m2=0.1:0.45:2000", "--param",
                             "zeta=geom:0.01:1:2000", "--param", "ratio=0.9:1.1:20",
                             "--memory", "200MB", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not list(tmp_path.glob(".big.nc.*")):       # the streamed file has begun
            assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
            time.sleep(0.1)
        proc.send_signal(getattr(signal, sig))
        t0 = time.monotonic()
        _, err = proc.communicate(timeout=20)
        assert time.monotonic() - t0 < 5                    # promptly
    finally:
        proc.kill()
    assert proc.returncode == code
    lines = [line for line in err.strip().splitlines() if not line.startswith("sweep:")]
    assert len(lines) == 1 and word in lines[0], err
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_an_interrupted_loaded_bench_leaves_no_busy_process():
    """Ctrl-C during ``lra bench --load 2``: one line, status 130, and the busy
    processes it started are gone (the command exits without unwinding)."""
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    lra = str(Path(sys.executable).with_name("lra"))
    proc = subprocess.Popen([lra, "bench", "--load", "2"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    children = lambda: subprocess.run(                               # noqa: E731
        ["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
    try:
        deadline = time.monotonic() + 30
        while len(children()) < 2:                  # the busy processes have started
            assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
            time.sleep(0.1)
        started = children()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 130 and "interrupted" in err.strip().splitlines()[-1]
    time.sleep(0.5)
    alive = [pid for pid in started if Path(f"/proc/{pid}").exists()
             and "while True" in Path(f"/proc/{pid}/cmdline").read_text(errors="replace")]
    assert not alive


def test_a_csv_and_its_sidecar_are_written_together(tmp_path, capsys, monkeypatch):
    import resource

    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "--param", "m2=0.2,0.3", "--out", "x.csv"]) == 0
    capsys.readouterr()
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, hard))
    try:
        refused(capsys, ["sweep", "--param", "m2=0.2:0.3:40", "--param", "zeta=0.01,0.1",
                         "--out", "x.csv"], "file-size limit")
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert main(["plot", "x.csv", "--quantity", "ee", "--out", "x.png"]) == 0


@pytest.mark.parametrize("change, fragment", [
    (lambda m: m.update(dims="m2"), "'dims' must map each dimension"),
    (lambda m: next(iter(m["variables"].values())).pop("name"), "'variables' must map"),
    (lambda m: m.update(sizes={"m2": "2"}), "'sizes' must give a whole number"),
    (lambda m: m.update(coords=[]), "'coords' must be an object"),
])
def test_a_broken_sidecar_is_one_line(capsys, tmp_path, monkeypatch, change, fragment):
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "--param", "m2=0.2,0.3", "--out", "x.csv"]) == 0
    capsys.readouterr()
    meta = json.loads((tmp_path / "x.csv.json").read_text())
    change(meta)
    (tmp_path / "x.csv.json").write_text(json.dumps(meta))
    refused(capsys, ["plot", "x.csv", "--quantity", "ee", "--out", "p.png"], fragment)


# ----------------------------------------------------- silent numbers, closed
@pytest.mark.parametrize("m", [1e-20, 1e-15, 1e-9, 1e-3, 0.5, 0.999, 1.0, 1.5, 1e3, 1e9, 1e20])
def test_the_efficiency_limit_keeps_its_digits_from_tiny_to_huge_m(m):
    # (sqrt(1+M) - 1)/(sqrt(1+M) + 1), against 50-digit arithmetic: at M = 1e-17 the
    # plain form gave exactly 0
    from types import SimpleNamespace

    import mpmath

    mpmath.mp.dps = 50
    root = mpmath.sqrt(1 + mpmath.mpf(m))
    exact = float((root - 1) / (root + 1))
    system = SimpleNamespace(name="t", roles=SimpleNamespace(transducer=(1.0, 1.0, 1.0 / m)))
    assert float(metrics.efficiency_limit(system)) == pytest.approx(exact, rel=1e-14)


def test_the_efficiency_limit_of_a_huge_resistance_is_not_zero(capsys):
    out = json.loads(_run(capsys, ["steady", "--network", "kelvin_voigt", "--voltage", "1",
                                   "--set", "r_e=1e17", "--json"]))
    assert out["efficiency_limit"] == pytest.approx(2.65e-17, rel=0.01)
    assert out["supply_to_skin_efficiency"] < out["efficiency_limit"]


def _run(capsys, args):
    assert main(args) == 0
    return capsys.readouterr().out


# ------------------------------------------------------- files read, bounded
def _network_file_cases(tmp_path):
    from pathlib import Path

    base = (Path(__file__).resolve().parents[1] / "examples" / "draft.toml").read_text()
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.toml"
    zero.symlink_to("/dev/zero")
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n" + base)
    inline = tmp_path / "inline.toml"
    inline.write_text("x = " + "{a = " * 5000 + "1" + "}" * 5000 + "\n" + base)
    big = tmp_path / "big.toml"
    with open(big, "w") as fh:
        fh.write(base)
        fh.write("#" * (33 << 20) + "\n")
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    return [(fifo, "is not a regular file"), (zero, "is not a regular file"),
            (deep, "nested too deeply"), (inline, "nested too deeply"),
            (big, "is more than 33,554,432 bytes"), (folder, "is not a regular file"),
            (tmp_path / "missing.toml", "cannot read the network file")]


def test_a_network_file_is_read_bounded(capsys, tmp_path):
    # a FIFO would block for ever and /dev/zero never end: neither is opened; a file
    # nested ten thousand deep or larger than any network is refused in one line
    import time

    for path, fragment in _network_file_cases(tmp_path):
        t0 = time.monotonic()
        refused(capsys, ["steady", "--network", str(path), "--json"], fragment)
        assert time.monotonic() - t0 < 10, path


def test_a_network_file_with_a_byte_order_mark_reads(capsys, tmp_path):
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "examples" / "draft.toml").read_text()
    path = tmp_path / "bom.toml"
    path.write_bytes("\ufeff".encode() + text.encode())
    out = json.loads(_run(capsys, ["steady", "--network", str(path), "--frequency", "150",
                                   "--json"]))
    plain = json.loads(_run(capsys, ["steady", "--frequency", "150", "--json"]))
    assert out["ee"] == pytest.approx(plain["ee"], rel=1e-12)


def test_make_check_set_refuses_a_network_it_cannot_read_in_one_line(tmp_path):
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    proc = subprocess.run(["make", "--no-print-directory", "check-set", f"SET=network={fifo}"],
                          cwd=root, capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0 and "is not a regular file" in proc.stderr
    assert "Traceback" not in proc.stderr


# ------------------------------------------------------------ streams, files
def _lra(args, **kwargs):
    import subprocess
    import sys
    from pathlib import Path

    return subprocess.run([str(Path(sys.executable).with_name("lra")), *args],
                          capture_output=True, timeout=120, **kwargs)


@pytest.mark.slow
def test_a_closed_output_is_one_line():
    import subprocess
    import sys
    from pathlib import Path

    lra = Path(sys.executable).with_name("lra")
    done = subprocess.run(f"exec 1>&-; {lra} steady --json", shell=True,
                          stderr=subprocess.PIPE, timeout=120)
    assert done.returncode == 2
    assert done.stderr.decode().strip().splitlines() == [
        "lra: error: the output is closed: there is nowhere to write the result"]


@pytest.mark.slow
@pytest.mark.parametrize("env", [{"PYTHONIOENCODING": "ascii"},
                                 {"LC_ALL": "C", "PYTHONUTF8": "0"}])
def test_an_ascii_terminal_gets_ascii_tables(env):
    import os as _os

    full = {k: v for k, v in _os.environ.items() if k not in ("PYTHONIOENCODING", "LC_ALL",
                                                               "LANG", "PYTHONUTF8")}
    full.update(env)
    for args in (["jig", "--actuator", "g1040003d"], ["steady", "--set", "m2=-1"],
                 ["click", "--waveform", "min-energy", "--duration", "0.02", "--target",
                  "1e-7"]):
        done = _lra(args, env=full)
        assert b"Traceback" not in done.stderr, done.stderr
        done.stdout.decode("ascii")
        done.stderr.decode("ascii")
    jig = _lra(["jig", "--actuator", "g1040003d"], env=full).stdout.decode("ascii")
    assert "609.3 um" in jig                     # the stroke, µm written in ASCII


def test_a_sidecar_folder_is_refused_before_any_file_is_written(capsys, tmp_path,
                                                                  monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out.csv.json").mkdir()
    refused(capsys, ["sweep", "--param", "m2=0.1:0.4:3", "--out", "out.csv"],
            "out.csv.json, where the CSV's sidecar goes, is a folder")
    assert not (tmp_path / "out.csv").exists()


def test_events_that_would_not_fit_are_refused_from_their_length():
    # the batch's records are estimated from the events' lengths before any is made
    from lra_lib.analysis.haptics import haptic_events

    system = networks.draft(LRAParameters().batch(m2=[0.2, 0.3])).system("voltage")
    with pytest.raises(ValueError, match=r"haptic events of up to [\d,]+ samples each \(32 a "
                                         r"period over .* would need about .* more than the "
                                         r"limit of 1000 B"):
        haptic_events(system, 151.0, memory_limit=1000)
    assert haptic_events(system, 151.0).input_energy.shape == (2,)



# ------------------------------------------------- resources, estimated first
@pytest.mark.parametrize("args, fragment", [
    # a drive sampled far finer than any use, refused before its record is made
    (["burst", "--frequency", "0.001"], "sampled 100,000,000 times a period with dt = 1e-05 s"),
    (["burst", "--set", "m1=1000"], "sampled 100,384,066 times a period"),

    (["sweep", "--sample", "lhs:400000000", "--range", "m2=0.1:0.4", "--out", "x.nc"],
     "a sample of 400,000,000 points over 1 range"),
])
def test_what_would_not_fit_is_refused_before_it_is_made(capsys, tmp_path, monkeypatch, args,
                                                          fragment):
    import resource
    import time

    monkeypatch.chdir(tmp_path)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.monotonic()
    refused(capsys, args, fragment)
    assert time.monotonic() - t0 < 10
    # nothing of the size it would need was allocated (ru_maxrss is in KiB)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 500_000


@pytest.mark.parametrize("args, fragment", [
    (["bench", "--npar", "1000000"], "would take about 111,111,111 hours, more than the "
                                     "benchmark's 1 hour: lower --npar or --cycles"),
    (["bench", "--sweeps", "--large-points", "1e12"], "a 1,000,000,000,000-point grid would take"),
    (["bench", "--load", "100000"], "--load must be from 0 to"),
])
def test_a_benchmark_that_would_not_end_is_refused_first(capsys, args, fragment):
    import time

    t0 = time.monotonic()
    refused(capsys, args, fragment)
    assert time.monotonic() - t0 < 5


# ------------------------------------------------------- a click says what it did
def _json_with_warnings(capsys, args):
    assert main([*args, "--json"]) == 0
    out, err = capsys.readouterr()
    return json.loads(out), err


@pytest.mark.slow
def test_a_closed_loop_that_does_not_lock_says_so(capsys):
    # started at 1 Hz, the loop follows its own slow back-EMF: it reports the
    # frequency it ran at, not the actuator's, and warns
    out, err = _json_with_warnings(capsys, ["click", "--waveform", "closed-loop", "--duration",
                                            "0.02", "--target", "1e-7", "--frequency", "1"])
    assert out["start_frequency_hz"] == 1.0
    assert out["drive_frequency_hz"] < 2.0 and out["mode_hz"] > 150
    assert any("did not lock onto the resonance" in w for w in out["warnings"])
    assert "did not lock" in err
    # a part 15 % above the nominal, started at it: the loop ends below the mode
    out, _ = _json_with_warnings(capsys, ["click", "--waveform", "closed-loop", "--duration",
                                          "0.06", "--target", "4.5e-8", "--frequency", "150",
                                          "--set", "f_n=172.5"])
    assert any("did not lock" in w for w in out["warnings"])
    # at the nominal it locks, and says nothing
    out, _ = _json_with_warnings(capsys, ["click", "--waveform", "closed-loop", "--duration",
                                          "0.02", "--target", "1e-7"])
    assert abs(out["drive_frequency_hz"] / out["mode_hz"] - 1) < 0.1
    assert out["warnings"] == []


def test_a_click_that_peaks_after_its_duration_says_so(capsys):
    out, _ = _json_with_warnings(capsys, ["click", "--waveform", "closed-loop", "--duration",
                                          "1e-4", "--target", "1e-7"])
    assert out["perceived_displacement_m"] == pytest.approx(1e-7, rel=1e-12)
    assert out["peak_displacement_m"] > 100 * out["perceived_displacement_m"]
    assert any("times the target over the whole click" in w for w in out["warnings"])
    out, _ = _json_with_warnings(capsys, ["click", "--waveform", "min-energy", "--duration",
                                          "0.02", "--target", "1e-7"])
    assert out["peak_displacement_m"] >= out["perceived_displacement_m"]


# --------------------------------------------- messages that say what to change
def _files_for_messages(tmp_path):
    from pathlib import Path

    base = (Path(__file__).resolve().parents[1] / "examples" / "draft.toml").read_text()
    files = {}
    files["k0"] = base.replace("k = 4441.321980490211", "k = 0.0")
    files["nan"] = base.replace("stroke_limit = 5e-4", "stroke_limit = nan")
    files["coil"] = base.replace("r_e = 8.0\nl_e = 4e-5\nbl = 1.0\n", "")
    files["nul"] = base.replace("[bodies]\n", '[bodies]\n"b\\u0000c" = 0.1\n')
    files["twice"] = base.replace('flow = "skin_damper"', 'flow = ["skin_damper", "skin_damper"]')
    files["nested"] = base.replace('elements = ["skin_spring"]', 'elements = [["skin_spring"]]')
    files["table"] = base.replace('elements = ["skin_spring"]', 'elements = [{a = 1}]')
    files["pair"] = base.replace('elements = ["skin_spring"]',
                                 'elements = ["skin_spring", "skin_spring"]')
    out = {}
    for name, text in files.items():
        path = tmp_path / f"{name}.toml"
        path.write_text(text)
        out[name] = str(path)
    return out


@pytest.mark.parametrize("args, fragment", [
    (["sweep", "--param", "k_skin=1e30", "--out", "x.nc"],
     "the model's equations are singular in double precision"),
    (["burst", "--dt", "1e-300"], "sampled 6.6 × 10²⁹⁷ times a period with dt = 1e-300 s; "
                                  "more than 1,000,000 add nothing but memory: use dt >="),
    (["steady", "--frequency", "1e-300"], "'1e-300' Hz is outside 0.001 Hz to 1 GHz"),
    (["burst", "--frequency", "1e300"], "'1e300' Hz is outside 0.001 Hz to 1 GHz"),
    (["steady", "--ratio", "1e-300"], "'1e-300' is outside 0.000001 to 1,000,000 times f_n"),
    (["simulate", "--network", "{k0}"], "the actuator's spring has no stiffness "
                                        "(lra_spring.k = 0), so it has no natural frequency"),
    (["sweep", "--network", "{k0}", "--param", "case.m=0.1,0.2", "--out", "x.nc"],
     "the actuator's spring has no stiffness"),
    (["sweep", "--scheduler", "tcp://" + "a" * 300 + ":1", "--param", "zeta=0.1", "--out",
      "x.nc"], "the host name is not one a network can resolve"),
    (["sweep", "--scheduler", "inproc://nothing", "--param", "zeta=0.1", "--out", "x.nc"],
     "only tcp:// addresses are supported"),
    (["steady", "--network", "{coil}"], "[coil]: is empty: give r_e [ohm], l_e [H] and bl"),
    (["steady", "--network", "{nul}"], "a name must be printable text"),
    # a flow counted twice gave twice the skin's energy (ee 0.061 for 0.030)
    (["steady", "--network", "{twice}"], "skin flow name 'skin_damper' is used twice"),
    (["modes", "--network", "{nested}"], "['skin_spring'] is not an element attached to"),
    (["modes", "--network", "{table}"], "{'a': 1} is not an element attached to"),
    (["steady", "--network", "{pair}"], "element of connection 'skin_input' name "
                                        "'skin_spring' is used twice"),
    (["steady", "--network", "{nan}"], "[actuator]: stroke_limit must be a finite number [m], "
                                       "got nan"),
    (["click", "--waveform", "open-loop", "--duration", "0.02", "--target", "-1e-7"],
     "argument --target: '-1e-7' must be > 0"),
    (["sweep", "--param", "m2=1_0,2", "--out", "x.nc"], "m2: '1_0' is not a number"),
    (["sweep", "--param", "m2=" + ",".join(["0.1"] * 20000), "--out", "x.nc"],
     "(79,999 characters)"),
])
def test_a_message_says_what_to_change(capsys, tmp_path, monkeypatch, args, fragment):
    files = _files_for_messages(tmp_path)
    monkeypatch.chdir(tmp_path)
    line = refused(capsys, [a.format(**files) if a.startswith("{") else a for a in args],
                   fragment)
    assert len(line) < 1000                        # never the input echoed whole
    for word in ("Singular matrix", "ZeroDivisionError", "Maximum allowed", "idna",
                 "unpack", "VLEN"):
        assert word not in line


def test_an_erm_refuses_a_skin_between_the_actuators_bodies(capsys, tmp_path):
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "examples" / "draft.toml").read_text()
    text = text.replace('name = "skin_damper"\nbetween = ["skin", "ground"]',
                        'name = "skin_damper"\nbetween = ["lra", "case"]')
    path = tmp_path / "odd.toml"
    path.write_text(text)
    refused(capsys, ["erm", "--network", str(path), "--frequency", "150"],
            "the skin's damper 'skin_damper' joins the actuator's moving mass and housing")


def test_a_relative_output_from_a_removed_folder_names_the_path(capsys, tmp_path, monkeypatch):
    gone = tmp_path / "gone"
    gone.mkdir()
    monkeypatch.chdir(gone)
    gone.rmdir()
    refused(capsys, ["sweep", "--param", "m2=0.1,0.2", "--out", "rel.nc"],
            "rel.nc: the working directory no longer exists")


def test_an_overdamped_mode_is_not_driven_at_without_a_warning(capsys):
    # at zeta = 1 the LRA's "mode" is a real eigenvalue: the default drive frequency,
    # its |eigenvalue| / 2 pi, is no resonance, and the command says so
    out, err = _json_with_warnings(capsys, ["steady", "--zeta", "1"])
    assert any("the LRA's mode is overdamped here" in w for w in out["warnings"])
    assert out["frequency_hz"] == pytest.approx(130.81, abs=0.01)
    out, _ = _json_with_warnings(capsys, ["steady", "--zeta", "1", "--frequency", "151.67"])
    assert not any("overdamped" in w for w in out["warnings"])
    out, _ = _json_with_warnings(capsys, ["steady", "--zeta", "0.5"])
    assert not any("overdamped" in w for w in out["warnings"])
    out, _ = _json_with_warnings(capsys, ["click", "--actuator", "g1040003d", "--waveform",
                                          "open-loop", "--duration", "0.02", "--target",
                                          "1e-7"])
    assert out["actuator"] == "g1040003d"
