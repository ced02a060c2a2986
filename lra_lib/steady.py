r"""Periodic steady state under a sine force, from the frequency response.

For :math:`f(t) = F\cos\omega t` every state is :math:`\mathrm{Re}(\hat
X e^{j\omega t})`, with the complex amplitudes solving the dynamic-stiffness
equations :math:`(K - \omega^2 M + j\omega C)\hat X = F\,[-1, 1, 0]^T`. With
:math:`z_1 = K_1 + j\omega B_1` (the LRA's spring and damper),
:math:`d_1 = z_1 - \omega^2 M_1`, :math:`d_2 = z_1 + K_2 - \omega^2 M_2` and
:math:`d_3 = K_2 - \omega^2 M_3 + j\omega B_3`, eliminating
:math:`\hat X_3 = K_2\hat X_2/d_3` leaves two equations, solved in closed
form:

.. math::

    e_2 = d_2 - K_2^2/d_3,\quad \Delta = d_1 e_2 - z_1^2,\quad
    \hat X_1 = F\frac{z_1 - e_2}{\Delta},\quad
    \hat X_2 = -F\frac{\omega^2 M_1}{\Delta}.

This is elementwise arithmetic, so a 1000 x 1000 grid of (frequency, zeta)
takes well under a second. The mean of a product of two sinusoids is
:math:`\langle a b\rangle = \tfrac12\mathrm{Re}(\hat A\bar{\hat B})`, which
gives the mean power of every flow of :mod:`lra_lib.ledger`.

Phases are relative to the force: the force's phasor is real.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import LRAParameters

__all__ = ["SteadyState", "steady_state", "steady_state_from_force", "unit_force_response",
           "skin_transmissibility",
           "case_motion_ratio", "energy_efficiency_from_momentum"]


def _coefficients(params: LRAParameters, zeta=None, f_n=None):
    """K1 and B1 as arrays when zeta and/or f_n are swept (broadcasting)."""
    zeta = params.zeta if zeta is None else np.asarray(zeta, dtype=float)
    f_n = params.f_n if f_n is None else np.asarray(f_n, dtype=float)
    if np.any(~np.isfinite(zeta)) or np.any(zeta < 0):
        raise ValueError(f"zeta must be finite and >= 0, got {zeta!r}")
    if np.any(~np.isfinite(f_n)) or np.any(f_n <= 0):
        raise ValueError(f"f_n must be finite and > 0 Hz, got {f_n!r}")
    k1 = (2 * np.pi * f_n) ** 2 * params.m1
    b1 = 2 * zeta * np.sqrt(k1 * params.m1)
    return k1, b1


def unit_force_response(params: LRAParameters, frequency_hz, zeta=None, f_n=None):
    """Complex displacement amplitudes per newton of force. [m/N]

    Parameters
    ----------
    params : LRAParameters
        Model parameters.
    frequency_hz : array_like
        Drive frequency, > 0. [Hz]
    zeta, f_n : array_like, optional
        Values that replace ``params.zeta`` and ``params.f_n``, broadcast
        against ``frequency_hz`` (for sweeps).

    Returns
    -------
    h1, h2, h3 : ndarray of complex
        :math:`\\hat X_i / F` for M1, M2, M3. [m/N]
    """
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    if np.any(~np.isfinite(w)) or np.any(w <= 0):
        raise ValueError(f"frequency_hz must be finite and > 0, got {frequency_hz!r}")
    k1, b1 = _coefficients(params, zeta, f_n)
    k2, b3 = params.k2, params.b3
    z1 = k1 + 1j * w * b1
    d1 = z1 - w**2 * params.m1
    d2 = z1 + k2 - w**2 * params.m2
    d3 = k2 - w**2 * params.m3 + 1j * w * b3
    e2 = d2 - k2**2 / d3
    det = d1 * e2 - z1**2
    h1 = (z1 - e2) / det
    h2 = -(w**2 * params.m1) / det
    h3 = k2 * h2 / d3
    return h1, h2, h3


@dataclass(frozen=True)
class SteadyState:
    """Periodic steady state under a sine force of amplitude ``force``.

    Array attributes broadcast over the drive frequencies (and any swept
    zeta or f_n). Mean powers are in watts, amplitudes in metres.

    Attributes
    ----------
    frequency_hz : drive frequency. [Hz]
    force : force amplitude F, or its complex phasor. [N]
    x1, x2, x3 : complex displacement amplitudes, phase relative to the force. [m]
    source_power : mean power delivered by the actuator. [W]
    lra_mass_input_power, case_input_power : its parts into M1 and M2. [W]
    lra_damper_power : mean dissipation in B1. [W]
    skin_input_power : mean power into the skin through K2. [W]
    skin_damper_power : mean dissipation in B3. [W]
    """

    frequency_hz: np.ndarray
    force: complex
    x1: np.ndarray
    x2: np.ndarray
    x3: np.ndarray
    source_power: np.ndarray
    lra_mass_input_power: np.ndarray
    case_input_power: np.ndarray
    lra_damper_power: np.ndarray
    skin_input_power: np.ndarray
    skin_damper_power: np.ndarray

    @property
    def omega(self):
        """Drive angular frequency. [rad/s]"""
        return 2 * np.pi * self.frequency_hz

    @property
    def x21(self):
        """Complex amplitude of the LRA's stroke ``x2 - x1``. [m]"""
        return self.x2 - self.x1

    def amplitude(self, name: str):
        """Amplitude of ``"x1"``, ``"x2"``, ``"x3"`` or ``"x21"``. [m]"""
        return np.abs(self._phasor(name))

    def phase(self, name: str):
        """Phase of a displacement relative to the force. [rad]"""
        return np.angle(self._phasor(name))

    def velocity_amplitude(self, name: str):
        """Velocity amplitude ``omega |X|``. [m/s]"""
        return self.omega * self.amplitude(name)

    def _phasor(self, name):
        if name not in ("x1", "x2", "x3", "x21"):
            raise ValueError(f"name must be x1, x2, x3 or x21, got {name!r}")
        return getattr(self, name)

    @property
    def ee(self):
        """Energy efficiency ``P_sk / P_so`` (skin input over source). [-]"""
        return self.skin_input_power / self.source_power

    @property
    def eo_displacement(self):
        """Output efficiency: skin displacement amplitude per newton. [m/N]"""
        return self.amplitude("x3") / np.abs(self.force)

    @property
    def eo_velocity(self):
        """Output efficiency: skin velocity amplitude per newton. [m/(s N)]"""
        return self.velocity_amplitude("x3") / np.abs(self.force)

    @property
    def gain(self):
        """Skin displacement over LRA-mass displacement, ``|X3| / |X1|``. [-]"""
        return self.amplitude("x3") / self.amplitude("x1")

    @property
    def residual_power(self):
        """``P_so - P_B1 - P_B3``: zero in a steady state, up to round-off. [W]"""
        return self.source_power - self.lra_damper_power - self.skin_damper_power


