r"""What a sweep computes at each point: evaluators that own their variables.

A sweep (:func:`lra_lib.studies.sweep.sweep`) is built from three parts: a builder
(parameters -> network, :class:`lra_lib.elements.networks.Builder`), a grid or a
sample, and an *evaluator*. An evaluator takes a (batch of) system(s) and
the drive frequency at every point, and returns its variables at a unit
drive amplitude; it declares each variable's unit, how it scales with the
amplitude (the model is linear: powers with its square), and what a point
costs in memory. Two ship:

:class:`SteadyEvaluator`
    The periodic steady state of a sine (:mod:`lra_lib.analysis.steady`): mean powers
    ``<flow>_power`` [W], amplitudes, figures of merit, the balance's residual.
:class:`LedgerEvaluator`
    A simulation from rest and the energy ledger of its final window
    (:mod:`lra_lib.analysis.ledger`), by the exact integrals or the draft's trapezoid
    sums: energies ``<flow>_energy`` [J], amplitudes, peaks, the draft's leak.
:class:`EventEvaluator`
    A haptic event from rest (:func:`lra_lib.analysis.haptics.haptic_events`): its
    energy, the skin's peaks, the envelope's rise and decay.

:func:`evaluator` resolves the sweep's ``method`` string to one, once.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np

from ..analysis import metrics
from ..core.checks import AccuracyWarning, check_contractive, check_sampling
from ..analysis.drives import DRIVES, make_drive, time_grid
from ..analysis.ledger import METHODS as LEDGER_METHODS, ledger_from_moments, window_start
from ..analysis.moments import window_moments
from ..analysis.simulate import discretize
from ..analysis.steady import steady_state

__all__ = ["Variable", "SteadyEvaluator", "LedgerEvaluator", "EventEvaluator", "evaluator",
           "METHODS"]

#: Grid points a steady-state block holds at most, by default: a block's
#: Python work (its network built, some 300 array operations) holds the
#: interpreter's lock, so fewer, larger blocks let two threads overlap more
#: (2**17 points: about 50 MB a block; 25 % faster than 2**16 on two cores).
STEADY_CHUNK = 2**17
#: The sweep's methods: the steady state, or a ledger of a simulation.
METHODS = LEDGER_METHODS + ("steady",)


@dataclass(frozen=True)
class Variable:
    """One output variable of an evaluator.

    Attributes
    ----------
    long_name, units : str
    order : int
        How it scales with the drive's amplitude: 2 (a power or an energy),
        1 (an amplitude or a peak), 0 (a ratio).
    ratio : bool
        A ratio of flows: undefined (NaN) where nothing is dissipated.
    """

    long_name: str
    units: str
    order: int
    ratio: bool = False


def _reported_signals(system):
    """The signals whose amplitudes a sweep reports (velocities follow from them)."""
    measured = {system.roles.housing_acceleration, system.roles.sensor_acceleration}
    return [k for k in system.signals
            if k.startswith("x_") or k in ("stroke", "force", "current", "voltage")
            or k in measured]


def _common(system, energy_suffix, energy_unit, energy_text):
    out = {f"{k}{energy_suffix}": Variable(f"{energy_text} {k}", energy_unit, 2)
           for k in system.flows}
    out.update({f"{k}_amplitude": Variable(f"amplitude of {k}", system.signal_units[k], 1)
                for k in _reported_signals(system)})
    names = []
    if system.roles.has_skin:
        names += ["ee", "eo_displacement", "eo_velocity", "gain"]
    if "supply" in system.flows:
        names += ["supply_to_mechanical_efficiency"]
        if system.roles.has_skin:
            names += ["supply_to_skin_efficiency"]
    for name in names:                 # in the order metrics.figures gives them
        text, unit = metrics.FIGURES[name]
        out[name] = Variable(text, unit, 0, ratio=True)
    if _has_limit(system):
        out["efficiency_limit"] = Variable("the most of the supply's power any load can take "
                                           "(the transducer's limit)", "-", 0)
    return out


def _common_values(system, result, energy_suffix, names=None):
    """What :func:`_common` declares, from a steady state or a ledger: every flow,
    the reported amplitudes, the figures (NaN where undefined), the limit; or
    only the ``names`` among them."""
    def wanted(name):
        return names is None or name in names

    out = {f"{k}{energy_suffix}": result.flows[k] for k in result.flows
           if wanted(f"{k}{energy_suffix}")}
    out.update({f"{k}_amplitude": result.amplitudes[k] for k in _reported_signals(system)
                if wanted(f"{k}_amplitude")})
    out.update(metrics.figures(result, undefined="nan", names=names))
    if _has_limit(system) and wanted("efficiency_limit"):
        out["efficiency_limit"] = np.broadcast_to(metrics.efficiency_limit(system),
                                                  np.shape(result.flows["supply"]))
    return out


def _has_limit(system):
    return system.roles.transducer is not None and "supply" in system.flows


#: The flag every evaluator's result carries, from its ``peak_stroke``.
STROKE_FLAG = Variable("peak stroke above the actuator's limit", "1", 0)


@dataclass(frozen=True)
class SteadyEvaluator:
    """The periodic steady state of a sine at every point (phasors, elementwise)."""

    #: The sweep's ``method`` attribute.
    method = "steady"
    #: Grid points evaluated at once (a block of the sweep), at most.
    chunk_points: int = STEADY_CHUNK

    def variables(self, system) -> dict:
        """Name -> :class:`Variable`, in order, for this system."""
        out = _common(system, "_power", "W", "mean power of")
        out["peak_stroke"] = Variable("peak stroke |x_moving - x_housing|", "m", 1)
        out["residual"] = Variable("residual of the energy balance", "W", 2)
        out["relative_residual"] = Variable("|residual| / sources", "-", 0, ratio=True)
        out["exceeds_stroke_limit"] = STROKE_FLAG
        return out

    def prepare(self, base_frequency: float) -> "SteadyEvaluator":
        """Itself: the steady state needs no time grid."""
        return self

    def evaluate(self, system, frequency, names=None) -> dict:
        """Every variable but the flag at a unit amplitude, broadcast over the
        batch; or only ``names`` and the peak stroke (the flag's)."""
        s = steady_state(system, frequency, 1.0)
        out = _common_values(system, s, "_power", names)
        out["peak_stroke"] = s.amplitudes["stroke"]
        if names is None or "residual" in names:
            out["residual"] = s.residual
        if names is None or "relative_residual" in names:
            lossless = np.logical_and.reduce([np.asarray(s.flows[k]) == 0
                                              for k in system.losses])
            with np.errstate(invalid="ignore", divide="ignore"):
                out["relative_residual"] = np.where(lossless, np.nan,
                                                    np.abs(s.residual) / np.abs(s.source_total))
        return out

    def bytes_per_point(self, system, n_variables: int) -> float:
        """Working memory of a point in a block: its variables twice (evaluated,
        stacked) and the phasor solve's temporaries (measured: about 400 B for
        the draft's network). [B]"""
        return 8.0 * (2 * n_variables + 8 * (system.n_states + 2))

    def chunks(self, shape, limit, workers, n_variables, system, chunk_points=None):
        """Block sizes per axis: whole trailing axes, the leading ones split."""
        per_chunk = chunk_points or self.chunk_points
        per_point = self.bytes_per_point(system, n_variables)
        per_chunk = int(max(1, min(per_chunk, limit / (2 * workers * per_point))))
        return _chunks(shape, per_chunk)

    def pieces(self, part, shape):
        """The block as one piece."""
        return [(slice(None), part)]

    def attrs(self) -> dict:
        return {"method": self.method, "waveform": "sine"}


@dataclass(frozen=True)
class LedgerEvaluator:
    """A simulation from rest and the ledger of its final window, at every point.

    Attributes
    ----------
    method : str
        ``"exact"`` (Van Loan integrals) or ``"trapezoid"`` (the draft's sums).
    waveform : str
        ``"sine"`` or ``"pulse"`` (Listing 1's pulse train).
    cycles, dt, window : float
        Run length in cycles of the base f_n [-], time step [s], and the
        final fraction of the run the ledger covers [-].
    rows_per_batch : int
        Values of the first dimension simulated at once.
    """

    method: str = "exact"
    waveform: str = "sine"
    cycles: float = 400
    dt: float = 1.0e-4
    window: float = 0.25
    rows_per_batch: int = 10
    t: object = None
    start: int = 0

    def __post_init__(self):
        if self.method not in LEDGER_METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)}, got {self.method!r}")
        if self.waveform not in DRIVES:
            raise ValueError(f"waveform must be one of {', '.join(DRIVES)}, "
                             f"got {self.waveform!r}")
        if not (np.isfinite(self.cycles) and self.cycles > 0):
            raise ValueError(f"cycles must be finite and > 0, got {self.cycles!r}")
        rows = self.rows_per_batch
        if isinstance(rows, bool) or not isinstance(rows, (int, np.integer)) or rows < 1:
            raise ValueError(f"rows_per_batch must be an integer >= 1, got {rows!r}")

    def variables(self, system) -> dict:
        out = _common(system, "_energy", "J", "energy over the window of")
        out["peak_stroke"] = Variable("peak stroke |x_moving - x_housing|", "m", 1)
        out["stored_change"] = Variable("change of stored energy over the window", "J", 2)
        out["residual"] = Variable("residual of the energy balance", "J", 2)
        out["relative_residual"] = Variable("|residual| / sources", "-", 0, ratio=True)
        out["leak_percent"] = Variable("the draft's leak 100 (sources - losses) / sources",
                                       "%", 0, ratio=True)
        out["exceeds_stroke_limit"] = STROKE_FLAG
        return out

    def prepare(self, base_frequency: float) -> "LedgerEvaluator":
        """The evaluator with its time grid: ``cycles`` periods of ``base_frequency``."""
        t = time_grid(self.cycles / float(base_frequency), self.dt)
        return dataclasses.replace(self, t=t, start=window_start(len(t), self.window))

    def evaluate(self, system, frequency, names=None) -> dict:
        """Every variable but the flag (or ``names`` and the peak stroke) at a
        unit amplitude."""
        t, dt = self.t, self.dt
        f = np.asarray(frequency)
        if self.waveform == "sine":
            check_sampling(f, dt, "the sweep's sine")       # once, for the highest frequency
        u = np.empty(f.shape + t.shape)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)   # said once above
            for idx in np.ndindex(f.shape):
                u[idx] = make_drive(self.waveform, t, float(f[idx]), 1.0)
        phi, g0, g1 = discretize(system.a, system.b, dt)
        check_contractive(phi, system, dt)
        mom = window_moments(phi, g0, g1, u, self.start, dt,
                             peak_weights=system.signal_vectors(["stroke"]))
        led = ledger_from_moments(system, mom, self.method, peak_signals=("stroke",))
        out = _common_values(system, led, "_energy", names)
        out["peak_stroke"] = led.peaks["stroke"]
        out["stored_change"] = led.stored_change
        out["residual"] = led.residual
        out["relative_residual"] = led.relative_residual
        out["leak_percent"] = led.leak_percent
        return out

    def bytes_per_point(self, system, n_variables: int) -> float:
        """Working memory of a point being simulated: its drive and its variables. [B]"""
        return 8.0 * (len(self.t) + 4 * n_variables)

    def chunks(self, shape, limit, workers, n_variables, system, chunk_points=None):
        """Blocks of ``rows_per_batch`` rows of the first axis, whole other axes."""
        from ..core.checks import check_memory

        rows = self.rows_per_batch
        block_points = rows * int(np.prod(shape[1:]))
        points = int(np.prod(shape))
        check_memory(workers * block_points * self.bytes_per_point(system, n_variables),
                     f"the time-domain blocks of a sweep of {points:,} points ({rows} rows at "
                     f"once on {workers} threads; lower rows_per_batch)", limit)
        return ((tuple(min(rows, shape[0] - lo) for lo in range(0, shape[0], rows)),)
                + tuple((n,) for n in shape[1:]))

    def pieces(self, part, shape):
        """The block in pieces of ``rows_per_batch`` rows."""
        rows, out = self.rows_per_batch, []
        for lo in range(0, shape[0], rows):
            sl = slice(lo, min(lo + rows, shape[0]))
            out.append((sl, {k: (v[sl] if v.shape[0] > 1 else v) for k, v in part.items()}))
        return out

    def attrs(self) -> dict:
        out = {"method": self.method, "waveform": self.waveform, "cycles": float(self.cycles),
               "dt": float(self.dt), "window": float(self.window)}
        if self.t is not None:
            out["window_duration"] = float((len(self.t) - 1 - self.start) * self.dt)
        return out


