r"""An eccentric-rotating-mass (ERM) motor, the actuator a resonant LRA replaced.

An ERM is a small DC motor that spins an unbalance, a counterweight of mass
m whose centre of mass is at e from the shaft. It has no resonance of its own:
its vibration frequency is its speed, and its force's amplitude is
:math:`m e \Omega^2`, set by the speed too.

Electrically, the model is a DC motor (the armature's inductance only smooths the
commutation ripple and is left out):

.. math:: V = R\,i + k\,\Omega ,\qquad J\,\dot\Omega = k\,i - \tau_f - P_\mathrm{vib}/\Omega ,

with :math:`k` its speed constant (back-EMF per rad/s, torque per ampere),
:math:`\tau_f` its friction torque, taken as constant (Coulomb: brushes and
bearings; a datasheet's starting voltage over its resistance is then its
running current, which :attr:`ERM.starting_current` lets one check), and
:math:`P_\mathrm{vib}` the mean power its unbalance puts into the vibration.

Mechanically, the counterweight turns on a circle about a shaft fixed in the
housing, so along each axis of the plane it moves :math:`e\cos\Omega t`
(:math:`e\sin\Omega t` along the other) *relative to the housing*. In a
:class:`~lra_lib.elements.network.Network` this is the actuator's moving mass with
its spring and damper taken away (:func:`rotor_network`) and its stroke
prescribed, ``e`` at ``Omega``: by linearity, the force-driven steady state
scaled so that its stroke has amplitude ``e``. The housing then feels
:math:`m e \Omega^2` less the counterweight's share of its own acceleration,
exactly. The two axes of the plane are two copies of the network, 90 degrees
apart: the model assumes the hand holds the case alike along both, so every
power is twice one axis's, and the case's motion along any one axis is one
axis's amplitude.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..elements.network import Network
from .steady import SteadyState, steady_state

__all__ = ["ERM", "ERMSteady", "ERMClick", "DEV_3408E03", "COUNTERWEIGHT", "ARMATURE_SHARE",
           "counterweight", "counterweights", "rotor_network", "steady", "matched_lra",
           "supply_ratio", "cheaper_band", "current_per_g", "click", "UnbalanceEstimate",
           "UnbalanceCalibration", "calibrate_unbalance", "calibrated"]

#: Density of the tungsten alloy a counterweight is made of, the datasheet's minimum. [kg/m^3]
TUNGSTEN = 17.0e3
#: The armature's moment of inertia, as a share of the counterweight's (assumed). [-]
ARMATURE_SHARE = 1.0


def counterweight(radius: float, length: float, density: float = TUNGSTEN):
    """A half-cylinder counterweight on its shaft: its mass, eccentricity and inertia.

    Parameters
    ----------
    radius, length : float
        The half-cylinder's radius and axial length, > 0. [m]
    density : float
        Its material's density, > 0. [kg/m^3]

    Returns
    -------
    mass : float
        :math:`\\rho \\pi r^2 L / 2`. [kg]
    eccentricity : float
        Its centre of mass from the shaft, :math:`4 r / (3 \\pi)`. [m]
    inertia : float
        Its moment of inertia about the shaft, :math:`m r^2 / 2`. [kg m^2]
    """
    for name, value in (("radius", radius), ("length", length), ("density", density)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"the counterweight's {name} must be finite and > 0, got {value!r}")
    mass = density * math.pi * radius**2 * length / 2
    return mass, 4 * radius / (3 * math.pi), mass * radius**2 / 2


@dataclass(frozen=True)
class ERM:
    """An ERM motor: its datasheet's ratings, and what the datasheet leaves open.

    Attributes
    ----------
    name : str
    rated_voltage : float
        The voltage the ratings are at. [V]
    running_current : float
        The current it draws running at the rated voltage. [A]
    rated_speed_rpm : float
        Its speed at the rated voltage. [rpm]
    locked_current : float
        The current at the rated voltage with the rotor held: the voltage over
        it is the resistance. [A]
    starting_voltage : float
        The least voltage that starts it (what checks the Coulomb friction). [V]
    rated_speed_spread_rpm : float
        How far a part's speed may be from ``rated_speed_rpm`` at the rated
        voltage. [rpm]
    eccentric_mass : float
        The counterweight's mass m. [kg]
    eccentricity : float
        Its centre of mass from the shaft, e. [m]
    rotor_inertia : float
        The rotor's moment of inertia about the shaft, counterweight and
        armature. [kg m^2]
    source : str
        Where the ratings come from.
    assumed : tuple of str
        The fields the datasheet does not give (the book states them).
    """

    name: str
    rated_voltage: float
    running_current: float
    rated_speed_rpm: float
    locked_current: float
    starting_voltage: float
    rated_speed_spread_rpm: float
    eccentric_mass: float
    eccentricity: float
    rotor_inertia: float
    source: str = ""
    assumed: tuple = field(default=())

    def __post_init__(self):
        for name in ("rated_voltage", "running_current", "rated_speed_rpm", "locked_current",
                     "starting_voltage", "rated_speed_spread_rpm", "eccentric_mass",
                     "eccentricity", "rotor_inertia"):
            value = getattr(self, name)
            zero_allowed = name == "rated_speed_spread_rpm"
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value < 0 or (value == 0 and not zero_allowed):
                raise ValueError(f"the ERM's {name} must be a finite number "
                                 f"{'>= 0' if zero_allowed else '> 0'}, got {value!r}")
        if self.rated_speed_spread_rpm >= self.rated_speed_rpm:
            raise ValueError(f"the ERM's speed spread ({self.rated_speed_spread_rpm:g} rpm) must "
                             f"be below its rated speed ({self.rated_speed_rpm:g} rpm)")
        if self.running_current >= self.locked_current:
            raise ValueError(f"the ERM's running current ({self.running_current:g} A) must be "
                             f"below its locked-rotor current ({self.locked_current:g} A): "
                             "a motor that runs has back-EMF")
        if self.starting_voltage > self.rated_voltage:
            raise ValueError(f"the ERM's starting voltage ({self.starting_voltage:g} V) exceeds "
                             f"its rated voltage ({self.rated_voltage:g} V)")

    @property
    def resistance(self) -> float:
        """R, the rated voltage over the locked-rotor current. [ohm]"""
        return self.rated_voltage / self.locked_current

    @property
    def rated_speed(self) -> float:
        """The rated speed. [rad/s]"""
        return self.rated_speed_rpm * 2 * math.pi / 60

    @property
    def speed_constant(self) -> float:
        """k = (V - R i) / Omega at the rating: back-EMF per rad/s, torque per ampere. [V s/rad]"""
        return (self.rated_voltage - self.resistance * self.running_current) / self.rated_speed

    @property
    def friction_torque(self) -> float:
        """tau_f = k i at the rating (its vibration's torque is negligible, see
        :func:`steady`). [N m]"""
        return self.speed_constant * self.running_current

    @property
    def starting_current(self) -> float:
        """The starting voltage over the resistance: the current that overcomes the
        static friction, to compare with the running current. [A]"""
        return self.starting_voltage / self.resistance

    def beyond_rating(self, frequency_hz):
        """Whether a speed is beyond what any part of the datasheet makes at its
        rated voltage (its rated speed and spread). [bool]"""
        return 60 * np.asarray(frequency_hz) > self.rated_speed_rpm + self.rated_speed_spread_rpm

    @property
    def unbalance(self) -> float:
        """m e. [kg m]"""
        return self.eccentric_mass * self.eccentricity

    @property
    def time_constant(self) -> float:
        """The mechanical time constant J R / k^2 of its spin-up. [s]"""
        return self.rotor_inertia * self.resistance / self.speed_constant**2

    def with_unbalance(self, unbalance: float):
        """The same motor with its unbalance m e set to ``unbalance`` [kg m], the
        counterweight's mass and the rotor's inertia kept: its eccentricity
        changes. What :func:`calibrate_unbalance` varies. [-]"""
        if isinstance(unbalance, bool) or not isinstance(unbalance, (int, float)) \
                or not (math.isfinite(unbalance) and unbalance > 0):
            raise ValueError(f"an ERM's unbalance must be finite and > 0 kg m, got {unbalance!r}")
        return dataclasses.replace(self, eccentricity=float(unbalance) / self.eccentric_mass)

    def with_counterweight(self, radius: float, length: float,
                           armature_share: float = ARMATURE_SHARE):
        """The same motor with a half-cylinder tungsten counterweight of its own
        (:func:`counterweight`), the armature adding ``armature_share`` times
        the counterweight's inertia. [-]"""
        mass, ecc, inertia = counterweight(radius, length)
        return dataclasses.replace(self, eccentric_mass=mass, eccentricity=ecc,
                                   rotor_inertia=inertia * (1 + armature_share))