def steady_state(params: LRAParameters, frequency_hz, force: float = 1.0,
                 zeta=None, f_n=None) -> SteadyState:
    """Steady state of the model under ``force * cos(2 pi f t)``.

    Parameters
    ----------
    params : LRAParameters
        Model parameters.
    frequency_hz : array_like
        Drive frequency, > 0. [Hz]
    force : float
        Force amplitude F; 1 N by default, as the draft. [N]
    zeta, f_n : array_like, optional
        Replace ``params.zeta`` / ``params.f_n``, broadcast with
        ``frequency_hz`` (for sweeps).

    Returns
    -------
    SteadyState

    Examples
    --------
    >>> s = steady_state(LRAParameters(), 150.0)
    >>> bool(abs(s.skin_input_power - s.skin_damper_power) < 1e-12)
    True
    """
    if not (np.isfinite(force) and force > 0):
        raise ValueError(f"force must be finite and > 0 N, got {force!r}")
    return steady_state_from_force(params, frequency_hz, float(force), zeta, f_n)


def steady_state_from_force(params: LRAParameters, frequency_hz, force,
                            zeta=None, f_n=None) -> SteadyState:
    """Steady state for a complex force amplitude ``F`` (``f = Re(F e^{jwt})``).

    The core of :func:`steady_state`; the electrical drive
    (:mod:`lra_lib.electrical`) passes the force ``Bl I`` of its current.
    Phases are then relative to whatever the force's phasor is relative to.
    """
    h1, h2, h3 = unit_force_response(params, frequency_hz, zeta, f_n)
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    _, b1 = _coefficients(params, zeta, f_n)
    x1, x2, x3 = force * h1, force * h2, force * h3
    v1, v2, v3 = 1j * w * x1, 1j * w * x2, 1j * w * x3

    def mean(a, b):
        return 0.5 * np.real(a * np.conj(b))

    mass_in = mean(-force, v1)
    case_in = mean(force, v2)
    freq = np.broadcast_to(np.asarray(frequency_hz, dtype=float), x1.shape)
    return SteadyState(
        frequency_hz=freq, force=force, x1=x1, x2=x2, x3=x3,
        source_power=mass_in + case_in,
        lra_mass_input_power=mass_in, case_input_power=case_in,
        lra_damper_power=b1 * mean(v2 - v1, v2 - v1),
        skin_input_power=mean(params.k2 * (x2 - x3), v2),
        skin_damper_power=params.b3 * mean(v3, v3))


