r"""A model as a network of elements, assembled into a :class:`~lra_lib.core.system.LinearSystem`.

An actuator in a hand, a test jig or any other lumped mechanical model is a
list of elements (:mod:`lra_lib.elements.kinds`):

* :class:`Body`: a named mass moving along one axis, positive one way;
* :class:`RigidBody`: a body that also turns (a small angle, about an axis
  normal to the network's), with named points at stated lever arms: a
  point ``"<body>.<point>"`` moves :math:`x + d\,\theta`, and any element
  may attach to it;
* :class:`Spring`, :class:`Damper` and :class:`Inerter`: between two
  bodies, or between a body and the ground (``b=None``);
* :class:`Actuator`: the force pair of an actuator, ``-f`` on its moving mass
  and ``+f`` on its housing;
* :class:`Coil`: the actuator's coil (R_e, L_e, Bl), which makes the actuator
  a current- or voltage-driven port: the force is ``Bl i`` and the back-EMF
  ``Bl (v_housing - v_moving)``;
* :class:`Connection`: a named place where power is counted, e.g. the power
  the case delivers into the skin;
* :class:`HapticRoles`: where the network meets a hand (the skin's flows and
  body, the surface the finger touches) and where a test's accelerometer
  reads; declared beside the elements.

:meth:`Network.system` writes the equations of motion

.. math:: M\ddot q + C\dot q + K q = g\,f,\qquad
          V = R_e i + L_e \frac{di}{dt} + Bl\, g^T \dot q \ \text{(voltage drive)},

with :math:`g` = −1 at the moving mass and +1 at the housing (on a rigid
body's point, :math:`g` also has the lever arm on its rotation), as a
first-order system with states ``[x_b, v_b (, theta_b, omega_b) for each body
b in order] (+ i)``, and every energy flow and store as a named quadratic
form. Each element stamps its own entries of M, C and K, its stores and its
losses (:class:`~lra_lib.elements.kinds.Stamp`); the assembly knows no kind
of element. M may be full (an inerter between two bodies couples them).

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
``rotational_<body>``    :math:`\tfrac12 I \omega^2` (rigid body)          store
``potential_<spring>``   :math:`\tfrac12 k\,\Delta x^2`                    store
``kinetic_<inerter>``    :math:`\tfrac12 b\,\Delta v^2`                    store
``magnetic``             :math:`\tfrac12 L_e i^2` (coil)                   store
=======================  ================================================  ======

The balance is declared here once: the source is ``supply`` with a coil,
``source`` without one; the losses are every element's (and ``copper_loss``).

The drive is the system's input port, chosen when the system is made:
``network.system("voltage")`` (a network's :attr:`~Network.drive` is the
input it has when none is named: a force for the phones, a voltage for the
jig and for a file with a coil).
"""

from __future__ import annotations

import copy
import dataclasses
import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.system import INPUT_UNITS, LinearSystem, Roles, Terms
from .kinds import (KINDS, Body, Damper, Field, Inerter, Places, RigidBody, Spring,
                    check_value)

__all__ = ["Body", "RigidBody", "Spring", "Damper", "Inerter", "Actuator", "Coil",
           "Connection", "HapticRoles", "Network", "DRIVES", "ELEMENT_FIELDS"]

#: The drives a network can have: what its input prescribes.
DRIVES = tuple(INPUT_UNITS)


def _unique(names, kind):
    seen = set()
    for name in names:
        if name in seen:
            raise ValueError(f"{kind} name {name!r} is used twice")
        seen.add(name)


@dataclass(frozen=True, eq=False)
class Actuator:
    """An actuator's force pair: ``-f`` on ``moving``, ``+f`` on ``housing``.

    Its stroke (signal ``stroke``) is ``x_moving - x_housing``.

    Attributes
    ----------
    moving, housing : str
        The bodies it acts on, or points ``"<body>.<point>"`` of a
        :class:`RigidBody` (the jig's ``"block.lra"``).
    stroke_limit : float, optional
        The largest stroke it allows; results that need more are flagged. [m]
    """

    moving: str
    housing: str
    stroke_limit: float | None = None

    kind = "actuator"
    FIELDS = (Field("stroke_limit", "stroke_limit", "m", "positive"),)

    def __post_init__(self):
        if self.stroke_limit is not None:
            check_value("the actuator's stroke limit", self.stroke_limit, "positive", "m")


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

    kind = "coil"
    FIELDS = (Field("r_e", "resistance", "ohm", "positive"),
              Field("l_e", "inductance", "H", "positive"),
              Field("bl", "force_constant", "N/A", "positive"))

    def __post_init__(self):
        check_value("coil resistance", self.resistance, "positive", "ohm")
        check_value("coil inductance", self.inductance, "positive", "H")
        check_value("coil force constant", self.force_constant, "positive", "N/A")


@dataclass(frozen=True, eq=False)
class Connection:
    """A named flow: the power that ``body`` (a body, or a rigid body's point)
    delivers into some of the elements attached to it.

    For a spring ``k`` between ``body`` and another body ``o`` (or the
    ground) it is :math:`k(x_{body} - x_o)\\,v_{body}`; for a damper
    :math:`c(v_{body} - v_o)\\,v_{body}`; for any element, the force it
    carries times the body's velocity.
    """

    name: str
    body: str
    elements: tuple
    description: str = ""


