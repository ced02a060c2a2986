r"""Periodic steady state of any system under a sinusoidal input, from its phasors.

For :math:`u(t) = U\cos\omega t` every state settles to
:math:`\mathrm{Re}(\hat X e^{j\omega t})` with :math:`(j\omega I - A)\hat X =
B U`. A mechanical network's positions obey :math:`\dot x = v` exactly (its
system's ``kinematics``), so :math:`\hat X_x = \hat X_v / j\omega` and the
solve shrinks to the velocities (and the coil's current): for a chain of
bodies it is the impedance form :math:`(j\omega M + C + K/j\omega)\hat V = g F`,
a 3 x 3 system for the draft's model instead of 6 x 6.

That small system is solved by Gaussian elimination written out over its
entries, each an array over every frequency and every system of a batch:
elementwise arithmetic, so a million-point grid takes a fraction of a
second. Where a pivot is tiny against its row (an undamped sub-chain driven
exactly at its own resonance), those points are solved again by LAPACK with
partial pivoting.

The mean of a product of two sinusoids is
:math:`\langle a b\rangle = \tfrac12\mathrm{Re}(\hat A\bar{\hat B})`, which
gives the mean power of every flow of the system from ``w = [x, u, du/dt]``'s
phasors, :math:`[\hat X, U, j\omega U]`. Phases are relative to the input.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.checks import check_closure
from ..core.system import FlowBalance, LinearSystem

__all__ = ["SteadyState", "steady_state", "solve_phasors"]

#: A pivot smaller than this fraction of its row's largest entry is redone
#: with partial pivoting.
PIVOT_RTOL = 1e-8


def _check_frequency(frequency_hz):
    f = np.asarray(frequency_hz, dtype=float)
    if np.any(~np.isfinite(f)) or np.any(f <= 0):
        bad = f[~(np.isfinite(f) & (f > 0))].flat[0] if f.ndim else f
        raise ValueError(f"frequency_hz must be finite and > 0 Hz, got {float(bad)!r}")
    return f


def _eliminate(mat, rhs):
    """Solve small batched systems given entry by entry; returns (solution, bad points).

    ``mat[i][j]`` and ``rhs[i]`` are arrays (or None for a structural zero)
    that broadcast together. No pivoting: the points whose pivots are tiny
    relative to their rows (or whose squared magnitude is not finite) come
    back flagged. Each pivot is inverted once, as ``conj(p) / |p|^2``, and
    multiplied: a complex division costs about ten multiplications.
    """
    r = len(rhs)
    mat = [list(row) for row in mat]
    rhs = list(rhs)
    def size(v):                     # |v|^2, cheaper than |v|
        v = np.asarray(v)
        return v.real**2 + v.imag**2

    scale = [functools.reduce(np.maximum, [size(v) for v in row if v is not None], 0.0)
             for row in mat]
    bad = False
    inverse = [None] * r
    for k in range(r):
        piv = mat[k][k]
        if piv is None:
            raise ZeroDivisionError
        square = size(piv)
        bad = bad | ~((square > PIVOT_RTOL**2 * scale[k]) & np.isfinite(square))
        inverse[k] = np.conj(piv) * (1.0 / square)
        for i in range(k + 1, r):
            if mat[i][k] is None:
                continue
            factor = mat[i][k] * inverse[k]
            for j in range(k + 1, r):
                if mat[k][j] is not None:
                    mat[i][j] = (-factor * mat[k][j] if mat[i][j] is None
                                 else mat[i][j] - factor * mat[k][j])
            if rhs[k] is not None:
                rhs[i] = -factor * rhs[k] if rhs[i] is None else rhs[i] - factor * rhs[k]
            mat[i][k] = None
    x = [None] * r
    for k in range(r - 1, -1, -1):
        acc = 0.0 if rhs[k] is None else rhs[k]
        for j in range(k + 1, r):
            if mat[k][j] is not None:
                acc = acc - mat[k][j] * x[j]
        x[k] = acc * inverse[k]
    # a non-finite unknown makes their sum non-finite: one test, not r
    return x, bad | ~np.isfinite(functools.reduce(np.add, x))


def solve_phasors(system: LinearSystem, frequency_hz, amplitude=1.0) -> np.ndarray:
    """The states' complex amplitudes under ``amplitude * cos(2 pi f t)``.

    Parameters
    ----------
    system : LinearSystem
        One system or a batch.
    frequency_hz : array_like
        Drive frequencies, > 0, broadcast against the system's batch. [Hz]
    amplitude : complex or array_like
        The input's phasor U (its magnitude in N, A or V). [input unit]

    Returns
    -------
    list of ndarray of complex
        One array per state, each broadcast to the frequencies' and the
        batch's shape.
    """
    w = 2 * np.pi * _check_frequency(frequency_hz)
    jw = np.asarray(1j * w)
    over_jw = -1j * (1.0 / w)           # 1 / (j w), by a real division
    n = system.n_states
    positions = {p: v for p, v in system.kinematics}
    for i, j, value in system.a_terms.entries:
        if i in positions and not (j == positions[i] and np.all(np.asarray(value) == 1.0)):
            raise ValueError(f"state {system.states[i]!r} is declared a position but its "
                             f"row of A is not d/dt = velocity")
    keep = [i for i in range(n) if i not in positions]
    where = {s: k for k, s in enumerate(keep)}
    r = len(keep)
    batch = np.broadcast_shapes(system.batch_shape, np.shape(w), np.shape(amplitude))
    mat = [[None] * r for _ in range(r)]

    def add(i, j, value):
        mat[i][j] = value if mat[i][j] is None else mat[i][j] + value

    for k in range(r):
        add(k, k, jw)
    for i, j, value in system.a_terms.entries:
        if i in positions:
            continue
        if j in positions:
            add(where[i], where[positions[j]], -value * over_jw)
        else:
            add(where[i], where[j], -value + 0j)
    rhs = [None] * r
    for i, _, value in system.b_terms.entries:
        if i in positions:
            raise ValueError(f"the input drives the position {system.states[i]!r} directly")
        rhs[where[i]] = value * amplitude + (0 if rhs[where[i]] is None else rhs[where[i]])
    rhs = [np.zeros(()) if v is None else v for v in rhs]
    try:
        # a zero pivot makes inf or nan at its points, which are then redone
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            y, bad = _eliminate(mat, rhs)
    except ZeroDivisionError:
        y, bad = None, True
    if y is None or np.any(bad):
        dense = np.zeros(batch + (r, r), dtype=complex)
        for i in range(r):
            for j in range(r):
                if mat[i][j] is not None:
                    dense[..., i, j] = mat[i][j]
        vec = np.zeros(batch + (r,), dtype=complex)
        for i in range(r):
            vec[..., i] = rhs[i]
        if y is None:
            _check_singular(dense.reshape((-1,) + dense.shape[-2:]), system)
            y = list(np.moveaxis(np.linalg.solve(dense, vec[..., None])[..., 0], -1, 0))
        else:
            mask = np.broadcast_to(bad, batch)
            _check_singular(dense[mask], system)
            redo = np.linalg.solve(dense[mask], vec[mask][..., None])[..., 0]
            y = [np.array(np.broadcast_to(v, batch), dtype=complex) for v in y]
            for k in range(r):
                y[k][mask] = redo[:, k]
    return [np.broadcast_to(y[where[positions[s]]] * over_jw if s in positions else y[where[s]],
                            batch) for s in range(n)]


#: A phasor solve whose matrix is worse conditioned than this has no steady state
#: in double precision (an undamped mode driven at its own frequency). [-]
CONDITION_LIMIT = 1e13


def _check_singular(mats, system):
    """Refuse the points of an undamped system whose impedance matrix is singular.

    Only a lossless system has a singular impedance at a real frequency (its
    mode's); any other ill-conditioned solve is judged by its balance.
    """
    lossless = all(np.all(np.asarray(value) == 0) for name in system.losses
                   for _, _, value in system.flows[name].entries)
    if not len(mats) or not lossless:
        return
    cond = np.linalg.cond(mats)
    if np.any(~(cond < CONDITION_LIMIT)):
        raise ValueError(f"the steady state of {system.name} is singular at a drive "
                         f"frequency: an undamped mode driven exactly at its own frequency "
                         f"has no steady state; add damping or move the frequency")


@dataclass(frozen=True, eq=False)
class SteadyState(FlowBalance):
    """Periodic steady state of a system under ``U cos(2 pi f t)``.

    Array values broadcast over the drive frequencies and the system's
    batch. Mean powers are in watts.

    Attributes
    ----------
    frequency_hz : ndarray
        Drive frequency. [Hz]
    input : complex or ndarray
        The input's phasor U, in the system's input unit (N, A or V).
    components : list of ndarray of complex
        Phasors of ``w = [x, u, du/dt]``: the states (phases relative to the
        input), the input and its slope, each broadcast to one shape.
    flows : Mapping of str -> ndarray
        Mean power of every flow, each formed when first read. [W]
    system : LinearSystem
    """

    frequency_hz: np.ndarray
    input: object
    components: list
    flows: dict
    system: LinearSystem

    @property
    def omega(self):
        """Drive angular frequency. [rad/s]"""
        return 2 * np.pi * self.frequency_hz

    @cached_property
    def states(self) -> np.ndarray:
        """The states' phasors, shape (..., n)."""
        return np.stack(self.components[:self.system.n_states], axis=-1)

    def phasor(self, name: str):
        """Complex amplitude of a state or a signal, e.g. ``"x_skin"``, ``"stroke"``. [SI]"""
        sys = self.system
        if name in sys.states:
            return self.components[sys.index(name)]
        if name in sys.signals:
            return sys.signals[name].linear(self.components)
        raise KeyError(f"no state or signal {name!r}; signals: {', '.join(sys.signals)}")

    def amplitude(self, name: str):
        """Amplitude ``|phasor|`` of a state or a signal. [SI]"""
        return np.abs(self.phasor(name))

    def phase(self, name: str):
        """Phase of a state or signal relative to the input. [rad]"""
        return np.angle(self.phasor(name))

    @cached_property
    def amplitudes(self) -> "Mapping[str, np.ndarray]":
        """The amplitude of every signal, computed when first read (what the metrics read)."""
        return _Amplitudes(self)

    @property
    def residual(self):
        """Sources less losses: zero in a steady state, up to round-off. [W]"""
        return self.source_total - self.loss_total

    def scaled(self, factor) -> "SteadyState":
        """The same steady state under ``factor`` times the input (the system is
        linear): every phasor times ``factor``, every mean power times its
        square. ``factor`` broadcasts against the frequencies and the batch.

        Raises
        ------
        ValueError
            For a factor that is not finite and positive.
        """
        k = np.asarray(factor, dtype=float)
        if not np.all(np.isfinite(k) & (k > 0)):
            raise ValueError(f"a steady state's scale must be finite and > 0, got {factor!r}")
        return SteadyState(frequency_hz=self.frequency_hz, input=self.input * k,
                           components=[c * k for c in self.components],
                           flows={name: v * k**2 for name, v in self.flows.items()},
                           system=self.system)


class _Amplitudes(Mapping):
    """Signal name -> amplitude, each computed once, on first access."""

    def __init__(self, state):
        self._state, self._cache = state, {}

    def __getitem__(self, name):
        if name not in self._cache:
            if name not in self._state.system.signals:
                raise KeyError(name)
            self._cache[name] = self._state.amplitude(name)
        return self._cache[name]

    def __iter__(self):
        return iter(self._state.system.signals)

    def __len__(self):
        return len(self._state.system.signals)


class _Flows(Mapping):
    """Flow name -> mean power [W], each formed when first read: a sweep that
    asks for two figures forms the flows they and the balance need, not all."""

    def __init__(self, system, real, imag):
        self._system, self._real, self._imag = system, real, imag
        self._products, self._cache = {}, {}

    def __getitem__(self, name):
        if name not in self._cache:
            terms = self._system.flows[name]        # KeyError for a flow it has not
            self._cache[name] = terms.mean_product(self._real, self._imag, self._products)
            if len(self._cache) == len(self._system.flows):
                self._products = None               # every flow formed: its products go
        return self._cache[name]

    def __contains__(self, name):
        return name in self._system.flows           # without forming it

    def __iter__(self):
        return iter(self._system.flows)

    def __len__(self):
        return len(self._system.flows)

    def __repr__(self):
        return f"<mean powers of {', '.join(self._system.flows)}>"


def steady_state(system: LinearSystem, frequency_hz, amplitude=1.0,
                 check: bool = True) -> SteadyState:
    """Steady state of a system under ``amplitude * cos(2 pi f t)``.

    Parameters
    ----------
    system : LinearSystem
        One system or a batch (e.g. from a
        :class:`~lra_lib.elements.parameters.ParameterBatch`).
    frequency_hz : array_like
        Drive frequency, > 0, broadcast against the batch. [Hz]
    amplitude : float or array_like
        The input's amplitude, > 0, in its unit (N, A or V); 1 by default,
        as the draft's 1 N.
    check : bool
        Check the balance as the time domain does: the sources' mean power
        against the losses' (a warning beyond
        :data:`~lra_lib.core.checks.CLOSURE_TOLERANCE` of the power that flows, an
        error beyond :data:`~lra_lib.core.checks.CLOSURE_LIMIT`), and that the net
        power is not round-off (:data:`RESOLUTION_LIMIT`).

    Returns
    -------
    SteadyState

    Raises
    ------
    ValueError
        For a frequency or amplitude that is not finite and positive, a
        result that is not finite, or a balance that does not close or is
        round-off (the message says which).

    Examples
    --------
    >>> from lra_lib import networks
    >>> s = steady_state(networks.draft().system(), 150.0)
    >>> bool(abs(s["skin_input"] - s["skin_damper"]) < 1e-12)
    True
    """
    amp = np.asarray(amplitude, dtype=float)
    if np.any(~np.isfinite(amp)) or np.any(amp <= 0):
        unit = system.input_unit
        raise ValueError(f"amplitude must be finite and > 0 {unit}, got {amplitude!r}")
    f = _check_frequency(frequency_hz)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        x = solve_phasors(system, f, amp)
    if not all(np.all(np.isfinite(c)) for c in x):
        raise ValueError(f"the steady state of {system.name} is not finite in double precision "
                         f"(a frequency of {float(np.min(f)):g} Hz or a parameter is too extreme)")
    shape = x[0].shape
    u = np.broadcast_to(amp + 0j, shape)
    w = x + [u, np.broadcast_to(2j * np.pi * f * amp, shape)]
    real, imag = [c.real for c in w], [c.imag for c in w]
    flows = _Flows(system, real, imag)
    if check:
        _check_balance(system, flows, real, imag)
    return SteadyState(frequency_hz=np.broadcast_to(f, shape), input=amp + 0j, components=w,
                       flows=flows, system=system)


#: The sources' net power may not be a smaller fraction than this of the power
#: they exchange: below it, the net power is round-off. [-]
RESOLUTION_LIMIT = 1e-11


def _check_balance(system, flows, real, imag):
    """The steady state's balance, as the time domain's: warn or refuse.

    In a steady state the sources' mean power equals the losses'. Their
    difference against the power that flows (:func:`~lra_lib.core.checks.check_closure`)
    reveals a phasor solve that double precision could not make (a stiff
    element, a frequency far from the model's). Where the net power is a
    tiny fraction of what the sources exchange with the stores, it is
    round-off and no ratio of it means anything. An exactly lossless point
    (every loss zero) is left to the figures, which call it undefined.
    """
    sources = [np.asarray(flows[k]) for k in system.sources]
    losses = [np.asarray(flows[k]) for k in system.losses]
    if not all(np.all(np.isfinite(v)) for v in sources + losses):
        raise ValueError(f"the mean powers of {system.name} are not finite in double "
                         f"precision: the drive's amplitude or a parameter is too large")
    lossless = np.logical_and.reduce([v == 0 for v in losses]) if losses else True
    if np.all(lossless):
        return
    net = sum(sources) - sum(losses)
    moved = sum(np.abs(v) for v in sources) + sum(np.abs(v) for v in losses)
    with np.errstate(invalid="ignore", divide="ignore"):
        closure = np.where(lossless, 0.0, np.abs(net) / np.where(moved > 0, moved, 1.0))
        exchanged = sum(system.flows[k].mean_abs_product(real, imag) for k in system.sources)
        resolution = np.where(lossless, 1.0, np.abs(sum(sources)) / exchanged)
    if np.any(~(resolution >= RESOLUTION_LIMIT)):
        worst = float(np.nanmin(np.where(np.isfinite(resolution), resolution, 0.0)))
        raise ValueError(f"the steady state of {system.name} cannot be resolved in double "
                         f"precision: the sources' net power is {worst:.2g} of the power they "
                         f"exchange with the stores (a drive frequency far from the model's "
                         f"modes, or a damping or a resistance extreme for its neighbours)")
    check_closure(closure, f"the steady state of {system.name}", "at this frequency")
