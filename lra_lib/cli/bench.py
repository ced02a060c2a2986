"""``lra bench``: the draft's study timed by its own method and by the library."""

from __future__ import annotations

from .common import add_common, count, positive, say
from .sweep import EXPERIMENTS

HELP = "time the draft's study by its own method and by the library"


def add(sub):
    p = sub.add_parser("bench", help=HELP, description=HELP + ".")
    add_common(p, network=False, actuator=False)
    p.add_argument("--npar", type=count, default=10, help="grid size per axis (default 10)")
    p.add_argument("--cycles", type=positive, default=400.0,
                   help="run length in cycles of f_n (default 400)")
    p.add_argument("--experiment", choices=EXPERIMENTS, default="natural",
                   help="the draft's experiment (default: natural, as its Listing 1)")
    p.add_argument("--steady-grid", type=count, default=1000,
                   help="size per axis of the steady-state sweep timed as well (default 1000)")
    p.add_argument("--sweeps", action="store_true",
                   help="also time design-space sweeps: steady-state points per second on a "
                        "6-parameter grid, a --large-points grid in bounded memory (its peak "
                        "resident memory measured), batched haptic events per second, one "
                        "click of each waveform, and the modes and a steady state of a "
                        "chain of 1,000 bodies")
    p.add_argument("--large-points", type=positive, default=1e8,
                   help="points of the large grid of --sweeps (default 1e8)")
    p.add_argument("--load", type=int, default=0, metavar="N",
                   help="run N CPU-bound processes beside the benchmark, as on a busy "
                        "machine (default 0)")
    p.add_argument("--peers", action="store_true",
                   help="time one point of the draft's study (its sine drive, --cycles long) "
                        "by the tools a user would pick instead: python-control's "
                        "forced_response and scipy.signal.lsim with trapezoid energies at the "
                        "draft's step and finer, and scipy's solve_ivp with the energies as "
                        "states; each with its energy residual and the library's ratio to it "
                        "(and, where none reaches the library's residual, the step and time "
                        "it would need, extrapolated)")
    p.add_argument("--startup", action="store_true",
                   help="time only how fast the command starts: 'lra --help' and "
                        "'lra steady --help' against importing NumPy and SciPy (medians "
                        "of 7 runs each)")
    return p


def run(args, setup):
    from ..studies.bench import (LARGE_POINTS_PER_S, busy, check_time, run_bench,
                                 run_startup_bench, run_sweep_bench)
    from .common import UsageError

    import os

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if args.load < 0 or args.load > 4 * (cores or 1):
        raise UsageError(f"--load must be from 0 to {4 * (cores or 1)} busy processes (four "
                         f"a core), got {args.load}")
    if args.sweeps:                     # before the draft's minutes, not after
        check_time(float(args.large_points) / LARGE_POINTS_PER_S,
                   f"a {args.large_points:,.0f}-point grid", "lower --large-points")
    with busy(args.load):
        if args.startup:
            out = run_startup_bench(progress=say)
        elif args.peers:
            from ..studies.bench import run_peer_bench

            out = run_peer_bench(setup.params, cycles=args.cycles, progress=say)
        else:
            out = run_bench(setup.params, args.npar, args.cycles, args.experiment,
                            steady_grid=args.steady_grid, progress=say)
            if args.sweeps:
                out["sweeps"] = run_sweep_bench(setup.params,
                                                large_points=int(args.large_points),
                                                progress=say)
    out["busy_processes"] = args.load
    return out
