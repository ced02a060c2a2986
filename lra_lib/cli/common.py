"""What every ``lra`` subcommand shares: argument types, the model it runs, progress.

This module imports only NumPy-level parts of the library, so that building
the parser (``lra --help``) starts fast; each subcommand imports what it
computes with inside its ``run``.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import time
from dataclasses import dataclass, field

from ..elements.parameters import LRAParameters, parse_number

__all__ = ["Parser", "Setup", "UsageError", "ACTUATOR_NAMES", "add_common", "add_drive",
           "add_frequency", "drive_of", "frequency_of", "driven", "Driven", "setup_of",
           "finite", "positive", "count", "fraction", "memory_bytes", "Progress", "say",
           "stroke_limit_json", "warn_stroke", "deprecated_options"]

#: The actuator presets, by name (:data:`lra_lib.analysis.actuators.ACTUATORS`; a test
#: keeps the two equal, so that the parser need not import the identification).
ACTUATOR_NAMES = ("draft", "g1040003d")
#: The drives and their units.
DRIVE_UNITS = {"force": "N", "current": "A", "voltage": "V"}


class UsageError(ValueError):
    """A command line that asks for something that does not apply (one line, exit 2)."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit 2, and that reads
    a negative number in scientific notation (``--target -1e-7``) as a value, to
    refuse it by its own rule, not as an unknown option."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def say(text):
    """A line of progress or a note on stderr."""
    print(text, file=sys.stderr, flush=True)


# ----------------------------------------------------------------- argument types
def finite(text):
    try:
        value = parse_number(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not finite")
    return value


def positive(text):
    value = finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return value


def count(text):
    try:
        value = int(text) if re.fullmatch(r"\s*\+?\d+\s*", text, re.ASCII) else None
    except ValueError:
        value = None
    if value is None:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return value


def add_sample_options(parser, default_n: int, points: str = "are evaluated"):
    """``--n`` (a Sobol' sample's base size) and ``--seed``, for the commands that
    sample the sources' ranges (``lra sensitivity``, ``lra answers``)."""
    parser.add_argument("--n", type=count, default=default_n,
                        help=f"base sample size, a power of two; n (d + 2) points {points} "
                             f"(default {default_n})")
    parser.add_argument("--seed", type=int, default=0, help="seed (default 0)")


def memory_bytes(text):
    units = {"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "kib": 2**10, "mib": 2**20,
             "gib": 2**30}
    t = text.strip().lower()
    digits = t.rstrip("abcdefghijklmnopqrstuvwxyz")
    unit = t[len(digits):]
    if unit not in units:
        raise argparse.ArgumentTypeError(f"{text!r}: the unit must be one of B, kB, MB, GB, "
                                         f"KiB, MiB, GiB")
    return positive(digits) * units[unit]


#: The drive frequencies a command takes: far outside, the powers (which go as
#: the frequency squared) or the samples of a period leave double precision. [Hz]
FREQUENCY_RANGE = (1e-3, 1e9)


def frequency(text):
    """A drive frequency [Hz], within :data:`FREQUENCY_RANGE`."""
    value = positive(text)
    low, high = FREQUENCY_RANGE
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"{text!r} Hz is outside {low:g} Hz to 1 GHz, the "
                                         f"frequencies the model is computed at")
    return value


def ratio(text):
    """A drive frequency's ratio to f_n, from 10^-6 to 10^6."""
    value = positive(text)
    if not 1e-6 <= value <= 1e6:
        raise argparse.ArgumentTypeError(f"{text!r} is outside 0.000001 to 1,000,000 times "
                                         f"f_n")
    return value


def fraction(text):
    value = finite(text)
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be in (0, 1]")
    return value


# ------------------------------------------------------------------- the options
def network_names():
    from ..elements.networks import NETWORKS

    return tuple(NETWORKS)