@dataclass(frozen=True)
class HapticRoles:
    """Where a network meets a hand, and where a test measures it.

    Attributes
    ----------
    skin : tuple of str
        The dampers whose dissipation the skin absorbs (what ``ee`` counts);
        empty for a model without skin.
    skin_body : str, optional
        The body whose displacement is the skin's.
    touched : str, optional
        The body the finger touches, whose motion is compared with
        perception thresholds (they are measured on the contactor or the
        grasped object); by default the body of the ``skin_input``
        connection (the case of a phone), else ``skin_body``.
    sensor : str, optional
        Where a test's accelerometer reads, a body or a rigid body's point
        (the jig's ``"block.sensor"``); the housing by default.
    """

    skin: tuple = ()
    skin_body: str | None = None
    touched: str | None = None
    sensor: str | None = None

    def __post_init__(self):
        skin = (self.skin,) if isinstance(self.skin, str) else tuple(self.skin)
        if not all(isinstance(s, str) for s in skin):
            raise ValueError(f"skin must name dampers, got {self.skin!r}")
        object.__setattr__(self, "skin", skin)
        _unique(skin, "skin flow")

    def check(self, network: "Network") -> None:
        """Refuse a role that names what the network does not have."""
        losses = {name for name, _, _ in network._stamped.losses}
        for name in self.skin:
            if name not in losses:
                raise ValueError(f"skin names {name!r}, which is not a damper")
        places = network.places
        for attr in ("skin_body", "touched", "sensor"):
            value = getattr(self, attr)
            if value is not None and value not in places:
                label = "skin_motion" if attr == "skin_body" else attr
                raise ValueError(f"{label} {value!r} is not a body (or a point)")


def _element_fields():
    out = {"body": {f.key: (f.attribute, f.unit) for f in RigidBody.FIELDS}}
    out.update({cls.kind: {f.key: (f.attribute, f.unit) for f in cls.FIELDS}
                for cls in KINDS.values()})
    out.update({cls.kind: {f.key: (f.attribute, f.unit) for f in cls.FIELDS}
                for cls in (Coil, Actuator)})
    return out


#: Each kind of element's values as ``NAME.FIELD``: field -> (attribute, unit)
#: (read off the kinds' own ``FIELDS``).
ELEMENT_FIELDS = _element_fields()
#: Kinds of which a network has at most one, addressed by the kind's name.
SINGLE = ("coil", "actuator")
#: The old keyword arguments of :class:`Network` that are its haptic roles now.
_ROLE_ARGUMENTS = {"skin": "skin", "skin_motion": "skin_body", "touched": "touched",
                   "sensor": "sensor"}


