"""``lra jig``: the actuator on the datasheet's 100 g test jig, against its datasheet."""

from __future__ import annotations

from .common import add_common, positive

HELP = "the actuator on the datasheet's 100 g test jig, as its Figure 1 draws it"


def add(sub):
    p = sub.add_parser("jig", help=HELP, description=HELP + " (the network jig).")
    add_common(p, network=False)
    p.add_argument("--voltage", type=positive, default=2.5,
                   help="drive voltage, rms as a datasheet rates it [V rms] (default 2.5)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--ratio", type=positive,
                       help="drive frequency as a multiple of the LRA's mode on the jig")
    group.add_argument("--frequency", type=positive,
                       help="drive frequency [Hz] (default: the LRA's mode on the jig)")
    return p


#: The network this command runs.
NETWORK = "jig"


def run(args, setup):
    import numpy as np

    from ..actuators import G1040003D, datasheet_check, jig_report

    params = setup.params
    if setup.builder.values:
        from .common import UsageError
        given = ", ".join(sorted(setup.builder.values))
        raise UsageError(f"--set: lra jig measures the actuator by its parameters (e.g. "
                         f"--set k_foam=300, jig_arm=0.02); an element's value ({given}) "
                         f"applies to lra steady --network jig and the other commands")
    mode = jig_report(params, args.voltage).mode_hz if args.ratio is not None else None
    f = args.frequency if args.frequency is not None else (
        None if args.ratio is None else args.ratio * mode)
    r = jig_report(params, args.voltage, f)
    out = {"actuator": args.actuator or "draft", "frequency_hz": r.frequency,
           "voltage_rms_v": r.voltage_rms, "mode_hz": r.mode_hz,
           "acceleration_grms": r.acceleration_grms, "current_arms": r.current_arms,
           "q_total": r.q_total, "rise_time_s": r.rise_time, "fall_time_s": r.fall_time,
           "stroke_peak_m": r.stroke_peak, "stroke_limit_m": params.stroke_limit,
           "exceeds_stroke_limit": bool(setup.system().roles.exceeds_stroke(r.stroke_peak))}
    if args.actuator == "g1040003d":
        out["datasheet"] = [{k: (v if not isinstance(v, np.bool_) else bool(v))
                             for k, v in row.items()} for row in datasheet_check(params)]
        out["datasheet_met"] = all(row["met"] for row in out["datasheet"])
        out["datasheet_source"] = G1040003D.source
        out["current_typical_arms"] = G1040003D.current_typical_rms
        out["current_typical_source"] = G1040003D.current_source
    # the JSON keeps every parameter; a person reads the jig network's own
    out["params"] = setup.params_json(own=not args.json)
    return out