def network_choice(text):
    """A shipped network's name or a network file's path."""
    if text in network_names() or text.endswith(".toml"):
        return text
    raise argparse.ArgumentTypeError(
        f"invalid choice: {text!r} (choose from {', '.join(network_names())}, or give a "
        f"network file NAME.toml)")


def actuator_choice(text):
    """A shipped actuator preset's name or an actuator file's path."""
    if text in ACTUATOR_NAMES or text.endswith(".toml"):
        return text
    raise argparse.ArgumentTypeError(
        f"invalid choice: {text!r} (choose from {', '.join(ACTUATOR_NAMES)}, or give an "
        f"actuator file NAME.toml)")


def add_common(parser, network=True, actuator=True, zeta=True, example="m2=0.18",
               names=None, values="case.m=0.3, skin_damper.b=5, coil.bl=1.2"):
    """``--network``, ``--actuator``, ``--set``, ``--zeta`` and ``--json``, as they apply.

    An option that does not apply to a command is not offered; where earlier
    versions offered it, it is still accepted, hidden, with a deprecation note
    (:data:`DEPRECATED`). ``network="own"``: the command adds its own ``--network``.
    ``example``, ``names`` and ``values`` are what ``--set``'s help shows (the
    phones' by default; the jig's for ``lra jig``).
    """
    if network == "own":
        pass                                     # the command adds its own
    elif network:
        parser.add_argument("--network", type=network_choice, default="draft",
                            metavar="NAME|FILE.toml",
                            help="the model: a shipped network (" + ", ".join(network_names())
                                 + "; default: draft) or a network file (.toml, see the "
                                   "README)")
    else:
        parser.add_argument("--network", dest="deprecated_network", help=argparse.SUPPRESS)
    if actuator:
        parser.add_argument("--actuator", type=actuator_choice, metavar="NAME|FILE.toml",
                            help="the LRA: draft (the draft's), g1040003d (a real 10 mm coin "
                                 "LRA, identified from its datasheet) or an actuator file "
                                 "FILE.toml (see the README); --set applies on top "
                                 "(default: draft; a network file keeps its own values)")
    else:
        parser.add_argument("--actuator", dest="deprecated_actuator", type=actuator_choice,
                            help=argparse.SUPPRESS)
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help=f"override a parameter in SI units: the network's (e.g. "
                             f"{example}; names: "
                             + ", ".join(names or LRAParameters.field_names())
                             + f") or any element's value NAME.FIELD (e.g. {values}); a name "
                               f"the network does not use is refused; repeatable")
    if zeta:
        parser.add_argument("--zeta", type=finite,
                            help="LRA damping ratio of a shipped network (default: the "
                                 "actuator's, 0.01 for the draft's LRA, 0.0894 for the "
                                 "G1040003D)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


#: What each drive option's number is. A datasheet rates an LRA's drive in
#: V rms, so ``--voltage`` is the sine's rms (its peak is sqrt(2) times it);
#: the draft's force and a current are amplitudes (peaks).
DRIVE_MEANINGS = {"force": "amplitude (peak) [N]", "current": "amplitude (peak) [A]",
                  "voltage": "rms, as a datasheet rates it [V rms; the peak is 1.414 times "
                             "it; a rectangular pulse's level is the number itself]"}


def _default_text(default):
    name, value = default
    if name == "voltage":
        return f"{value:g} V rms"
    return f"{value:g} {DRIVE_UNITS[name]} ({name} amplitude)"


def add_drive(parser, default):
    group = parser.add_mutually_exclusive_group()
    for name, unit in DRIVE_UNITS.items():
        group.add_argument(f"--{name}", type=positive,
                           metavar=f"{unit}_RMS" if name == "voltage" else unit,
                           help=f"drive with a {name}: its {DRIVE_MEANINGS[name]}"
                                + (f" (default: {_default_text(default)}; a network file's "
                                   f"own drive, 1 V rms with a coil)"
                                   if name == default[0] else ""))
    group.add_argument("--voltage-peak", type=positive, metavar="V",
                       help="drive with a voltage of this amplitude (peak) [V]")
    parser.set_defaults(drive_default=default)


#: The drive amplitudes double precision can square: powers scale with the
#: amplitude squared. [N, A or V]
AMPLITUDE_RANGE = (1e-150, 1e150)


def drive_of(args, setup=None, waveform: str = "sine"):
    """The drive chosen on the command line: (name, amplitude).

    ``--voltage`` is the sine's rms (the amplitude returned is its peak,
    sqrt(2) times it; for ``waveform="pulse"`` the pulse's level is the
    number given); ``--voltage-peak``, ``--force`` and ``--current`` are
    amplitudes. Without a drive option: the command's default for a shipped
    network, and a network file's own drive (a voltage with a coil) at 1 V
    rms or 1 of its unit.

    Raises
    ------
    UsageError
        For an amplitude whose square over- or underflows double precision.
    """
    rms = math.sqrt(2.0) if waveform == "sine" else 1.0
    for option in (*DRIVE_UNITS, "voltage_peak"):
        value = getattr(args, option, None)
        if value is not None:
            name = "voltage" if option == "voltage_peak" else option
            low, high = AMPLITUDE_RANGE
            if not low <= value <= high:
                flag = option.replace("_", "-")
                raise UsageError(f"--{flag} {value:g} {DRIVE_UNITS[name]}: its powers (the "
                                 f"amplitude squared) {'under' if value < low else 'over'}flow "
                                 f"double precision; the model is linear: compute at 1 "
                                 f"{DRIVE_UNITS[name]} and scale powers by the amplitude "
                                 f"squared, displacements by the amplitude")
            return name, value * rms if option == "voltage" else value
    if setup is not None and setup.builder.source != "shipped":
        drive = setup.builder.default_drive
        return drive, rms if drive == "voltage" else 1.0
    name, value = args.drive_default
    return name, value * rms if name == "voltage" else value


def voltage_rms(system, amplitude, waveform: str = "sine"):
    """The drive's rms voltage for a voltage-driven sine (else None). [V rms]"""
    if system.input != "voltage" or waveform != "sine":
        return None
    return amplitude / math.sqrt(2.0)


def add_frequency(parser):
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--ratio", type=ratio,
                       help="drive frequency as a multiple of the LRA's own f_n (its mass on "
                            "its spring, the housing held fixed)")
    group.add_argument("--frequency", type=frequency, help="drive frequency [Hz]")
    group.add_argument("--at-mode", action="store_true",
                       help="drive at the LRA's mode in the coupled system, as the book's "
                            "numbers are (the default)")


