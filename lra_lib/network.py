r"""A model as a network of elements, assembled into a :class:`~lra_lib.system.LinearSystem`.

An actuator in a hand, a test jig or any other lumped mechanical model is a
list of elements:

* :class:`Body`: a named mass moving along one axis, positive one way;
* :class:`Spring` and :class:`Damper`: between two bodies, or between a body
  and the ground (``b=None``);
* :class:`Actuator`: the force pair of an actuator, ``-f`` on its moving mass
  and ``+f`` on its housing;
* :class:`Coil`: the actuator's coil (R_e, L_e, Bl), which makes the actuator
  a current- or voltage-driven port: the force is ``Bl i`` and the back-EMF
  ``Bl (v_housing - v_moving)``;
* :class:`Connection`: a named place where power is counted, e.g. the power
  the case delivers into the skin.

:meth:`Network.system` writes the equations of motion

.. math:: M\ddot q + C\dot q + K q = g\,f,\qquad
          V = R_e i + L_e \frac{di}{dt} + Bl\, g^T \dot q \ \text{(voltage drive)},

with :math:`g` = −1 at the moving mass and +1 at the housing, as a first-order
system with states ``[x_b, v_b for each body b in order] (+ i)``, and every
energy flow and store as a named quadratic form:

=======================  ================================================  ======
flow or store            power or energy                                   kind
=======================  ================================================  ======
``source``               actuator's work :math:`f\,(v_h - v_m)`            flow
``source_to_<body>``     its part into the moving mass or the housing      flow
``<damper>``             the damper's dissipation :math:`c\,\Delta v^2`    flow
``<connection>``         power from a body into the listed elements        flow
``supply``               the supply's power :math:`V i` (coil)             flow
``copper_loss``          :math:`R_e i^2` (coil)                            flow
``kinetic_<body>``       :math:`\tfrac12 m v^2`                            store
``potential_<spring>``   :math:`\tfrac12 k\,\Delta x^2`                    store
``magnetic``             :math:`\tfrac12 L_e i^2` (coil)                   store
=======================  ================================================  ======

The balance is declared here once: the source is ``supply`` with a coil,
``source`` without one; the losses are every damper (and ``copper_loss``).

The drive is part of the network (:attr:`Network.drive`): a voltage-driven
LRA is another network, ``network.with_drive("voltage")``, not a flag that
the rest of the library has to thread through.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .system import INPUT_UNITS, LinearSystem, Terms

__all__ = ["Body", "Spring", "Damper", "Actuator", "Coil", "Connection", "Network",
           "DRIVES"]

#: The drives a network can have: what its input prescribes.
DRIVES = tuple(INPUT_UNITS)


def _values(name, value, rule):
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        bad = float(arr[~np.isfinite(arr)].flat[0]) if arr.ndim else float(arr)
        raise ValueError(f"{name} must be finite, got {bad:g} (a parameter too large or "
                         f"too small for double precision?)")
    if rule == "positive" and np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0, got {float(arr.min()):g}")
    if rule == "non-negative" and np.any(arr < 0):
        raise ValueError(f"{name} must be >= 0, got {float(arr.min()):g}")
    return value


@dataclass(frozen=True, eq=False)
class Body:
    """A mass moving along the network's axis.

    Attributes
    ----------
    name : str
        Names its states ``x_<name>`` [m] and ``v_<name>`` [m/s].
    mass : float or ndarray
        > 0 (an array makes a batch of networks). [kg]
    description : str
        What it is, e.g. ``"LRA moving mass M1"``.
    """

    name: str
    mass: object
    description: str = ""

    def __post_init__(self):
        _values(f"mass of body {self.name!r}", self.mass, "positive")


@dataclass(frozen=True, eq=False)
class Spring:
    """A linear spring between bodies ``a`` and ``b`` (``b=None``: the ground).

    Attributes
    ----------
    name : str
        Names its store ``potential_<name>``.
    a, b : str or None
        The bodies it joins.
    stiffness : float or ndarray
        >= 0. [N/m]
    description : str
    """

    name: str
    a: str
    b: str | None
    stiffness: object
    description: str = ""

    def __post_init__(self):
        _values(f"stiffness of spring {self.name!r}", self.stiffness, "non-negative")


@dataclass(frozen=True, eq=False)
class Damper:
    """A linear (viscous) damper between bodies ``a`` and ``b`` (``b=None``: the ground).

    Attributes
    ----------
    name : str
        Names its flow, the power it dissipates.
    a, b : str or None
        The bodies it joins.
    damping : float or ndarray
        >= 0. [N s/m]
    description : str
    """

    name: str
    a: str
    b: str | None
    damping: object
    description: str = ""

    def __post_init__(self):
        _values(f"damping of damper {self.name!r}", self.damping, "non-negative")


@dataclass(frozen=True, eq=False)
class Actuator:
    """An actuator's force pair: ``-f`` on ``moving``, ``+f`` on ``housing``.

    Its stroke (signal ``stroke``) is ``x_moving - x_housing``.

    Attributes
    ----------
    moving, housing : str
        The bodies it acts on.
    stroke_limit : float, optional
        The largest stroke it allows; results that need more are flagged. [m]
    """

    moving: str
    housing: str
    stroke_limit: float | None = None


@dataclass(frozen=True, eq=False)
class Coil:
    """The actuator's coil.

    Attributes
    ----------
    resistance : float or ndarray
        R_e > 0. [ohm]
    inductance : float or ndarray
        L_e > 0. [H]
    force_constant : float or ndarray
        Bl > 0: force per current and back-EMF per relative velocity. [N/A]
    """

    resistance: object
    inductance: object
    force_constant: object

    def __post_init__(self):
        _values("coil resistance", self.resistance, "positive")
        _values("coil inductance", self.inductance, "positive")
        _values("coil force constant", self.force_constant, "positive")


@dataclass(frozen=True, eq=False)
class Connection:
    """A named flow: the power that ``body`` delivers into some springs and dampers.

    For a spring ``k`` between ``body`` and another body ``o`` (or the
    ground) it is :math:`k(x_{body} - x_o)\\,v_{body}`; for a damper
    :math:`c(v_{body} - v_o)\\,v_{body}`.
    """

    name: str
    body: str
    elements: tuple
    description: str = ""


@dataclass(frozen=True, eq=False)
class Network:
    """A lumped model: bodies, springs, dampers, one actuator and perhaps a coil.

    Attributes
    ----------
    name : str
        Short name, e.g. ``"draft"``.
    bodies : tuple of Body
        In state order.
    springs, dampers : tuple of Spring, tuple of Damper
    actuator : Actuator
    coil : Coil, optional
        Needed for a current or voltage drive.
    drive : str
        ``"force"`` (the input is the force [N]), ``"current"`` [A] or
        ``"voltage"`` [V].
    connections : tuple of Connection
    skin : tuple of str
        The dampers whose dissipation the skin absorbs (what ``ee`` counts);
        empty for a model without skin.
    skin_motion : str, optional
        The body whose displacement is the skin's.
    description : str

    Raises
    ------
    ValueError
        For a name used twice, an element that names a body that does not
        exist, a drive that needs a coil without one, and so on; the message
        says which.
    """

    name: str
    bodies: tuple
    actuator: Actuator
    springs: tuple = ()
    dampers: tuple = ()
    coil: Coil | None = None
    drive: str = "force"
    connections: tuple = ()
    skin: tuple = ()
    skin_motion: str | None = None
    description: str = ""

    def __post_init__(self):
        for attr in ("bodies", "springs", "dampers", "connections", "skin"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        names = [b.name for b in self.bodies]
        if not names:
            raise ValueError("a network needs at least one body")
        _unique(names, "body")
        elements = [e.name for e in self.springs + self.dampers]
        _unique(elements, "spring or damper")
        for e in self.springs + self.dampers:
            kind = "spring" if isinstance(e, Spring) else "damper"
            for end in (e.a, e.b):
                if end is not None and end not in names:
                    raise ValueError(f"{kind} {e.name!r} joins {end!r}, which is not a body "
                                     f"(bodies: {', '.join(names)})")
            if e.a is None or e.a == e.b:
                raise ValueError(f"{kind} {e.name!r} must join a body to another body or "
                                 f"to the ground (b=None)")
        act = self.actuator
        for end in (act.moving, act.housing):
            if end not in names:
                raise ValueError(f"the actuator acts on {end!r}, which is not a body")
        if act.moving == act.housing:
            raise ValueError("the actuator's moving mass and housing must be two bodies")
        if self.drive not in DRIVES:
            raise ValueError(f"drive must be one of {', '.join(DRIVES)}, got {self.drive!r}")
        if self.drive != "force" and self.coil is None:
            raise ValueError(f"a {self.drive} drive needs a coil")
        dampers = {d.name for d in self.dampers}
        for name in self.skin:
            if name not in dampers:
                raise ValueError(f"skin names {name!r}, which is not a damper")
        if self.skin_motion is not None and self.skin_motion not in names:
            raise ValueError(f"skin_motion {self.skin_motion!r} is not a body")
        attached = {e.name: e for e in self.springs + self.dampers}
        for c in self.connections:
            if c.body not in names:
                raise ValueError(f"connection {c.name!r} is at {c.body!r}, which is not a body")
            for el in c.elements:
                if el not in attached or c.body not in (attached[el].a, attached[el].b):
                    raise ValueError(f"connection {c.name!r}: {el!r} is not a spring or "
                                     f"damper attached to {c.body!r}")
        _unique(self.flow_names, "flow")

    # -------------------------------------------------------------- variants
    def with_drive(self, drive: str) -> "Network":
        """The same network driven by a force, a current or a voltage."""
        return dataclasses.replace(self, drive=drive)

    def extended(self, *elements, name: str | None = None, **changes) -> "Network":
        """A network with more bodies, springs, dampers or connections.

        Parameters
        ----------
        *elements : Body, Spring, Damper or Connection
            Appended to their kind's tuple (bodies after the existing ones).
        name : str, optional
            The new network's name; the same by default.
        **changes
            Other fields to replace (e.g. ``skin=("skin_damper", "extra")``); a
            replaced tuple of bodies, springs, dampers or connections is the one
            ``elements`` are appended to.
        """
        kinds = {Body: "bodies", Spring: "springs", Damper: "dampers",
                 Connection: "connections"}
        new = {v: list(changes.pop(v, getattr(self, v))) for v in kinds.values()}
        for e in elements:
            if type(e) not in kinds:
                raise ValueError(f"cannot add {e!r}: elements are Body, Spring, Damper, "
                                 f"Connection")
            new[kinds[type(e)]].append(e)
        return dataclasses.replace(self, name=self.name if name is None else name,
                                   **{k: tuple(v) for k, v in new.items()}, **changes)

    def without(self, *names: str, **changes) -> "Network":
        """A network with the named springs, dampers or connections removed."""
        keep = lambda items: tuple(e for e in items if e.name not in names)  # noqa: E731
        return dataclasses.replace(self, springs=keep(self.springs), dampers=keep(self.dampers),
                                   connections=keep(self.connections), **changes)

    # ----------------------------------------------------------------- names
    @property
    def body_names(self) -> tuple:
        return tuple(b.name for b in self.bodies)

    @property
    def flow_names(self) -> tuple:
        """Every flow this network's system has, in order."""
        act = self.actuator
        names = ["source", f"source_to_{act.moving}", f"source_to_{act.housing}"]
        names += [d.name for d in self.dampers] + [c.name for c in self.connections]
        if self.drive != "force":
            names += ["supply", "copper_loss"]
        return tuple(names)

    # ------------------------------------------------------ second-order form
    def _body_index(self):
        return {b.name: k for k, b in enumerate(self.bodies)}

    def _batch(self):
        values = [b.mass for b in self.bodies] + [s.stiffness for s in self.springs]
        values += [d.damping for d in self.dampers]
        if self.coil is not None:
            values += [self.coil.resistance, self.coil.inductance, self.coil.force_constant]
        return np.broadcast_shapes(*(np.shape(v) for v in values))

    def mass_matrix(self) -> np.ndarray:
        """M, shape ``batch + (n_bodies, n_bodies)``. [kg]"""
        nb, batch = len(self.bodies), self._batch()
        out = np.zeros(batch + (nb, nb))
        for k, b in enumerate(self.bodies):
            out[..., k, k] = b.mass
        return out

    def _incidence_matrix(self, elements, attr):
        idx, batch = self._body_index(), self._batch()
        nb = len(self.bodies)
        out = np.zeros(batch + (nb, nb))
        for e in elements:
            value = getattr(e, attr)
            i = idx[e.a]
            out[..., i, i] += value
            if e.b is not None:
                j = idx[e.b]
                out[..., j, j] += value
                out[..., i, j] -= value
                out[..., j, i] -= value
        return out

    def stiffness_matrix(self) -> np.ndarray:
        """K, shape ``batch + (n_bodies, n_bodies)``. [N/m]"""
        return self._incidence_matrix(self.springs, "stiffness")

    def damping_matrix(self) -> np.ndarray:
        """C, shape ``batch + (n_bodies, n_bodies)``. [N s/m]"""
        return self._incidence_matrix(self.dampers, "damping")

    def actuator_vector(self) -> np.ndarray:
        """g: where the actuator's force acts, -1 on the moving mass, +1 on the housing."""
        idx = self._body_index()
        g = np.zeros(len(self.bodies))
        g[idx[self.actuator.moving]] = -1.0
        g[idx[self.actuator.housing]] = 1.0
        return g

    # ------------------------------------------------------------- assembly
    def system(self) -> LinearSystem:
        """The network's equations, flows, stores and signals as one system."""
        idx = self._body_index()
        nb = len(self.bodies)
        electrical_state = self.drive == "voltage"
        n = 2 * nb + (1 if electrical_state else 0)
        X = {b: 2 * k for b, k in idx.items()}
        V = {b: 2 * k + 1 for b, k in idx.items()}
        I_STATE, U, DU = 2 * nb, n, n + 1
        mass = {b.name: b.mass for b in self.bodies}
        a_entries, b_entries = [], []
        for b in self.bodies:
            a_entries.append((X[b.name], V[b.name], 1.0))
        for elements, coord, attr in ((self.springs, X, "stiffness"),
                                      (self.dampers, V, "damping")):
            for e in elements:
                c = getattr(e, attr)
                a_entries += [(V[e.a], coord[e.a], -c / mass[e.a])]
                if e.b is not None:
                    a_entries += [(V[e.a], coord[e.b], c / mass[e.a]),
                                  (V[e.b], coord[e.b], -c / mass[e.b]),
                                  (V[e.b], coord[e.a], c / mass[e.b])]
        mv, hs = self.actuator.moving, self.actuator.housing
        coil = self.coil
        if self.drive == "force":
            force = [(U, 1.0)]
            b_entries += [(V[mv], 0, -1.0 / mass[mv]), (V[hs], 0, 1.0 / mass[hs])]
        elif self.drive == "current":
            bl = coil.force_constant
            force = [(U, bl)]
            b_entries += [(V[mv], 0, -bl / mass[mv]), (V[hs], 0, bl / mass[hs])]
        else:
            bl, r, ind = coil.force_constant, coil.resistance, coil.inductance
            force = [(I_STATE, bl)]
            a_entries += [(V[mv], I_STATE, -bl / mass[mv]), (V[hs], I_STATE, bl / mass[hs]),
                          (I_STATE, V[hs], -bl / ind), (I_STATE, V[mv], bl / ind),
                          (I_STATE, I_STATE, -r / ind)]
            b_entries += [(I_STATE, 0, 1.0 / ind)]

        nw = n + 2
        relative = [(V[hs], 1.0), (V[mv], -1.0)]

        def product(left, right, scale=1.0):
            return Terms((nw, nw), tuple((i, j, scale * ci * cj)
                                         for i, ci in left for j, cj in right))

        def rel(e, coord):
            out = [(coord[e.a], 1.0)]
            if e.b is not None:
                out.append((coord[e.b], -1.0))
            return out

        flows = {"source": product(force, relative),
                 f"source_to_{mv}": product(force, [(V[mv], -1.0)]),
                 f"source_to_{hs}": product(force, [(V[hs], 1.0)])}
        for d in self.dampers:
            flows[d.name] = product(rel(d, V), rel(d, V), d.damping)
        elements = {e.name: e for e in self.springs + self.dampers}
        for c in self.connections:
            entries = []
            for name in c.elements:
                e = elements[name]
                coord, value = (X, e.stiffness) if isinstance(e, Spring) else (V, e.damping)
                sign = 1.0 if e.a == c.body else -1.0
                entries += product(rel(e, coord), [(V[c.body], sign)], value).entries
            flows[c.name] = Terms((nw, nw), tuple(entries))

        stores = {f"kinetic_{b.name}": product([(V[b.name], 1.0)], [(V[b.name], 1.0)],
                                               0.5 * b.mass) for b in self.bodies}
        for s in self.springs:
            stores[f"potential_{s.name}"] = product(rel(s, X), rel(s, X), 0.5 * s.stiffness)

        signals, units = {}, {}
        a_rows = {}
        for i, j, v in a_entries:
            a_rows.setdefault(i, []).append((j, v))
        b_rows = {i: v for i, _, v in b_entries}
        for b in self.bodies:
            signals[f"x_{b.name}"] = [(X[b.name], 1.0)]
            signals[f"v_{b.name}"] = [(V[b.name], 1.0)]
            signals[f"a_{b.name}"] = a_rows.get(V[b.name], []) + (
                [(U, b_rows[V[b.name]])] if V[b.name] in b_rows else [])
            units.update({f"x_{b.name}": "m", f"v_{b.name}": "m/s", f"a_{b.name}": "m/s^2"})
        signals["stroke"] = [(X[mv], 1.0), (X[hs], -1.0)]
        signals["force"] = force
        units.update(stroke="m", force="N")
        for c in self.connections:
            # the force the body applies to the connection's elements
            entries = []
            for name in c.elements:
                e = elements[name]
                coord, value = (X, e.stiffness) if isinstance(e, Spring) else (V, e.damping)
                sign = 1.0 if e.a == c.body else -1.0
                entries += [(i, sign * value * k) for i, k in rel(e, coord)]
            signals[f"{c.name}_force"] = entries
            units[f"{c.name}_force"] = "N"

        sources, losses = ("source",), tuple(d.name for d in self.dampers)
        states = [f"{p}_{b.name}" for b in self.bodies for p in ("x", "v")]
        state_units = ["m", "m/s"] * nb
        if self.drive != "force":
            bl, r, ind = coil.force_constant, coil.resistance, coil.inductance
            current = [(I_STATE, 1.0)] if electrical_state else [(U, 1.0)]
            if electrical_state:
                voltage = [(U, 1.0)]
            else:
                voltage = [(U, r), (DU, ind)] + [(i, bl * c) for i, c in relative]
            flows["supply"] = product([(U, 1.0)], current if electrical_state else voltage)
            flows["copper_loss"] = product(current, current, r)
            stores["magnetic"] = product(current, current, 0.5 * ind)
            signals["current"], signals["voltage"] = current, voltage
            signals["back_emf"] = [(i, bl * c) for i, c in relative]
            units.update(current="A", voltage="V", back_emf="V")
            sources, losses = ("supply",), ("copper_loss",) + losses
        if electrical_state:
            states.append("i")
            state_units.append("A")

        resonator = [f"kinetic_{mv}"] + [
            f"potential_{s.name}" for s in self.springs if {s.a, s.b} == {mv, hs}]
        roles = {"skin": self.skin,
                 "skin_motion": None if self.skin_motion is None else f"x_{self.skin_motion}",
                 "moving_motion": f"x_{mv}", "resonator": tuple(resonator),
                 "moving": mv, "housing": hs, "stroke_limit": self.actuator.stroke_limit}
        drive = {"force": "force drive", "current": "current drive",
                 "voltage": "voltage drive"}[self.drive]
        return LinearSystem(
            name=f"{self.name} ({drive})", states=tuple(states), state_units=tuple(state_units),
            input=self.drive, a_terms=Terms((n, n), tuple(a_entries)),
            b_terms=Terms((n, 1), tuple(b_entries)), flows=flows, stores=stores,
            signals={k: Terms((1, nw), tuple((0, j, c) for j, c in v))
                     for k, v in signals.items()},
            signal_units=units, sources=sources, losses=losses,
            kinematics=tuple((X[b.name], V[b.name]) for b in self.bodies),
            roles=roles, description=self.description)


def _unique(names, kind):
    seen = set()
    for name in names:
        if name in seen:
            raise ValueError(f"{kind} name {name!r} is used twice")
        seen.add(name)
