r"""The actuator's coil: voltage and current drive, and the electrical ledger.

The coil (resistance R_e, inductance L_e, force constant Bl) drives the
masses with the force :math:`f = Bl\,i`, equal and opposite on M1 and M2 as
in :mod:`lra_lib.model` (−f on M1, +f on M2). Its back-EMF is the motional
voltage of the same coupling, :math:`e = Bl(\dot x_2 - \dot x_1)`: positive
current pushes the case forward and the moving mass back, and the coil's
voltage equation is

.. math:: V = R_e i + L_e \frac{di}{dt} + Bl\,(\dot x_2 - \dot x_1).

Multiplying by ``i`` gives the electrical balance: the supply's power
:math:`Vi` goes into copper loss :math:`R_e i^2`, magnetic storage
:math:`\tfrac12 L_e i^2` and the mechanical work
:math:`Bl\,i(\dot x_2-\dot x_1) = f(\dot x_2-\dot x_1)`, which is the
actuator's output ``source`` of the mechanical ledger.

Two drive modes:

``current``
    The current is prescribed (a current-mode driver); the force is
    ``Bl i`` and the mechanical model is unchanged: every mechanical result
    equals that of the force drive with ``f = Bl i``. The voltage the supply
    must provide follows from the equation above.
``voltage``
    The voltage is prescribed; the current is a seventh state, the state
    order ``[x1, v1, x2, v2, x3, v3, i]``, and the back-EMF adds an
    electrical damping :math:`(Bl)^2/R_e` to the LRA at low frequency.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .ledger import (EnergyLedger, _sym, energy_ledger, flow_forms, form_energies,
                     store_forms, window_start)
from .model import N_STATES, STATE_NAMES, state_matrices
from .moments import moments_from_states
from .parameters import LRAParameters
from .simulate import Trajectory
from .steady import SteadyState, steady_state_from_force, unit_force_response

__all__ = ["DRIVE_MODES", "ELECTRICAL_STATE_NAMES", "voltage_drive_matrices",
           "mechanical_forms", "electrical_forms", "coil_energies", "ElectricalLedger",
           "electrical_ledger",
           "ElectricalSteadyState", "electrical_steady_state", "motional_impedance"]

DRIVE_MODES = ("current", "voltage")
#: State order of the voltage-driven model.
ELECTRICAL_STATE_NAMES = STATE_NAMES + ("i",)
_I, _V = N_STATES, N_STATES + 1
_V1, _V2 = 1, 3


def voltage_drive_matrices(p: LRAParameters) -> tuple[np.ndarray, np.ndarray]:
    """State matrix A (7, 7) and input matrix B (7, 1) for a voltage drive.

    ``dx/dt = A x + B V`` with ``x = [x1, v1, x2, v2, x3, v3, i]`` and the
    coil voltage ``V`` [V] as input.
    """
    a6, b6 = state_matrices(p)
    a = np.zeros((N_STATES + 1, N_STATES + 1))
    a[:N_STATES, :N_STATES] = a6
    a[:N_STATES, _I] = b6[:, 0] * p.bl          # force Bl i, -on M1, +on M2
    a[_I, _V1] = p.bl / p.l_e                     # back-EMF Bl (v2 - v1)
    a[_I, _V2] = -p.bl / p.l_e
    a[_I, _I] = -p.r_e / p.l_e
    b = np.zeros((N_STATES + 1, 1))
    b[_I, 0] = 1.0 / p.l_e
    return a, b


def _force_to_current_map(p):
    """T with ``[x, f] = T [x, i, V]``: the force is ``Bl i``."""
    t = np.zeros((N_STATES + 1, N_STATES + 2))
    t[:N_STATES, :N_STATES] = np.eye(N_STATES)
    t[N_STATES, _I] = p.bl
    return t


def mechanical_forms(p: LRAParameters) -> tuple[np.ndarray, np.ndarray]:
    """The mechanical flows and stores of :mod:`lra_lib.ledger` for a voltage drive.

    Returns
    -------
    forms_flow : ndarray, shape (5, 8, 8)
        :func:`lra_lib.ledger.flow_forms` on ``z = [x, i, V]``, with the force
        ``Bl i``.
    forms_store : ndarray, shape (5, 7, 7)
        :func:`lra_lib.ledger.store_forms` on ``[x, i]``.
    """
    t = _force_to_current_map(p)
    qf = np.einsum("ai,fab,bj->fij", t, flow_forms(p), t)
    qs = np.zeros((5, N_STATES + 1, N_STATES + 1))
    qs[:, :N_STATES, :N_STATES] = store_forms(p)
    return qf, qs


def electrical_forms(p: LRAParameters) -> np.ndarray:
    """Supply ``V i`` and copper loss ``R_e i^2`` as forms on ``[x, i, V]``. [W]

    Returns
    -------
    ndarray, shape (2, 8, 8)
    """
    n = N_STATES + 2
    return np.stack([_sym(n, (_V, _I, 1.0)), _sym(n, (_I, _I, p.r_e))])


def coil_energies(p: LRAParameters, drive_mode: str, a, b, moments, method: str,
                  u_ends, mechanical_source):
    """Supply, copper loss and change of magnetic energy over a (batched) window. [J]

    The batched core of :func:`electrical_ledger`, shared with the sweeps.

    Parameters
    ----------
    p : LRAParameters
        Gives the coil's R_e, L_e and Bl.
    drive_mode : str
        ``"voltage"``: ``a``, ``b`` and ``moments`` are of the 7-state model,
        and the supply's energy is integrated on its own. ``"current"``: they
        are of the mechanical model with the force as input; the current is
        ``u / Bl`` and the supply's energy is the sum of copper loss,
        magnetic change and ``mechanical_source`` (the voltage follows from
        the prescribed current).
    a, b : ndarray
        State and input matrices.
    moments : WindowMoments
        The window's moments.
    method : str
        ``"exact"`` or ``"trapezoid"``.
    u_ends : ndarray, shape (..., 2)
        The drive's samples at the window's first and last sample.
    mechanical_source : ndarray
        The coil's mechanical work over the window (the mechanical ledger's
        ``source``). [J]

    Returns
    -------
    supply, copper_loss, magnetic_change : ndarray
    """
    if drive_mode == "voltage":
        supply, copper = np.moveaxis(form_energies(a, b, electrical_forms(p), moments, method),
                                     -1, 0)
        magnetic = 0.5 * p.l_e * (moments.x_last[..., _I] ** 2 - moments.x_first[..., _I] ** 2)
        return supply, copper, magnetic
    copper_form = _sym(N_STATES + 1, (N_STATES, N_STATES, p.r_e / p.bl**2))[None]
    copper = form_energies(a, b, copper_form, moments, method)[..., 0]
    magnetic = 0.5 * p.l_e / p.bl**2 * (u_ends[..., 1] ** 2 - u_ends[..., 0] ** 2)
    supply = copper + magnetic + mechanical_source
    return supply, copper, magnetic


@dataclass(frozen=True)
class ElectricalLedger:
    """The electrical side of the energy ledger over a window. [J]

    Attributes
    ----------
    supply : energy from the supply, the integral of ``V i``.
    copper_loss : dissipation in the coil's resistance, ``R_e i^2``.
    magnetic_change : change of ``L_e i^2 / 2`` over the window.
    mechanical : the mechanical ledger; its ``source`` is the coil's
        mechanical work ``Bl i (v2 - v1)``.
    drive_mode : ``"voltage"``: all terms are integrated independently, so
        :attr:`residual` checks the books; ``"current"``: the supply is
        computed as ``copper_loss + magnetic_change + mechanical.source``
        (the voltage follows from the prescribed current), and the check is
        the mechanical ledger's.
    """

    supply: float
    copper_loss: float
    magnetic_change: float
    mechanical: EnergyLedger
    drive_mode: str

    @property
    def residual(self) -> float:
        """Supply less every dissipation and change of storage; 0 if exact. [J]"""
        m = self.mechanical
        return (self.supply - self.copper_loss - self.magnetic_change
                - m.lra_damper - m.skin_damper - m.stored_change)

    @property
    def relative_residual(self) -> float:
        """``|residual| / supply``. [-]"""
        return abs(self.residual) / abs(self.supply)

    @property
    def supply_to_skin_efficiency(self) -> float:
        """``E_B3 / E_supply``: the supply's energy dissipated in the skin. [-]"""
        return self.mechanical.skin_damper / self.supply

    @property
    def supply_to_mechanical_efficiency(self) -> float:
        """``E_mech / E_supply``: the share converted to mechanical work. [-]"""
        return self.mechanical.source / self.supply


