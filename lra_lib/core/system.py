r"""One linear, energy-tracked system: what simulation, ledger, steady state and sweeps take.

A :class:`LinearSystem` is :math:`\dot x = A x + B u` with one scalar input
``u`` (a force, a current or a voltage), together with everything the energy
bookkeeping needs, by name:

* **flows**: each power flow of the model (a damper's dissipation, the
  actuator's work, the power through a connection, the supply's power) as a
  quadratic form :math:`P = w^T Q w` of the *interval vector*
  :math:`w = [x, u, \dot u]`, whose last entry is the input's slope (a
  current drive's supply power needs :math:`L\,di/dt`);
* **stores**: each stored energy (a mass's kinetic energy, a spring's
  potential energy, the coil's magnetic energy) as a quadratic form of ``w``;
* **signals**: linear functions of ``w`` with units (each body's
  displacement, velocity and acceleration, the actuator's stroke and force,
  the coil's current and voltage);
* the **balance**, declared once: which flows are sources and which are
  losses. With every store, :math:`\sum \text{sources} = \sum \text{losses} +
  d/dt \sum \text{stores}` at every instant; every residual of the library is
  computed from it.

Every matrix is held as :class:`Terms`, a few entries whose values may be
arrays: a *batch* of systems (one per element of the arrays) costs no more
than its distinct values, which is what makes a million-point steady-state
sweep cheap. ``.a``, ``.b`` and the form matrices give them dense, with the
batch axes first.

Systems are made by :class:`lra_lib.elements.network.Network`; nothing downstream asks
which network a system came from.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping

import numpy as np

__all__ = ["Terms", "LinearSystem", "Roles", "INPUT_UNITS", "FlowBalance"]

#: The inputs a system can have, and their units.
INPUT_UNITS = {"force": "N", "current": "A", "voltage": "V"}


@dataclass(frozen=True, eq=False)
class Roles:
    """What the metrics need to know of a system's elements, by name.

    Attributes
    ----------
    moving, housing : str
        The bodies of the actuator's moving mass and of its housing.
    skin : tuple of str
        The loss flows the skin absorbs (what ``ee`` counts); empty for a
        model without skin (the ``jig``).
    skin_body : str or None
        The body whose motion is called the skin's displacement (the draft's
        x3, the lumped skin mass); None without skin.
    touched : str or None
        The body the finger touches (the case of a phone), whose motion is
        compared with perception thresholds; None without skin. This and
        ``moving``, ``housing`` and ``skin_body`` may name a rigid body's
        point, ``"<body>.<point>"``, whose signals are ``x_<body>_<point>``.
    resonator : tuple of str
        The stores of the actuator's own mass and spring (what recognises
        its mode).
    stroke_limit : float or ndarray
        The largest stroke the actuator allows, ``inf`` where it states
        none: the one place a stroke is flagged (:meth:`exceeds_stroke`). [m]
    transducer : tuple or None
        ``(Bl, R_e, b_m)`` of a coil-driven actuator: its force constant
        [N/A], coil resistance [ohm] and the mechanical damping across its
        motion [N s/m] (what bounds its efficiency,
        :func:`lra_lib.analysis.metrics.efficiency_limit`); None without a coil.
    sensor : str or None
        Where a test's accelerometer reads (the jig's ``"block.sensor"``);
        None: on the housing.
    """

    moving: str
    housing: str
    skin: tuple = ()
    skin_body: str | None = None
    resonator: tuple = ()
    touched: str | None = None
    stroke_limit: object = np.inf
    transducer: tuple | None = None
    sensor: str | None = None

    @staticmethod
    def displacement(body: str) -> str:
        """The signal of a body's displacement, ``x_<body>`` (a rigid body's point
        ``"<body>.<point>"``: ``x_<body>_<point>``). [m]"""
        return f"x_{body.replace('.', '_')}"

    @staticmethod
    def velocity(body: str) -> str:
        """The signal of a body's (or a point's) velocity, ``v_<body>``. [m/s]"""
        return f"v_{body.replace('.', '_')}"

    @staticmethod
    def acceleration(body: str) -> str:
        """The signal of a body's (or a point's) acceleration, ``a_<body>``. [m/s^2]"""
        return f"a_{body.replace('.', '_')}"

    @property
    def has_skin(self) -> bool:
        """Whether the model has a skin (flows to count and a body to read)."""
        return bool(self.skin)

    def _skin(self) -> str:
        if self.skin_body is None:
            raise ValueError("this model has no skin")
        return self.skin_body

    @property
    def skin_displacement(self) -> str:
        """The signal of the skin's displacement. Raises ValueError without skin."""
        return self.displacement(self._skin())

    @property
    def skin_velocity(self) -> str:
        """The signal of the skin's velocity. Raises ValueError without skin."""
        return self.velocity(self._skin())

    @property
    def perceived_displacement(self) -> str:
        """The signal of the touched surface's displacement, the one compared with
        perception thresholds. Raises ValueError without skin."""
        self._skin()
        return self.displacement(self.touched or self.skin_body)

    @property
    def moving_displacement(self) -> str:
        """The signal of the moving mass's displacement."""
        return self.displacement(self.moving)

    @property
    def housing_acceleration(self) -> str:
        """The signal of the housing's acceleration."""
        return self.acceleration(self.housing)

    @property
    def sensor_acceleration(self) -> str:
        """The signal a test's accelerometer reads (a datasheet's figure, on a jig):
        at :attr:`sensor`, or on the housing."""
        return self.acceleration(self.sensor or self.housing)

    def exceeds_stroke(self, stroke):
        """Whether a stroke (a peak, or a sinusoid's amplitude) exceeds the limit. [bool]"""
        return np.asarray(stroke) > np.asarray(self.stroke_limit)

    def select(self, index, batch_shape: tuple) -> "Roles":
        """The same roles for the batch elements ``index``."""
        def pick(v):
            return np.broadcast_to(v, batch_shape)[index] if np.ndim(v) else v

        transducer = None if self.transducer is None else tuple(pick(v) for v in self.transducer)
        return dataclasses.replace(self, stroke_limit=pick(self.stroke_limit),
                                   transducer=transducer)

    def __getitem__(self, key):
        """The dict these roles replaced, read by name: kept for scripts that use it."""
        import warnings

        warnings.warn("system.roles[...] is deprecated: use its attributes (roles.skin_body, "
                      "roles.skin_displacement, roles.stroke_limit, ...)", DeprecationWarning,
                      stacklevel=2)
        if key == "skin_motion":
            return None if self.skin_body is None else self.displacement(self.skin_body)
        if key == "moving_motion":
            return self.moving_displacement
        if key in ("skin", "resonator", "moving", "housing", "stroke_limit"):
            return getattr(self, key)
        raise KeyError(key)

    def get(self, key, default=None):
        """Deprecated dict-style access (see :meth:`__getitem__`)."""
        try:
            return self[key]
        except KeyError:
            return default


