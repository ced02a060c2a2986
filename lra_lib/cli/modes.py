"""``lra modes``: the eigenvalues of the coupled model, and which is the actuator's."""

from __future__ import annotations

import math

from .common import add_common, add_drive, drive_of

HELP = "eigenvalues of the coupled model"


def add(sub):
    p = sub.add_parser("modes", help=HELP, description=HELP + ".")
    add_common(p)
    add_drive(p, ("force", 1.0))
    return p


def run(args, setup):
    from ..model import modes

    drive = drive_of(args, setup)[0]
    net = setup.network(drive)
    system = net.system()
    m = modes(system)
    masses = {b.name: b.mass for b in net.bodies}
    act = net.actuator
    return {"network": net.name, "drive": system.input, "modes": m.as_records(),
            "lra_mode_frequency_hz": m.lra_frequency_hz,
            "lra_mode_damping_ratio": m.lra_damping_ratio,
            "two_mass_estimate_hz": float(setup.natural_frequency()) * math.sqrt(
                1 + masses[act.moving] / masses[act.housing])}