#: Counterweight assumed for :data:`DEV_3408E03` (the datasheet gives its material only):
#: a tungsten half-cylinder, radius and length [m], nominal and the range the book spans.
COUNTERWEIGHT = {"nominal": (1.75e-3, 3.0e-3), "low": (1.5e-3, 2.0e-3),
                 "high": (2.25e-3, 4.0e-3)}
_mass, _ecc, _inertia = counterweight(*COUNTERWEIGHT["nominal"])

#: A phone's cylindrical coreless ERM (DOOCO DEV-3408E03): 3.6 V nominal, running
#: current 120 mA max and load speed 9,000 +- 2,000 rpm at it, locked-rotor current
#: 150 mA max, starting voltage 2.8 V max, counterweight of tungsten alloy of at
#: least 17 g/cm^3. The counterweight's size and the armature's inertia (as much
#: as the counterweight's) are assumed; the maxima are taken as typical values.
DEV_3408E03 = ERM(
    name="DEV-3408E03", rated_voltage=3.6, running_current=0.120, rated_speed_rpm=9000.0,
    locked_current=0.150, starting_voltage=2.8, rated_speed_spread_rpm=2000.0,
    eccentric_mass=_mass, eccentricity=_ecc,
    rotor_inertia=(1 + ARMATURE_SHARE) * _inertia,
    source="DOOCO Electronics, vibration motor DEV-3408E03 specification, rev. 1.00 (2008)",
    assumed=("eccentric_mass", "eccentricity", "rotor_inertia"))