def electrical_ledger(traj: Trajectory, window: float = 0.25,
                      method: str = "exact") -> ElectricalLedger:
    """The electrical ledger of a trajectory, for either drive mode.

    For a current drive (``traj.u`` the force), the coil's current is
    ``u / Bl``; for a voltage drive (``traj.u`` the voltage), it is the
    trajectory's seventh state.

    Returns
    -------
    ElectricalLedger
    """
    p = traj.params
    mech = energy_ledger(traj, window, method)
    start = window_start(len(traj.t), window)
    a, b = (voltage_drive_matrices(p) if traj.drive_mode == "voltage" else state_matrices(p))
    mom = moments_from_states(traj.x[start:], traj.u[start:], traj.dt)
    supply, copper, magnetic = coil_energies(p, traj.drive_mode, a, b, mom, method,
                                             traj.u[[start, -1]], mech.source)
    return ElectricalLedger(float(supply), float(copper), float(magnetic), mech,
                            traj.drive_mode)


def motional_impedance(params: LRAParameters, frequency_hz, zeta=None, f_n=None):
    """The coil's motional impedance ``Bl^2 j w (X2 - X1) / F``. [ohm]

    The back-EMF per ampere: ``Z_e = R_e + j w L_e + Z_mot`` is the coil's
    impedance seen by the supply. Its real part is the motional resistance,
    which takes the mechanical power.
    """
    h1, h2, _ = unit_force_response(params, frequency_hz, zeta, f_n)
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    return params.bl**2 * 1j * w * (h2 - h1)