@dataclass(frozen=True)
class Driven:
    """A command's model under its drive: the network, its system, the drive."""

    network: object
    system: object
    amplitude: float
    frequency: float

    waveform: str = "sine"
    actuator: str = "draft"

    def header(self) -> dict:
        """The first keys of a driven result: network, actuator, drive, amplitude (its
        peak, and for a voltage sine its rms), frequency."""
        out = {"network": self.network.name, "actuator": self.actuator,
               "drive": self.system.input,
               "amplitude": self.amplitude, "amplitude_unit": self.system.input_unit}
        rms = voltage_rms(self.system, self.amplitude, self.waveform)
        if rms is not None:
            out["voltage_rms_v"] = rms
        out["frequency_hz"] = self.frequency
        return out


def driven(args, setup, waveform: str = "sine") -> Driven:
    """The network with the command line's drive, and the drive's frequency."""
    drive, amplitude = drive_of(args, setup, waveform)
    net = setup.network(drive)
    return Driven(net, net.system(), amplitude, frequency_of(args, setup), waveform,
                  setup.actuator_name)


def frequency_of(args, setup) -> float:
    """The drive frequency the options name: ``--frequency``, ``--ratio`` times
    f_n, or the LRA's mode in the coupled system (``--at-mode``, the default:
    where the book's numbers are). [Hz]"""
    if args.frequency is not None:
        return args.frequency
    if args.ratio is not None:
        return args.ratio * float(setup.natural_frequency())
    from ..analysis.model import modes

    try:
        m = modes(setup.system("force"))
    except ValueError as exc:
        raise UsageError(f"{exc}; to drive at a frequency of your own, give --frequency HZ "
                         f"or --ratio R (times f_n)") from None
    kind = m.kind[m.lra_index]
    if kind != "oscillatory":
        import warnings

        from ..core.checks import AccuracyWarning

        warnings.warn(f"the LRA's mode is {kind} here (a real eigenvalue, damping ratio "
                      f"{m.lra_damping_ratio:.3g}): it has no resonance to drive at, and "
                      f"{m.lra_frequency_hz:.5g} Hz, its |eigenvalue| / 2 pi, is not one; give "
                      f"--frequency HZ or --ratio R", AccuracyWarning)
    return m.lra_frequency_hz