def counterweights(motor: ERM = DEV_3408E03) -> dict:
    """``motor`` with each counterweight of :data:`COUNTERWEIGHT`: the nominal and
    either end of the range the book spans, ``{"nominal": ERM, "low": ..., "high": ...}``."""
    return {k: motor.with_counterweight(*size) for k, size in COUNTERWEIGHT.items()}


def rotor_network(network: Network, motor: ERM) -> Network:
    """A network with its actuator replaced by an ERM's rotor, per axis.

    The actuator's moving mass becomes the counterweight (``motor``'s m), and
    every spring and damper between it and its housing goes: the counterweight
    is held to its circle by the shaft, not by a spring. The drive is the
    actuator's force, and there is no coil (:func:`steady` prescribes the
    counterweight's motion and does the motor's electrics). The housing's
    mass is the case's as before: the ERM's stator takes the LRA's place.

    Parameters
    ----------
    network : Network
        Any network with an actuator, e.g. ``networks.draft(params)`` or the
        datasheet's ``networks.jig``.
    motor : ERM

    Returns
    -------
    Network
    """
    act = network.actuator
    pair = {network.body_of(act.moving), network.body_of(act.housing)}
    joined = [e.name for e in network.two_terminals
              if e.b is not None and {network.body_of(e.a), network.body_of(e.b)} == pair]
    counted = [name for name in joined if name in network.skin]
    if counted:
        raise ValueError(f"network {network.name!r}: the skin's damper {counted[0]!r} joins the "
                         f"actuator's moving mass and housing, the elements an ERM's rotor "
                         f"replaces: put the skin on a body of its own")
    rotor = network.without(*joined, coil=None, drive="force",
                            name=f"{network.name}_erm",
                            description=f"{network.description}, its actuator an ERM's rotor")
    return rotor.with_values({f"{network.body_of(act.moving)}.m": motor.eccentric_mass})