class FlowBalance:
    """Flows by name and their totals by the system's balance.

    For results that hold ``flows`` (name -> energy [J] or mean power [W])
    and the ``system`` they came from: a ledger, a steady state.
    """

    def __getitem__(self, name: str):
        """A flow by name, e.g. ``result["skin_damper"]``. [J or W]"""
        if name not in self.flows:
            raise KeyError(f"no flow {name!r}; flows: {', '.join(self.flows)}")
        return self.flows[name]

    @property
    def source_total(self):
        """The balance's sources: the actuator, or the supply with a coil. [J or W]"""
        return sum(self.flows[k] for k in self.system.sources)

    @property
    def loss_total(self):
        """The balance's losses: every damper, and the coil's copper. [J or W]"""
        return sum(self.flows[k] for k in self.system.losses)


@dataclass(frozen=True, eq=False)
class Terms:
    """A matrix of fixed shape given by entries whose values may be arrays.

    Attributes
    ----------
    shape : (int, int)
        The matrix's shape.
    entries : tuple of (int, int, value)
        ``(row, column, value)``; entries at the same place add up. A value
        is a float or an array; the arrays of all entries broadcast to the
        batch shape.
    """

    shape: tuple
    entries: tuple = ()

    @cached_property
    def batch_shape(self) -> tuple:
        """Broadcast shape of the entries' values (``()`` for one system)."""
        return np.broadcast_shapes(*(np.shape(v) for _, _, v in self.entries))

    def dense(self, batch_shape: tuple | None = None) -> np.ndarray:
        """The matrix, shape ``batch_shape + shape`` (default: its own batch shape)."""
        batch = self.batch_shape if batch_shape is None else tuple(batch_shape)
        out = np.zeros(batch + tuple(self.shape))
        for i, j, v in self.entries:
            out[..., i, j] += v
        return out

    def symmetric(self, batch_shape: tuple | None = None) -> np.ndarray:
        """``(Q + Q^T) / 2`` of :meth:`dense`: the symmetric matrix of a quadratic form."""
        q = self.dense(batch_shape)
        return (q + np.swapaxes(q, -1, -2)) / 2

    def quadratic(self, w, v=None) -> np.ndarray:
        """``sum value w_i v_j`` over the entries; ``v`` defaults to ``w``. [...]

        ``w`` and ``v`` are arrays with the vector on their last axis, or
        sequences of component arrays.
        """
        v = w if v is None else v
        total = 0.0
        for i, j, value in self.entries:
            total = total + value * (_part(w, i) * _part(v, j))
        return np.asarray(total)

    def mean_product(self, real, imag, cache=None) -> np.ndarray:
        r"""Mean of the form over one period of sinusoids, from their phasors.

        :math:`\langle w^T Q w\rangle = \tfrac12\sum_{ij} Q_{ij}
        \mathrm{Re}(\hat w_i \bar{\hat w}_j)`.

        Parameters
        ----------
        real, imag : sequence of ndarray
            Real and imaginary parts of each component's phasor.
        cache : dict, optional
            Products ``Re(w_i conj(w_j))`` already formed, by ``(i, j)``;
            shared between the forms of one system, it is filled as needed.
        """
        cache = {} if cache is None else cache
        total = None
        for i, j, value in self.entries:
            key = (min(i, j), max(i, j))
            if key not in cache:
                product = real[i] * real[j]
                product += imag[i] * imag[j]
                cache[key] = product
            term = value * cache[key]
            if total is not None and np.shape(total) == np.broadcast_shapes(np.shape(total),
                                                                         np.shape(term)):
                total += term                  # in place: the batch's arrays are large
            else:
                total = term if total is None else total + term
        return 0.5 * np.asarray(0.0 if total is None else total)

    def mean_abs_product(self, real, imag) -> np.ndarray:
        r"""The scale of :meth:`mean_product`'s terms: :math:`\tfrac12\sum_{ij}|Q_{ij}|
        |\hat w_i||\hat w_j|`.

        What the mean power is the cancellation of (a spring's reactive power,
        say): the round-off of :meth:`mean_product` is a few ``eps`` of it.
        """
        total, size = 0.0, {}
        for i, j, value in self.entries:
            for k in (i, j):
                if k not in size:
                    size[k] = _magnitude(real[k], imag[k])
            total = total + np.abs(value) * size[i] * size[j]
        return 0.5 * np.asarray(total)

    def linear(self, w) -> np.ndarray:
        """``sum value w_j`` over the entries of a one-row matrix (a signal)."""
        total = 0.0
        for _, j, value in self.entries:
            total = total + value * _part(w, j)
        return np.asarray(total)

    def select(self, index, batch_shape: tuple | None = None) -> "Terms":
        """The same matrix for the elements ``index`` of ``batch_shape`` (default: its own)."""
        batch = self.batch_shape if batch_shape is None else tuple(batch_shape)
        return Terms(self.shape, tuple(
            (i, j, np.broadcast_to(v, batch)[index] if np.ndim(v) else v)
            for i, j, v in self.entries))