@dataclass(frozen=True, eq=False, init=False)
class Network:
    """A lumped model: bodies, two-terminal elements, one actuator and perhaps a coil.

    Parameters
    ----------
    name : str
        Short name, e.g. ``"draft"``.
    bodies : tuple of Body or RigidBody
        In state order.
    actuator : Actuator
    springs, dampers : tuple of Spring, tuple of Damper
    coil : Coil, optional
        Needed for a current or voltage drive.
    drive : str
        The input the network's system has when none is named
        (:meth:`system`): ``"force"`` [N], ``"current"`` [A] or
        ``"voltage"`` [V].
    connections : tuple of Connection
    description : str
    aliases : tuple of (str, tuple of (str, float))
        Old value names kept working: ``(old, ((new, share), ...))`` sets
        each new value to ``share`` times the old one's, with a
        deprecation warning (e.g. the jig's one foam spring, now two).
    elements : tuple
        Two-terminal elements of any other kind (:class:`Inerter`, or a kind
        of one's own, :mod:`lra_lib.elements.kinds`).
    roles : HapticRoles, optional
        Where the network meets a hand, and where a test measures it.
    skin, skin_motion, touched, sensor : optional
        The roles one by one (``skin_motion`` is :attr:`HapticRoles.skin_body`),
        as earlier versions took them; each replaces its part of ``roles``.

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
    description: str = ""
    aliases: tuple = ()
    elements: tuple = ()
    roles: HapticRoles = HapticRoles()

    def __init__(self, name, bodies, actuator, springs=(), dampers=(), coil=None,
                 drive="force", connections=(), skin=None, skin_motion=None, description="",
                 touched=None, aliases=(), sensor=None, elements=(), roles=None):
        roles = HapticRoles() if roles is None else roles
        given = {"skin": skin, "skin_motion": skin_motion, "touched": touched,
                 "sensor": sensor}
        changes = {_ROLE_ARGUMENTS[k]: v for k, v in given.items() if v is not None}
        if changes:
            roles = dataclasses.replace(roles, **changes)
        values = dict(name=name, bodies=tuple(bodies), actuator=actuator,
                      springs=tuple(springs), dampers=tuple(dampers), coil=coil, drive=drive,
                      connections=tuple(connections), description=description,
                      aliases=tuple(aliases), elements=tuple(elements), roles=roles)
        for key, value in values.items():
            object.__setattr__(self, key, value)
        self._validate()

    def _validate(self):
        names = [b.name for b in self.bodies]
        if not names:
            raise ValueError("a network needs at least one body")
        for b in self.bodies:
            if not hasattr(b, "coordinates"):
                raise ValueError(f"bodies must be Body or RigidBody, got {b!r}")
        _unique(names, "body")
        for name in names:
            if not isinstance(name, str) or not name or "." in name:
                raise ValueError(f"a body's name must be a non-empty text without '.' (which "
                                 f"names a rigid body's point), got {name!r}")
        for e in self.bodies + self.two_terminals + self.connections:
            if not (isinstance(e.name, str) and e.name and e.name.isprintable()):
                raise ValueError(f"a name must be printable text (no control characters), "
                                 f"got {e.name!r}")
        places = self.places
        listed = ", ".join(places)

        def check_place(where, place):
            if place not in places:
                raise ValueError(f"{where} {place!r}, which is not a body or a rigid body's "
                                 f"point (places: {listed})")

        for e in self.elements:
            if not (hasattr(e, "stamp") and hasattr(e, "places") and hasattr(e, "FIELDS")):
                raise ValueError(f"cannot add {e!r}: an element stamps itself (a kind of "
                                 f"lra_lib.elements.kinds)")
        _unique([e.name for e in self.two_terminals], "element")
        for e in self.two_terminals:
            a, b = e.places()
            for end in (a, b):
                if end is not None:
                    check_place(f"{e.kind} {e.name!r} joins", end)
            if a is None or a == b or (b is not None and self.body_of(a) == self.body_of(b)):
                raise ValueError(f"{e.kind} {e.name!r} must join a body to another body or "
                                 f"to the ground (b=None)")
        act = self.actuator
        for end in (act.moving, act.housing):
            check_place("the actuator acts on", end)
        if self.body_of(act.moving) == self.body_of(act.housing):
            raise ValueError("the actuator's moving mass and housing must be two bodies")
        self._check_drive()
        attached = {e.name: e for e in self.two_terminals}
        for c in self.connections:
            if c.body not in places:
                raise ValueError(f"connection {c.name!r} is at {c.body!r}, which is not a body")
            for el in c.elements:
                if not isinstance(el, str) or el not in attached \
                        or c.body not in attached[el].places():
                    raise ValueError(f"connection {c.name!r}: {el!r} is not an element "
                                     f"attached to {c.body!r}")
            _unique(list(c.elements), f"element of connection {c.name!r}")
        self.roles.check(self)
        _unique(self.flow_names, "flow")
        _unique(self.signal_names, "signal")

    # ------------------------------------------------------------- its parts
    @property
    def two_terminals(self) -> tuple:
        """Every two-terminal element: the springs, the dampers, then :attr:`elements`."""
        return self.springs + self.dampers + self.elements

    @property
    def skin(self) -> tuple:
        """The dampers the skin's dissipation is counted on (:attr:`roles`)."""
        return self.roles.skin

    @property
    def skin_motion(self) -> str | None:
        """The body whose displacement is the skin's (:attr:`roles`)."""
        return self.roles.skin_body

    @property
    def touched(self) -> str | None:
        """The body the finger touches, as declared (:attr:`roles`; see :attr:`touched_body`)."""
        return self.roles.touched

    @property
    def sensor(self) -> str | None:
        """Where a test's accelerometer reads (:attr:`roles`)."""
        return self.roles.sensor

    @property
    def touched_body(self) -> str | None:
        """The body the finger touches: :attr:`touched`, or the ``skin_input``
        connection's body, or the skin's body (None without skin)."""
        if not self.skin:
            return None
        if self.touched is not None:
            return self.touched
        for c in self.connections:
            if c.name == "skin_input":
                return c.body
        return self.skin_motion

    @property
    def places(self) -> tuple:
        """Every place an element can attach to: each body's name, and each rigid
        body's points as ``"<body>.<point>"``."""
        out = []
        for b in self.bodies:
            out.append(b.name)
            out += [f"{b.name}.{p}" for p, _ in b.points]
        return tuple(out)

    def body_of(self, place: str) -> str:
        """The body a place belongs to: ``"block.lra"`` -> ``"block"``."""
        return str(place).partition(".")[0]

    @property
    def coordinates(self) -> tuple:
        """The generalised coordinates, in state order: ``(body, "x")`` for each
        body's translation and ``(body, "theta")`` for a rigid body's rotation."""
        return self._places.coordinates

    @cached_property
    def _places(self) -> Places:
        return Places(self.bodies)

    # -------------------------------------------------------------- variants
    def with_drive(self, drive: str) -> "Network":
        """The same network, whose system has the input ``drive`` when none is named.

        Only the drive is checked again: the elements' stamps (which do not
        depend on it) are shared with this network, not formed anew.
        """
        if drive == self.drive:
            return self
        out = copy.copy(self)
        object.__setattr__(out, "drive", drive)
        out._check_drive()
        return out

    def _check_drive(self):
        if self.drive not in DRIVES:
            raise ValueError(f"drive must be one of {', '.join(DRIVES)}, got {self.drive!r}")
        if self.drive != "force" and self.coil is None:
            raise ValueError(f"network {self.name!r} has no coil: a {self.drive} drive needs "
                             f"one (drive it with a force)")

    def extended(self, *elements, name: str | None = None, **changes) -> "Network":
        """A network with more bodies, elements or connections.

        Parameters
        ----------
        *elements : Body, RigidBody, Spring, Damper, Connection or any element
            Appended to their tuple (bodies after the existing ones; a kind
            other than a spring or a damper to :attr:`elements`).
        name : str, optional
            The new network's name; the same by default.
        **changes
            Other fields to replace (e.g. ``skin=("skin_damper", "extra")``); a
            replaced tuple of bodies, springs, dampers, elements or
            connections is the one ``elements`` are appended to.
        """
        tuples = ("bodies", "springs", "dampers", "elements", "connections")
        new = {v: list(changes.pop(v, getattr(self, v))) for v in tuples}
        for e in elements:
            if isinstance(e, (Body, RigidBody)):
                new["bodies"].append(e)
            elif isinstance(e, Spring):
                new["springs"].append(e)
            elif isinstance(e, Damper):
                new["dampers"].append(e)
            elif isinstance(e, Connection):
                new["connections"].append(e)
            elif hasattr(e, "stamp") and hasattr(e, "places"):
                new["elements"].append(e)
            else:
                raise ValueError(f"cannot add {e!r}: elements are Body, RigidBody, Spring, "
                                 f"Damper, Inerter (or a kind that stamps itself), Connection")
        return dataclasses.replace(self, name=self.name if name is None else name,
                                   **{k: tuple(v) for k, v in new.items()}, **changes)

    def without(self, *names: str, **changes) -> "Network":
        """A network with the named elements or connections removed."""
        keep = lambda items: tuple(e for e in items if e.name not in names)  # noqa: E731
        return dataclasses.replace(self, springs=keep(self.springs), dampers=keep(self.dampers),
                                   elements=keep(self.elements),
                                   connections=keep(self.connections), **changes)

    # ------------------------------------------------------------ its values
    def _valued(self):
        """(prefix, element) for every element with values: bodies, two-terminal
        elements, the coil and the actuator (prefixed by their kind's name)."""
        out = [(b.name, b) for b in self.bodies] + [(e.name, e) for e in self.two_terminals]
        if self.coil is not None:
            out.append(("coil", self.coil))
        out.append(("actuator", self.actuator))
        return out

    def values(self) -> dict:
        """Every element's value by ``NAME.FIELD``, e.g. ``{"case.m": 0.225, ...}``. [SI]

        Each element kind declares its values (its ``FIELDS``): bodies give
        ``<body>.m`` [kg] (a rigid body also ``<body>.i`` [kg m^2]), springs
        ``<spring>.k`` [N/m], dampers ``<damper>.b`` [N s/m], inerters
        ``<inerter>.b`` [kg], the coil ``coil.r_e`` [ohm], ``coil.l_e`` [H]
        and ``coil.bl`` [N/A], and the actuator ``actuator.stroke_limit`` [m]
        (when it states one). These are the names ``--set`` and
        ``lra sweep --param`` accept for any network.
        """
        out = {}
        for prefix, e in self._valued():
            for f in e.FIELDS:
                value = getattr(e, f.attribute, None)
                if value is not None:
                    out[f"{prefix}.{f.key}"] = value
        return out

    def value_field(self, name: str) -> Field:
        """The :class:`~lra_lib.elements.kinds.Field` of a value ``NAME.FIELD``
        (its unit and its bounds).

        Raises
        ------
        ValueError
            If the network has no such value (the message lists them).
        """
        return self._locate(name)[2]

    def value_unit(self, name: str) -> str:
        """The unit of a value ``NAME.FIELD`` of :meth:`values`.

        Raises
        ------
        ValueError
            If the network has no such value (the message lists them).
        """
        return self._locate(name)[2].unit

    def value_description(self, name: str) -> str:
        """What a value ``NAME.FIELD`` is, e.g. ``"mass of body 'case'"``."""
        kind, element, f = self._locate(name)
        if kind in SINGLE:
            return f"the {kind}'s {f.attribute.replace('_', ' ')}"
        return f"{f.attribute} of {kind} {element.name!r}"

    def alias_targets(self, name: str) -> tuple:
        """The values an old name (:attr:`aliases`) sets; ``(name,)`` for any other."""
        table = dict(self.aliases)
        return tuple(n for n, _ in table[name]) if name in table else (name,)

    def _unaliased(self, changes) -> dict:
        """``changes`` with old value names (:attr:`aliases`) replaced by the new ones."""
        table = dict(self.aliases)
        out = {}
        for name, value in dict(changes).items():
            if name not in table:
                out[name] = value
                continue
            news = table[name]
            warnings.warn(f"{name} is deprecated: it sets {' and '.join(n for n, _ in news)}",
                          DeprecationWarning, stacklevel=3)
            for new, share in news:
                out[new] = share * np.asarray(value, dtype=float)[()]
        return out

    def _locate(self, name):
        """(kind, element, field) of ``NAME.FIELD`` (an alias: its first new one)."""
        name = dict(self.aliases).get(name, ((name, 1.0),))[0][0]
        element, dot, key = str(name).rpartition(".")
        if dot:
            for prefix, e in self._valued():
                if prefix != element:
                    continue
                for f in e.FIELDS:
                    if f.key == key and getattr(e, f.attribute, None) is not None:
                        return e.kind, e, f
        known = ", ".join(self.values())
        raise ValueError(f"network {self.name!r} has no value {name!r}; its values: {known}")

    def with_values(self, changes) -> "Network":
        """The same network with some element values replaced (arrays make a batch).

        Parameters
        ----------
        changes : mapping of str -> float or ndarray
            ``NAME.FIELD`` (:meth:`values`) -> the new value in SI units.

        Raises
        ------
        ValueError
            For a name the network does not have, or an invalid value (the
            message names the element and the field).
        """
        replaced = {}
        for name, value in self._unaliased(changes).items():
            _, element, f = self._locate(name)
            value = np.asarray(value, dtype=float) if np.ndim(value) else float(value)
            replaced.setdefault(id(element), {})[f.attribute] = value
        if not replaced:
            return self

        def swap(items):
            return tuple(dataclasses.replace(e, **replaced[id(e)]) if id(e) in replaced else e
                         for e in items)

        fields = dict(bodies=swap(self.bodies), springs=swap(self.springs),
                      dampers=swap(self.dampers), elements=swap(self.elements),
                      actuator=swap((self.actuator,))[0])
        if self.coil is not None:
            fields["coil"] = swap((self.coil,))[0]
        return dataclasses.replace(self, **fields)

    def actuator_natural_frequency(self):
        """The actuator's own natural frequency, its housing held fixed. [Hz]

        :math:`f_n = \\sqrt{k/m}/2\\pi` of the moving mass on the springs
        that join it to its housing (the draft's ``f_n``); what a drive's
        ``ratio`` multiplies.

        Raises
        ------
        ValueError
            If no spring joins the moving mass to its housing.
        """
        act = self.actuator
        springs = [s for s in self.springs if {s.a, s.b} == {act.moving, act.housing}]
        if not springs:
            raise ValueError(f"network {self.name!r}: no spring joins the actuator's moving "
                             f"mass {act.moving!r} to its housing {act.housing!r}, so it has "
                             f"no natural frequency f_n; give the drive's frequency instead")
        k = sum(s.stiffness for s in springs)
        if np.any(np.asarray(k) == 0):
            names = " and ".join(f"{s.name}.k" for s in springs)
            raise ValueError(f"network {self.name!r}: the actuator's spring has no stiffness "
                             f"({names} = 0), so it has no natural frequency f_n: a ratio to "
                             f"f_n, or a run of cycles of it, has no meaning; give the drive's "
                             f"frequency (and a duration) instead")
        return np.sqrt(k / self.effective_mass(act.moving)) / (2 * np.pi)

    def effective_mass(self, place: str):
        """The mass a force along the axis meets at a place: a body's mass, or for a
        rigid body's point at lever arm d, :math:`1/(1/m + d^2/I)`. [kg]

        The body's own mass and inertia: an inerter to it is not counted.
        """
        body = self._body(self.body_of(place))
        mass = np.asarray(body.mass, dtype=float)
        point = str(place).partition(".")[2]
        if not point:
            return mass
        compliance = 1.0 / mass + body.arm(point) ** 2 / np.asarray(body.inertia, dtype=float)
        if getattr(body, "rocking_inertia", None) is not None:
            compliance = compliance + body.height(point) ** 2 / np.asarray(
                body.rocking_inertia, dtype=float)
        return 1.0 / compliance

    def _body(self, name):
        for b in self.bodies:
            if b.name == name:
                return b
        raise ValueError(f"network {self.name!r} has no body {name!r}")

    # ----------------------------------------------------------------- names
    @property
    def body_names(self) -> tuple:
        return tuple(b.name for b in self.bodies)

    @property
    def flow_names(self) -> tuple:
        """Every flow this network's system has, in order (with its own drive)."""
        act = self.actuator
        names = ["source", f"source_to_{self.body_of(act.moving)}",
                 f"source_to_{self.body_of(act.housing)}"]
        names += [name for name, _, _ in self._stamped.losses]
        names += [c.name for c in self.connections]
        if self.drive != "force":
            names += ["supply", "copper_loss"]
        return tuple(names)

    @property
    def signal_names(self) -> tuple:
        """Every signal this network's system has: a connection's force must not be
        named as a body's displacement (``Connection("x")`` on a body ``force``)."""
        names = [f"{p}_{b.name}" for b in self.bodies for p in ("x", "v", "a")]
        for b in self.bodies:
            if isinstance(b, RigidBody):
                names += [f"{p}_{b.name}" for p in ("theta", "omega", "alpha")]
                if "phi" in b.coordinates:
                    names += [f"{p}_{b.name}" for p in ("phi", "omega_phi", "alpha_phi")]
                names += [f"{p}_{b.name}_{q}" for q, _ in b.points for p in ("x", "v", "a")]
        names += ["stroke", "force"] + [f"{c.name}_force" for c in self.connections]
        if self.drive != "force":
            names += ["current", "voltage", "back_emf"]
        return tuple(names)

    # ------------------------------------------------------ second-order form
    def _batch(self):
        values = [v for _, e in self._valued() if e is not self.actuator
                  for v in (getattr(e, f.attribute) for f in e.FIELDS) if v is not None]
        values += [a for b in self.bodies for _, a in b.points]
        return np.broadcast_shapes(*(np.shape(v) for v in values))

    @cached_property
    def _stamped(self) -> "_Assembly":
        return _Assembly(self)

    def _matrix(self, entries) -> np.ndarray:
        nb, batch = len(self.coordinates), self._batch()
        out = np.zeros(batch + (nb, nb))
        for i, j, value in entries:
            out[..., i, j] += value
        return out

    def mass_matrix(self) -> np.ndarray:
        """M, shape ``batch + (n, n)`` on the :attr:`coordinates`. [kg, kg m^2]"""
        return self._matrix(self._stamped.mass)

    def stiffness_matrix(self) -> np.ndarray:
        """K, shape ``batch + (n, n)`` on the :attr:`coordinates`. [N/m, N/rad, N m/rad]"""
        return self._matrix(self._stamped.stiffness)

    def damping_matrix(self) -> np.ndarray:
        """C, shape ``batch + (n, n)`` on the :attr:`coordinates`. [N s/m, ...]"""
        return self._matrix(self._stamped.damping)

    def actuator_vector(self) -> np.ndarray:
        """g: where the actuator's force acts, -1 on the moving mass, +1 on the housing
        (times the lever arm on a rigid body's rotation)."""
        g = np.zeros(len(self.coordinates))
        for i, c in self._stamped.actuator:
            g[i] += c
        return g

    # ------------------------------------------------------------- assembly
    def system(self, input: str | None = None) -> LinearSystem:
        """The network's equations, flows, stores and signals as one system.

        Each element has stamped its entries once (:class:`_Assembly`): its
        rows of M, C and K, its stores and losses, the force it carries. The
        state matrix is the first-order form of those,
        :math:`\\dot v = M^{-1}(-Kx - Cv + g f)`, and a body's acceleration
        signal is its row of it. Where M is diagonal (no element couples two
        coordinates' inertia) it is inverted entry by entry, else for each
        network of a batch. The input port (:class:`_Port`) adds the drive's
        coupling, and with a coil the supply, the copper and the coil's store.

        Parameters
        ----------
        input : str, optional
            The input port: ``"force"`` (the actuator's force is prescribed),
            ``"current"`` or ``"voltage"`` (the coil's); the network's own
            :attr:`drive` by default.

        Raises
        ------
        ValueError
            For an input that needs a coil the network lacks, or an unknown one.
        """
        if input is not None and input != self.drive:
            return self.with_drive(input).system()
        st = self._stamped
        nb = len(self.coordinates)
        lay = _Layout(nb, self.drive == "voltage")
        X, V = lay.x, lay.v
        inverse = st.inverse_mass(self._batch())
        port = _Port(self, st, lay, inverse)
        a_entries = [(X[k], V[k], 1.0) for k in range(nb)]
        for entries, coord in ((st.stiffness, X), (st.damping, V)):
            a_entries += [(V[i], coord[j], c) for i, j, c in inverse(entries, negate=True)]
        a_entries += port.a_entries
        rows = _Rows(a_entries, port.b_entries, lay)
        mv, hs = self.actuator.moving, self.actuator.housing
        at = st.place
        product = lay.product

        # the flows: the actuator's work and its parts, every loss, every
        # connection, then the port's own
        flows = {"source": product(port.force, port.relative),
                 f"source_to_{self.body_of(mv)}": product(port.force, lay.on(
                     V, [(i, -c) for i, c in at(mv)])),
                 f"source_to_{self.body_of(hs)}": product(port.force, lay.on(V, at(hs)))}
        for name, rel, b in st.losses:
            flows[name] = product(lay.on(V, rel), lay.on(V, rel), b)
        for name, parts in st.connections:
            entries = []
            for (kind, rel, value), where, sign in parts:
                entries += product(rows.state(kind, rel), [(V[i], sign * c) for i, c in where],
                                   value).entries
            flows[name] = Terms((lay.nw, lay.nw), tuple(entries))
        flows.update(port.flows)

        stores = {}
        for name, kind, rel, value in st.stores:
            coord = X if kind == "x" else V
            stores[name] = product(lay.on(coord, rel), lay.on(coord, rel), 0.5 * value)
        stores.update(port.stores)

        signals, units = self._kinematic_signals(lay, rows, at)
        signals["stroke"] = lay.on(X, at(mv)) + lay.on(X, [(i, -c) for i, c in at(hs)])
        signals["force"] = port.force
        units.update(stroke="m", force="N")
        for name, parts in st.connections:
            # the force the body applies to the connection's elements
            entries = []
            for (kind, rel, value), _, sign in parts:
                entries += [(i, sign * value * c) for i, c in rows.state(kind, rel)]
            signals[f"{name}_force"] = entries
            units[f"{name}_force"] = "N"
        signals.update(port.signals)
        units.update(port.units)

        states, state_units = [], []
        for body, kind in self.coordinates:
            names = _STATE_NAMES[kind]
            states += [f"{names[0]}_{body}", f"{names[1]}_{body}"]
            state_units += ["m", "m/s"] if kind == "x" else ["rad", "rad/s"]
        states += port.states
        state_units += ["A"] * len(port.states)
        losses = tuple(name for name, _, _ in st.losses)
        drive = {"force": "force drive", "current": "current drive",
                 "voltage": "voltage drive"}[self.drive]
        return LinearSystem(
            name=f"{self.name} ({drive})", states=tuple(states), state_units=tuple(state_units),
            input=self.drive, a_terms=Terms((lay.n, lay.n), tuple(a_entries)),
            b_terms=Terms((lay.n, 1), tuple(port.b_entries)), flows=flows, stores=stores,
            signals={k: Terms((1, lay.nw), tuple((0, j, c) for j, c in v))
                     for k, v in signals.items()},
            signal_units=units, sources=port.sources, losses=port.losses + losses,
            kinematics=tuple((X[k], V[k]) for k in range(nb)),
            roles=self._roles(), description=self.description)

    def _kinematic_signals(self, lay, rows, at):
        """Each coordinate's and each point's displacement, velocity and
        acceleration (a rigid body's rotation as theta, omega, alpha), with units."""
        signals, units = {}, {}
        for k, (body, kind) in enumerate(self.coordinates):
            row = rows.kinematic(body, [(k, 1.0)])
            if kind == "x":
                signals.update(row)
                units.update({f"x_{body}": "m", f"v_{body}": "m/s", f"a_{body}": "m/s^2"})
            else:
                rotation = ("theta", "omega", "alpha") if kind == "theta" else \
                    ("phi", "omega_phi", "alpha_phi")
                for old, new, unit in zip(("x", "v", "a"), rotation,
                                          ("rad", "rad/s", "rad/s^2")):
                    signals[f"{new}_{body}"] = row[f"{old}_{body}"]
                    units[f"{new}_{body}"] = unit
        for b in self.bodies:
            for point, _ in b.points:
                signals.update(rows.kinematic(f"{b.name}_{point}", at(f"{b.name}.{point}")))
                units.update({f"{p}_{b.name}_{point}": u
                              for p, u in (("x", "m"), ("v", "m/s"), ("a", "m/s^2"))})
        return signals, units

    def _roles(self) -> Roles:
        """What the metrics need to know of this network's elements."""
        mv, hs = self.actuator.moving, self.actuator.housing
        resonator = [f"kinetic_{self.body_of(mv)}"] + [
            f"potential_{s.name}" for s in self.springs if {s.a, s.b} == {mv, hs}]
        limit = self.actuator.stroke_limit
        transducer = None
        if self.coil is not None:
            b_m = sum((d.damping for d in self.dampers if {d.a, d.b} == {mv, hs}), 0.0)
            transducer = (self.coil.force_constant, self.coil.resistance, b_m)
        return Roles(moving=mv, housing=hs, skin=self.skin, skin_body=self.skin_motion,
                     touched=self.touched_body, resonator=tuple(resonator), sensor=self.sensor,
                     stroke_limit=np.inf if limit is None else limit, transducer=transducer)