@dataclass(frozen=True)
class ERMSteady:
    """An ERM spinning steadily at a frequency, in a network.

    Array values broadcast over the frequencies and the network's batch.

    Attributes
    ----------
    motor : ERM
        Its counterweight's mass and its rotor; its own unbalance only where
        :func:`steady` was given none (:attr:`unbalance` is what spun).
    frequency_hz : ndarray
        The speed as a vibration frequency, Omega / (2 pi). [Hz]
    axis : SteadyState
        One axis of the plane: the rotor network with the counterweight's
        stroke at amplitude e.
    voltage : ndarray
        The DC voltage that holds this speed. [V]
    current : ndarray
        The current it then draws. [A]
    """

    motor: ERM
    frequency_hz: np.ndarray
    axis: SteadyState
    voltage: np.ndarray
    current: np.ndarray

    @property
    def unbalance(self):
        """The unbalance m e that spins at each point: the counterweight's mass
        times its circle's radius, the axis's stroke. [kg m]"""
        return self.motor.eccentric_mass * self.axis.amplitude("stroke")

    @property
    def speed(self):
        """Omega. [rad/s]"""
        return 2 * np.pi * self.frequency_hz

    @property
    def supply(self):
        """The supply's power V i. [W]"""
        return self.voltage * self.current

    @property
    def copper_loss(self):
        """R i^2. [W]"""
        return self.motor.resistance * self.current**2

    @property
    def friction_loss(self):
        """tau_f Omega. [W]"""
        return self.motor.friction_torque * self.speed

    @property
    def vibration_power(self):
        """The mean power the unbalance puts into the vibration, both axes. [W]"""
        return 2 * self.axis["source"]

    @property
    def skin_power(self):
        """The mean power the skin absorbs, both axes (zero for a network without
        skin). [W]"""
        roles = self.axis.system.roles
        return 2 * sum(self.axis[name] for name in roles.skin) if roles.skin \
            else np.zeros_like(self.supply)

    def amplitude(self, name: str):
        """A signal's amplitude along one axis, e.g. ``"x_case"``. [SI]"""
        return self.axis.amplitude(name)


def steady(motor: ERM, network: Network, frequency_hz, unbalance=None) -> ERMSteady:
    """An ERM spinning at ``frequency_hz`` in ``network``, in steady state.

    Parameters
    ----------
    motor : ERM
    network : Network
        The network its rotor replaces the actuator of (:func:`rotor_network`).
    frequency_hz : array_like
        The speed as a vibration frequency, > 0. [Hz]
    unbalance : array_like, optional
        The unbalance m e at each point, broadcast against the frequencies and
        the network's batch, in place of the motor's (its counterweight's mass
        and its rotor kept, as :meth:`ERM.with_unbalance`). [kg m]

    Returns
    -------
    ERMSteady

    Raises
    ------
    ValueError
        For a frequency that is not finite and positive, or a speed the motor
        cannot hold at any voltage below ten times its rating (the message
        names both).
    """
    f = np.asarray(frequency_hz, dtype=float)
    if not np.all(np.isfinite(f) & (f > 0)):
        raise ValueError(f"an ERM's speed must be finite and > 0 Hz, got {frequency_hz!r}")
    omega = 2 * np.pi * f
    # the voltage friction alone needs: the vibration's torque only adds to it
    least = motor.resistance * motor.running_current + motor.speed_constant * omega
    if np.any(least > 10 * motor.rated_voltage):
        raise ValueError(f"the {motor.name} would need {np.max(least):.3g} V for "
                         f"{np.max(f):.4g} Hz, over ten times its rated {motor.rated_voltage:g} "
                         "V: ask for a lower speed")
    if unbalance is None:
        eccentricity = motor.eccentricity
    else:
        me = np.asarray(unbalance, dtype=float)
        if not np.all(np.isfinite(me) & (me > 0)):
            raise ValueError(f"an ERM's unbalance must be finite and > 0 kg m, got {unbalance!r}")
        eccentricity = me / motor.eccentric_mass
    unit = steady_state(rotor_network(network, motor).system(), f)
    axis = unit.scaled(eccentricity / unit.amplitude("stroke"))
    current = (motor.friction_torque + 2 * axis["source"] / omega) / motor.speed_constant
    voltage = motor.resistance * current + motor.speed_constant * omega
    return ERMSteady(motor, f, axis, voltage, current)