@dataclass(frozen=True)
class ElectricalSteadyState:
    """Steady state of the coil and the masses under a sine drive.

    Attributes
    ----------
    voltage, current : complex amplitudes of the coil's voltage and current
        (phases relative to whichever of them is prescribed). [V, A]
    supply_power : mean power from the supply. [W]
    copper_loss_power : mean dissipation in R_e. [W]
    mechanical : the mechanical steady state under the force ``Bl i``.
    drive_mode : ``"current"`` or ``"voltage"``.
    """

    voltage: np.ndarray
    current: np.ndarray
    supply_power: np.ndarray
    copper_loss_power: np.ndarray
    mechanical: SteadyState
    drive_mode: str

    @property
    def mechanical_power(self):
        """Mean mechanical work of the coil, ``Bl i (v2 - v1)``. [W]"""
        return self.mechanical.source_power

    @property
    def residual_power(self):
        """Supply less copper loss and the dampers; 0 up to round-off. [W]"""
        m = self.mechanical
        return self.supply_power - self.copper_loss_power - m.lra_damper_power - m.skin_damper_power

    @property
    def supply_to_skin_efficiency(self):
        """``P_B3 / P_supply``. [-]"""
        return self.mechanical.skin_damper_power / self.supply_power

    @property
    def supply_to_mechanical_efficiency(self):
        """``P_mech / P_supply``. [-]"""
        return self.mechanical.source_power / self.supply_power


def electrical_steady_state(params: LRAParameters, frequency_hz, drive_mode: str = "current",
                            amplitude: float = 1.0, zeta=None, f_n=None) -> ElectricalSteadyState:
    """Steady state under a sine of current or voltage.

    Parameters
    ----------
    params : LRAParameters
    frequency_hz : array_like
        Drive frequency, > 0. [Hz]
    drive_mode : str
        ``"current"``: ``amplitude`` is the current [A]; ``"voltage"``: the
        voltage [V].
    amplitude : float
        Amplitude of the prescribed quantity, > 0. [A or V]
    zeta, f_n : array_like, optional
        Replace ``params.zeta`` / ``params.f_n`` (for sweeps).

    Notes
    -----
    With the mechanical response per newton, the back-EMF per ampere is the
    motional impedance (:func:`motional_impedance`); for a voltage drive
    ``I = V / (R_e + j w L_e + Z_mot)``, for a current drive
    ``V = (R_e + j w L_e + Z_mot) I``. Mean powers are
    ``Re(V conj(I)) / 2`` and ``R_e |I|^2 / 2``.
    """
    if drive_mode not in DRIVE_MODES:
        raise ValueError(f"drive_mode must be current or voltage, got {drive_mode!r}")
    if not (np.isfinite(amplitude) and amplitude > 0):
        unit = "A" if drive_mode == "current" else "V"
        raise ValueError(f"amplitude must be finite and > 0 {unit}, got {amplitude!r}")
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    z_e = params.r_e + 1j * w * params.l_e + motional_impedance(params, frequency_hz, zeta, f_n)
    if drive_mode == "current":
        current = np.full(np.shape(z_e), complex(amplitude))
        voltage = z_e * current
    else:
        voltage = np.full(np.shape(z_e), complex(amplitude))
        current = voltage / z_e
    mech = steady_state_from_force(params, frequency_hz, params.bl * current, zeta, f_n)
    return ElectricalSteadyState(
        voltage=voltage, current=current,
        supply_power=0.5 * np.real(voltage * np.conj(current)),
        copper_loss_power=0.5 * params.r_e * np.abs(current) ** 2,
        mechanical=mech, drive_mode=drive_mode)