# ----------------------------------------------------------------------- the model
@dataclass(frozen=True)
class Setup:
    """The model a command runs: a builder and its parameters.

    Attributes
    ----------
    builder : lra_lib.elements.networks.Builder
        With ``--set``'s element values on it, and for a file with
        ``--actuator``, its actuator mapped from the parameters.
    params : LRAParameters
        The builder's parameters (the actuator preset's, then ``--set``).
    given : dict
        Every name of ``--set`` (and ``--zeta``) with its value, as given. [SI]
    actuator : str, optional
        The ``--actuator`` given (a preset's name or a file).
    """

    builder: object
    params: LRAParameters
    given: dict = field(default_factory=dict)
    actuator: str | None = None

    @property
    def actuator_name(self) -> str:
        """The actuator the result is of: the preset or file named, the draft's LRA
        for a shipped network, or a network file's own."""
        if self.actuator is not None:
            return self.actuator
        return "draft" if self.builder.source == "shipped" else "the network file's own"

    @property
    def values(self) -> dict:
        """The element values ``NAME.FIELD`` given with ``--set``. [SI]"""
        return self.builder.values

    def network(self, drive: str | None = None):
        """The network, whose system has the input ``drive`` (or its own) by default."""
        net = self.builder(self.params)
        return net if drive is None else net.with_drive(drive)

    def system(self, drive: str | None = None):
        """The network's system, with the input ``drive`` or the network's own."""
        return self.builder(self.params).system(drive)

    def natural_frequency(self):
        """The actuator's own f_n (its housing held fixed). [Hz]"""
        return self.builder.natural_frequency(self.params)

    def params_json(self, own: bool = True) -> dict:
        """Every value the result used, SI, by the names given: the network's own
        parameters (one whose every element value ``--set`` gives by its own name
        is left out: it set nothing) and the element values set; any other
        network's element values, as built (which say it whole). ``own=False``
        is kept for scripts and means the same."""
        from ..elements.networks import Settings

        values = {k: v for k, v in self.values.items()}
        return Settings(self.builder, self.params, values, {}, dict(self.given)).used()


def deprecated_options(args, network=None):
    """Notes for options that no longer apply, still accepted as before; refused as before."""
    notes = []
    given = getattr(args, "deprecated_network", None)
    if given is not None:
        fixed = network or "draft"
        if given != "draft":
            what = f"uses the {network} network" if network else "chooses its network by --case"
            raise UsageError(f"lra {args.command} {what}; leave out --network")
        notes.append(f"--network is deprecated for lra {args.command} and does nothing here "
                     f"(it runs the {fixed} network): leave it out")
    for name in (*DRIVE_UNITS, "voltage_peak"):
        if getattr(args, f"deprecated_{name}", None) is not None:
            notes.append(f"lra {args.command} --{name.replace('_', '-')} is deprecated: its "
                         f"results do not depend on the amplitude; use --drive "
                         f"{'voltage' if name == 'voltage_peak' else name}")
    if getattr(args, "deprecated_actuator", None) is not None:
        notes.append(f"--actuator is deprecated for lra {args.command}: "
                     + ("use --case g1040003d" if args.command == "sensitivity"
                        else "it applies as --set would, and will be removed"))
    return notes