@dataclass(frozen=True)
class ERMClick:
    """An ERM switched on at a voltage for a while, from rest, then left to coast.

    Attributes
    ----------
    duration : float
        How long the voltage is on. [s]
    voltage : float
        [V]
    charge : float
        The charge it draws. [C]
    energy : float
        The supply's energy, voltage times charge. [J]
    final_speed : float
        Its speed when the voltage goes off. [rad/s]
    steady_speed : float
        The speed the voltage would hold. [rad/s]
    spin_up_time : float
        When it reaches 90 % of the speed the voltage would hold. [s]
    coast_time : float
        How long friction then takes to stop it. [s]
    """

    duration: float
    voltage: float
    charge: float
    energy: float
    final_speed: float
    steady_speed: float
    spin_up_time: float
    coast_time: float

    @property
    def rise_time(self) -> float:
        """Deprecated: :attr:`spin_up_time` (to 90 % of the speed the voltage would hold); ``rise_time`` means the envelope's rise
        from 10 % to 90 % of its peak (a haptic event's). [s]"""
        import warnings

        warnings.warn("ERMClick.rise_time is deprecated: it is spin_up_time (to 90 % of the speed the voltage would hold)",
                      DeprecationWarning, stacklevel=2)
        return self.spin_up_time


def click(motor: ERM, duration: float, voltage: float | None = None) -> ERMClick:
    """An ERM click in closed form: a voltage step from rest, then the terminals open.

    With constant friction and no inductance the speed rises as
    :math:`\\Omega_\\infty (1 - e^{-t/\\tau})`, :math:`\\Omega_\\infty =
    (V - R\\tau_f/k)/k`, :math:`\\tau = J R/k^2`, and the current falls from
    V/R to :math:`\\tau_f/k`. The vibration's own torque is left out (a
    thousandth of the friction's or less, :func:`steady`).

    Parameters
    ----------
    motor : ERM
    duration : float
        How long the voltage is on, > 0. [s]
    voltage : float, optional
        The step, above what overcomes the friction and at most ten times
        the rated voltage (as :func:`steady` allows); the rated voltage by
        default. [V]

    Returns
    -------
    ERMClick
    """
    v = motor.rated_voltage if voltage is None else float(voltage)
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"a click's duration must be finite and > 0, got {duration!r} s")
    if not math.isfinite(v) or v > 10 * motor.rated_voltage:
        raise ValueError(f"a click's voltage must be finite and at most ten times the "
                         f"{motor.name}'s rated {motor.rated_voltage:g} V, got {v!r} V")
    i_f = motor.running_current                 # friction's current: tau_f / k
    if not v > motor.resistance * i_f:
        raise ValueError(f"{v!r} V does not start the {motor.name}: it needs more than "
                         f"{motor.resistance * i_f:.3g} V to overcome its friction")
    k, r, tau = motor.speed_constant, motor.resistance, motor.time_constant
    top = (v - r * i_f) / k
    decay = 1 - math.exp(-duration / tau)
    charge = i_f * duration + (v / r - i_f) * tau * decay
    final = top * decay
    return ERMClick(duration=float(duration), voltage=v, charge=charge, energy=v * charge,
                    final_speed=final, steady_speed=top, spin_up_time=tau * math.log(10),
                    coast_time=motor.rotor_inertia * final / motor.friction_torque)


def matched_lra(spin: ERMSteady, network: Network) -> SteadyState:
    """The network's own actuator, voltage-driven at the ERM's frequencies, scaled
    to the ERM's motion of the surface the finger touches along one axis (the
    model is linear: its phasors go as the drive, its powers as its square).

    Its ``input`` is the voltage amplitude that needs, and its ``"stroke"``
    the stroke. [SI]

    Parameters
    ----------
    spin : ERMSteady
        The ERM in ``network`` (:func:`steady`).
    network : Network
        A network with skin and a coil, e.g. ``networks.draft(params)``.

    Raises
    ------
    ValueError
        For a network without skin or without a coil.
    """
    if network.coil is None:
        raise ValueError(f"the {network.name} network has no coil: an LRA to compare with "
                         "needs one")
    own = steady_state(network.system("voltage"), spin.frequency_hz)
    touched = own.system.roles.perceived_displacement
    return own.scaled(spin.amplitude(touched) / own.amplitude(touched))