def _magnitude(real, imag):
    """``hypot(real, imag)``, formed once along the axes where both repeat one value
    (a broadcast input's zero strides), then broadcast back."""
    real, imag = np.asarray(real), np.asarray(imag)
    shape = np.broadcast_shapes(real.shape, imag.shape)
    real, imag = np.broadcast_to(real, shape), np.broadcast_to(imag, shape)
    index = tuple(slice(0, 1) if a == 0 and b == 0 else slice(None)
                  for a, b in zip(real.strides, imag.strides))
    return np.broadcast_to(np.hypot(real[index], imag[index]), shape)


def _part(w, i):
    return w[i] if isinstance(w, (list, tuple)) else w[..., i]


@dataclass(frozen=True, eq=False)
class LinearSystem:
    """A linear system with one input, its energy flows and stores by name.

    Attributes
    ----------
    name : str
        What it models, e.g. ``"draft (voltage drive)"``.
    states : tuple of str
        State names in order, e.g. ``("x_lra", "v_lra", ...)``.
    state_units : tuple of str
        Their units.
    input : str
        ``"force"`` [N], ``"current"`` [A] or ``"voltage"`` [V].
    a_terms, b_terms : Terms
        :math:`A` (n, n) and :math:`B` (n, 1).
    flows, stores : dict of str -> Terms
        Quadratic forms on ``w = [x, u, du/dt]`` (n + 2, n + 2): powers [W]
        and energies [J].
    signals : dict of str -> Terms
        Linear forms on ``w`` (1, n + 2).
    signal_units : dict of str -> str
        The unit of each signal.
    sources, losses : tuple of str
        The balance: the flows that bring energy in, and those that dissipate
        it; every store holds the rest.
    kinematics : tuple of (int, int)
        Pairs ``(position, velocity)`` of state indices with
        ``d position/dt = velocity`` exactly (the steady state eliminates
        them); may be empty.
    roles : Roles
        What the metrics need to know (:mod:`lra_lib.analysis.metrics`): the skin's
        flows and body, the actuator's bodies, the stores of its own mass and
        spring, its stroke limit.
    description : str
        A sentence on the model.
    """

    name: str
    states: tuple
    state_units: tuple
    input: str
    a_terms: Terms
    b_terms: Terms
    flows: Mapping = field(default_factory=dict)
    stores: Mapping = field(default_factory=dict)
    signals: Mapping = field(default_factory=dict)
    signal_units: Mapping = field(default_factory=dict)
    sources: tuple = ()
    losses: tuple = ()
    kinematics: tuple = ()
    roles: Roles | None = None
    description: str = ""

    def __post_init__(self):
        n = len(self.states)
        if self.input not in INPUT_UNITS:
            raise ValueError(f"input must be one of {', '.join(INPUT_UNITS)}, got {self.input!r}")
        if len(self.state_units) != n:
            raise ValueError("state_units must name a unit for every state")
        if self.a_terms.shape != (n, n) or self.b_terms.shape != (n, 1):
            raise ValueError(f"A must be ({n}, {n}) and B ({n}, 1)")
        for kind, forms, shape in (("flow", self.flows, (n + 2, n + 2)),
                                   ("store", self.stores, (n + 2, n + 2)),
                                   ("signal", self.signals, (1, n + 2))):
            for name, terms in forms.items():
                if terms.shape != shape:
                    raise ValueError(f"{kind} {name!r} must be a {shape} form on [x, u, du/dt]")
        unknown = [name for name in self.sources + self.losses if name not in self.flows]
        if unknown:
            raise ValueError(f"the balance names flows that do not exist: {', '.join(unknown)}")
        missing = set(self.signals) - set(self.signal_units)
        if missing:
            raise ValueError(f"signals without a unit: {', '.join(sorted(missing))}")
        for terms in (self.a_terms, self.b_terms):
            for _, _, value in terms.entries:
                if not np.all(np.isfinite(value)):
                    raise ValueError(
                        f"{self.name}: the equations of motion are not finite in double "
                        f"precision; a parameter is too large or too small (the state matrix "
                        f"has an entry {float(np.asarray(value).flat[0]):g})")

    # ------------------------------------------------------------------ sizes
    @property
    def n_states(self) -> int:
        """Number of states n."""
        return len(self.states)

    @property
    def input_unit(self) -> str:
        """Unit of the input: N, A or V."""
        return INPUT_UNITS[self.input]

    @cached_property
    def batch_shape(self) -> tuple:
        """Broadcast shape of every value of the system (``()`` for one system)."""
        shapes = [self.a_terms.batch_shape, self.b_terms.batch_shape]
        for forms in (self.flows, self.stores, self.signals):
            shapes += [t.batch_shape for t in forms.values()]
        return np.broadcast_shapes(*shapes)

    def index(self, state: str) -> int:
        """Position of a state in :attr:`states`.

        Raises
        ------
        KeyError
            If there is no such state (the message lists them).
        """
        if state not in self.states:
            raise KeyError(f"no state {state!r}; states: {', '.join(self.states)}")
        return self.states.index(state)

    # ------------------------------------------------------------ dense forms
    @cached_property
    def a(self) -> np.ndarray:
        """State matrix A, shape ``batch_shape + (n, n)``."""
        return self.a_terms.dense(self.batch_shape)

    @cached_property
    def b(self) -> np.ndarray:
        """Input matrix B, shape ``batch_shape + (n, 1)``."""
        return self.b_terms.dense(self.batch_shape)

    def flow_matrices(self, names=None) -> np.ndarray:
        """Symmetric matrices of the flows ``names`` (default: all, in order).

        Returns
        -------
        ndarray, shape ``batch_shape + (len(names), n + 2, n + 2)``
        """
        return self._stack(self.flows, names)

    def store_matrices(self, names=None) -> np.ndarray:
        """Symmetric matrices of the stores ``names`` (default: all, in order)."""
        return self._stack(self.stores, names)

    def signal_vectors(self, names=None) -> np.ndarray:
        """Weights of the signals ``names`` on ``w``, shape ``batch_shape + (k, n + 2)``."""
        names = list(self.signals) if names is None else list(names)
        self._check_names(self.signals, names, "signal")
        if not names:
            return np.zeros(self.batch_shape + (0, self.n_states + 2))
        return np.stack([self.signals[k].dense(self.batch_shape)[..., 0, :] for k in names],
                        axis=-2)

    def _stack(self, forms, names):
        names = list(forms) if names is None else list(names)
        kind = "flow" if forms is self.flows else "store"
        self._check_names(forms, names, kind)
        nw = self.n_states + 2
        if not names:
            return np.zeros(self.batch_shape + (0, nw, nw))
        return np.stack([forms[k].symmetric(self.batch_shape) for k in names], axis=-3)

    @staticmethod
    def _check_names(forms, names, kind):
        unknown = [k for k in names if k not in forms]
        if unknown:
            raise KeyError(f"no {kind} {unknown[0]!r}; {kind}s: {', '.join(forms)}")

    # --------------------------------------------------------------- helpers
    def select(self, index) -> "LinearSystem":
        """The system of the batch elements ``index`` (e.g. ``(2, 3)`` or a slice)."""
        batch = self.batch_shape

        def sel(t):
            return t.select(index, batch)
        return LinearSystem(
            name=self.name, states=self.states, state_units=self.state_units, input=self.input,
            a_terms=sel(self.a_terms), b_terms=sel(self.b_terms),
            flows={k: sel(t) for k, t in self.flows.items()},
            stores={k: sel(t) for k, t in self.stores.items()},
            signals={k: sel(t) for k, t in self.signals.items()},
            signal_units=self.signal_units, sources=self.sources, losses=self.losses,
            kinematics=self.kinematics,
            roles=None if self.roles is None else self.roles.select(index, batch),
            description=self.description)

    def to_control(self):
        """The system as a ``control.StateSpace`` whose outputs are its states.

        Raises
        ------
        ValueError
            For a batch of systems (select one with :meth:`select`).
        """
        import control

        if self.batch_shape:
            raise ValueError(f"to_control needs one system, this is a batch of shape "
                             f"{self.batch_shape}; pick one with select()")
        n = self.n_states
        return control.ss(self.a, self.b, np.eye(n), np.zeros((n, 1)),
                          inputs=[self.input], outputs=list(self.states),
                          states=list(self.states), name=self.name.replace(" ", "_"))
