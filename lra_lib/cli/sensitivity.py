"""``lra sensitivity``: Sobol' indices (SALib) of the study's answers over sourced ranges."""

from __future__ import annotations

from .common import add_common, count, say

HELP = "Sobol' indices of ee, supply-to-skin efficiency and click energy"
#: The cases (:data:`lra_lib.sensitivity.CASES`; a test keeps them equal).
CASES = ("draft", "kelvin_voigt", "g1040003d")


def add(sub):
    p = sub.add_parser("sensitivity", help=HELP, description=HELP + ".")
    add_common(p, network=False, actuator=False)
    p.add_argument("--case", choices=CASES, default="draft",
                   help="draft, kelvin_voigt (another skin) or g1040003d (the real LRA) "
                        "(default: draft)")
    p.add_argument("--n", type=count, default=512,
                   help="base sample size, a power of two; n (d + 2) points are evaluated "
                        "(default 512)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    return p


def run(args, setup):
    from ..sensitivity import sobol_indices

    ds = sobol_indices(args.case, args.n, setup.params, args.seed, progress=say)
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