def supply_ratio(motor: ERM, network: Network, frequency_hz, unbalance=None):
    """The ERM's supply power over what the network's own actuator needs, under a
    voltage drive, for the same motion of the surface the finger touches along
    one axis, at the same frequency (:func:`matched_lra`). [-]

    Parameters
    ----------
    motor : ERM
    network : Network
        A network with skin and a coil, e.g. ``networks.draft(params)``.
    frequency_hz : array_like
        [Hz]
    unbalance : array_like, optional
        The unbalance at each point, in place of the motor's (:func:`steady`). [kg m]
    """
    spin = steady(motor, network, frequency_hz, unbalance)
    return spin.supply / matched_lra(spin, network)["supply"]


def cheaper_band(frequency_hz, ratio):
    """Where an LRA costs less supply power than an ERM across a grid of frequencies.

    Parameters
    ----------
    frequency_hz : array_like
        An increasing grid. [Hz]
    ratio : array_like
        The ERM's supply power over the LRA's at each frequency, for the same
        motion (:func:`supply_ratio`). [-]

    Returns
    -------
    inside : ndarray of int
        The grid's indices where the LRA is the cheaper (ratio above 1); empty
        where it is nowhere the cheaper.
    edges : (float, float)
        The first and the last crossing of the ratio through 1, interpolated
        linearly in its logarithm between the grid's points; NaN where the LRA
        is still the cheaper at the grid's end, and both NaN where there is no
        band. [Hz]

    Raises
    ------
    ValueError
        For grids of different sizes, or a ratio that is not finite and positive.
    """
    f = np.asarray(frequency_hz, dtype=float)
    r = np.asarray(ratio, dtype=float)
    if f.ndim != 1 or r.shape != f.shape:
        raise ValueError(f"frequency_hz and ratio must be one-dimensional and of one size, "
                         f"got shapes {f.shape} and {r.shape}")
    if not np.all(np.isfinite(r) & (r > 0)):
        raise ValueError("the supply ratio must be finite and > 0 at every frequency")
    gap = np.log(r)
    inside = np.nonzero(gap > 0)[0]
    if not inside.size:
        return inside, (np.nan, np.nan)
    lo, hi = inside[0], inside[-1]

    def edge(i, j):
        return float(f[i] + (f[j] - f[i]) * gap[i] / (gap[i] - gap[j]))

    return inside, (edge(lo - 1, lo) if lo > 0 else np.nan,
                    edge(hi, hi + 1) if hi < f.size - 1 else np.nan)


def current_per_g(supply, acceleration, battery: float = 3.6):
    """TI's figure of a continuous buzz: the mean current a battery gives through an
    ideal driver, per g of the accelerometer's reading (rms). [mA/g]

    Parameters
    ----------
    supply : array_like
        The mean supply power. [W]
    acceleration : array_like
        The acceleration's amplitude (a sinusoid's peak) where it is read. [m/s^2]
    battery : float
        The cell's voltage (a Li-ion cell by default). [V]
    """
    from .actuators import STANDARD_GRAVITY

    g_rms = np.asarray(acceleration) / np.sqrt(2) / STANDARD_GRAVITY
    return 1e3 * np.asarray(supply) / battery / g_rms


@dataclass(frozen=True)
class UnbalanceEstimate:
    """The unbalance that makes the model reproduce one measured figure.

    Attributes
    ----------
    figure : str
        What was measured, and by whom.
    measured : float
        Its value, in ``unit``.
    unit : str
    rms : float
        The unbalance m e that reproduces it if the figure's g are rms. [kg m]
    peak : float
        The same if they are peak values (a figure that is a ratio of two g's
        does not depend on it). [kg m]
    """

    figure: str
    measured: float
    unit: str
    rms: float
    peak: float


