"""Haptic events: tone bursts, braking and clicks, and what each costs.

A haptic event is a short drive (a burst of a few cycles, perhaps followed by
an antiphase brake, or a single pulse) simulated from rest until the
vibration has died away. Its figures of merit: the energy drawn from the
supply, the peak displacement and velocity of the skin, the rise and decay
times of the skin's vibration envelope, and the travel of the moving mass,
flagged when it exceeds ``params.stroke_limit``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

from .drives import braked_burst, time_grid
from .electrical import DRIVE_MODES, electrical_ledger, voltage_drive_matrices
from .model import state_matrices
from .parameters import LRAParameters
from .simulate import Trajectory, simulate

__all__ = ["EVENT_KINDS", "HapticEvent", "event_metrics", "haptic_event", "single_pulse"]

EVENT_KINDS = ("burst", "pulse")


@dataclass(frozen=True)
class HapticEvent:
    """Figures of merit of one haptic event, from rest to rest.

    Attributes
    ----------
    supply_energy_j : energy from the supply over the event. [J]
    copper_loss_j : of which heat in the coil. [J]
    mechanical_energy_j : the coil's mechanical work. [J]
    skin_energy_j : dissipated in the skin, E_B3. [J]
    peak_skin_displacement_m, peak_skin_velocity_m_s : largest |x3|, |v3|. [m, m/s]
    peak_stroke_m : largest travel |x1 - x2| of the moving mass. [m]
    exceeds_stroke_limit : ``peak_stroke_m > params.stroke_limit``.
    rise_time_s : the skin's vibration envelope's rise from 10 % to 90 % of
        its peak. [s]
    decay_time_s : from the end of the drive until the envelope last exceeds
        10 % of its peak. [s]
    drive_end_s : when the drive ends. [s]
    t, envelope : the time grid and the skin displacement's envelope. [s, m]
    """

    supply_energy_j: float
    copper_loss_j: float
    mechanical_energy_j: float
    skin_energy_j: float
    peak_skin_displacement_m: float
    peak_skin_velocity_m_s: float
    peak_stroke_m: float
    exceeds_stroke_limit: bool
    rise_time_s: float
    decay_time_s: float
    drive_end_s: float
    t: np.ndarray
    envelope: np.ndarray

    def scaled_to_peak(self, displacement_m: float) -> float:
        """Supply energy of the same event scaled to a peak skin displacement. [J]

        The model is linear: every energy scales with the drive squared.
        """
        return self.supply_energy_j * (displacement_m / self.peak_skin_displacement_m) ** 2

    def as_dict(self) -> dict:
        """The scalar figures, JSON-ready."""
        return {k: (bool(v) if isinstance(v, (bool, np.bool_)) else float(v))
                for k, v in self.__dict__.items() if k not in ("t", "envelope")}


def single_pulse(t: np.ndarray, width: float, amplitude: float = 1.0,
                 start: float = 0.0) -> np.ndarray:
    """A single rectangular pulse of ``width`` seconds (a click). [N or V]"""
    if not (np.isfinite(width) and width > 0):
        raise ValueError(f"width must be a finite number > 0 s, got {width!r}")
    tau = np.asarray(t, dtype=float) - start
    return np.where((tau >= 0) & (tau < width), float(amplitude), 0.0)


def event_metrics(traj: Trajectory, drive_end: float, frequency: float) -> HapticEvent:
    """Figures of merit of a simulated event that starts and ends at rest.

    Parameters
    ----------
    traj : Trajectory
        A simulation from rest, long enough for the vibration to die away.
    drive_end : float
        Time at which the drive ends. [s]
    frequency : float
        The event's frequency. The envelope is that of the skin's vibration:
        ``x3`` high-passed (zero-phase, 4th-order Butterworth at a third of
        ``frequency``) so that the slow settling of the case on the skin does
        not count as vibration, then the magnitude of its analytic signal. [Hz]
    """
    led = electrical_ledger(traj, window=1.0)
    x3 = traj["x3"]
    sos = scipy.signal.butter(4, frequency / 3, "highpass", fs=1.0 / traj.dt, output="sos")
    # The event starts and ends at rest: padding with zeros keeps the filter's
    # and the Hilbert transform's edge effects out of the record.
    pad = len(x3) // 2
    padded = np.concatenate([np.zeros(pad), x3, np.zeros(pad)])
    envelope = np.abs(scipy.signal.hilbert(scipy.signal.sosfiltfilt(sos, padded)))[pad:-pad]
    peak = envelope.max()
    t = traj.t
    above10, above90 = envelope >= 0.1 * peak, envelope >= 0.9 * peak
    rise = t[np.argmax(above90)] - t[np.argmax(above10)]
    last10 = t[len(t) - 1 - np.argmax(above10[::-1])]
    stroke = np.abs(traj["x1"] - traj["x2"]).max()
    return HapticEvent(
        supply_energy_j=float(led.supply), copper_loss_j=float(led.copper_loss),
        mechanical_energy_j=float(led.mechanical.source),
        skin_energy_j=float(led.mechanical.skin_damper),
        peak_skin_displacement_m=float(np.abs(x3).max()),
        peak_skin_velocity_m_s=float(np.abs(traj["v3"]).max()),
        peak_stroke_m=float(stroke), exceeds_stroke_limit=bool(stroke > traj.params.stroke_limit),
        rise_time_s=float(rise), decay_time_s=float(max(last10 - drive_end, 0.0)),
        drive_end_s=float(drive_end), t=t, envelope=envelope)


def _ring_down_time(params, drive_mode):
    """Seven time constants of the slowest decaying oscillatory mode. [s]"""
    a, _ = voltage_drive_matrices(params) if drive_mode == "voltage" else state_matrices(params)
    lam = np.linalg.eigvals(a)
    # the rigid-body eigenvalue is 0 up to round-off; it does not ring
    decaying = -lam.real[lam.real < -1e-9 * np.abs(lam).max()]
    return 7.0 / decaying.min()


def haptic_event(params: LRAParameters, frequency: float, kind: str = "burst",
                 n_cycles: float = 4, brake_cycles: float = 0, amplitude: float = 1.0,
                 drive_mode: str = "voltage", dt: float = 1.0e-5) -> HapticEvent:
    """Simulate one haptic event from rest and measure it.

    Parameters
    ----------
    params : LRAParameters
    frequency : float
        Burst frequency; for a pulse, the pulse lasts half a period. [Hz]
    kind : str
        ``"burst"`` (``n_cycles`` of sine, then ``brake_cycles`` in
        antiphase) or ``"pulse"`` (one rectangular pulse).
    n_cycles, brake_cycles : float
        Cycles of drive and of braking (bursts). [-]
    amplitude : float
        Drive amplitude: voltage [V] or, for a current drive, force [N].
    drive_mode : str
        ``"voltage"`` (default: what a phone's driver applies) or ``"current"``.
    dt : float
        Time step. [s]

    Returns
    -------
    HapticEvent
    """
    if kind not in EVENT_KINDS:
        raise ValueError(f"kind must be burst or pulse, got {kind!r}")
    if drive_mode not in DRIVE_MODES:
        raise ValueError(f"drive_mode must be current or voltage, got {drive_mode!r}")
    if not (np.isfinite(frequency) and frequency > 0):
        raise ValueError(f"frequency must be finite and > 0 Hz, got {frequency!r}")
    if not (np.isfinite(amplitude) and amplitude > 0):
        raise ValueError(f"amplitude must be finite and > 0, got {amplitude!r}")
    if kind == "burst":
        drive_end = (n_cycles + brake_cycles) / frequency
    else:
        drive_end = 0.5 / frequency
    t = time_grid(drive_end + _ring_down_time(params, drive_mode), dt)
    if kind == "burst":
        u = braked_burst(t, frequency, n_cycles, brake_cycles, amplitude)
    else:
        u = single_pulse(t, drive_end, amplitude)
    return event_metrics(simulate(params, t, u, drive_mode=drive_mode), drive_end, frequency)
