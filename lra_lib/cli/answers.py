"""``lra answers``: the study's headline answers, each with its interval and what dominates it."""

from __future__ import annotations

from .common import Progress, add_sample_options, say

HELP = "the headline answers with the interval their sources leave open"
#: The cases (:data:`lra_lib.studies.uncertainty.CASES`; a test keeps them equal).
CASES = ("draft", "kelvin_voigt", "g1040003d")


def add(sub):
    p = sub.add_parser(
        "answers", help=HELP,
        description=HELP + ": ee, the supply-to-skin efficiency, a just-perceptible click's "
        "energy and an ERM's supply power over the LRA's, each at the LRA's mode in the "
        "phone, at the study's parameters and over a Sobol' sample of every input the "
        "sources leave open (the LRA, the hand, the case, the detection threshold, the "
        "ERM's calibrated unbalance, the G1040003D's identifications): the sample's 5th to "
        "95th percentile, its extremes, and the inputs by total Sobol' index "
        "(lra_lib.studies.uncertainty).")
    p.add_argument("--case", choices=CASES, action="append",
                   help="draft (a phone LRA, the draft's skin), kelvin_voigt (the "
                        "Kelvin-Voigt skin) or g1040003d (the real part); repeatable "
                        "(default: all three)")
    add_sample_options(p, 128, "per case for d inputs")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return p


def run(args, setup):
    from ..studies.uncertainty import CASES as LIBRARY_CASES
    from ..studies.uncertainty import headline_answers, inputs

    cases = tuple(dict.fromkeys(args.case or CASES))
    answers = headline_answers(args.n, args.seed, cases=cases, progress=say,
                               report=Progress("answers", "points"))
    sampled = {}
    for case in cases:
        ranges, discrete = inputs(case)
        sampled[case] = ([{"name": k, "low": r.low, "high": r.high, "log": r.log,
                           "source": r.source} for k, r in ranges.items()]
                         + [{"name": k, "values": list(v)} for k, v in discrete.items()])
    return {"n": args.n, "seed": args.seed,
            "cases": {c: LIBRARY_CASES[c] for c in cases}, "inputs": sampled,
            "interval": "the sample's 5th to 95th percentile (low, high) and its extremes "
                        "(least, most); central: at the study's parameters, the grasp "
                        "threshold and the calibrated unbalance",
            "answers": [a.as_dict() for a in answers.values()]}


def human(result) -> None:
    """The answers as a table: each case's answers with their central value, the
    sample's 90 % range and extremes, and the three inputs that dominate each."""
    from ..studies.uncertainty import answer_text

    print(f"headline answers at the LRA's mode in the phone, n = {result['n']}; "
          f"{result['interval']}")
    for case, what in result["cases"].items():
        print(f"{case}: {what}")
        rows = [a for a in result["answers"] if a["case"] == case]

        def shown(a, key):
            return answer_text(a["answer"], a["unit"], a[key])

        cells = [(a["answer"], shown(a, "central"),
                  f"{shown(a, 'low')} to {shown(a, 'high')}",
                  f"{shown(a, 'least')} to {shown(a, 'most')}",
                  ", ".join(f"{d['input']} {max(d['total_index'], 0.0):.2f}"
                            for d in a["dominant"][:3])) for a in rows]
        head = ("answer", "central", "5 to 95 %", "extremes", "dominated by (total index)")
        widths = [max(len(h), *(len(c[k]) for c in cells)) for k, h in enumerate(head)]
        print("  " + "  ".join(h.ljust(w) for h, w in zip(head, widths)))
        for c in cells:
            print("  " + "  ".join(v.ljust(w) for v, w in zip(c, widths)))
    print("inputs sampled (uniform, or log-uniform where marked):")
    seen = []
    for a in result["answers"]:
        for text in a["includes"]:
            if text not in seen:
                seen.append(text)
    for text in seen:
        print(f"  {text}")