def skin_transmissibility(params: LRAParameters, frequency_hz):
    """``X3 / X2``: skin motion per case motion, ``K2 / (K2 - w^2 M3 + j w B3)``. [-]"""
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    return params.k2 / (params.k2 - w**2 * params.m3 + 1j * w * params.b3)


def case_motion_ratio(params: LRAParameters, frequency_hz):
    r"""``X2 / X1`` from conservation of momentum alone. [-]

    The actuator force and the LRA's spring and damper are internal to the
    phone; the only external force is the skin's damper on M3. So
    :math:`-\omega^2(M_1X_1 + M_2X_2 + M_3X_3) = -j\omega B_3 X_3`, and with
    :math:`X_3 = T X_2` (:func:`skin_transmissibility`),

    .. math:: \frac{X_2}{X_1} = \frac{-M_1}{M_2 + T\,(M_3 - jB_3/\omega)},

    which does not depend on K1, B1, f_n or zeta: neither does the gain
    :math:`|X_3/X_1| = |T X_2/X_1|`.
    """
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    t = skin_transmissibility(params, frequency_hz)
    return -params.m1 / (params.m2 + t * (params.m3 - 1j * params.b3 / w))


def energy_efficiency_from_momentum(params: LRAParameters, frequency_hz, zeta=None):
    r"""``ee`` in closed form: ``1 / (1 + (B1/B3) |X21/X3|^2)``. [-]

    In a steady state :math:`P_{so} = P_{B1} + P_{B3}` with
    :math:`P_{B1} = \tfrac12 B_1\omega^2|X_2-X_1|^2` and
    :math:`P_{B3} = \tfrac12 B_3\omega^2|X_3|^2`. By
    :func:`case_motion_ratio`, :math:`r = X_2/X_1` and
    :math:`X_3/(X_2 - X_1) = T r/(r - 1)` do not depend on the LRA's damping,
    so ``ee`` depends on zeta only through :math:`B_1 \propto \zeta`: for
    small ``ee`` it is inversely proportional to zeta.

    Parameters
    ----------
    params : LRAParameters
    frequency_hz : array_like
        Drive frequency. [Hz]
    zeta : array_like, optional
        Replaces ``params.zeta`` (broadcast).
    """
    r = case_motion_ratio(params, frequency_hz)
    g = np.abs(skin_transmissibility(params, frequency_hz) * r / (r - 1))
    _, b1 = _coefficients(params, zeta)
    return 1.0 / (1.0 + b1 / (params.b3 * g**2))
