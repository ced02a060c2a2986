"""lra_lib: energy flows of a linear resonant actuator in a hand-held case.

The modules follow the data flow, in layers (``tests/test_imports.py`` holds
them)::

    elements and systems: parameters, network (elements), netfile (a network
        from a TOML file), networks (the shipped ones, their builders),
        system (one energy-tracked LinearSystem), drives, checks
    analysis: simulate -> moments -> ledger; steady; metrics; model (modes);
        operating (the mode, ee and the efficiency there); haptics (events);
        perception; closed_forms; actuators (identified from a datasheet)
    studies: evaluators -> sweep (grids, samples); io; sensitivity; plots;
        explorer; bench
    the book (``lra_lib.book``) and the ``lra`` command (``lra_lib.cli``)

``draft`` keeps the draft study's own method as a reference. The public
names below load when first used, so that ``import lra_lib`` stays light.
"""

import importlib

__all__ = ["LRAParameters", "ParameterBatch", "Body", "RigidBody", "Spring", "Damper", "Actuator", "Coil",
           "Connection", "Network", "NETWORKS", "LinearSystem", "Trajectory", "EnergyLedger",
           "energy_ledger", "SteadyState", "steady_state", "modes", "load_network",
           "closed_forms", "drives", "haptics", "ledger", "metrics", "model", "moments",
           "network", "networks", "perception", "simulate", "steady", "sweep", "system"]

#: Where each public name lives; modules and names are imported when first used,
#: so that ``import lra_lib`` (and the ``lra`` command's start) stays light.
_NAMES = {
    "LRAParameters": "parameters", "ParameterBatch": "parameters",
    "Body": "network", "RigidBody": "network", "Spring": "network", "Damper": "network", "Actuator": "network",
    "Coil": "network", "Connection": "network", "Network": "network",
    "NETWORKS": "networks", "LinearSystem": "system", "Trajectory": "simulate",
    "EnergyLedger": "ledger", "energy_ledger": "ledger", "SteadyState": "steady",
    "steady_state": "steady", "modes": "model", "load_network": "netfile",
}


def __getattr__(name):
    if name in _NAMES:
        value = getattr(importlib.import_module(f".{_NAMES[name]}", __name__), name)
    elif name in __all__:
        value = importlib.import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module 'lra_lib' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))


__version__ = "0.3.0"