class _Layout:
    """Where each quantity sits: states ``[x_0, v_0, x_1, v_1, ...] (+ i)`` and the
    interval vector ``w = [states, u, du/dt]`` the forms are written on.

    Attributes
    ----------
    x, v : dict of int -> int
        A coordinate's position and velocity state.
    i, u, du : int
        The coil's current state (a voltage drive), the input and its slope in ``w``.
    n, nw : int
        The number of states, and ``w``'s length.
    """

    def __init__(self, n_coordinates: int, electrical: bool):
        self.x = {k: 2 * k for k in range(n_coordinates)}
        self.v = {k: 2 * k + 1 for k in range(n_coordinates)}
        self.n = 2 * n_coordinates + (1 if electrical else 0)
        self.i, self.u, self.du = 2 * n_coordinates, self.n, self.n + 1
        self.nw = self.n + 2

    @staticmethod
    def on(coord, rel):
        """A combination of coordinates on their positions or velocities."""
        return [(coord[i], c) for i, c in rel]

    def product(self, left, right, scale=1.0) -> Terms:
        """The quadratic form ``scale (left . w)(right . w)``."""
        return Terms((self.nw, self.nw), tuple((i, j, scale * ci * cj)
                                               for i, ci in left for j, cj in right))


class _Rows:
    """The rows of the first-order equations, for the accelerations they give."""

    def __init__(self, a_entries, b_entries, lay: _Layout):
        self.lay = lay
        self.a_rows = {}
        for i, j, v in a_entries:
            self.a_rows.setdefault(i, []).append((j, v))
        self.b_rows = {}
        for i, _, v in b_entries:
            self.b_rows[i] = v

    def acceleration(self, rel):
        """The accelerations of a combination of coordinates, on ``w``."""
        V, acc = self.lay.v, []
        for i, c in rel:
            acc += [(j, c * v) for j, v in self.a_rows.get(V[i], [])]
            if V[i] in self.b_rows:
                acc.append((self.lay.u, c * self.b_rows[V[i]]))
        return acc

    def state(self, kind, rel):
        """A combination's positions (``"x"``), velocities (``"v"``) or
        accelerations (``"a"``), on ``w``."""
        if kind == "x":
            return self.lay.on(self.lay.x, rel)
        if kind == "v":
            return self.lay.on(self.lay.v, rel)
        return self.acceleration(rel)

    def kinematic(self, prefix, rel):
        """The x, v and a signals of a combination of coordinates."""
        return {f"x_{prefix}": self.state("x", rel), f"v_{prefix}": self.state("v", rel),
                f"a_{prefix}": self.acceleration(rel)}


