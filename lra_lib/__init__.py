"""lra_lib: energy flows of a linear resonant actuator in a hand-held case.

The modules follow the data flow::

    parameters -> model -> drives -> simulate -> moments -> ledger
                     \\-> electrical (the coil)  \\-> steady -> sweep -> plots
    haptics (events from rest), perception (detection thresholds)

``draft`` keeps the draft study's own method as a reference, ``bench`` times
it against the library, and ``cli`` is the ``lra`` command.
"""

from . import drives, electrical, haptics, ledger, model, moments, perception, simulate, steady, sweep
from .ledger import EnergyLedger, energy_ledger
from .model import STATE_NAMES, modes, state_space
from .parameters import LRAParameters
from .simulate import Trajectory
from .steady import SteadyState, steady_state
from .sweep import SweepTable

__all__ = ["LRAParameters", "STATE_NAMES", "state_space", "modes", "Trajectory",
           "EnergyLedger", "energy_ledger", "SteadyState", "steady_state", "SweepTable",
           "drives", "electrical", "haptics", "ledger", "model", "moments", "perception",
           "simulate", "steady", "sweep"]
__version__ = "0.1.0"