def setup_of(args, network=None) -> Setup:
    """The model the command line names (``network`` fixes it, e.g. the jig's).

    Every name of ``--set`` (and ``--zeta``) is resolved by the network
    (:meth:`lra_lib.elements.networks.Builder.settings`): a name it does not
    use, two names for one value and a value out of bounds are refused.

    Raises
    ------
    UsageError
        For a malformed or repeated ``--set``, a parameter or value the
        network does not have, two names for one value, or an invalid value;
        the message names it.
    """
    from ..analysis.actuators import actuator
    from ..elements.networks import parse_settings, resolve

    builder = resolve(network or getattr(args, "network", "draft"))
    name = getattr(args, "actuator", None) or getattr(args, "deprecated_actuator", None)
    if name is not None:
        builder = builder.with_actuator_parameters()
    try:
        given, named = parse_settings(getattr(args, "set", []))
    except ValueError as exc:
        raise UsageError(f"--set: {exc}") from None
    if named is not None:
        raise UsageError("--set: choose the network with --network, not --set network=")
    zeta = getattr(args, "zeta", None)
    if zeta is not None:
        if "zeta" not in builder.parameters:
            raise UsageError(f"--zeta applies to the shipped networks (or a file with "
                             f"--actuator); for {builder.name!r} set its actuator's damper, "
                             f"NAME.b=...")
        if "zeta" in given:
            raise UsageError("zeta is given twice: --zeta and --set zeta=; give one")
        try:
            given["zeta"] = builder.parameter("zeta").check(zeta)
        except ValueError as exc:
            raise UsageError(f"--zeta: {exc}") from None
    try:
        settings = builder.settings(given, actuator(name or "draft"))
    except ValueError as exc:
        raise UsageError(f"--set: {exc}") from None
    if settings.values:
        builder = builder.with_values(settings.values)
    return Setup(builder, settings.params, given, name)


def warn_stroke(system, stroke, what: str) -> bool:
    """Warn where a result needs more stroke than the actuator has; returns the flag.

    The linear model's ratios do not depend on the drive's amplitude; its
    absolute figures (powers, energies, displacements) do: the warning says by
    how much the drive would have to shrink.
    """
    import warnings

    from ..core.checks import AccuracyWarning

    exceeds = bool(system.roles.exceeds_stroke(stroke))
    if exceeds:
        limit = float(system.roles.stroke_limit)
        stroke = float(stroke)
        warnings.warn(f"{what} is {1e3 * stroke:.3g} mm, beyond the actuator's stroke limit "
                      f"of {1e3 * limit:.3g} mm: the ratios hold, but the absolute figures "
                      f"need a drive {stroke / limit:.3g} times smaller (the model is linear)",
                      AccuracyWarning)
    return exceeds


def stroke_limit_json(system):
    """The actuator's stroke limit for a result, None where it states none. [m]"""
    limit = float(system.roles.stroke_limit)
    return limit if math.isfinite(limit) else None


class Progress:
    """Progress on stderr for work that takes more than two seconds: at most one line a second."""

    def __init__(self, what, unit="blocks"):
        self.what, self.unit = what, unit
        self.start, self.shown = time.perf_counter(), 0.0

    def __call__(self, done, total):
        now = time.perf_counter() - self.start
        if now < 2.0 or (now - self.shown < 1.0 and done < total):
            return
        self.shown = now
        say(f"{self.what}: {100 * done / total:.0f} % ({done:,}/{total:,} {self.unit}), "
            f"{now:.0f} s")
