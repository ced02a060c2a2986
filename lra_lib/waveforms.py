"""A click's drive, and the cheapest click there is.

A click is judged by what the finger feels: the perceived displacement, the
peak displacement of the surface the finger touches (the case) within the
click's duration T. Each waveform here is scaled, the model being linear, so
that its perceived displacement reaches a target, and its costs are then
compared with a limit no waveform can beat:

* :func:`copper_loss_limit`: the least copper loss that any coil current on
  [0, T], from rest, needs to bring the case's displacement to ``a`` at T,
  ``E = R_e a^2 / (c W(T) c^T)``, with ``W(T)`` the controllability Gramian
  of the current-driven network (:func:`lra_lib.linalg.gramian`). Any click
  whose peak reaches ``a`` by T passes through ``a`` at some ``t <= T``, and
  the limit falls with the time allowed, so it bounds those clicks too.
* :func:`min_energy_click`: the current that reaches that limit,
  ``u*(t) = a b^T e^{A^T (T - t)} c^T / (c W c^T)``, realised with the
  voltage that makes it (its supply energy includes the mechanical work and
  the coil's stored energy).
* :func:`open_loop_click`: a sine of voltage at a fixed frequency (the
  part's nominal by default) for T, then off.
* :func:`overdrive_brake_click`: the same sine overdriven for its first
  cycles and reversed at its end to brake, as phone drivers do open loop.

The closed-loop drive (auto-resonance on the back-EMF) is not modelled yet.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .drives import time_grid
from .haptics import ring_down_time, vibration_envelope
from .ledger import energy_ledger
from .linalg import expm, gramian
from .network import Network
from .simulate import simulate

__all__ = ["WAVEFORMS", "OVERDRIVE", "Click", "copper_loss_limit", "min_energy_click",
           "open_loop_click", "overdrive_brake_click", "click"]

#: The waveforms :func:`click` makes.
WAVEFORMS = ("open-loop", "overdrive-brake", "min-energy")
#: The overdrive-and-brake drive's shape, as phone drivers configure it
#: (``parameters.md``): the first cycles at an overdrive of about twice the
#: rated voltage (a 1.2 V rms part overdriven at 2.5 V rms), and the last
#: cycles of the duration in antiphase at that same clamp. Assumed: 2 cycles
#: of overdrive, 2 of braking. [-]
OVERDRIVE = {"ratio": 2.0, "overdrive_cycles": 2.0, "brake_cycles": 2.0}


@dataclass(frozen=True, eq=False)
class Click:
    """One click, scaled to its target.

    Attributes
    ----------
    waveform : str
    drive_frequency_hz : float or None
        The sine's frequency (None for a waveform without one). [Hz]
    supply_energy, copper_loss : float
        From the supply over the whole event, and in the coil's resistance. [J]
    copper_loss_limit : float
        :func:`copper_loss_limit` for the same network, duration and target. [J]
    perceived_displacement : float
        The touched surface's peak displacement within the duration. [m]
    rise_time : float
        From the start until the touched surface's vibration envelope first
        reaches 90 % of the perceived displacement. [s]
    stop_time : float
        From the end of the drive until that envelope last exceeds 10 % of
        it. [s]
    t, voltage, current, displacement : ndarray
        The record: time [s], the coil's voltage [V] and current [A], and the
        touched surface's displacement [m].
    """

    waveform: str
    drive_frequency_hz: float | None
    supply_energy: float
    copper_loss: float
    copper_loss_limit: float
    perceived_displacement: float
    rise_time: float
    stop_time: float
    t: np.ndarray
    voltage: np.ndarray
    current: np.ndarray
    displacement: np.ndarray


def _check(network: Network, duration, target):
    if not isinstance(network, Network):
        raise TypeError(f"network must be a Network, got {type(network).__name__}")
    if network.coil is None:
        raise ValueError(f"network {network.name!r} has no coil: a click's copper loss needs one")
    if network.touched_body is None:
        raise ValueError(f"network {network.name!r} has no skin: nothing to feel the click")
    for name, value, unit in (("duration", duration, "s"), ("target", target, "m")):
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be finite and > 0 {unit}, got {value!r}")


def _touched_row(system):
    """c: the touched surface's displacement as a row over the states."""
    return system.signal_vectors([system.roles.perceived_displacement])[0, :system.n_states]