@dataclass(frozen=True)
class EventEvaluator:
    """A haptic event from rest at every point (:func:`lra_lib.analysis.haptics.haptic_events`).

    A burst of ``n_cycles`` at the point's drive frequency, then
    ``brake_cycles`` in antiphase, measured to rest: its energy and the skin's
    peak motion, envelope, rise and decay, and the energy of the
    just-perceptible event (:func:`lra_lib.analysis.haptics.just_perceptible_energy`).

    Attributes
    ----------
    n_cycles, brake_cycles : float
        Cycles of drive and of braking. [-]
    samples_per_period : int
        Samples of the recorded motion per period. [-]
    condition : str
        The detection threshold the just-perceptible event reaches: ``"grasp"``
        (a lower bound) or ``"contactor"``.
    """

    n_cycles: float = 4.0
    brake_cycles: float = 0.0
    samples_per_period: int = 32
    condition: str = "grasp"

    #: The sweep's ``method`` attribute.
    method = "event"

    def variables(self, system) -> dict:
        return {
            "input_energy": Variable("energy from the sources over the event", "J", 2),
            "peak_envelope": Variable("perceived displacement: peak of the vibration envelope "
                                      "of the surface the finger touches", "m", 1),
            "peak_perceived_displacement": Variable("peak displacement of the surface the "
                                                    "finger touches", "m", 1),
            "peak_skin_displacement": Variable("peak skin displacement", "m", 1),
            "peak_skin_velocity": Variable("peak skin velocity", "m/s", 1),
            "peak_stroke": Variable("peak stroke |x_moving - x_housing|", "m", 1),
            "rise_time": Variable("envelope's rise from 10 % to 90 % of its peak", "s", 0),
            "decay_time": Variable("from the drive's end to the envelope's last 10 %", "s", 0),
            "just_perceptible_energy": Variable(
                f"input energy of the event scaled to be just perceptible on the touched "
                f"surface ({self.condition} threshold)", "J", 0),
            "exceeds_stroke_limit": STROKE_FLAG,
        }

    def prepare(self, base_frequency: float) -> "EventEvaluator":
        return self

    def evaluate(self, system, frequency, names=None) -> dict:
        """Every variable but the flag (``names`` is accepted for the evaluators'
        common call: an event's figures come together)."""
        from ..analysis.haptics import haptic_events

        shape = np.broadcast_shapes(system.batch_shape, np.shape(frequency))
        if system.batch_shape != shape:
            system = _broadcast_system(system, shape)
        events = haptic_events(system, np.broadcast_to(frequency, shape), self.n_cycles,
                               self.brake_cycles, 1.0, self.samples_per_period)
        out = {name: getattr(events, name) for name in self.variables(system)
               if name not in ("exceeds_stroke_limit", "just_perceptible_energy")}
        out["just_perceptible_energy"] = events.just_perceptible(self.condition)
        return out

    def bytes_per_point(self, system, n_variables: int) -> float:
        """An event's samples (drive, brake and ring-down: a few hundred periods)
        and its matrices. [B]"""
        return 8.0 * (400 * self.samples_per_period + 60 * (system.n_states + 2) ** 2)

    def chunks(self, shape, limit, workers, n_variables, system, chunk_points=None):
        per_point = self.bytes_per_point(system, n_variables)
        per_chunk = int(max(1, min(chunk_points or 4096, limit / (2 * workers * per_point))))
        return _chunks(shape, per_chunk)

    def pieces(self, part, shape):
        return [(slice(None), part)]

    def attrs(self) -> dict:
        return {"method": self.method, "waveform": "burst", "n_cycles": float(self.n_cycles),
                "brake_cycles": float(self.brake_cycles),
                "samples_per_period": int(self.samples_per_period),
                "threshold": self.condition}