class _Port:
    """The actuator as the system's input: what each drive adds.

    A force drive prescribes the force (``u`` in N). A current drive
    prescribes the coil's current (the force is ``Bl u``; the supply's
    voltage follows, :math:`R_e u + L_e \\dot u + Bl\\,g^T\\dot q`). A
    voltage drive prescribes the coil's voltage; the current is one more
    state, :math:`L_e \\dot i = u - R_e i - Bl\\,g^T\\dot q`. With a coil,
    the balance's source is the supply, and its losses start with the copper.

    Attributes
    ----------
    force : combination on ``w``
        The actuator's force.
    relative : combination on ``w``
        The relative velocity the force does work on, :math:`g^T\\dot q`.
    a_entries, b_entries : list of (int, int, value)
        What the port adds to A and B.
    flows, stores, signals, units : dict
        The supply, the copper loss, the coil's magnetic energy, the current,
        voltage and back-EMF (with a coil).
    states : list of str
        ``["i"]`` for a voltage drive.
    sources, losses : tuple of str
    """

    def __init__(self, net: "Network", st: "_Assembly", lay: _Layout, inverse):
        V, drive = lay.v, net.drive
        g = st.actuator
        self.relative = lay.on(V, [(i, c) for i, c in reversed(g)])
        self.a_entries, self.b_entries, self.states = [], [], []
        self.flows, self.stores, self.signals, self.units = {}, {}, {}, {}
        self.sources, self.losses = ("source",), ()
        if drive == "force":
            self.force = [(lay.u, 1.0)]
            self.b_entries = [(V[i], 0, v) for i, _, v in inverse([(i, 0, c) for i, c in g])]
            return
        coil = net.coil
        bl, r, ind = coil.force_constant, coil.resistance, coil.inductance
        emf = [(i, bl * c) for i, c in self.relative]
        if drive == "current":
            self.force = [(lay.u, bl)]
            self.b_entries = [(V[i], 0, v) for i, _, v in inverse([(i, 0, c * bl) for i, c in g])]
            current = [(lay.u, 1.0)]
            voltage = [(lay.u, r), (lay.du, ind)] + emf
            supply = lay.product([(lay.u, 1.0)], voltage)
        else:
            self.force = [(lay.i, bl)]
            self.a_entries = [(V[i], lay.i, v) for i, _, v in inverse([(i, 0, c * bl)
                                                                      for i, c in g])]
            self.a_entries += [(lay.i, V[i], -c * bl / ind) for i, c in reversed(g)]
            self.a_entries += [(lay.i, lay.i, -r / ind)]
            self.b_entries = [(lay.i, 0, 1.0 / ind)]
            current = [(lay.i, 1.0)]
            voltage = [(lay.u, 1.0)]
            supply = lay.product([(lay.u, 1.0)], current)
            self.states = ["i"]
        self.flows = {"supply": supply, "copper_loss": lay.product(current, current, r)}
        self.stores = {"magnetic": lay.product(current, current, 0.5 * ind)}
        self.signals = {"current": current, "voltage": voltage, "back_emf": emf}
        self.units = {"current": "A", "voltage": "V", "back_emf": "V"}
        self.sources, self.losses = ("supply",), ("copper_loss",)