def copper_loss_limit(network: Network, duration: float, target: float) -> float:
    """The least copper loss of any coil current on [0, T] that brings the touched
    surface (the case) from rest to the displacement ``target`` at ``T``. [J]

    Parameters
    ----------
    network : Network
        With a coil and skin (e.g. ``networks.draft(params)``); its drive is
        ignored (the limit is over coil currents).
    duration : float
        T. [s]
    target : float
        a. [m]
    """
    _check(network, duration, target)
    system = network.with_drive("current").system()
    c = _touched_row(system)
    w = gramian(system.a, system.b[:, 0], duration)
    return float(network.coil.resistance * target**2 / (c @ w @ c))


def _measure(waveform, system, t, u, duration, frequency, limit, scale_to):
    """Simulate the drive ``u`` from rest, scale it to the target, and measure."""
    traj = simulate(system, t, u)
    x = traj[system.roles.perceived_displacement]
    within = t <= duration * (1 + 1e-12)
    peak = float(np.max(np.abs(x[within])))
    k = scale_to / peak
    led = energy_ledger(traj, window=1.0)
    dt = float(t[1] - t[0])
    env = vibration_envelope(x, dt, frequency) * k
    perceived = peak * k
    rise = float(t[np.argmax(env >= 0.9 * perceived)])
    after = np.nonzero(env >= 0.1 * perceived)[0]
    stop = max(float(t[after[-1]]) - duration, 0.0) if after.size else 0.0
    current = traj["current"] * k
    voltage = traj["voltage"] * k if "voltage" in system.signals else None
    return Click(waveform=waveform, drive_frequency_hz=frequency,
                 supply_energy=float(led["supply"]) * k**2,
                 copper_loss=float(led["copper_loss"]) * k**2, copper_loss_limit=limit,
                 perceived_displacement=perceived, rise_time=rise, stop_time=stop, t=t,
                 voltage=voltage, current=current, displacement=x * k)


def _record(system, duration, dt, ring_time):
    """The record's time grid: the drive, then the ring-down (seven time
    constants of the slowest mode by default). [s]"""
    if ring_time is None:
        ring_time = float(ring_down_time(system))
    if not (np.isfinite(dt) and dt > 0 and np.isfinite(ring_time) and ring_time >= 0):
        raise ValueError(f"dt must be > 0 s and ring_time >= 0 s, got {dt!r}, {ring_time!r}")
    return time_grid(duration + ring_time, dt)


def open_loop_click(network: Network, duration: float, target: float,
                    frequency: float | None = None, dt: float = 1e-5,
                    ring_time: float | None = None) -> Click:
    """A sine of coil voltage at ``frequency`` for ``duration``, then off, scaled so
    that the touched surface's peak within the duration is ``target``.

    Parameters
    ----------
    network : Network
        With a coil and skin.
    duration, target : float
        T [s] and the perceived displacement wanted [m].
    frequency : float, optional
        The sine's; the actuator's own f_n by default (a part's nominal). [Hz]
    dt, ring_time : float
        Time step, and the record after the drive for the stop time (by
        default seven time constants of the slowest mode). [s]
    """
    _check(network, duration, target)
    f = float(network.actuator_natural_frequency() if frequency is None else frequency)
    system = network.with_drive("voltage").system()
    t = _record(system, duration, dt, ring_time)
    u = np.where(t < duration, np.sin(2 * np.pi * f * t), 0.0)
    limit = copper_loss_limit(network, duration, target)
    return _measure("open-loop", system, t, u, duration, f, limit, target)


