"""The ``lra`` command: the library's studies from the shell.

Every subcommand accepts ``--set NAME=VALUE`` (repeatable; a field of
:class:`lra_lib.LRAParameters` in SI units), ``--zeta Z`` and ``--json``
(one JSON object on stdout). A bad argument exits with status 2 and one line
on stderr.

Examples
--------
::

    lra modes --json
    lra steady --zeta 0.01 --ratio 1.0 --json
    lra simulate --zeta 1 --drive pulse --method trapezoid --json
    lra steady --drive-mode voltage --voltage 2 --set r_e=12 --json
    lra burst --cycles 4 --brake 2 --amplitude 2 --json
    lra sweep --drive pulse --method exact --out sweep.csv
    lra plot sweep.csv --quantity leak_percent --out leak.png
    lra bench --json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from .drives import DRIVES, make_drive, time_grid
from .electrical import DRIVE_MODES, electrical_ledger, electrical_steady_state
from .haptics import EVENT_KINDS, haptic_event
from .perception import CONDITIONS, describe, threshold_displacement
from .ledger import METHODS
from .model import modes
from .parameters import LRAParameters
from .simulate import simulate
from .sweep import EXPERIMENTS, SWEEP_METHODS, SweepTable, sweep

__all__ = ["main", "parse_overrides"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def parse_overrides(items, zeta=None) -> LRAParameters:
    """Parameters from ``--set NAME=VALUE`` strings (and an optional zeta).

    Raises
    ------
    ValueError
        For a malformed item, an unknown name, or an invalid value.
    """
    try:
        params = LRAParameters.from_overrides(items)
    except ValueError as exc:
        raise ValueError(f"--set: {exc}") from None
    return params if zeta is None else params.replace(zeta=zeta)


def _finite(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not finite")
    return value


def _positive(text):
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return value


def _count(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return value


def _fraction(text):
    value = _finite(text)
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be in (0, 1]")
    return value


def _build_parser() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="override a parameter in SI units (f_n [Hz], zeta, m1, m2 [kg], "
                             "n_contact, k_skin [N/m], b_skin [N s/m], m_skin [kg], "
                             "r_e [ohm], l_e [H], bl [N/A], stroke_limit [m])")
    common.add_argument("--zeta", type=_finite, help="LRA damping ratio")
    common.add_argument("--json", action="store_true", help="print one JSON object")

    parser = _Parser(prog="lra", description="Energy flows of a linear resonant "
                     "actuator held in the hand (lra_lib).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    sub.add_parser("modes", parents=[common], help="eigenvalues of the coupled model")

    electrical = argparse.ArgumentParser(add_help=False)
    electrical.add_argument("--drive-mode", choices=DRIVE_MODES, default="current",
                            help="'current': the force (Bl i) is prescribed, as the "
                                 "mechanical model; 'voltage': the coil's voltage is")
    electrical.add_argument("--force", type=_positive, default=1.0,
                            help="force amplitude, current drive [N]")
    electrical.add_argument("--voltage", type=_positive, default=1.0,
                            help="voltage amplitude, voltage drive [V]")

    p = sub.add_parser("steady", parents=[common, electrical],
                       help="periodic steady state under a sine")
    p.add_argument("--ratio", type=_positive, default=1.0, help="drive frequency / f_n")

    p = sub.add_parser("simulate", parents=[common, electrical],
                       help="simulate and take the energy ledger")
    p.add_argument("--ratio", type=_positive, default=1.0, help="drive frequency / f_n")
    p.add_argument("--drive", choices=DRIVES, default="sine")
    p.add_argument("--cycles", type=_positive, default=400.0, help="run length in cycles of f_n")
    p.add_argument("--dt", type=_positive, default=1e-4, help="time step [s]")
    p.add_argument("--window", type=_fraction, default=0.25, help="final fraction analysed")
    p.add_argument("--method", choices=METHODS, default="exact")

    p = sub.add_parser("burst", parents=[common],
                       help="one haptic event from rest: energy, peak skin motion, timing")
    p.add_argument("--ratio", type=_positive, default=1.0, help="event frequency / f_n")
    p.add_argument("--kind", choices=EVENT_KINDS, default="burst",
                   help="'burst': --cycles of sine then --brake antiphase cycles; "
                        "'pulse': one rectangular pulse of half a period")
    p.add_argument("--cycles", type=_positive, default=4.0, help="cycles of drive")
    p.add_argument("--brake", type=_finite, default=0.0, help="cycles of antiphase braking")
    p.add_argument("--drive-mode", choices=DRIVE_MODES, default="voltage")
    p.add_argument("--amplitude", type=_positive, default=1.0,
                   help="drive amplitude: voltage [V], or force [N] for a current drive")
    p.add_argument("--dt", type=_positive, default=1e-5, help="time step [s]")
    p.add_argument("--threshold", choices=CONDITIONS, default="grasp",
                   help="detection threshold for the just-perceptible energy")

    p = sub.add_parser("sweep", parents=[common, electrical],
                       help="the draft's grid study, to CSV")
    p.add_argument("--nratio", type=_count, default=10)
    p.add_argument("--nzeta", type=_count, default=10)
    p.add_argument("--ratio-range", type=_positive, nargs=2, default=(0.95, 1.05),
                   metavar=("LOW", "HIGH"))
    p.add_argument("--zeta-range", type=_positive, nargs=2, default=(0.01, 1.0),
                   metavar=("LOW", "HIGH"))
    p.add_argument("--drive", choices=DRIVES, default="sine")
    p.add_argument("--method", choices=SWEEP_METHODS, default="exact")
    p.add_argument("--experiment", choices=EXPERIMENTS, default="drive",
                   help="'drive': sweep the drive frequency (the text); 'natural': "
                        "sweep the LRA's f_n at a fixed drive (Listing 1)")
    p.add_argument("--cycles", type=_positive, default=400.0)
    p.add_argument("--dt", type=_positive, default=1e-4, help="time step [s]")
    p.add_argument("--window", type=_fraction, default=0.25)
    p.add_argument("--out", required=True, help="CSV file to write")

    p = sub.add_parser("plot", parents=[common], help="heatmap of a sweep CSV")
    p.add_argument("csv", help="CSV file written by 'lra sweep'")
    p.add_argument("--quantity", required=True, help="column to plot, e.g. leak_percent")
    p.add_argument("--out", required=True, help="image file to write (.png, .svg, .pdf)")

    p = sub.add_parser("bench", parents=[common],
                       help="time the draft's study by its own method and by the library")
    p.add_argument("--npar", type=_count, default=10)
    p.add_argument("--cycles", type=_positive, default=400.0)
    p.add_argument("--experiment", choices=EXPERIMENTS, default="natural")
    p.add_argument("--steady-grid", type=_count, default=1000,
                   help="size per axis of the steady-state sweep timed as well")
    return parser


def _cmd_modes(args, params):
    m = modes(params)
    return {"modes": m.as_records(), "lra_mode_frequency_hz": m.lra_frequency_hz,
            "lra_mode_damping_ratio": m.lra_damping_ratio,
            "undamped_lra_frequency_estimate_hz":
                params.f_n * math.sqrt(1 + params.m1 / params.m2)}


def _drive_amplitude(args, params):
    """The prescribed amplitude: current (force / Bl) [A] or voltage [V]."""
    return args.force / params.bl if args.drive_mode == "current" else args.voltage


def _cmd_steady(args, params):
    f = args.ratio * params.f_n
    es = electrical_steady_state(params, f, args.drive_mode, _drive_amplitude(args, params))
    s = es.mechanical
    out = {"drive_frequency_hz": f, "drive_mode": args.drive_mode,
           "force_n": abs(complex(s.force)),
           "source_power_w": s.source_power, "lra_mass_input_power_w": s.lra_mass_input_power,
           "case_input_power_w": s.case_input_power, "lra_damper_power_w": s.lra_damper_power,
           "skin_input_power_w": s.skin_input_power, "skin_damper_power_w": s.skin_damper_power,
           "residual_power_w": s.residual_power}
    for name in ("x1", "x2", "x3", "x21"):
        out[f"{name}_amplitude_m"] = s.amplitude(name)
        out[f"{name}_phase_rad"] = s.phase(name)
    out.update(ee=s.ee, eo_displacement_m_per_n=s.eo_displacement,
               eo_velocity_m_s_per_n=s.eo_velocity, gain=s.gain,
               current_amplitude_a=abs(complex(es.current)),
               voltage_amplitude_v=abs(complex(es.voltage)),
               supply_power_w=es.supply_power, copper_loss_w=es.copper_loss_power,
               mechanical_power_w=es.mechanical_power,
               supply_to_skin_efficiency=es.supply_to_skin_efficiency,
               supply_to_mechanical_efficiency=es.supply_to_mechanical_efficiency,
               stroke_limit_m=params.stroke_limit,
               exceeds_stroke_limit=bool(s.amplitude("x21") > params.stroke_limit))
    return {k: (float(v) if isinstance(v, (float, np.floating, np.ndarray)) else v)
            for k, v in out.items()}



def _cmd_simulate(args, params):
    t = time_grid(args.cycles / params.f_n, args.dt)
    f = args.ratio * params.f_n
    amplitude = args.force if args.drive_mode == "current" else args.voltage
    u = make_drive(args.drive, t, f, amplitude)
    traj = simulate(params, t, u, drive_mode=args.drive_mode)
    el = electrical_ledger(traj, args.window, args.method)
    led = el.mechanical
    stroke = float(np.abs(traj["x1"] - traj["x2"]).max())
    return {"drive": args.drive, "drive_mode": args.drive_mode, "drive_frequency_hz": f,
            "method": args.method, "window_s": led.duration,
            "supply_energy_j": el.supply, "copper_loss_j": el.copper_loss,
            "magnetic_energy_change_j": el.magnetic_change,
            "supply_to_skin_efficiency": el.supply_to_skin_efficiency,
            "supply_to_mechanical_efficiency": el.supply_to_mechanical_efficiency,
            "electrical_residual_j": el.residual,
            "peak_stroke_m": stroke, "stroke_limit_m": params.stroke_limit,
            "exceeds_stroke_limit": stroke > params.stroke_limit,
            "source_energy_j": led.source, "lra_mass_input_energy_j": led.lra_mass_input,
            "case_input_energy_j": led.case_input, "lra_damper_energy_j": led.lra_damper,
            "skin_input_energy_j": led.skin_input, "skin_damper_energy_j": led.skin_damper,
            "stored_energy_change_j": led.stored_change, "residual_j": led.residual,
            "relative_residual": led.relative_residual, "leak_percent": led.leak_percent,
            "ee": led.ee}


def _cmd_burst(args, params):
    f = args.ratio * params.f_n
    if args.brake < 0:
        raise ValueError(f"--brake must be >= 0 cycles, got {args.brake!r}")
    e = haptic_event(params, f, args.kind, args.cycles, args.brake, args.amplitude,
                     args.drive_mode, args.dt)
    out = {"frequency_hz": f, "kind": args.kind, "drive_mode": args.drive_mode,
           "amplitude": args.amplitude, "stroke_limit_m": params.stroke_limit}
    out.update(e.as_dict())
    out["energy_per_event_j"] = e.supply_energy_j
    threshold = float(threshold_displacement(min(f, 300.0), args.threshold))
    out["threshold_condition"] = describe(args.threshold)
    out["threshold_displacement_m"] = threshold
    out["perceptible"] = bool(e.peak_skin_displacement_m >= threshold)
    out["just_perceptible_energy_j"] = e.scaled_to_peak(threshold)
    return out


def _progress(text):
    print(text, file=sys.stderr, flush=True)


def _cmd_sweep(args, params):
    t0 = time.perf_counter()
    table = sweep(params, args.nratio, args.nzeta, tuple(args.ratio_range),
                  tuple(args.zeta_range), args.drive, args.method, args.experiment,
                  args.cycles, args.dt, args.window, args.force,
                  progress=lambda done, total: _progress(f"sweep: {done}/{total} rows"),
                  drive_mode=args.drive_mode, voltage=args.voltage)
    seconds = time.perf_counter() - t0
    table.to_csv(args.out)
    return {"out": args.out, "rows": table.n_ratio * table.n_zeta, "seconds": seconds,
            "max_relative_residual": float(np.max(table["relative_residual"])),
            "max_leak_percent": float(np.max(table["leak_percent"]))}


def _cmd_plot(args, params):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .plots import plot_heatmap

    try:
        table = SweepTable.from_csv(args.csv)
    except FileNotFoundError:
        raise ValueError(f"no such file: {args.csv}") from None
    ax = plot_heatmap(table, args.quantity)
    ax.figure.savefig(args.out, dpi=150)
    plt.close(ax.figure)
    return {"out": args.out, "quantity": args.quantity}


def _cmd_bench(args, params):
    from .bench import run_bench
    return run_bench(params, args.npar, args.cycles, args.experiment,
                     steady_grid=args.steady_grid, progress=_progress)


_COMMANDS = {"modes": _cmd_modes, "steady": _cmd_steady, "simulate": _cmd_simulate,
             "burst": _cmd_burst,
             "sweep": _cmd_sweep, "plot": _cmd_plot, "bench": _cmd_bench}


def _print_human(result, indent=""):
    for key, value in result.items():
        if isinstance(value, list) and value and isinstance(value[0], dict):
            print(f"{indent}{key}:")
            for item in value:
                print(indent + "  - " + ", ".join(
                    f"{k}={_fmt(v)}" for k, v in item.items()))
        else:
            print(f"{indent}{key}: {_fmt(value)}")


def _fmt(value):
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def main(argv=None) -> int:
    """Run the ``lra`` command; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    try:
        params = parse_overrides(args.set, args.zeta)
        result = _COMMANDS[args.command](args, params)
    except (ValueError, OSError) as exc:
        message = " ".join(str(exc).split())
        print(f"lra: error: {message}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(_jsonable(result), allow_nan=False))
    else:
        _print_human(result)
    return 0


def _jsonable(value):
    """Plain JSON types; NaN and infinities become null."""
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.ndarray, np.generic)):
        return _jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


if __name__ == "__main__":
    sys.exit(main())
