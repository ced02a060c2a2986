r"""The three-mass model of an LRA in a hand-held case, and its modes.

::

        x1 ->                 x2 ->                       x3 ->
     +--------+    K1     +--------------+     K2      +--------+   B3
     |   M1   |--/\/\/\/--|              |--/\/\/\/\---|   M3   |--[==]--|//
     |  LRA   |           |      M2      |             |  skin  |  (hand,
     | moving |---[==]----|  phone case  |             |  mass  |  ground)
     |  mass  |    B1     |              |             +--------+
     +--------+           +--------------+
      -f(t) on M1           +f(t) on M2

The actuator force f acts between M1 and M2, equal and opposite: -f on the
moving mass, +f on the case. Every displacement is positive to the right and
measured from the rest position. The skin (four fingertips in parallel) is a
spring K2 from the case to a small skin mass M3, which is held by a damper B3
to the (motionless) hand. There is no spring to ground: the whole phone may
drift, which gives the model a zero eigenvalue (a rigid-body mode).

Equations of motion (the draft's Appendix with errata 3-5 fixed):

.. math::

    M_1\ddot x_1 + B_1(\dot x_1-\dot x_2) + K_1(x_1-x_2) &= -f \\
    M_2\ddot x_2 + B_1(\dot x_2-\dot x_1) + K_1(x_2-x_1) + K_2(x_2-x_3) &= f \\
    M_3\ddot x_3 + B_3\dot x_3 + K_2(x_3-x_2) &= 0

The state order, used everywhere in the library, is :data:`STATE_NAMES`,
``[x1, v1, x2, v2, x3, v3]`` as in the draft's Appendix.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

from .parameters import LRAParameters

__all__ = [
    "STATE_NAMES", "N_STATES", "mass_matrix", "damping_matrix",
    "stiffness_matrix", "FORCE_DIRECTIONS", "state_matrices", "state_space",
    "Modes", "modes", "undamped_frequencies", "critical_damping_ratio",
]

#: Names of the states, in the library's one state order.
STATE_NAMES = ("x1", "v1", "x2", "v2", "x3", "v3")
#: Number of mechanical states.
N_STATES = len(STATE_NAMES)
#: Where the actuator force acts: -f on M1, +f on M2, nothing on M3.
FORCE_DIRECTIONS = np.array([-1.0, 1.0, 0.0])


def mass_matrix(p: LRAParameters) -> np.ndarray:
    """Mass matrix diag(M1, M2, M3). [kg]"""
    return np.diag([p.m1, p.m2, p.m3])


def damping_matrix(p: LRAParameters) -> np.ndarray:
    """Damping matrix: B1 between M1 and M2, B3 from M3 to ground. [N s/m]"""
    b1, b3 = p.b1, p.b3
    return np.array([[b1, -b1, 0.0],
                     [-b1, b1, 0.0],
                     [0.0, 0.0, b3]])


def stiffness_matrix(p: LRAParameters) -> np.ndarray:
    """Stiffness matrix: K1 between M1 and M2, K2 between M2 and M3. [N/m]"""
    k1, k2 = p.k1, p.k2
    return np.array([[k1, -k1, 0.0],
                     [-k1, k1 + k2, -k2],
                     [0.0, -k2, k2]])


def state_matrices(p: LRAParameters) -> tuple[np.ndarray, np.ndarray]:
    """State matrix A (6, 6) [1/s, 1/s^2] and input matrix B (6, 1) [1/kg].

    ``dx/dt = A x + B f`` with ``x = [x1, v1, x2, v2, x3, v3]``. These are the
    draft's Appendix matrices, with the last row's ``-B3/M3`` (erratum 6).
    """
    minv = 1.0 / np.array([p.m1, p.m2, p.m3])
    a = np.zeros((N_STATES, N_STATES))
    pos, vel = slice(0, None, 2), slice(1, None, 2)
    a[pos, vel] = np.eye(3)
    a[vel, pos] = -minv[:, None] * stiffness_matrix(p)
    a[vel, vel] = -minv[:, None] * damping_matrix(p)
    b = np.zeros((N_STATES, 1))
    b[vel, 0] = minv * FORCE_DIRECTIONS
    return a, b


def state_space(p: LRAParameters) -> control.StateSpace:
    """The model as a ``control.StateSpace`` whose outputs are all six states.

    Input ``f`` [N]; outputs ``x1, v1, x2, v2, x3, v3`` [m, m/s].
    """
    a, b = state_matrices(p)
    return control.ss(a, b, np.eye(N_STATES), np.zeros((N_STATES, 1)),
                      inputs=["f"], outputs=list(STATE_NAMES),
                      states=list(STATE_NAMES), name="lra_in_hand")


@dataclass(frozen=True)
class Modes:
    """Every eigenvalue of the coupled model, and which is the LRA's mode.

    Attributes
    ----------
    eigenvalues : ndarray of complex, shape (6,)
        Eigenvalues of A, sorted by natural frequency, then imaginary part.
        The rigid-body eigenvalue is set to exactly 0. [1/s]
    frequency_hz : ndarray, shape (6,)
        Undamped natural frequency ``|lambda| / 2 pi``. [Hz]
    damped_frequency_hz : ndarray, shape (6,)
        Oscillation frequency ``|Im lambda| / 2 pi``; 0 for real eigenvalues. [Hz]
    damping_ratio : ndarray, shape (6,)
        ``-Re lambda / |lambda|``; NaN for the rigid-body eigenvalue 0. [-]
    kind : tuple of str
        ``"oscillatory"``, ``"overdamped"`` (real, negative) or ``"rigid-body"``.
    lra_share : ndarray, shape (6,)
        Share of the mode's energy (kinetic at |lambda| plus potential) held by
        M1's motion and K1's stretch; 0 for the rigid-body mode. [-]
    lra_index : int
        Index of the LRA's mode: the largest ``lra_share``, and of a complex
        pair the member with positive imaginary part.
    """

    eigenvalues: np.ndarray
    frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    kind: tuple
    lra_share: np.ndarray
    lra_index: int

    @property
    def lra_frequency_hz(self) -> float:
        """Natural frequency of the LRA's mode in the coupled system. [Hz]"""
        return float(self.frequency_hz[self.lra_index])

    @property
    def lra_damping_ratio(self) -> float:
        """Damping ratio of the LRA's mode in the coupled system. [-]"""
        return float(self.damping_ratio[self.lra_index])

    def as_records(self) -> list[dict]:
        """One dict per eigenvalue, JSON-ready (NaN damping becomes None)."""
        out = []
        for i, lam in enumerate(self.eigenvalues):
            zeta = float(self.damping_ratio[i])
            out.append({
                "eigenvalue_real": float(lam.real),
                "eigenvalue_imag": float(lam.imag),
                "frequency_hz": float(self.frequency_hz[i]),
                "damped_frequency_hz": float(self.damped_frequency_hz[i]),
                "damping_ratio": None if np.isnan(zeta) else zeta,
                "kind": self.kind[i],
                "lra_share": float(self.lra_share[i]),
                "is_lra_mode": i == self.lra_index,
            })
        return out