#: A coordinate's two states' names: a translation, a rotation, a rocking.
_STATE_NAMES = {"x": ("x", "v"), "theta": ("theta", "omega"), "phi": ("phi", "omega_phi")}


class _Assembly:
    """Every element's stamp, gathered once, on the network's coordinates.

    A place (a body, or a rigid body's point at lever arm d) is a combination
    of coordinates: ``[(x, 1)]``, or ``[(x, 1), (theta, d)]``
    (:class:`~lra_lib.elements.kinds.Places`). The actuator's force acts
    along ``g`` (minus the moving mass's place, plus the housing's); a
    connection's power is each of its elements' force times the body's
    velocity.
    """

    def __init__(self, net: "Network"):
        at = net._places
        self.place = at.place
        stamps = [b.stamp(at) for b in net.bodies] + [e.stamp(at) for e in net.two_terminals]
        self.mass = [e for s in stamps for e in s.mass]
        self.stiffness = [e for s in stamps for e in s.stiffness]
        self.damping = [e for s in stamps for e in s.damping]
        self.stores = [e for s in stamps for e in s.stores]
        self.losses = [e for s in stamps for e in s.losses]
        self.diagonal = all(i == j for i, j, _ in self.mass)
        act = net.actuator
        self.actuator = [(i, -c) for i, c in at.place(act.moving)] + at.place(act.housing)
        forces = {e.name: (e, s.force) for e, s in zip(net.two_terminals,
                                                       stamps[len(net.bodies):])}
        self.connections = []
        for c in net.connections:
            parts = []
            for name in c.elements:
                element, force = forces[name]
                if force is None:
                    raise ValueError(f"connection {c.name!r}: {name!r} carries no force")
                sign = 1.0 if element.places()[0] == c.body else -1.0
                parts.append((force, at.place(c.body), sign))
            self.connections.append((c.name, parts))
        self.n = len(at.coordinates)

    def inverse_mass(self, batch):
        """A function ``entries -> entries`` of :math:`M^{-1} X` for a matrix X
        given by ``(row, column, value)`` entries on the coordinates.

        With M diagonal, each entry is divided by its row's mass (``negate``:
        ``-value / m``, as the equations of motion write it); with a full M,
        M is inverted for each network of the batch.
        """
        if self.diagonal:
            mass = {}
            for i, _, m in self.mass:
                mass[i] = m if i not in mass else mass[i] + m

            def diagonal(entries, negate=False):
                return [(i, j, (-c if negate else c) / mass[i]) for i, j, c in entries]
            return diagonal

        m = np.zeros(tuple(batch) + (self.n, self.n))
        for i, j, v in self.mass:
            m[..., i, j] += v
        try:
            minv = np.linalg.inv(m)
        except np.linalg.LinAlgError:
            raise ValueError("the mass matrix is singular: an inerter's inertance cancels a "
                             "body's mass") from None

        def full(entries, negate=False):
            if not entries:
                return []
            columns = sorted({j for _, j, _ in entries})
            col = {j: k for k, j in enumerate(columns)}
            x = np.zeros(tuple(batch) + (self.n, len(columns)))
            for i, j, c in entries:
                x[..., i, col[j]] += c
            y = minv @ x
            if negate:
                y = -y
            return [(i, j, y[..., i, col[j]]) for i in range(self.n) for j in columns]
        return full
