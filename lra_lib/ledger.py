r"""The energy ledger: every energy flow of the draft's Q2 over a time window.

Every power flow of the model is a quadratic form of ``z = [x, f]`` (the six
states and the actuator force), :math:`P(t) = z^T Q z`:

==================  =====================================  ==================
flow                power [W]                              draft's name
==================  =====================================  ==================
``source``          :math:`f(\dot x_2-\dot x_1)`           E_so (eso)
``lra_mass_input``  :math:`-f\dot x_1`                     E_1 (elm)
``case_input``      :math:`f\dot x_2`                      E_ca (eca)
``lra_damper``      :math:`B_1(\dot x_2-\dot x_1)^2`       E_B1 (eld)
``skin_input``      :math:`K_2(x_2-x_3)\dot x_2`           E_sk (esk1)
``skin_damper``     :math:`B_3\dot x_3^2`                  E_B3 (ebs)
==================  =====================================  ==================

and the stored energy is :math:`\tfrac12\sum M_i\dot x_i^2 +
\tfrac12 K_1(x_1-x_2)^2 + \tfrac12 K_2(x_2-x_3)^2` (with the ½ that the
draft's ``Etot`` lacks, erratum 8). Conservation of energy is the identity

.. math:: E_{so} = E_{B1} + E_{B3} + \Delta E_{stored}

over any window (erratum 9); the draft's leak ``E_so - E_B1 - E_B3`` omits
the last term.

Two methods integrate the flows:

``exact``
    The integral of every flow over each sample interval, exact for the
    first-order-hold drive. With the force's slope as a constant extra state,
    ``w = [x, f, df/dt]`` obeys ``dw/dt = F w`` over an interval, so
    :math:`\int_0^h P\,dt = w_k^T W w_k` with
    :math:`W = \int_0^h e^{F^T s} Q e^{F s} ds`, which Van Loan's block
    exponential gives: :math:`\exp\left(\begin{bmatrix}-F^T & Q\\0 & F
    \end{bmatrix}h\right) = \begin{bmatrix}\cdot & G_{12}\\0 & G_{22}
    \end{bmatrix}`, :math:`W = G_{22}^T G_{12}` (applied on a fraction of
    the step and doubled up, so that fast-decaying modes cannot overflow the
    exponential). Summed over the window,
    :math:`E = \langle W, \sum_k w_k w_k^T\rangle`: one small Gram matrix of
    the trajectory (:mod:`lra_lib.moments`) serves every flow.

``trapezoid``
    The draft's Listing 2: per-sample powers times ``dt``, accumulated with
    its trapezoid rule, over samples ``int(N (1 - window))`` to ``N - 2``
    (the loop's ``range(start, end)`` stops one short of the last sample and
    its first term is halved against a zero). It reproduces the draft's
    Figure 2.

Both report the residual :math:`E_{so} - E_{B1} - E_{B3} - \Delta E_{stored}`
and the draft's leak percentage :math:`100 (E_{so} - E_{B1} - E_{B3})/E_{so}`.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
import scipy.linalg

from .model import N_STATES, state_matrices
from .moments import WindowMoments, interval_vectors, moments_from_states
from .parameters import LRAParameters
from .simulate import Trajectory

__all__ = ["FLOWS", "STORES", "METHODS", "flow_forms", "store_forms",
           "EnergyLedger", "window_start", "energy_ledger", "ledger_from_moments",
           "form_energies", "trajectory_forms",
           "instantaneous_powers", "interval_energies", "stored_energies", "LeakDecomposition",
           "leak_decomposition"]

#: The primitive power flows (source = lra_mass_input + case_input).
FLOWS = ("lra_mass_input", "case_input", "lra_damper", "skin_input", "skin_damper")
#: The energy stores: kinetic energy of each mass, potential of each spring.
STORES = ("kinetic_m1", "kinetic_m2", "kinetic_m3", "potential_k1", "potential_k2")
#: Ledger methods.
METHODS = ("exact", "trapezoid")

_X1, _V1, _X2, _V2, _X3, _V3, _F = range(N_STATES + 1)


def _sym(n, *entries):
    q = np.zeros((n, n))
    for i, j, value in entries:
        q[i, j] += value / 2
        q[j, i] += value / 2
    return q


def flow_forms(p: LRAParameters) -> np.ndarray:
    """Symmetric matrices Q of every flow in :data:`FLOWS`, on ``[x, f]``.

    Returns
    -------
    ndarray, shape (5, 7, 7)
        ``P_flow = z^T Q[flow] z`` with ``z = [x1, v1, x2, v2, x3, v3, f]``. [W]
    """
    n = N_STATES + 1
    b1, b3, k2 = p.b1, p.b3, p.k2
    return np.stack([
        _sym(n, (_F, _V1, -1.0)),
        _sym(n, (_F, _V2, 1.0)),
        _sym(n, (_V1, _V1, b1), (_V2, _V2, b1), (_V1, _V2, -2 * b1)),
        _sym(n, (_X2, _V2, k2), (_X3, _V2, -k2)),
        _sym(n, (_V3, _V3, b3)),
    ])


def store_forms(p: LRAParameters) -> np.ndarray:
    """Symmetric matrices S of every store in :data:`STORES`, on ``x``.

    Returns
    -------
    ndarray, shape (5, 6, 6)
        ``E_store = x^T S[store] x``. [J]
    """
    n = N_STATES
    half = 0.5
    return np.stack([
        _sym(n, (_V1, _V1, half * p.m1)),
        _sym(n, (_V2, _V2, half * p.m2)),
        _sym(n, (_V3, _V3, half * p.m3)),
        _sym(n, (_X1, _X1, half * p.k1), (_X2, _X2, half * p.k1), (_X1, _X2, -p.k1)),
        _sym(n, (_X2, _X2, half * p.k2), (_X3, _X3, half * p.k2), (_X2, _X3, -p.k2)),
    ])


def _interval_weights(a, b, forms, dt):
    """Weights W (..., n_flows, n+2, n+2) of each flow over one step.

    :math:`W(h) = \\int_0^h e^{F^T s} Q e^{F s} ds`. Van Loan's block
    exponential holds :math:`e^{-F^T h}`, which overflows when a mode decays
    fast (a stiff skin: ``B3/M3 h`` in the hundreds), so it is applied on a
    step :math:`\\tau = h / 2^k` short enough that :math:`\\|F\\tau\\| \\le 1`,
    and the step doubled k times:
    :math:`W(2\\tau) = W(\\tau) + e^{F^T\\tau} W(\\tau) e^{F\\tau}`.
    """
    n = a.shape[-1]
    nw = n + 2
    f = np.zeros(a.shape[:-2] + (nw, nw))
    f[..., :n, :n] = a
    f[..., :n, n] = b[..., :, 0]
    f[..., n, n + 1] = 1.0
    q = np.zeros(forms.shape[:-2] + (nw, nw))
    q[..., :n + 1, :n + 1] = forms
    norm = np.max(np.abs(f).sum(axis=-2)) * dt
    doublings = max(0, int(np.ceil(np.log2(norm)))) if norm > 0 else 0
    tau = dt / 2**doublings
    batch = np.broadcast_shapes(f.shape[:-2], q.shape[:-3])
    q = np.broadcast_to(q, batch + q.shape[-3:])
    fb = np.broadcast_to(f[..., None, :, :], q.shape)
    m = np.zeros(q.shape[:-2] + (2 * nw, 2 * nw))
    m[..., :nw, :nw] = -np.swapaxes(fb, -1, -2) * tau
    m[..., :nw, nw:] = q * tau
    m[..., nw:, nw:] = fb * tau
    e = scipy.linalg.expm(m)
    step = e[..., nw:, nw:]
    w = np.swapaxes(step, -1, -2) @ e[..., :nw, nw:]
    for _ in range(doublings):
        w = w + np.swapaxes(step, -1, -2) @ w @ step
        step = step @ step
    return (w + np.swapaxes(w, -1, -2)) / 2


@dataclass(frozen=True)
class EnergyLedger:
    """Energy of every flow over a window, and the balance's residual.

    Every attribute is a float for one simulation, or an array over a batch.
    Energies are in joules.

    Attributes
    ----------
    source : energy delivered by the actuator, ``lra_mass_input + case_input``.
    lra_mass_input : work of ``-f`` on M1.
    case_input : work of ``+f`` on M2.
    lra_damper : dissipation in B1.
    skin_input : work done on the skin through K2 (the draft's E_sk).
    skin_damper : dissipation in B3.
    stored_change : change of the stored energy over the window.
    stored_start, stored_end : stored energy at the window's ends.
    duration : length of the window. [s]
    method : ``"exact"`` or ``"trapezoid"``.
    """

    source: np.ndarray
    lra_mass_input: np.ndarray
    case_input: np.ndarray
    lra_damper: np.ndarray
    skin_input: np.ndarray
    skin_damper: np.ndarray
    stored_change: np.ndarray
    stored_start: np.ndarray
    stored_end: np.ndarray
    duration: float
    method: str

    @property
    def residual(self):
        """``source - lra_damper - skin_damper - stored_change``; 0 if exact. [J]"""
        return self.source - self.lra_damper - self.skin_damper - self.stored_change

    @property
    def relative_residual(self):
        """``|residual| / |source|``. [-]"""
        return np.abs(self.residual) / np.abs(self.source)

    @property
    def leak_percent(self):
        """The draft's leak ``100 (E_so - E_B1 - E_B3) / E_so``. [%]"""
        return 100 * (self.source - self.lra_damper - self.skin_damper) / self.source

    @property
    def ee(self):
        """Energy efficiency ``E_sk / E_so``: skin input over source energy. [-]"""
        return self.skin_input / self.source

    def as_dict(self) -> dict:
        """The ledger as a flat dict of floats (for one simulation), SI units."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out.update(residual=self.residual, relative_residual=self.relative_residual,
                   leak_percent=self.leak_percent, ee=self.ee)
        return {k: (v if isinstance(v, str) else np.asarray(v).tolist())
                for k, v in out.items()}


def window_start(n_samples: int, window: float) -> int:
    """First sample of the analysis window, ``int(N (1 - window))`` as Listing 2.

    Raises
    ------
    ValueError
        If ``window`` is not in (0, 1] or leaves fewer than 2 samples.
    """
    if not (isinstance(window, (int, float, np.floating)) and 0 < window <= 1):
        raise ValueError(f"window must be a fraction in (0, 1], got {window!r}")
    start = int(n_samples * (1 - window))
    if n_samples - start < 3:
        raise ValueError(
            f"window={window!r} of {n_samples} samples leaves fewer than 3 samples")
    return start


def ledger_from_moments(a, b, forms_flow, forms_store, moments: WindowMoments,
                        method: str = "exact") -> EnergyLedger:
    """Ledger of a (batched) window from its moments.

    This is the batched core of :func:`energy_ledger`; most users want that.

    Parameters
    ----------
    a, b : ndarray, shapes (..., 6, 6) and (..., 6, 1)
        State and input matrices of each system.
    forms_flow, forms_store : ndarray, shapes (..., 5, 7, 7) and (..., 5, 6, 6)
        From :func:`flow_forms` and :func:`store_forms`.
    moments : WindowMoments
        From :func:`lra_lib.moments.window_moments` or
        :func:`lra_lib.moments.moments_from_states`.
    method : str
        ``"exact"`` or ``"trapezoid"``.
    """
    energy = form_energies(a, b, forms_flow, moments, method)
    ends = np.stack([moments.x_first, moments.x_last], axis=-2)
    stored = np.einsum("...ki,...sij,...kj->...k", ends, forms_store, ends)
    e = {name: energy[..., i] for i, name in enumerate(FLOWS)}
    return EnergyLedger(
        source=e["lra_mass_input"] + e["case_input"], **e,
        stored_change=stored[..., 1] - stored[..., 0],
        stored_start=stored[..., 0], stored_end=stored[..., 1],
        duration=moments.duration, method=method)


def form_energies(a, b, forms, moments: WindowMoments, method: str = "exact"):
    """Energy of each quadratic power form ``z^T Q z`` over a window. [J]

    Parameters
    ----------
    a, b : ndarray
        State and input matrices, shapes (..., n, n) and (..., n, 1).
    forms : ndarray, shape (..., n_forms, n + 1, n + 1)
        Symmetric forms on ``z = [x, u]``.
    moments : WindowMoments
        The window's moments.
    method : str
        ``"exact"`` (Van Loan integrals of the first-order-hold trajectory)
        or ``"trapezoid"`` (the draft's sums of sampled powers).

    Returns
    -------
    ndarray, shape (..., n_forms)
    """
    dt = moments.dt
    if method == "exact":
        weights = _interval_weights(np.asarray(a), np.asarray(b), forms, dt)
        return np.einsum("...fij,...ij->...f", weights, moments.gram)
    if method == "trapezoid":
        # Listing 2's accumulation: weight 1 on every sample of the window
        # but the last two; 1/2 on the second-to-last; the last not used.
        nz = forms.shape[-1]
        zpen = moments.z_penultimate
        return dt * (np.einsum("...fij,...ij->...f", forms, moments.gram[..., :nz, :nz])
                     - 0.5 * np.einsum("...i,...fij,...j->...f", zpen, forms, zpen))
    raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")


def trajectory_forms(traj: Trajectory):
    """State matrices and mechanical flow and store forms for a trajectory.

    For a current (force) drive these are :func:`flow_forms` and
    :func:`store_forms` on ``[x, f]``; for a voltage drive the same flows
    with the force ``Bl i`` (:func:`lra_lib.electrical.mechanical_forms`).

    Returns
    -------
    a, b, forms_flow, forms_store : ndarray
    """
    p = traj.params
    if traj.drive_mode == "voltage":
        from .electrical import mechanical_forms, voltage_drive_matrices
        a, b = voltage_drive_matrices(p)
        return (a, b) + mechanical_forms(p)
    a, b = state_matrices(p)
    return a, b, flow_forms(p), store_forms(p)


def energy_ledger(traj: Trajectory, window: float = 0.25,
                  method: str = "exact") -> EnergyLedger:
    """Energy ledger of a trajectory over its final ``window`` fraction.

    Parameters
    ----------
    traj : Trajectory
        From :func:`lra_lib.simulate.simulate`.
    window : float
        Fraction of the samples, counted from the end: the window runs from
        sample ``int(N (1 - window))`` to the last sample (the draft's last
        25 % by default). [-]
    method : str
        ``"exact"`` (default) or ``"trapezoid"`` (the draft's Listing 2).

    Returns
    -------
    EnergyLedger

    Examples
    --------
    >>> from lra_lib import LRAParameters, drives, simulate
    >>> t = drives.time_grid(400 / 150)
    >>> traj = simulate.simulate(LRAParameters(), t, drives.sine(t, 150.0))
    >>> led = energy_ledger(traj)
    >>> bool(led.relative_residual < 1e-9)
    True
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    start = window_start(len(traj.t), window)
    a, b, qf, qs = trajectory_forms(traj)
    moments = moments_from_states(traj.x[start:], traj.u[start:], traj.dt)
    led = ledger_from_moments(a, b, qf, qs, moments, method)
    return EnergyLedger(**{f.name: (v.item() if isinstance(v, np.ndarray) else v)
                           for f in fields(led) for v in [getattr(led, f.name)]})


def instantaneous_powers(traj: Trajectory) -> dict:
    """Every power flow at every sample of a trajectory. [W]

    Returns
    -------
    dict of str -> ndarray, shape (N,)
        ``source`` and each flow of :data:`FLOWS`.
    """
    z = np.column_stack([traj.x, traj.u])
    power = np.einsum("ki,fij,kj->fk", z, trajectory_forms(traj)[2], z)
    out = {name: power[i] for i, name in enumerate(FLOWS)}
    out["source"] = out["lra_mass_input"] + out["case_input"]
    return out


def stored_energies(traj: Trajectory) -> dict:
    """Energy of every store at every sample, and their ``total``. [J]"""
    e = np.einsum("ki,sij,kj->sk", traj.x, trajectory_forms(traj)[3], traj.x)
    out = {name: e[i] for i, name in enumerate(STORES)}
    out["total"] = e.sum(axis=0)
    return out


@dataclass(frozen=True)
class LeakDecomposition:
    """The draft's leak ``E_so - E_B1 - E_B3`` (its Listing 2), taken apart.

    ``leak = storage + quadrature + endpoints + residual``, every term in
    joules:

    Attributes
    ----------
    leak : the draft's leak, by its own trapezoid sums.
    storage : the change of stored energy over the window, exact: the term
        the draft's balance leaves out (erratum 9).
    quadrature : what the composite trapezoid rule on the sampled powers
        (both ends weighted 1/2) adds to ``E_so - E_B1 - E_B3`` beyond the
        exact integrals of the first-order-hold trajectory.
    endpoints : what the draft's accumulation adds beyond the composite
        rule: its first sample weighted 1 (halved against a zero), its
        second-to-last 1/2, and its last sample left out.
    residual : the exact ledger's residual (round-off).
    source : the draft's ``E_so``, the denominator of its percentage.
    """

    leak: float
    storage: float
    quadrature: float
    endpoints: float
    residual: float
    source: float

    def percent(self, name: str) -> float:
        """A term as a percentage of the draft's ``E_so``. [%]"""
        return 100 * getattr(self, name) / self.source


def leak_decomposition(traj: Trajectory, window: float = 0.25) -> LeakDecomposition:
    """Take the draft's leak apart into its causes over the final ``window``.

    Examples
    --------
    >>> from lra_lib import LRAParameters, drives, simulate
    >>> t = drives.time_grid(400 / 150)
    >>> traj = simulate.simulate(LRAParameters(zeta=1.0), t, drives.pulse_train(t, 150.0))
    >>> d = leak_decomposition(traj)
    >>> bool(abs(d.leak - (d.storage + d.quadrature + d.endpoints + d.residual)) < 1e-15)
    True
    """
    def net(led):
        return led.source - led.lra_damper - led.skin_damper

    exact = energy_ledger(traj, window, "exact")
    draft = energy_ledger(traj, window, "trapezoid")
    start = window_start(len(traj.t), window)
    p = instantaneous_powers(traj)
    sampled = {}
    for name in ("source", "lra_damper", "skin_damper"):
        seg = p[name][start:]
        sampled[name] = traj.dt * (seg.sum() - 0.5 * (seg[0] + seg[-1]))
    net_sampled = sampled["source"] - sampled["lra_damper"] - sampled["skin_damper"]
    return LeakDecomposition(
        leak=float(net(draft)), storage=float(exact.stored_change),
        quadrature=float(net_sampled - net(exact)), endpoints=float(net(draft) - net_sampled),
        residual=float(exact.residual), source=float(draft.source))


def interval_energies(traj: Trajectory) -> dict:
    """Exact energy of every flow over each sample interval. [J]

    Their cumulative sums are the ledger at every instant:
    ``cumsum(source) = cumsum(lra_damper) + cumsum(skin_damper) + E(t) - E(0)``.

    Returns
    -------
    dict of str -> ndarray, shape (N - 1,)
        ``source`` and each flow of :data:`FLOWS`.
    """
    a, b, qf, _ = trajectory_forms(traj)
    weights = _interval_weights(a, b, qf, traj.dt)
    w = interval_vectors(traj.x, traj.u, traj.dt)
    e = np.einsum("ki,fij,kj->fk", w, weights, w)
    out = {name: e[i] for i, name in enumerate(FLOWS)}
    out["source"] = out["lra_mass_input"] + out["case_input"]
    return out