def overdrive_brake_click(network: Network, duration: float, target: float,
                          frequency: float | None = None, dt: float = 1e-5,
                          ring_time: float | None = None, shape: dict | None = None) -> Click:
    """A sine of voltage at ``frequency``: :data:`OVERDRIVE`'s first cycles at its
    overdrive ratio times the rated amplitude, the rated amplitude after, and its
    last cycles of the duration in antiphase at the overdrive clamp (active
    braking); scaled so that the touched surface's peak within the duration,
    braking included, is ``target``.

    Parameters
    ----------
    network, duration, target, frequency, dt, ring_time
        As :func:`open_loop_click`.
    shape : dict, optional
        ``ratio``, ``overdrive_cycles``, ``brake_cycles`` (:data:`OVERDRIVE`).
    """
    _check(network, duration, target)
    shape = {**OVERDRIVE, **(shape or {})}
    f = float(network.actuator_natural_frequency() if frequency is None else frequency)
    brake_time = shape["brake_cycles"] / f
    if shape["overdrive_cycles"] / f + brake_time > duration:
        raise ValueError(f"a click of {1e3 * duration:g} ms is shorter than its "
                         f"{shape['overdrive_cycles']:g} cycles of overdrive and "
                         f"{shape['brake_cycles']:g} of braking at {f:.4g} Hz")
    system = network.with_drive("voltage").system()
    t = _record(system, duration, dt, ring_time)
    gain = np.where(t < shape["overdrive_cycles"] / f, shape["ratio"], 1.0)
    gain = np.where(t >= duration - brake_time, -shape["ratio"], gain)
    u = np.where(t < duration, gain * np.sin(2 * np.pi * f * t), 0.0)
    limit = copper_loss_limit(network, duration, target)
    return _measure("overdrive-brake", system, t, u, duration, f, limit, target)


def min_energy_click(network: Network, duration: float, target: float, dt: float = 1e-5,
                     ring_time: float | None = None) -> Click:
    """The coil current of least copper loss that brings the touched surface to
    ``target`` at ``duration``, then zero; realised through the current drive,
    whose supply energy is the voltage that makes the current times it.

    Its copper loss is :func:`copper_loss_limit` up to the record's sampling.
    """
    _check(network, duration, target)
    system = network.with_drive("current").system()
    c = _touched_row(system)
    w = gramian(system.a, system.b[:, 0], duration)
    t = _record(system, duration, dt, ring_time)
    n_drive = int(np.searchsorted(t, duration, side="right"))
    # y(s) = e^{A^T s} c^T, stepped from s = 0 (t = T) back to s = T (t = 0)
    s = duration - t[:n_drive]
    step = expm((system.a.T * dt)[None])[0]
    y = np.empty((n_drive, system.n_states))
    first = expm((system.a.T * s[-1])[None])[0] @ c           # at t[n_drive-1]
    y[-1] = first
    for k in range(n_drive - 2, -1, -1):
        y[k] = step @ y[k + 1]
    u = np.zeros_like(t)
    u[:n_drive] = target * (y @ system.b[:, 0]) / (c @ w @ c)
    limit = float(network.coil.resistance * target**2 / (c @ w @ c))
    centre = float(network.actuator_natural_frequency())
    out = _measure("min-energy", system, t, u, duration, centre, limit, target)
    return dataclasses.replace(out, drive_frequency_hz=None)


def click(network: Network, waveform: str, duration: float, target: float,
          frequency: float | None = None, dt: float = 1e-5) -> Click:
    """One click of a :data:`WAVEFORMS` waveform, scaled to ``target``."""
    if waveform == "open-loop":
        return open_loop_click(network, duration, target, frequency, dt)
    if waveform == "overdrive-brake":
        return overdrive_brake_click(network, duration, target, frequency, dt)
    if waveform == "min-energy":
        if frequency is not None:
            raise ValueError("the min-energy waveform has no frequency of its own")
        return min_energy_click(network, duration, target, dt)
    raise ValueError(f"waveform must be one of {', '.join(WAVEFORMS)}, got {waveform!r}")
