"""The ``lra`` command: the library's studies from the shell.

Every subcommand accepts ``--network NAME`` (a shipped network, ``draft`` by
default), ``--set NAME=VALUE`` (repeatable; a field of
:class:`lra_lib.LRAParameters` in SI units), ``--zeta Z`` and ``--json``
(one JSON object on stdout). The drive is chosen by its amplitude:
``--force N``, ``--current A`` or ``--voltage V``. A bad argument exits with
status 2 and one line on stderr.

JSON keys are the library's names with their unit as a suffix
(``source_power_w``, ``x_skin_amplitude_m``).

Examples
--------
::

    lra modes --json
    lra steady --zeta 0.01 --ratio 1.0 --json
    lra steady --network kelvin_voigt --voltage 2 --set r_e=12 --json
    lra simulate --zeta 1 --waveform pulse --method trapezoid --json
    lra burst --cycles 4 --brake 2 --voltage 2 --json
    lra sweep --waveform pulse --method exact --out sweep.nc
    lra plot sweep.nc --quantity leak_percent --out leak.png
    lra sweep --method steady --param m2=0.10:0.45:8 --param zeta=geom:0.01:1:10 \\
        --param ratio=0.9:1.1:41 --voltage 2 --out cube.nc
    lra plot cube.nc --quantity supply_to_skin_efficiency --x ratio --y zeta --sel m2=0.225
    lra sensitivity --case draft --json
    lra jig --actuator g1040003d --voltage 2.5 --json
    lra bench --json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings

import numpy as np

from . import metrics
from .actuators import ACTUATORS, actuator
from .checks import AccuracyWarning
from .drives import DRIVES, make_drive, time_grid
from .formatting import eng, percent, sci
from .haptics import EVENT_KINDS, haptic_event
from .io import DATASET_FORMATS, atomic_write, check_writable, load_dataset, save_dataset, suffixed
from .ledger import METHODS, energy_ledger
from .model import modes
from .networks import NETWORKS, build
from .parameters import LRAParameters
from .perception import CONDITIONS, THRESHOLD_RANGE_HZ, describe, threshold_displacement
from .sensitivity import CASES as SENSITIVITY_CASES
from .simulate import simulate
from .steady import steady_state
from .sweep import EXPERIMENTS, SWEEP_METHODS, draft_study

__all__ = ["main", "parse_overrides"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def parse_overrides(items, zeta=None, actuator_name: str = "draft") -> LRAParameters:
    """Parameters from an actuator preset, then ``--set NAME=VALUE`` strings and ``--zeta``.

    Raises
    ------
    ValueError
        For a malformed item, an unknown name, or an invalid value.
    """
    base = actuator(actuator_name)
    try:
        params = LRAParameters.from_overrides(items, base)
        return params if zeta is None else params.replace(zeta=zeta)
    except ValueError as exc:
        raise ValueError(f"--set: {exc}") from None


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


def _bytes(text):
    units = {"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "kib": 2**10, "mib": 2**20,
             "gib": 2**30}
    t = text.strip().lower()
    number = t.rstrip("abcdefghijklmnopqrstuvwxyz")
    unit = t[len(number):]
    if unit not in units:
        raise argparse.ArgumentTypeError(f"{text!r}: the unit must be one of B, kB, MB, GB, "
                                         f"KiB, MiB, GiB")
    value = _positive(number) * units[unit]
    return value


def _fraction(text):
    value = _finite(text)
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be in (0, 1]")
    return value


def _add_drive(parser, default):
    unit = {"force": "N", "current": "A", "voltage": "V"}
    group = parser.add_mutually_exclusive_group()
    for name in ("force", "current", "voltage"):
        group.add_argument(f"--{name}", type=_positive, metavar=unit[name],
                           help=f"drive with a {name} of this amplitude [{unit[name]}]"
                                + (f" (default: {default[1]:g} {unit[default[0]]} of "
                                   f"{default[0]})" if name == default[0] else ""))
    parser.set_defaults(drive_default=default)


def _drive(args):
    """The drive chosen on the command line: (name, amplitude)."""
    for name in ("force", "current", "voltage"):
        value = getattr(args, name, None)
        if value is not None:
            return name, value
    return args.drive_default


def _add_frequency(parser):
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--ratio", type=_positive,
                       help="drive frequency as a multiple of the LRA's own f_n, the housing "
                            "held fixed (default 1: at f_n, not at the coupled mode)")
    group.add_argument("--frequency", type=_positive, help="drive frequency [Hz]")
    group.add_argument("--at-mode", action="store_true",
                       help="drive at the LRA's mode in the coupled system (of the network "
                            "with its force drive), as the book's numbers are")


def _frequency(args, params):
    if args.frequency is not None:
        return args.frequency
    if getattr(args, "at_mode", False):
        return modes(build(args.network, params, "force").system()).lra_frequency_hz
    return (1.0 if args.ratio is None else args.ratio) * params.f_n


def _build_parser() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--network", choices=list(NETWORKS), default="draft",
                        help="the model: " + ", ".join(NETWORKS) + " (default: draft)")
    common.add_argument("--actuator", choices=list(ACTUATORS), default="draft",
                        help="the LRA: draft (the draft's) or g1040003d (a real 10 mm coin LRA, "
                             "identified from its datasheet); --set applies on top "
                             "(default: draft)")
    common.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="override a parameter in SI units, e.g. m2=0.18; names: "
                             + ", ".join(LRAParameters.field_names()))
    common.add_argument("--zeta", type=_finite, help="LRA damping ratio (default 0.01)")
    common.add_argument("--json", action="store_true", help="print one JSON object")

    parser = _Parser(prog="lra", description="Energy flows of a linear resonant "
                     "actuator held in the hand (lra_lib).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("modes", parents=[common], help="eigenvalues of the coupled model")
    _add_drive(p, ("force", 1.0))

    p = sub.add_parser("steady", parents=[common], help="periodic steady state under a sine")
    _add_drive(p, ("force", 1.0))
    _add_frequency(p)

    p = sub.add_parser("simulate", parents=[common], help="simulate and take the energy ledger")
    _add_drive(p, ("force", 1.0))
    _add_frequency(p)
    p.add_argument("--waveform", choices=DRIVES, default="sine",
                   help="sine, or the draft's pulse train (default: sine)")
    p.add_argument("--cycles", type=_positive, default=400.0,
                   help="run length in cycles of f_n (default 400)")
    p.add_argument("--dt", type=_positive, default=1e-4, help="time step [s] (default 1e-4)")
    p.add_argument("--window", type=_fraction, default=0.25,
                   help="final fraction of the run analysed (default 0.25)")
    p.add_argument("--method", choices=METHODS, default="exact",
                   help="exact integrals, or the draft's trapezoid sums (default: exact)")

    p = sub.add_parser("burst", parents=[common],
                       help="one haptic event from rest: energy, peak skin motion, timing")
    _add_drive(p, ("voltage", 1.0))
    _add_frequency(p)
    p.add_argument("--kind", choices=EVENT_KINDS, default="burst",
                   help="burst: --cycles of sine then --brake antiphase cycles; "
                        "pulse: one rectangular pulse of half a period (default: burst)")
    p.add_argument("--cycles", type=_positive, default=4.0, help="cycles of drive (default 4)")
    p.add_argument("--brake", type=_finite, default=0.0,
                   help="cycles of antiphase braking (default 0)")
    p.add_argument("--dt", type=_positive, default=1e-5, help="time step [s] (default 1e-5)")
    p.add_argument("--threshold", choices=CONDITIONS, default="grasp",
                   help="detection threshold for the just-perceptible energy (default: grasp)")

    p = sub.add_parser("sweep", parents=[common],
                       help="the draft's grid study, to netCDF (.nc) or CSV (.csv)")
    _add_drive(p, ("force", 1.0))
    p.add_argument("--nratio", type=_count, default=10, help="grid points in ratio (default 10)")
    p.add_argument("--nzeta", type=_count, default=10, help="grid points in zeta (default 10)")
    p.add_argument("--ratio-range", type=_positive, nargs=2, default=(0.95, 1.05),
                   metavar=("LOW", "HIGH"), help="frequency ratios (default 0.95 1.05)")
    p.add_argument("--zeta-range", type=_positive, nargs=2, default=(0.01, 1.0),
                   metavar=("LOW", "HIGH"), help="damping ratios (default 0.01 1)")
    p.add_argument("--waveform", choices=DRIVES, default="sine",
                   help="sine, or the draft's pulse train (default: sine)")
    p.add_argument("--method", choices=SWEEP_METHODS,
                   help="exact or trapezoid ledger of a simulation, or the steady state "
                        "(default: exact for the draft's study, steady for a --param grid "
                        "or a --sample)")
    p.add_argument("--experiment", choices=EXPERIMENTS, default="drive",
                   help="drive: sweep the drive frequency (the draft's text); natural: "
                        "sweep the LRA's f_n at a fixed drive (its Listing 1) (default: drive)")
    p.add_argument("--cycles", type=_positive, default=400.0,
                   help="run length in cycles of f_n (default 400)")
    p.add_argument("--dt", type=_positive, default=1e-4, help="time step [s] (default 1e-4)")
    p.add_argument("--window", type=_fraction, default=0.25,
                   help="final fraction of the run analysed (default 0.25)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=SPEC",
                   help="a dimension of the grid, instead of the draft's ratio x zeta: "
                        "NAME=LOW:HIGH:COUNT (linear), NAME=geom:LOW:HIGH:COUNT, "
                        "NAME=V1,V2,... (a parameter, frequency, ratio, amplitude, or "
                        "network=... / actuator=... by name); repeatable")
    p.add_argument("--sample", metavar="METHOD:N",
                   help="N points of a sample over the --range values instead of a grid: "
                        "sobol:N or lhs:N (the first dimension, 'sample')")
    p.add_argument("--range", action="append", default=[], metavar="NAME=LOW:HIGH",
                   help="a sampled parameter's range, NAME=LOW:HIGH or NAME=geom:LOW:HIGH "
                        "(log-uniform); repeatable, with --sample")
    p.add_argument("--seed", type=int, default=0, help="the sample's seed (default 0)")
    p.add_argument("--var", action="append", default=[], metavar="NAME",
                   help="a variable to keep (repeatable; default: all)")
    p.add_argument("--memory", type=_bytes, metavar="BYTES",
                   help="most memory the sweep may hold, e.g. 2GiB (default 4GiB): the "
                        "result, and the blocks being evaluated; a larger result is "
                        "written to the .nc file block by block")
    p.add_argument("--chunk-points", type=_count, metavar="N",
                   help="grid points per block (default about 65 000)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask distributed scheduler (tcp://host:8786) to run the blocks on "
                        "(default: this machine's cores)")
    p.add_argument("--out", required=True, help="file to write: .nc (netCDF) or .csv")

    p = sub.add_parser("jig", parents=[common],
                       help="the actuator on the datasheet's 100 g test jig")
    p.add_argument("--voltage", type=_positive, default=2.5,
                   help="drive voltage, rms as a datasheet rates it [V rms] (default 2.5)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--ratio", type=_positive,
                       help="drive frequency as a multiple of the LRA's mode on the jig")
    group.add_argument("--frequency", type=_positive,
                       help="drive frequency [Hz] (default: the LRA's mode on the jig)")

    p = sub.add_parser("plot", help="a variable of a sweep file against one or two dimensions")
    p.add_argument("sweep", help="file written by 'lra sweep' (.nc, or .csv with its .json)")
    p.add_argument("--quantity", required=True, help="variable to plot, e.g. leak_percent")
    p.add_argument("--x", help="dimension on the x axis (default: the first left)")
    p.add_argument("--y", help="dimension on the y axis, for a heatmap (default: the second)")
    p.add_argument("--sel", action="append", default=[], metavar="NAME=VALUE",
                   help="select a dimension by value (the nearest grid value); repeatable, "
                        "for every dimension not plotted")
    p.add_argument("--out", required=True, help="image file to write (.png, .svg, .pdf)")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("sensitivity", parents=[common],
                       help="Sobol' indices of ee, supply-to-skin efficiency and click energy")
    p.add_argument("--case", choices=list(SENSITIVITY_CASES), default="draft",
                   help="draft, kelvin_voigt (another skin) or g1040003d (the real LRA) "
                        "(default: draft)")
    p.add_argument("--n", type=_count, default=512,
                   help="base sample size, a power of two; n (d + 2) points are evaluated "
                        "(default 512)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")

    p = sub.add_parser("bench", parents=[common],
                       help="time the draft's study by its own method and by the library")
    p.add_argument("--npar", type=_count, default=10, help="grid size per axis (default 10)")
    p.add_argument("--cycles", type=_positive, default=400.0,
                   help="run length in cycles of f_n (default 400)")
    p.add_argument("--experiment", choices=EXPERIMENTS, default="natural",
                   help="the draft's experiment (default: natural, as its Listing 1)")
    p.add_argument("--steady-grid", type=_count, default=1000,
                   help="size per axis of the steady-state sweep timed as well (default 1000)")
    p.add_argument("--sweeps", action="store_true",
                   help="also time design-space sweeps: steady-state points per second on a "
                        "6-parameter grid, a --large-points grid in bounded memory (its peak "
                        "resident memory measured), and batched haptic events per second")
    p.add_argument("--large-points", type=_positive, default=1e8,
                   help="points of the large grid of --sweeps (default 1e8)")
    return parser


def _system(args, params):
    drive, amplitude = _drive(args)
    return build(args.network, params, drive).system(), amplitude


def _cmd_modes(args, params):
    system, _ = _system(args, params)
    m = modes(system)
    net = build(args.network, params, _drive(args)[0])
    masses = {b.name: b.mass for b in net.bodies}
    act = net.actuator
    return {"network": args.network, "drive": system.input, "modes": m.as_records(),
            "lra_mode_frequency_hz": m.lra_frequency_hz,
            "lra_mode_damping_ratio": m.lra_damping_ratio,
            "two_mass_estimate_hz": params.f_n * math.sqrt(
                1 + masses[act.moving] / masses[act.housing])}


def _edge(values: dict, units: dict, suffix: str = "") -> dict:
    return {suffixed(k + suffix, units[k]): v for k, v in values.items()}


def _steady_report(s, system):
    units = system.signal_units
    out = {suffixed(f"{k}_power", "W"): v for k, v in s.flows.items()}
    out.update(_edge(s.amplitudes, units, "_amplitude"))
    out.update({f"{k}_phase_rad": s.phase(k) for k in system.signals})
    out.update({suffixed(k, metrics.FIGURES[k][1]): v for k, v in metrics.figures(s).items()})
    out["residual_power_w"] = s.residual
    return out


def _cmd_steady(args, params):
    system, amplitude = _system(args, params)
    f = _frequency(args, params)
    s = steady_state(system, f, amplitude)
    out = {"network": args.network, "drive": system.input, "amplitude": amplitude,
           "amplitude_unit": system.input_unit, "frequency_hz": f}
    out.update(_steady_report(s, system))
    out.update(stroke_limit_m=params.stroke_limit,
               exceeds_stroke_limit=bool(metrics.exceeds_stroke_limit(
                   system, s.amplitudes["stroke"])))
    return out


def _cmd_simulate(args, params):
    system, amplitude = _system(args, params)
    f = _frequency(args, params)
    t = time_grid(args.cycles / params.f_n, args.dt)
    traj = simulate(system, t, make_drive(args.waveform, t, f, amplitude))
    led = energy_ledger(traj, args.window, args.method)
    out = {"network": args.network, "drive": system.input, "amplitude": amplitude,
           "amplitude_unit": system.input_unit, "waveform": args.waveform,
           "frequency_hz": f, "method": args.method, "window_s": led.duration}
    out.update({suffixed(f"{k}_energy", "J"): v for k, v in led.flows.items()})
    out.update(stored_change_j=led.stored_change, residual_j=led.residual,
               relative_residual=led.relative_residual, leak_percent=led.leak_percent)
    out.update({suffixed(k, metrics.FIGURES[k][1]): v for k, v in metrics.figures(led).items()})
    out.update(_edge(led.amplitudes, system.signal_units, "_amplitude"))
    out.update(_edge(led.peaks, system.signal_units, "_peak"))
    out.update(stroke_limit_m=params.stroke_limit,
               exceeds_stroke_limit=bool(metrics.exceeds_stroke_limit(
                   system, led.peaks["stroke"])))
    return out


def _cmd_burst(args, params):
    system, amplitude = _system(args, params)
    f = _frequency(args, params)
    if args.brake < 0:
        raise ValueError(f"--brake must be >= 0 cycles, got {args.brake:g}")
    e = haptic_event(system, f, args.kind, args.cycles, args.brake, amplitude, args.dt)
    units = {"input_energy": "J", "peak_skin_displacement": "m", "peak_skin_velocity": "m/s",
             "peak_envelope": "m", "peak_stroke": "m", "exceeds_stroke_limit": "-",
             "rise_time": "s", "decay_time": "s", "drive_end": "s"}
    out = {"network": args.network, "drive": system.input, "amplitude": amplitude,
           "amplitude_unit": system.input_unit, "frequency_hz": f, "kind": args.kind,
           "stroke_limit_m": params.stroke_limit}
    figures = e.as_dict()
    out.update({suffixed(k, units.get(k, "J")): v for k, v in figures.items()})
    threshold = float(threshold_displacement(f, args.threshold))
    out["threshold_condition"] = describe(args.threshold)
    if math.isfinite(threshold):
        out["threshold_displacement_m"] = threshold
        out["perceptible"] = bool(e.peak_envelope >= threshold)
        out["just_perceptible_energy_j"] = e.scaled_to_envelope(threshold)
    else:
        warnings.warn(f"the detection thresholds cover {THRESHOLD_RANGE_HZ[0]:g} to "
                      f"{THRESHOLD_RANGE_HZ[1]:g} Hz; at {f:g} Hz whether the event is felt "
                      f"is not known, so perceptible and just_perceptible_energy are left out",
                      AccuracyWarning)
    return out


def _progress(text):
    print(text, file=sys.stderr, flush=True)


class _Progress:
    """Progress on stderr for work that takes more than two seconds: at most one line a second."""

    def __init__(self, what):
        self.what, self.start, self.shown = what, time.perf_counter(), 0.0

    def __call__(self, done, total):
        now = time.perf_counter() - self.start
        if now < 2.0 or (now - self.shown < 1.0 and done < total):
            return
        self.shown = now
        _progress(f"{self.what}: {100 * done / total:.0f} % ({done}/{total} blocks), "
                  f"{now:.0f} s")


def _cmd_sweep(args, params):
    from .grids import parse_values, sample
    from .sweep import sweep

    check_writable(args.out, DATASET_FORMATS)
    drive, amplitude = _drive(args)
    progress = _Progress("sweep")
    t0 = time.perf_counter()
    if args.range and not args.sample:
        raise ValueError("--range gives a sample's ranges: add --sample sobol:N or lhs:N")
    if not args.param and not args.sample:
        if args.var or args.scheduler or args.chunk_points:
            raise ValueError("--var, --scheduler and --chunk-points need a grid of --param "
                             "(or a --sample)")
        ds = draft_study(params, args.experiment, args.waveform, args.method or "exact",
                         args.nratio,
                         args.nzeta, tuple(args.ratio_range), tuple(args.zeta_range),
                         args.cycles, args.dt, args.window, network=args.network, drive=drive,
                         amplitude=amplitude, progress=progress, memory_limit=args.memory)
    else:
        grid = dict(parse_values(text) for text in args.param)
        if len(grid) != len(args.param):
            raise ValueError("--param: a dimension is given twice")
        points = None
        if args.sample:
            method, _, n = args.sample.partition(":")
            try:
                n = int(n)
            except ValueError:
                raise ValueError(f"--sample: expected METHOD:N, e.g. sobol:1024, got "
                                 f"{args.sample!r}") from None
            if not args.range:
                raise ValueError("--sample needs the ranges to sample: --range NAME=LOW:HIGH")
            points = sample(args.range, n, method, args.seed)
        stream = args.out.endswith(".nc")
        kwargs = dict(params=params, network=args.network, drive=drive, amplitude=amplitude,
                      method=args.method or "steady", waveform=args.waveform,
                      cycles=args.cycles,
                      dt=args.dt, window=args.window, progress=progress,
                      memory_limit=args.memory, sample=points, variables=args.var or None,
                      chunk_points=args.chunk_points, scheduler=args.scheduler)
        try:
            ds = sweep(grid, **kwargs)
        except ValueError as exc:
            # a result larger than memory goes to the netCDF file block by block
            if not (stream and "block by block" in str(exc) and args.scheduler is None):
                raise
            ds = sweep(grid, compute=False, **kwargs)
    seconds_eval = time.perf_counter() - t0
    save_dataset(ds, args.out, progress=progress)
    seconds = time.perf_counter() - t0
    out = {"out": str(args.out), "dims": {d: int(n) for d, n in ds.sizes.items()},
           "points": int(np.prod(list(ds.sizes.values()))), "variables": list(ds.data_vars),
           "seconds": seconds, "evaluation_seconds": seconds_eval}
    for name, key in (("relative_residual", "max_relative_residual"),
                      ("leak_percent", "max_leak_percent")):
        if name in ds and ds[name].chunks is None:         # computed, not streamed
            out[key] = float(ds[name].max())
    return out


def _cmd_plot(args, params):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import plot_sweep, select

    out = check_writable(args.out, (".png", ".svg", ".pdf"))
    ds = load_dataset(args.sweep)
    sel = {}
    for item in args.sel:
        name, eq, value = item.partition("=")
        if not eq or not name.strip() or not value.strip():
            raise ValueError(f"--sel: expected NAME=VALUE, got {item!r}")
        sel[name.strip()] = value.strip()
    if args.quantity not in ds.data_vars:
        raise ValueError(f"unknown quantity {args.quantity!r}; known: {', '.join(ds.data_vars)}")
    _, chosen = select(ds, sel)           # the grid values nearest to those asked for
    ax = plot_sweep(ds, args.quantity, args.x, args.y, sel)
    try:
        atomic_write(out, lambda tmp: ax.figure.savefig(tmp, dpi=150,
                                                        format=out.suffix[1:].lower()))
    finally:
        plt.close(ax.figure)
    return {"out": str(out), "quantity": args.quantity, "selected": chosen}


def _cmd_sensitivity(args, params):
    from .sensitivity import sobol_indices

    if args.network != "draft":
        raise ValueError("lra sensitivity chooses its network by --case; leave out --network")
    ds = sobol_indices(args.case, args.n, params, args.seed, progress=_progress)
    indices = {}
    for output in ds.output.values:
        row = ds.sel(output=output)
        indices[str(output)] = {
            str(p): {k: float(row[k].sel(parameter=p)) for k in ("S1", "S1_conf", "ST",
                                                                    "ST_conf")}
            for p in ds.parameter.values}
    ranges = {str(p): [float(ds.low.sel(parameter=p)), float(ds.high.sel(parameter=p))]
              for p in ds.parameter.values}
    return {"case": args.case, "n": ds.attrs["n"], "evaluations": ds.attrs["evaluations"],
            "outputs": list(map(str, ds.output.values)), "ranges": ranges,
            "indices": indices, "of": "log10 of each output",
            "sources": ds.attrs["sources"]}


def _cmd_jig(args, params):
    if args.network != "draft":
        raise ValueError("lra jig always uses the jig network; leave out --network")
    from .actuators import G1040003D, datasheet_check, jig_report
    mode = jig_report(params, args.voltage).mode_hz if args.ratio is not None else None
    f = args.frequency if args.frequency is not None else (
        None if args.ratio is None else args.ratio * mode)
    r = jig_report(params, args.voltage, f)
    out = {"actuator": args.actuator, "frequency_hz": r.frequency, "voltage_rms_v": r.voltage_rms,
           "mode_hz": r.mode_hz, "acceleration_grms": r.acceleration_grms,
           "current_arms": r.current_arms, "q_total": r.q_total, "rise_time_s": r.rise_time,
           "fall_time_s": r.fall_time, "stroke_peak_m": r.stroke_peak,
           "stroke_limit_m": params.stroke_limit,
           "exceeds_stroke_limit": bool(r.stroke_peak > params.stroke_limit)}
    if args.actuator == "g1040003d":
        out["datasheet"] = [{k: (v if not isinstance(v, np.bool_) else bool(v))
                             for k, v in row.items()} for row in datasheet_check(params)]
        out["datasheet_met"] = all(row["met"] for row in out["datasheet"])
        out["datasheet_source"] = G1040003D.source
    out["params"] = params.as_dict()
    return out


def _cmd_bench(args, params):
    from .bench import run_bench, run_sweep_bench
    out = run_bench(params, args.npar, args.cycles, args.experiment,
                    steady_grid=args.steady_grid, progress=_progress)
    if args.sweeps:
        out["sweeps"] = run_sweep_bench(params, large_points=int(args.large_points),
                                        progress=_progress)
    return out


_COMMANDS = {"modes": _cmd_modes, "steady": _cmd_steady, "simulate": _cmd_simulate,
             "burst": _cmd_burst, "sweep": _cmd_sweep, "plot": _cmd_plot, "bench": _cmd_bench,
             "jig": _cmd_jig, "sensitivity": _cmd_sensitivity}


#: JSON key suffix -> unit, for the human output.
_SUFFIX_UNITS = {"_w": "W", "_j": "J", "_m": "m", "_m_s": "m/s", "_m_s2": "m/s²", "_n": "N",
                 "_a": "A", "_v": "V", "_hz": "Hz", "_s": "s", "_kg": "kg", "_rad": "rad",
                 "_arms": "A rms", "_grms": "G rms", "_m_per_n": "m/N",
                 "_m_s_per_n": "m/(s N)", "_bytes": "B", "_percent": "%",
                 "seconds": "s"}
#: Keys that are shares of one energy in another: printed in percent.
_SHARE_KEYS = ("ee", "supply_to_skin_efficiency", "supply_to_mechanical_efficiency")


def _split_unit(key):
    """(name, unit) of a JSON key named after its unit (``stroke_peak_m``); unit None if not."""
    for suffix in sorted(_SUFFIX_UNITS, key=len, reverse=True):
        if key.endswith(suffix):
            return key[: -len(suffix)].rstrip("_") or key, _SUFFIX_UNITS[suffix]
    return key, None


def _human(key, value):
    """A key and its value as a person reads them: the unit scaled (mm, µW, %)."""
    if isinstance(value, bool) or value is None:
        return key, "yes" if value is True else ("no" if value is False else "—")
    if not isinstance(value, (int, float)):
        return key, str(value)
    if key in _SHARE_KEYS:
        return key, percent(value)
    name, unit = _split_unit(key)
    if unit is None:
        return key, sci(value, 3) if isinstance(value, float) else str(value)
    if unit == "%":
        return name, f"{value:.4g}\u00a0%"
    if unit == "A rms":
        return name, eng(value, "A", 4) + " rms"
    if " " in unit.partition("/")[0] or unit in ("rad", "B"):
        return name, f"{value:.4g}\u00a0{unit}"
    return name, eng(value, unit, 5 if unit == "Hz" else 4)


def _table(rows):
    """Aligned columns of (label, text) rows."""
    width = max((len(a) for a, _ in rows), default=0)
    return [f"{a.ljust(width)}  {b}" for a, b in rows]


def _print_human(result, indent=""):
    scalars = []

    def flush():
        for line in _table(scalars):
            print(indent + line)
        scalars.clear()

    for key, value in result.items():
        if isinstance(value, list) and value and isinstance(value[0], dict):
            flush()
            print(f"{indent}{key}:")
            columns = list(value[0])
            cells = [[_human(c, item.get(c))[1] for c in columns] for item in value]
            heads = [c if c in _SHARE_KEYS else _split_unit(c)[0] for c in columns]
            widths = [max(len(h), *(len(r[k]) for r in cells)) for k, h in enumerate(heads)]
            print(indent + "  " + "  ".join(h.ljust(w) for h, w in zip(heads, widths)))
            for r in cells:
                print(indent + "  " + "  ".join(c.ljust(w) for c, w in zip(r, widths)))
        elif key == "params" and isinstance(value, dict):
            flush()
            print(f"{indent}{key}:")
            rows = []
            for name, v in value.items():
                unit = LRAParameters.describe(name)["unit"] if name in \
                    LRAParameters.field_names() else ""
                unit = {"-": "", "ohm": "Ω"}.get(unit, unit)
                rows.append((name, f"{v:g}\u00a0{unit}".rstrip("\u00a0")))
            for line in _table(rows):
                print(indent + "  " + line)
        elif isinstance(value, dict) and value:
            flush()
            print(f"{indent}{key}:")
            _print_human(value, indent + "  ")
        elif isinstance(value, list):
            scalars.append((key, ", ".join(_human(key, v)[1] for v in value)))
        else:
            scalars.append(_human(key, value))
    flush()


def _error(message) -> int:
    print("lra: error: " + " ".join(str(message).split()), file=sys.stderr)
    return 2


def _not_finite(value, key=""):
    """The first key whose number is NaN or infinite, or None."""
    if isinstance(value, dict):
        for k, v in value.items():
            found = _not_finite(v, k)
            if found is not None:
                return found
    elif isinstance(value, list):
        for v in value:
            found = _not_finite(v, key)
            if found is not None:
                return found
    elif isinstance(value, float) and not math.isfinite(value):
        return key
    return None


def main(argv=None) -> int:
    """Run the ``lra`` command; returns the exit status.

    Every failure is one line on stderr and status 2; a result that is
    legitimate but limited is printed with its warnings (each on stderr, and
    listed under ``warnings`` in the JSON).
    """
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:          # a usage error (2) or --help (0), already printed
        return int(exc.code or 0)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", AccuracyWarning)
            params = parse_overrides(getattr(args, "set", []), getattr(args, "zeta", None),
                                 getattr(args, "actuator", "draft"))
            result = _jsonable(_COMMANDS[args.command](args, params))
    except (ValueError, OSError, KeyError) as exc:
        return _error(exc.args[0] if isinstance(exc, KeyError) and exc.args else exc)
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        return _error(f"the computation failed in double precision ({type(exc).__name__}: "
                      f"{exc}); a parameter or amplitude is too extreme")
    except MemoryError:
        return _error("not enough memory for this request; make the grid or the run smaller")
    bad = _not_finite(result)
    if bad is not None:
        return _error(f"{bad} is not finite in double precision: a parameter or amplitude "
                      f"is too extreme")
    notes = list(dict.fromkeys(str(w.message) for w in caught
                               if issubclass(w.category, AccuracyWarning)))
    for note in notes:
        print(f"lra: warning: {note}", file=sys.stderr)
    try:
        if args.json:
            if args.command not in ("plot", "bench"):
                # every parameter value the result used, SI: enough to reproduce it
                result.setdefault("params", params.as_dict())
            print(json.dumps({**result, "warnings": notes}, allow_nan=False))
        else:
            _print_human(result)
        sys.stdout.flush()
    except BrokenPipeError:
        # the reader stopped early (``lra modes | head -1``): say so once, quietly exit
        sys.stdout = None
        return _error("the output was closed before it was all written")
    except OSError as exc:
        return _error(f"cannot write the output: {exc.strerror or exc}")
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