@dataclass(frozen=True)
class UnbalanceCalibration:
    """An ERM's unbalance m e fitted to measured ERMs' vibration per current.

    Attributes
    ----------
    motor : ERM
        The motor at the central unbalance.
    estimates : tuple of UnbalanceEstimate
        One per measured figure.
    central : float
        The geometric mean of the estimates read as rms (the least-squares fit
        of log m e to them, each weighted alike). [kg m]
    low, high : float
        The least and the largest estimate, reading the figures' g either way:
        the spread the measurements leave, not a confidence interval. [kg m]
    jig : str
        The network the model's motor was measured on.
    battery : float
        The cell's voltage the currents are drawn at. [V]
    lra_per_g : float
        The jig's own LRA at its datasheet's rating, the current per g that TI's
        ERM-to-LRA ratio is taken against. [mA/g]
    """

    motor: ERM
    estimates: tuple
    central: float
    low: float
    high: float
    jig: str
    battery: float
    lra_per_g: float = float("nan")

    def motors(self) -> dict:
        """The motor at the central unbalance and at either end of the interval,
        ``{"calibrated": ERM, "low": ERM, "high": ERM}``."""
        return {"calibrated": self.motor, "low": self.motor.with_unbalance(self.low),
                "high": self.motor.with_unbalance(self.high)}

    def residuals(self) -> dict:
        """Each figure's log residual at the central unbalance, ln(m e / the
        figure's own m e) read as rms: the model's vibration per current over the
        measured, as a log. [-]"""
        return {e.figure: math.log(self.central / e.rms) for e in self.estimates}


def _scale_to(value_of, target: float, start: float, figure: str) -> float:
    """The unbalance at which ``value_of(unbalance)``, a current per g, equals
    ``target``; a ValueError naming ``figure`` where none between a thousandth
    and twenty times ``start`` does."""
    from scipy.optimize import brentq

    def gap(log_me):
        return math.log(value_of(math.exp(log_me)) / target)

    # a current per g falls as 1 / (m e) until the vibration's own torque, which goes as
    # (m e)^2, draws as much current as the friction: some thirty times the nominal's
    lo, hi = math.log(start / 1e3), math.log(start * 20)
    if gap(lo) * gap(hi) > 0:
        raise ValueError(f"no unbalance from {start / 1e3:.3g} to {20 * start:.3g} kg m "
                         f"reproduces {figure}: the jig or the motor is far from TI's")
    return math.exp(brentq(gap, lo, hi, xtol=1e-12))


