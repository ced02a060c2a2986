"""``lra sensitivity``: Sobol' indices (SALib) of the study's answers over sourced ranges."""

from __future__ import annotations

from .common import Progress, add_common, add_sample_options, network_choice, say

HELP = "Sobol' indices of ee, supply-to-skin efficiency and click energy"
#: The cases (:data:`lra_lib.studies.sensitivity.CASES`; a test keeps them equal).
CASES = ("draft", "kelvin_voigt", "g1040003d")


def add(sub):
    p = sub.add_parser("sensitivity", help=HELP, description=HELP + ".")
    add_common(p, network="own", actuator=False)
    p.add_argument("--case", choices=CASES, default="draft",
                   help="draft, kelvin_voigt (another skin) or g1040003d (the real LRA) "
                        "(default: draft)")
    p.add_argument("--network", dest="sensitivity_network", metavar="NAME|FILE.toml",
                   type=network_choice,
                   help="a network instead of the case's: a shipped one or a network file; "
                        "the case's factors it has are varied (a file's actuator takes the "
                        "study's LRA), the others left out")
    p.add_argument("--range", action="append", default=[], metavar="NAME=LOW:HIGH",
                   help="one more factor, any name of the network (a parameter or an "
                        "element value NAME.FIELD), NAME=LOW:HIGH or NAME=geom:LOW:HIGH "
                        "(log-uniform); repeatable")
    add_sample_options(p, 512)
    return p


def network_of(args):
    """The network the indices are of: ``--network``, or the case's."""
    from ..studies.sensitivity import CASES as LIBRARY_CASES

    return args.sensitivity_network or LIBRARY_CASES[args.case]["network"]


def run(args, setup):
    from ..studies.grids import parse_range
    from ..studies.sensitivity import Factor, factors_of, sobol_indices
    from .common import UsageError

    ranges = {}
    for text in args.range:
        r = parse_range(text)
        if r.name in ranges:
            raise UsageError(f"--range: {r.name} is given twice")
        ranges[r.name] = Factor(r.low, r.high, r.log, "given on the command line")
    builder = setup.builder.with_actuator_parameters()   # a file's actuator: the study's LRA
    varied, _ = factors_of(args.case, builder, ranges)
    both = sorted(set(varied) & set(setup.given))
    if both:
        raise UsageError(f"{both[0]} is varied (its range) and set with --set or --zeta: "
                         f"the sample would override it; leave it out, or give its range with "
                         f"--range")
    try:
        builder.conflicts([*varied, *setup.given])
    except ValueError as exc:
        raise UsageError(f"{exc} (one is varied, the other set)") from None
    ds = sobol_indices(args.case, args.n, setup.params, args.seed, progress=say,
                       report=Progress(f"sensitivity {args.case}", "points"),
                       network=builder, ranges=ranges)
    indices = {}
    for output in ds.output.values:
        row = ds.sel(output=output)
        indices[str(output)] = {
            str(p): {k: float(row[k].sel(parameter=p)) for k in ("S1", "S1_conf", "ST",
                                                                    "ST_conf")}
            for p in ds.parameter.values}
    ranges = {str(p): [float(ds.low.sel(parameter=p)), float(ds.high.sel(parameter=p))]
              for p in ds.parameter.values}
    return {"case": args.case, "network": ds.attrs["network"], "n": ds.attrs["n"],
            "evaluations": ds.attrs["evaluations"],
            "outputs": list(map(str, ds.output.values)), "ranges": ranges,
            "left_out": [s for s in ds.attrs["left_out"].split(", ") if s],
            "units": {str(p): builder.parameter(str(p)).unit for p in ds.parameter.values},
            "indices": indices, "of": "log10 of each output",
            "sources": ds.attrs["sources"]}


def human(result) -> None:
    """The indices as a table (one row per output and parameter, with their 95 %
    confidence half-widths) under the ranges, each in its parameter's unit."""
    print(f"Sobol' indices of the log10 of each output: case {result['case']} on network "
          f"{result['network']}, n = {result['n']} ({result['evaluations']:,} evaluations)")
    if result["left_out"]:
        print(f"not varied (not parameters of this network): {', '.join(result['left_out'])}")
    print("ranges sampled:")
    names = list(result["ranges"])
    width = max(len(n) for n in names)
    for name, (low, high) in result["ranges"].items():
        unit = {"-": "", "ohm": "Ω"}.get(result["units"][name], result["units"][name])
        text = f"{low:g} to {high:g}" + (f" {unit}" if unit else "")
        print(f"  {name.ljust(width)}  {text}")
    print("indices (S1 first-order, ST total; ± the 95 % confidence half-width):")
    head = f"  {'output'.ljust(26)}{'parameter'.ljust(width + 2)}{'S1'.rjust(14)}" \
           f"{'ST'.rjust(16)}"
    print(head)
    for output in result["outputs"]:
        rows = sorted(result["indices"][output].items(), key=lambda kv: -kv[1]["ST"])
        for k, (name, v) in enumerate(rows):
            label = output if k == 0 else ""
            s1 = f"{_index(v['S1'])} ± {_index(v['S1_conf'])}"
            st = f"{_index(v['ST'])} ± {_index(v['ST_conf'])}"
            print(f"  {label.ljust(26)}{name.ljust(width + 2)}{s1.rjust(14)}{st.rjust(16)}")
    print("sources of the ranges:")
    import re

    for source in re.split(r"; (?=[a-z_0-9]+: )", result["sources"]):
        print(f"  {source}")


def _index(value) -> str:
    """An index to two decimals; one that rounds to zero is 0.00, not -0.00."""
    text = f"{value:.2f}"
    return "0.00" if text == "-0.00" else text
