r"""The study's answers in numbers: what the introduction and the conclusions quote.

Each chapter of the book computes its own figures and tables; this module
computes the few numbers that carry its answer, with the same library calls
and the same definitions, so that the pages that summarise the study cannot
drift from the chapters. Every number names the band or the point it holds
at: a "best" or "at most" without its band is not a result.

>>> from lra_lib.book.answers import key_numbers
>>> numbers = key_numbers()                       # the draft's parameters
>>> numbers["f_mode"].text
'151.67\xa0Hz'
>>> round(numbers["ee_resonant"].value, 5)        # a share, not a percentage
0.00125
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy import optimize

from ..analysis import closed_forms, erm, metrics, model
from ..elements import networks
from ..analysis.actuators import actuator
from ..core.formatting import sci
from ..analysis.haptics import haptic_event, haptic_events, just_perceptible_energy
from ..elements.network import Spring
from ..analysis.operating import at_mode
from ..elements.parameters import LRAParameters
from ..studies.sensitivity import FACTORS
from ..analysis.steady import steady_state

__all__ = ["Number", "HEADLINE_KEYS", "SITUATION_FACTORS", "key_ranges", "same_damper", "key_numbers", "summary_curves", "detuning_cost", "ZETA_RESONANT", "ZETA_DAMPED",
           "CLICK_BAND", "SUMMARY_ZETAS", "ERM_BAND", "ERMBand", "erm_bands"]

#: The resonant and the non-resonant LRA the study compares (the draft's). [-]
ZETA_RESONANT, ZETA_DAMPED = 0.01, 1.0
#: The band of click frequencies searched for the non-resonant LRA's cheapest
#: click, in units of f_n up to 300 Hz (the threshold curves' upper end). [-]
CLICK_BAND = (0.5, 300.0)
#: The detuning at which the cost of missing the mode is quoted. [-]
DETUNING = 0.05
#: Drive frequencies, in units of the LRA's mode, between which ee's fall is quoted. [-]
EE_BAND = (0.95, 1.05)


@dataclass(frozen=True)
class Number:
    """One number of the study's answer.

    Attributes
    ----------
    value : float
        In SI units, or a plain ratio (a share is a fraction, not a percentage).
    unit : str
        Of ``value``.
    label : str
        What it is, and where (frequency, band, drive) it holds.
    chapter : str
        The book's page that derives and shows it.
    scale, shown, digits : float, str, str
        How the page prints it: ``value * scale`` with the format ``digits``
        and the unit ``shown``.
    interval : tuple of float
        ``(low, high)`` in ``value``'s units where the number carries one, or
        ``()``.
    includes : str
        The inputs the interval spans (what it leaves out is held at its
        central value).
    """

    value: float
    unit: str
    label: str
    chapter: str
    scale: float = 1.0
    shown: str = ""
    digits: str = ".3g"
    interval: tuple = ()
    includes: str = ""

    @property
    def text(self) -> str:
        """The printed value with its unit, e.g. ``'0.125 %'``."""
        unit = self.shown if self.shown or self.scale != 1.0 else self.unit
        if self.digits.endswith("e"):       # powers of ten for people, not e-notation
            value = sci(self.value * self.scale, int(self.digits.strip(".e") or 0) + 1)
        else:
            value = format(self.value * self.scale, self.digits).replace("-", "−")
        return f"{value}\u00a0{unit}" if unit not in ("", "-") else value

    @property
    def interval_text(self) -> str:
        """The interval as printed, e.g. ``'0.54 to 4.2'``, or ``''``."""
        if not self.interval:
            return ""
        from dataclasses import replace

        low, high = (replace(self, value=v, interval=(),
                             digits=",.0f" if abs(v * self.scale) >= 100 else ".2g").text
                     for v in self.interval)
        return f"{low} to {high}"


#: The ranges a key number's spread is taken over: the hand's and the case's,
#: as sourced (:data:`lra_lib.studies.sensitivity.FACTORS`); the LRA is the design.
SITUATION_FACTORS = ("k_skin", "b_skin", "n_contact", "m2")


def key_ranges(params: LRAParameters | None = None) -> dict:
    """The spread of the headline numbers over both skins and the sourced ranges.

    For the resonant LRA (:data:`ZETA_RESONANT`) in the draft's and the
    Kelvin–Voigt hand, at every corner of the :data:`SITUATION_FACTORS`'
    sourced ranges, each at its own mode: ee and the supply-to-skin
    efficiency (each skin's under its own name, ``ee_resonant`` and
    ``ee_resonant_kv``; the G1040003D's ee, ``real_ee``, with the draft's),
    the just-perceptible 4-cycle click (grasp threshold, felt on the case),
    the supply power that the non-resonant LRA (:data:`ZETA_DAMPED`)
    needs for the same case motion there, and that an ERM needs over it
    and over the G1040003D (over the calibrated unbalance's interval too,
    :func:`lra_lib.analysis.erm.calibrated`).

    Returns
    -------
    dict of str -> (float, float)
        Key number name -> (lowest, highest), in the number's own units.
    """
    import itertools

    p = LRAParameters() if params is None else params
    corners = list(itertools.product(*[(FACTORS[k].low, FACTORS[k].high)
                                       for k in SITUATION_FACTORS]))
    columns = {k: np.array([c[i] for c in corners], dtype=float)
               for i, k in enumerate(SITUATION_FACTORS)}
    columns["n_contact"] = np.rint(columns["n_contact"])
    out = {k: [] for k in ("ee_resonant", "eta_resonant", "ee_resonant_kv", "eta_resonant_kv",
                           "click_resonant", "same_frequency_ratio", "erm_ratio",
                           "real_erm_ratio", "real_ee")}
    real = actuator("g1040003d", p)       # identified on the jig once: the hand does not enter
    for name in ("draft", "kelvin_voigt"):
        own = "" if name == "draft" else "_kv"           # a skin's own numbers, its own rows
        res = p.replace(zeta=ZETA_RESONANT).batch(**columns)
        damp = p.replace(zeta=ZETA_DAMPED).batch(**columns)
        f = model.lra_modes(networks.build(name, res).system())[0]
        out[f"ee_resonant{own}"] += list(metrics.ee(steady_state(
            networks.build(name, res).system(), f)))
        volt = networks.build(name, res).system("voltage")
        out[f"eta_resonant{own}"] += list(metrics.supply_to_skin_efficiency(
            steady_state(volt, f)))
        events = haptic_events(volt, f)
        out["click_resonant"] += list(just_perceptible_energy(events, f))
        skin = volt.roles.skin_displacement       # the headline's measure (any, at one frequency)
        cost = [metrics.supply_per_squared(steady_state(
            networks.build(name, q).system("voltage"), f), skin) for q in (damp, res)]
        out["same_frequency_ratio"] += list(cost[0] / cost[1])
        res_net, real_net = networks.build(name, res), networks.build(name, real.batch(**columns))
        f_real = model.lra_modes(real_net.system())[0]
        for motor in erm.calibrated().values():
            out["erm_ratio"] += list(erm.supply_ratio(motor, res_net, f))
            out["real_erm_ratio"] += list(erm.supply_ratio(motor, real_net, f_real))
        if name == "draft":                      # the G1040003D's ee: the draft's skin
            out["real_ee"] += list(metrics.ee(steady_state(real_net.system(), f_real)))
    return {k: (float(np.min(v)), float(np.max(v))) for k, v in out.items()}


def _draft(p, drive="force"):
    return networks.draft(p).system(drive)


def _mode(p):
    return model.modes(_draft(p)).lra_frequency_hz


def _model_numbers(p):
    f_mode = _mode(p)
    z = complex(closed_forms.skin_impedance_series(p, p.f_n))
    w = 2 * np.pi * p.f_n
    return {
        "f_mode": Number(f_mode, "Hz", "the LRA's mode in the phone", "q1_model",
                         digits=".2f"),
        "skin_resistance": Number(z.real, "N s/m", f"the skin's resistance at {p.f_n:g} Hz",
                                  "q1_model", digits=".2f"),
        "skin_reactance": Number(-z.imag, "N s/m",
                                 f"the skin's (spring-like) reactance at {p.f_n:g} Hz",
                                 "q1_model", digits=".2f"),
        "case_over_skin": Number(w * p.m2 / abs(z), "-",
                                 f"the case's inertia over the skin's impedance at {p.f_n:g} Hz",
                                 "q1_model", digits=".0f"),
    }, f_mode


def _efficiency_numbers(p, f_mode):
    res = steady_state(_draft(p.replace(zeta=ZETA_RESONANT)), f_mode)
    damp = steady_state(_draft(p.replace(zeta=ZETA_DAMPED)), f_mode)
    # ee with the LRA's spring changed and its damper kept: K1 = 0, K1/9, K1, 4 K1
    ee_k1 = []
    for factor in (0.0, 1 / 9, 1.0, 4.0):
        net = networks.draft(p.replace(zeta=ZETA_RESONANT)).without("lra_spring")
        if factor:
            net = net.extended(Spring("lra_spring", "lra", "case", factor * p.k1))
        ee_k1.append(float(metrics.ee(steady_state(net.system(), p.f_n))))
    ee_k1 = np.array(ee_k1)
    band = steady_state(_draft(p.replace(zeta=ZETA_RESONANT)), f_mode * np.array(EE_BAND))
    ee_band = metrics.ee(band)
    return {
        "ee_resonant": Number(float(metrics.ee(res)), "-",
                              f"ee at the mode, ζ = {ZETA_RESONANT:g}, the draft's skin",
                              "q2_energy_flows",
                              100.0, "%", ".3f"),
        "ee_damped": Number(float(metrics.ee(damp)), "-",
                            f"ee at the mode, ζ = {ZETA_DAMPED:g}", "q2_energy_flows",
                            100.0, "%", ".2g"),
        "ee_k1_spread": Number(float(np.ptp(ee_k1) / ee_k1.mean()), "-",
                               f"relative spread of ee at {p.f_n:g} Hz over K1 = 0 to 4 K1, "
                               "B1 fixed", "q4_experiments", digits=".0e"),
        "ee_band_ratio": Number(float(ee_band[0] / ee_band[1]), "-",
                                f"ee at {EE_BAND[0]:g} over ee at {EE_BAND[1]:g} times the mode, ζ = "
                                f"{ZETA_RESONANT:g}", "q4_experiments", digits=".3f"),
        "eo_ratio": Number(float(metrics.eo_displacement(res) / metrics.eo_displacement(damp)),
                           "-", f"skin displacement per newton at the mode, ζ = "
                           f"{ZETA_RESONANT:g} over ζ = {ZETA_DAMPED:g}", "q4_experiments",
                           digits=".0f"),
    }


def same_damper(params: LRAParameters, f_n: float) -> LRAParameters:
    """The same LRA with its resonance moved to ``f_n`` and its mechanical damper
    B1 = 2 zeta sqrt(K1 M1) kept: the fair non-resonant comparison (a wideband
    voice-coil actuator when f_n is far below the band). [-]"""
    return params.replace(f_n=float(f_n), zeta=params.zeta * params.f_n / float(f_n))


def _supply_numbers(p, f_mode):
    res_v = steady_state(_draft(p.replace(zeta=ZETA_RESONANT), "voltage"), f_mode)
    damp_v = steady_state(_draft(p.replace(zeta=ZETA_DAMPED), "voltage"), f_mode)
    low_loss_v = steady_state(_draft(same_damper(p.replace(zeta=ZETA_RESONANT), 50.0),
                                     "voltage"), f_mode)
    # a wideband voice-coil actuator: the same motor and damper, no spring to speak of
    vca_v = steady_state(_draft(same_damper(p.replace(zeta=ZETA_RESONANT), 1.0), "voltage"),
                         f_mode)

    def cost(st):
        return float(st["supply"] / st.amplitude("x_skin") ** 2)

    resonant_v = _draft(p.replace(zeta=ZETA_RESONANT), "voltage")
    f_scan = f_mode * np.linspace(0.9, 1.1, 401)
    eta_scan = metrics.supply_to_skin_efficiency(steady_state(resonant_v, f_scan))
    # the peak itself, refined between the scan's neighbours of its largest point
    k = int(np.clip(np.argmax(eta_scan), 1, f_scan.size - 2))
    f_peak = optimize.minimize_scalar(
        lambda f: -float(metrics.supply_to_skin_efficiency(steady_state(resonant_v, f))),
        bounds=(f_scan[k - 1], f_scan[k + 1]), method="bounded",
        options={"xatol": 1e-9 * f_mode}).x
    detuned = {name: float(detuning_cost(p, name, DETUNING)[0])
               for name in ("draft", "g1040003d")}
    return {
        "eta_resonant": Number(float(metrics.supply_to_skin_efficiency(res_v)), "-",
                               f"supply to skin at the mode, ζ = {ZETA_RESONANT:g}, voltage "
                               "drive, the draft's skin", "battery_view", 100.0, "%", ".3f"),
        "eta_peak_offset": Number(float(f_peak / f_mode - 1), "-",
                                  "where the supply-to-skin efficiency peaks, relative to the "
                                  "mode", "battery_view", 100.0, "%", ".1e"),
        "same_frequency_ratio": Number(cost(damp_v) / cost(res_v), "-",
                                       f"supply power for the same skin displacement at the "
                                       f"mode, ζ = {ZETA_DAMPED:g} over ζ = {ZETA_RESONANT:g}",
                                       "battery_view", digits=",.0f"),
        "low_loss_ratio": Number(cost(low_loss_v) / cost(res_v), "-",
                                 "supply power for the same skin displacement at the mode, "
                                 "the resonant LRA's damper B1 with the resonance moved to "
                                 "50 Hz over the resonant LRA",
                                 "battery_view", digits=",.0f"),
        "erm_ratio": _erm_number(networks.draft(p.replace(zeta=ZETA_RESONANT)), f_mode,
                                 f"the supply power of an ERM ({erm.DEV_3408E03.name}, its "
                                 "unbalance calibrated) spinning at the mode over the "
                                 "resonant LRA's for the same case motion along one axis",
                                 ",.0f"),
        "vca_ratio": Number(cost(vca_v) / cost(res_v), "-",
                            "supply power for the same skin displacement at the mode, a "
                            "wideband voice-coil actuator (the same motor and damper B1, no "
                            "spring to speak of: f_n = 1 Hz) over the resonant LRA",
                            "battery_view",
                            digits=",.0f"),
        "detuning_draft": Number(detuned["draft"], "-",
                                 f"supply power for the same skin displacement "
                                 f"{100 * DETUNING:g} % above the mode, over that at it, "
                                 "the draft's LRA", "battery_view", digits=".1f"),
        "detuning_real": Number(detuned["g1040003d"], "-",
                                f"supply power for the same skin displacement "
                                f"{100 * DETUNING:g} % above the mode, over that at it, "
                                "the G1040003D", "battery_view", digits=".2f"),
    }


def _erm_number(network, frequency_hz, label, digits):
    """An ERM's supply power over the network's LRA's, at the calibrated unbalance and
    over its interval (:func:`lra_lib.analysis.erm.calibrated`)."""
    motors = erm.calibrated()
    ratio = {k: float(erm.supply_ratio(m, network, frequency_hz)) for k, m in motors.items()}
    return Number(ratio["calibrated"], "-", label, "battery_view", digits=digits,
                  interval=(min(ratio.values()), max(ratio.values())),
                  includes="the ERM's unbalance over its calibration's interval (TI's "
                           "measured ERMs, g read as rms or peak)")


#: The drive frequencies over which the LRAs are compared with the ERM, in units
#: of f_n, and the grid's points (the battery view's figure). [-]
ERM_BAND, ERM_BAND_POINTS = (0.5, 2.0), 151


class ERMBand(NamedTuple):
    """Where an LRA needs less supply power than the calibrated ERM (:func:`erm_bands`)."""

    #: The LRA's own mode in the phone. [Hz]
    mode_hz: float
    #: The grid compared on. [Hz]
    frequency_hz: np.ndarray
    #: The grid's indices where the LRA is the cheaper (:func:`lra_lib.analysis.erm.cheaper_band`).
    inside: np.ndarray
    #: The band's edges; NaN where it reaches the grid's end or is empty. [Hz]
    edges: tuple


def erm_bands(p: LRAParameters | None = None, phone=None) -> dict:
    """Where each LRA (the resonant LRA, the G1040003D) needs less supply power than the
    calibrated ERM for the same case motion along one axis, across :data:`ERM_BAND`.

    Parameters
    ----------
    p : LRAParameters, optional
        The study's (the draft's by default).
    phone : callable, optional
        Parameters -> the phone's network (``networks.draft`` by default).

    Returns
    -------
    dict of str -> ERMBand
        ``"resonant LRA"`` and ``"G1040003D"``.
    """
    p = LRAParameters() if p is None else p
    phone = networks.draft if phone is None else phone
    frequency = np.linspace(*ERM_BAND, ERM_BAND_POINTS) * p.f_n
    spin = erm.steady(erm.calibrated()["calibrated"], phone(p), frequency)
    out = {}
    for name, q in (("resonant LRA", p.replace(zeta=ZETA_RESONANT)),
                    ("G1040003D", actuator("g1040003d", p))):
        net = phone(q)
        ratio = spin.supply / erm.matched_lra(spin, net)["supply"]
        inside, edges = erm.cheaper_band(frequency, ratio)
        out[name] = ERMBand(model.modes(net.system()).lra_frequency_hz, frequency, inside,
                            edges)
    return out


def detuning_cost(p: LRAParameters, name: str, detuning) -> tuple[np.ndarray, float]:
    """What missing the mode costs an actuator in the phone, under a voltage drive.

    Parameters
    ----------
    p : LRAParameters
        The phone and the hand; the actuator's own values come from ``name``.
    name : str
        An actuator preset (:data:`lra_lib.analysis.actuators.ACTUATORS`).
    detuning : array_like
        Drive frequencies relative to the LRA's mode, minus 1 (0.05: 5 % above). [-]

    Returns
    -------
    cost : ndarray
        Supply power for the same skin displacement, over that at the mode. [-]
    q_total : float
        The mode's total quality factor, 1 / (2 ζ'), coil included. [-]
    """
    system = _draft(actuator(name, p), "voltage")
    mode = model.modes(system)
    f0 = mode.lra_frequency_hz
    shifted = steady_state(system, f0 * (1 + np.asarray(detuning, dtype=float)))
    at = steady_state(system, f0)
    cost = (shifted["supply"] / shifted.amplitude("x_skin") ** 2) \
        / (at["supply"] / at.amplitude("x_skin") ** 2)
    return np.asarray(cost), 1 / (2 * mode.lra_damping_ratio)


#: The key numbers the introduction's table gives; the conclusions list the rest.
HEADLINE_KEYS = ("f_mode", "ee_resonant", "ee_resonant_kv", "ee_damped", "eta_resonant",
                 "eta_resonant_kv", "same_frequency_ratio", "vca_ratio", "erm_ratio",
                 "real_erm_ratio",
                 "low_loss_ratio", "detuning_draft", "click_resonant", "click_damped",
                 "real_ee", "parallel_over_series")

#: The detection thresholds in words, where a table first names them.
THRESHOLD_WORDS = {"grasp": "grasp threshold, a lower bound on the least vibration a "
                            "hand holding an object feels",
                   "contactor": "contactor threshold: the least vibration a fingertip "
                                "feels on a large probe"}


def _click_numbers(p, f_mode, condition="grasp"):
    def just(z, fc):
        event = haptic_event(_draft(p.replace(zeta=z), "voltage"), fc)
        return just_perceptible_energy(event, fc, condition)

    band = np.geomspace(CLICK_BAND[0] * p.f_n, CLICK_BAND[1], 25)
    resonant = just(ZETA_RESONANT, f_mode)
    damped = np.array([just(ZETA_DAMPED, fc) for fc in band])
    where = f"{band[0]:.0f}–{band[-1]:.0f} Hz"
    return {
        "click_resonant": Number(resonant, "J",
                                 f"supply energy of a just-perceptible 4-cycle click at the "
                                 f"mode, ζ = {ZETA_RESONANT:g} ({THRESHOLD_WORDS[condition]})",
                                 "battery_view", 1e6, "µJ", ".2g"),
        "click_damped": Number(float(damped.min()), "J",
                               f"the cheapest just-perceptible 4-cycle click for "
                               f"ζ = {ZETA_DAMPED:g}, over {where}",
                               "battery_view", 1e6, "µJ", ".2g"),
        "click_damped_hz": Number(float(band[np.argmin(damped)]), "Hz",
                                  f"where the cheapest just-perceptible 4-cycle click for "
                                  f"ζ = {ZETA_DAMPED:g} lies, over {where}", "battery_view",
                                  digits=".0f"),
    }


def _real_numbers(p):
    point = at_mode("draft", actuator("g1040003d", p))
    return {
        "real_ee": Number(point.ee, "-", "ee of the G1040003D at its mode in the phone",
                          "real_lra", 100.0, "%", ".4f"),
        "real_eta": Number(point.supply_to_skin_efficiency, "-",
                           "supply to skin of the G1040003D at its mode", "real_lra",
                           100.0, "%", ".4f"),
        "real_erm_ratio": _erm_number(
            networks.draft(actuator("g1040003d", p)), point.frequency_hz,
            f"the supply power of the ERM ({erm.DEV_3408E03.name}, its unbalance calibrated) "
            "over the G1040003D's for the same case motion, at the G1040003D's mode in the "
            "phone", ".2f"),
    }


def _hand_numbers(p):
    points = {name: at_mode(name, p.replace(zeta=ZETA_RESONANT))
              for name in ("draft", "kelvin_voigt")}

    def kv_cost(z):
        """Supply power per squared skin motion, Kelvin-Voigt skin, at its resonant mode."""
        kv = networks.kelvin_voigt(p.replace(zeta=z)).system("voltage")
        return float(metrics.supply_per_squared(steady_state(
            kv, points["kelvin_voigt"].frequency_hz), kv.roles.skin_displacement))

    rows = {name: at_mode(name, p).ee for name in ("draft", "kelvin_voigt")}
    k_high = FACTORS["k_skin"].high                    # the sourced range's stiff end
    return {
        "ee_resonant_kv": Number(points["kelvin_voigt"].ee, "-",
                                 f"ee at the mode, ζ = {ZETA_RESONANT:g}, the Kelvin–Voigt "
                                 f"skin (which measured fingertips favour)", "hands",
                                 100.0, "%", ".2f"),
        "same_frequency_ratio_kv": Number(kv_cost(ZETA_DAMPED) / kv_cost(ZETA_RESONANT), "-",
                                          f"supply power for the same skin displacement at "
                                          f"the mode, ζ = {ZETA_DAMPED:g} over ζ = "
                                          f"{ZETA_RESONANT:g}, the Kelvin–Voigt skin", "hands",
                                          digits=",.0f"),
        "eta_resonant_kv": Number(points["kelvin_voigt"].supply_to_skin_efficiency, "-",
                                  f"supply to skin at the mode, ζ = {ZETA_RESONANT:g}, the "
                                  f"Kelvin–Voigt skin", "hands", 100.0, "%", ".2f"),
        "parallel_over_series": Number(rows["kelvin_voigt"] / rows["draft"], "-",
                                       "ee at the mode, the Kelvin–Voigt skin (spring and "
                                       "damper in parallel) over the draft's (in series)",
                                       "hands", digits=".0f"),
        "ee_stiff_skin": Number(at_mode("draft", p.replace(k_skin=k_high)).ee, "-",
                                f"ee at the mode with K_skin = {k_high:g} N/m per contact",
                                "hands", 100.0, "%", ".2f"),
    }


def key_numbers(params: LRAParameters | None = None) -> dict[str, Number]:
    """The numbers that carry the study's answer, for ``params``.

    Parameters
    ----------
    params : LRAParameters, optional
        The study's parameters; the draft's Table 1 by default. The damping
        ratio is set to :data:`ZETA_RESONANT` and :data:`ZETA_DAMPED` where
        the two LRAs are compared.

    Returns
    -------
    dict of str -> Number
        In the order of the book's chapters.
    """
    p = LRAParameters() if params is None else params
    out, f_mode = _model_numbers(p)
    out.update(_efficiency_numbers(p, f_mode))
    out.update(_supply_numbers(p, f_mode))
    out.update(_click_numbers(p, f_mode))
    out.update(_real_numbers(p))
    out.update(_hand_numbers(p))
    return out


#: The damping ratios of the summary figure: resonant, intermediate, not resonant. [-]
SUMMARY_ZETAS = (0.01, 0.1, 1.0)


def summary_curves(params: LRAParameters | None = None, zetas=SUMMARY_ZETAS,
                   band=(75.0, 300.0), condition: str = "grasp") -> dict:
    """The study's answer as curves against the drive frequency.

    For each damping ratio: ee (force drive) and the supply-to-skin
    efficiency (voltage drive) in the steady state, and the supply energy of
    a just-perceptible 4-cycle click (voltage drive, ``condition``
    threshold, scaled by its vibration envelope), over ``band`` [Hz].

    Returns
    -------
    dict
        ``frequency`` [Hz] and ``click_frequency`` [Hz]; ``ee``,
        ``supply_to_skin_efficiency`` [-] and ``click_energy`` [J], each a
        dict zeta -> array; ``efficiency_limit``, zeta -> the transducer's
        ceiling on the supply-to-skin efficiency [-]; ``mode_hz``, the LRA's
        mode [Hz].
    """
    p = LRAParameters() if params is None else params
    f = np.geomspace(band[0], band[1], 600)
    fc = np.geomspace(band[0], band[1], 41)
    out = {"frequency": f, "click_frequency": fc, "mode_hz": _mode(p), "zetas": tuple(zetas),
           "ee": {}, "supply_to_skin_efficiency": {}, "click_energy": {},
           "efficiency_limit": {}}
    for z in zetas:
        q = p.replace(zeta=z)
        out["ee"][z] = metrics.ee(steady_state(_draft(q), f))
        voltage = _draft(q, "voltage")
        out["supply_to_skin_efficiency"][z] = metrics.supply_to_skin_efficiency(
            steady_state(voltage, f))
        out["efficiency_limit"][z] = float(metrics.efficiency_limit(voltage))
        system = networks.draft(q.batch(f_n=np.full(fc.size, q.f_n))).system("voltage")
        events = haptic_events(system, fc)
        out["click_energy"][z] = just_perceptible_energy(events, fc, condition)
    return out