def calibrate_unbalance(motor: ERM | None = None, jig_network: Network | None = None,
                        battery: float = 3.6) -> UnbalanceCalibration:
    """Fit an ERM's unbalance m e to TI's measured ERMs (SLOA194A).

    An ERM's current is set by its friction, its vibration by m e: what a
    measurement of vibration per current calibrates is m e. Each of TI's
    figures gives the m e at which the model motor, on ``jig_network`` and
    from a ``battery`` through an ideal driver, reproduces it:

    - the continuous buzz's current per g (Table 2-3: 62.1 mA/g as TI
      quotes it; its 58.3 mA at 0.916 g give 2.5 % more), at the motor's
      rated speed;
    - the buzz's ERM-to-LRA ratio of current per g, against the LRA of
      ``jig_network`` at its datasheet's rating: this one compares like with
      like (TI measured both on one board) and does not depend on how g are
      read;
    - the four ERM clicks of Table 5-1, charge per g: the model's click
      (:func:`click`, at the rated voltage for the table's duration) and the
      acceleration at the speed it ends at.

    TI does not say on what mass it measured, nor whether its g are peak or
    rms; the model's jig is ``jig_network``, and every estimate is given both
    ways (:class:`UnbalanceEstimate`).

    Parameters
    ----------
    motor : ERM, optional
        The motor whose unbalance is fitted; :data:`DEV_3408E03` with its
        nominal counterweight by default. Its counterweight's mass and its
        rotor's inertia are kept (:meth:`ERM.with_unbalance`).
    jig_network : Network, optional
        A jig with a coil and an accelerometer (``roles.sensor_acceleration``);
        the G1040003D's datasheet jig by default.
    battery : float
        The cell's voltage (a Li-ion cell's, as the motor's rated voltage). [V]

    Returns
    -------
    UnbalanceCalibration
    """
    from ..elements import networks
    from .actuators import G1040003D, STANDARD_GRAVITY, TI_SLOA194A, actuator

    motor = counterweights()["nominal"] if motor is None else motor
    if isinstance(battery, bool) or not isinstance(battery, (int, float)) \
            or not (math.isfinite(battery) and battery > 0):
        raise ValueError(f"the battery's voltage must be a finite number > 0, got {battery!r} V")
    datasheet = G1040003D
    jig_network = networks.jig(actuator("g1040003d")) if jig_network is None else jig_network
    volt = jig_network.system("voltage")
    sensor = volt.roles.sensor_acceleration
    if sensor is None:
        raise ValueError(f"network {jig_network.name!r} has no accelerometer "
                         "(roles.sensor_acceleration) to read the g from")
    rated = steady_state(volt, datasheet.f0, datasheet.voltage_rms * math.sqrt(2))
    lra_per_g = float(current_per_g(rated["supply"], rated.amplitude(sensor), battery))
    spin_hz = motor.rated_speed / (2 * math.pi)

    def buzz_per_g(me):
        m = motor.with_unbalance(me)
        spin = steady(m, jig_network, spin_hz)
        return float(current_per_g(spin.supply, spin.amplitude(sensor), battery))

    start = motor.unbalance
    ti = TI_SLOA194A
    estimates = []
    buzz_ma, buzz_g = ti["erm_buzz"]
    per_g = ti["erm_ma_per_g"]
    figure = f"TI's ERM buzz, {per_g:g} mA/g ({buzz_ma:g} mA at {buzz_g:g} g)"
    estimates.append(UnbalanceEstimate(
        figure, per_g, "mA/g", _scale_to(buzz_per_g, per_g, start, figure),
        _scale_to(buzz_per_g, per_g * math.sqrt(2), start, figure)))
    ratio = ti["erm_ma_per_g"] / ti["lra_ma_per_g"]
    figure = (f"TI's buzz, ERM over LRA current per g ({ti['erm_ma_per_g']:g} / "
              f"{ti['lra_ma_per_g']:g}), against the model's {datasheet.name}")
    by_ratio = _scale_to(buzz_per_g, ratio * lra_per_g, start, figure)
    estimates.append(UnbalanceEstimate(figure, ratio, "-", by_ratio, by_ratio))
    for name, duration, g, uah in ti["erm_clicks"]:
        on = click(motor, duration)
        spin_end = steady(motor, jig_network, on.final_speed / (2 * np.pi))
        # its acceleration goes as m e (the mass and the rotor are kept): scale it
        a_rms = float(spin_end.amplitude(sensor)) / math.sqrt(2) / STANDARD_GRAVITY
        per_g = on.charge / 3.6e-3 / a_rms            # µAh per g (rms) at the motor's m e
        me_rms = motor.unbalance * per_g / (uah / g)
        estimates.append(UnbalanceEstimate(
            f"TI's {name} click ({1e3 * duration:g} ms, {uah:g} µAh at {g:g} g)",
            uah / g, "µAh/g", me_rms, me_rms / math.sqrt(2)))
    rms = np.array([e.rms for e in estimates])
    both = np.concatenate([rms, [e.peak for e in estimates]])
    central = float(np.exp(np.mean(np.log(rms))))
    return UnbalanceCalibration(motor=motor.with_unbalance(central), estimates=tuple(estimates),
                                central=central, low=float(both.min()), high=float(both.max()),
                                jig=jig_network.name, battery=float(battery),
                                lra_per_g=lra_per_g)


_CALIBRATED = {}


def calibrated() -> dict:
    """:data:`DEV_3408E03` (its nominal counterweight's mass and inertia) at the
    unbalance :func:`calibrate_unbalance` fits by default, and at either end of
    its interval: ``{"calibrated": ERM, "low": ERM, "high": ERM}`` (computed once)."""
    if not _CALIBRATED:
        _CALIBRATED.update(calibrate_unbalance().motors())
    return dict(_CALIBRATED)