def modes(p: LRAParameters) -> Modes:
    """Modal analysis of the coupled model: all six eigenvalues of A.

    Notes
    -----
    The LRA's mode is not at ``f_n``: with the case free to move, M1 vibrates
    against M2 through K1, so its mass is the reduced mass
    ``M1 M2 / (M1 + M2)`` and, if the skin is neglected, its frequency is
    ``f_n sqrt(1 + M1/M2)`` (151.66 Hz for the draft's values).

    The LRA's mode is recognised by its eigenvector ``q`` (positions):
    the share ``(K1 |q1-q2|^2 + |lambda|^2 M1 |q1|^2) /
    (q^H K q + |lambda|^2 q^H M q)``, largest for the LRA.
    """
    a, _ = state_matrices(p)
    lam, vec = scipy.linalg.eig(a)
    scale = np.max(np.abs(lam))
    lam = np.where(np.abs(lam) < 1e-10 * scale, 0.0, lam)
    lam = np.where(np.abs(lam.imag) < 1e-12 * scale, lam.real + 0j, lam)
    order = np.lexsort((lam.imag, np.abs(lam)))
    lam, vec = lam[order], vec[:, order]

    absl = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(absl > 0, -lam.real / np.where(absl > 0, absl, 1), np.nan)
    kind = tuple("rigid-body" if l == 0 else
                 ("oscillatory" if l.imag != 0 else "overdamped") for l in lam)

    kmat, mmat = stiffness_matrix(p), mass_matrix(p)
    q = vec[0::2, :]
    potential = np.real(np.einsum("im,ij,jm->m", q.conj(), kmat, q))
    kinetic = absl**2 * np.real(np.einsum("im,ij,jm->m", q.conj(), mmat, q))
    lra_part = p.k1 * np.abs(q[0] - q[1])**2 + absl**2 * p.m1 * np.abs(q[0])**2
    total = potential + kinetic
    share = np.where((total > 0) & (absl > 0), lra_part / np.where(total > 0, total, 1), 0.0)
    candidates = np.where(lam.imag >= 0, share, -1.0)
    lra_index = int(np.argmax(candidates))
    return Modes(eigenvalues=lam, frequency_hz=absl / (2 * np.pi),
                 damped_frequency_hz=np.abs(lam.imag) / (2 * np.pi),
                 damping_ratio=zeta, kind=kind, lra_share=share,
                 lra_index=lra_index)


def undamped_frequencies(p: LRAParameters) -> np.ndarray:
    """Natural frequencies of the undamped model from ``eigh(K, M)``. [Hz]

    Returns three frequencies in ascending order; the first is the rigid-body
    mode at 0 Hz (set exactly to 0 when round-off makes it tiny).
    """
    w2 = scipy.linalg.eigh(stiffness_matrix(p), mass_matrix(p), eigvals_only=True)
    w2 = np.where(np.abs(w2) < 1e-9 * np.max(np.abs(w2)), 0.0, w2)
    return np.sqrt(w2) / (2 * np.pi)


def critical_damping_ratio(p: LRAParameters, rtol: float = 1e-9) -> float:
    """The LRA damping ratio zeta at which the LRA's mode stops oscillating.

    Found by bisection on whether the LRA's eigenvalue pair is complex. Without
    the skin it is ``1 / sqrt(1 + M1/M2)``: the coupled mode's damping ratio is
    ``zeta sqrt(1 + M1/M2)``.

    Returns
    -------
    float
        Critical zeta. [-]
    """
    def oscillates(z):
        m = modes(p.replace(zeta=z))
        return m.kind[m.lra_index] == "oscillatory"

    lo, hi = 0.0, 1.0
    while oscillates(hi):
        lo, hi = hi, 2 * hi
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if oscillates(mid) else (lo, mid)
    return 0.5 * (lo + hi)