def _broadcast_system(system, shape):
    """The system with every value broadcast to ``shape`` (a batch of that shape)."""
    from ..core.system import Terms

    def wide(t):
        return Terms(t.shape, tuple((i, j, np.broadcast_to(v, shape)) for i, j, v in t.entries))

    return dataclasses.replace(
        system, a_terms=wide(system.a_terms), b_terms=wide(system.b_terms),
        flows={k: wide(t) for k, t in system.flows.items()},
        stores={k: wide(t) for k, t in system.stores.items()},
        signals={k: wide(t) for k, t in system.signals.items()},
        roles=dataclasses.replace(system.roles, stroke_limit=np.broadcast_to(
            system.roles.stroke_limit, shape)))


def evaluator(method: str = "steady", waveform: str = "sine", cycles: float = 400,
              dt: float = 1.0e-4, window: float = 0.25, rows_per_batch: int = 10):
    """The evaluator a sweep's ``method`` names (resolved once, at the sweep's edge).

    Raises
    ------
    ValueError
        For an unknown method or waveform, or a pulse drive with the steady
        state (a steady state is of one frequency).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if waveform not in DRIVES:
        raise ValueError(f"waveform must be one of {', '.join(DRIVES)}, got {waveform!r}")
    if method == "steady":
        if waveform != "sine":
            raise ValueError("method 'steady' needs the sine waveform (a steady state of one "
                             "frequency)")
        return SteadyEvaluator()
    return LedgerEvaluator(method, waveform, cycles, dt, window, rows_per_batch)


def _chunks(shape, per_chunk):
    """Chunk sizes per axis: whole trailing axes, the leading ones split."""
    chunks, room = [], max(1, int(per_chunk))
    for n in reversed(shape):
        size = max(1, min(n, room))
        chunks.append(size)
        room = max(1, room // n)
    return tuple(tuple(min(c, n - lo) for lo in range(0, n, c))
                 for c, n in zip(reversed(chunks), shape))
