"""lra_lib: energy flows of a linear resonant actuator in a hand-held case.

The modules follow the data flow::

    parameters -> network (elements) -> system (one energy-tracked LinearSystem)
        -> drives -> simulate -> moments -> ledger
                  \\-> steady                \\-> metrics -> sweep -> plots
    networks (the shipped models), model (modes), haptics (events from rest),
    perception (detection thresholds), closed_forms (the draft's model by hand)

``draft`` keeps the draft study's own method as a reference, ``bench`` times
it against the library, ``io`` reads and writes files, and ``cli`` is the
``lra`` command.
"""

from . import (closed_forms, drives, haptics, ledger, metrics, model, moments, network,
               networks, perception, simulate, steady, sweep, system)
from .ledger import EnergyLedger, energy_ledger
from .model import modes
from .network import Actuator, Body, Coil, Connection, Damper, Network, Spring
from .networks import NETWORKS
from .parameters import LRAParameters, ParameterBatch
from .simulate import Trajectory
from .steady import SteadyState, steady_state
from .system import LinearSystem

__all__ = ["LRAParameters", "ParameterBatch", "Body", "Spring", "Damper", "Actuator", "Coil",
           "Connection", "Network", "NETWORKS", "LinearSystem", "Trajectory", "EnergyLedger",
           "energy_ledger", "SteadyState", "steady_state", "modes",
           "closed_forms", "drives", "haptics", "ledger", "metrics", "model", "moments",
           "network", "networks", "perception", "simulate", "steady", "sweep", "system"]
__version__ = "0.3.0"
