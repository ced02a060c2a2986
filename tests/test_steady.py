"""Steady state: the generic phasor solve against closed forms and python-control."""
import control
import numpy as np
import pytest

from lra_lib import LRAParameters, closed_forms, metrics, networks
from lra_lib.analysis.draft import draft_system
from lra_lib.analysis.steady import steady_state

FREQS = np.array([20.0, 140.0, 150.0, 151.667, 160.0, 400.0, 2000.0])


def draft(p=None, drive="force"):
    return networks.draft(p).system(drive)


@pytest.mark.parametrize("zeta", [0.0, 0.01, 1.0])
def test_equals_the_three_mass_closed_form(zeta):
    p = LRAParameters(zeta=zeta)
    s = steady_state(draft(p), FREQS)
    h = closed_forms.three_mass_response(p, FREQS)
    for name, hk in zip(("x_lra", "x_case", "x_skin"), h):
        np.testing.assert_allclose(s.phasor(name), hk, rtol=1e-10)


@pytest.mark.parametrize("name", list(networks.NETWORKS))
@pytest.mark.parametrize("drive", ["force", "voltage"])
def test_equals_control_frequency_response(name, drive):
    system = networks.build(name, LRAParameters(zeta=0.05)).system(drive)
    resp = control.frequency_response(system.to_control(), 2 * np.pi * FREQS)
    s = steady_state(system, FREQS)
    expected = resp.complex[:, 0, :].T
    # each state to 1e-9 of its largest value over the frequencies
    scale = np.abs(expected).max(axis=0)
    assert np.all(np.abs(s.states - expected) <= 1e-9 * scale)


def test_draft_equals_the_drafts_own_system():
    p = LRAParameters(zeta=0.05)
    resp = control.frequency_response(draft_system(p)[0], 2 * np.pi * FREQS)
    np.testing.assert_allclose(steady_state(draft(p), FREQS).states, resp.complex[:, 0, :].T,
                               rtol=1e-9)


def test_power_balance_in_steady_state():
    # Mean power: source = B1 + B3, and the skin's input equals its dissipation.
    s = steady_state(draft(LRAParameters(zeta=0.02)), FREQS)
    np.testing.assert_allclose(s["source"], s["lra_damper"] + s["skin_damper"], rtol=1e-9)
    np.testing.assert_allclose(s["skin_input"], s["skin_damper"], rtol=1e-9)
    assert np.all(s["lra_damper"] > 0) and np.all(s["skin_damper"] > 0)


def test_single_dof_limit():
    # Case immovable, no skin: |X1| = F / |K1 - w^2 M1 + j w B1|.
    p = LRAParameters(zeta=0.1, m2=1e9, k_skin=1e-9, b_skin=0.0)
    w = 2 * np.pi * FREQS
    expected = 1.0 / np.abs(p.k1 - w**2 * p.m1 + 1j * w * p.b1)
    np.testing.assert_allclose(steady_state(draft(p), FREQS).amplitude("x_lra"), expected,
                               rtol=1e-8)


def test_undamped_drive_at_the_lra_alone_needs_pivoting():
    # zeta = 0 at exactly f_n: the LRA's own row of the impedance matrix has a
    # zero pivot, yet the coupled system (its mode is at 151.67 Hz) has a
    # finite response. The solver redoes such points with partial pivoting.
    p = LRAParameters(zeta=0.0)
    s = steady_state(draft(p), np.array([p.f_n, 0.9 * p.f_n]))
    h = closed_forms.three_mass_response(p, np.array([p.f_n, 0.9 * p.f_n]))
    assert np.all(np.isfinite(s.states))
    np.testing.assert_allclose(s.phasor("x_skin"), h[2], rtol=1e-9)


def test_momentum_sets_the_gain():
    # gain = |X3/X1| from momentum alone, whatever zeta or f_n
    p = LRAParameters()
    expected = abs(closed_forms.skin_transmissibility(p, 150.0)
                   * closed_forms.case_motion_ratio(p, 150.0))
    for q in (p, p.replace(zeta=0.3), p.replace(zeta=1.0, f_n=222.0)):
        assert metrics.gain(steady_state(draft(q), 150.0)) == pytest.approx(expected, rel=1e-9)


def test_energy_efficiency_closed_form():
    p = LRAParameters()
    f = np.array([140.0, 150.0, 151.667, 160.0])[:, None]
    z = np.array([0.0005, 0.01, 0.3, 1.0])[None, :]
    batch = p.batch(zeta=z)
    s = steady_state(draft(batch), f)
    np.testing.assert_allclose(closed_forms.energy_efficiency_from_momentum(batch, f),
                               metrics.ee(s), rtol=1e-9)
    # and ee does not depend on K1 at all: f_n sweeps K1 = (2 pi f_n)^2 M1, and
    # zeta ~ 1/f_n holds B1 = 2 zeta (2 pi f_n) M1 fixed
    e = [float(metrics.ee(steady_state(draft(p.replace(f_n=fn, zeta=0.01 * 150.0 / fn)),
                                       150.0)))
         for fn in (50.0, 150.0, 300.0)]
    np.testing.assert_allclose(e, e[0], rtol=1e-9)


def test_skin_impedances():
    # The series skin seen from the case: the force the case feels per its
    # velocity, from the steady state of the draft's network; the parallel
    # (Kelvin-Voigt) skin's is B + j(w M - K/w).
    p = LRAParameters()
    s = steady_state(draft(p), FREQS)
    v2, x2, x3 = s.phasor("v_case"), s.phasor("x_case"), s.phasor("x_skin")
    force_on_skin = p.k2 * (x2 - x3)
    np.testing.assert_allclose(force_on_skin / v2, closed_forms.skin_impedance_series(p, FREQS),
                               rtol=1e-9)
    kv = steady_state(networks.kelvin_voigt(p).system(), FREQS)
    v, x = kv.phasor("v_case"), kv.phasor("x_case")
    z_parallel = (p.k2 * x + p.b3 * v) / v + 1j * 2 * np.pi * FREQS * p.m3
    np.testing.assert_allclose(z_parallel, closed_forms.skin_impedance_parallel(p, FREQS),
                               rtol=1e-9)


def test_broadcast_grid():
    f = np.geomspace(0.95, 1.05, 300)[:, None] * 150
    z = np.geomspace(0.01, 1, 200)[None, :]
    s = steady_state(draft(LRAParameters().batch(zeta=z)), f)
    assert metrics.ee(s).shape == (300, 200)
    one = steady_state(draft(LRAParameters(zeta=float(z[0, 7]))), float(f[11, 0]))
    assert metrics.ee(s)[11, 7] == pytest.approx(float(metrics.ee(one)), rel=1e-12)


def test_flows_formed_when_read_are_each_elements_mean_power():
    """Each mean power, formed on first read in any order, is its element's:
    a damper's 1/2 b |dV|^2, the coil's 1/2 R |I|^2, the supply's 1/2 Re(V conj I)."""
    p = LRAParameters(zeta=0.03)
    s = steady_state(networks.draft(p).system("voltage"), FREQS, 2.0)
    v_lra, v_case, v_skin = (s.phasor(k) for k in ("v_lra", "v_case", "v_skin"))
    current = s.phasor("current")
    expected = {"copper_loss": 0.5 * p.r_e * np.abs(current) ** 2,
                "skin_damper": 0.5 * p.b3 * np.abs(v_skin) ** 2,
                "supply": 0.5 * np.real(2.0 * np.conj(current)),
                "lra_damper": 0.5 * p.b1 * np.abs(v_lra - v_case) ** 2}
    for name in ("copper_loss", "skin_damper", "supply", "lra_damper"):   # not the order built
        np.testing.assert_allclose(s.flows[name], expected[name], rtol=1e-10)
    assert list(s.flows) == list(s.system.flows) and len(s.flows) == len(s.system.flows)
    assert "supply" in s.flows and "no_such_flow" not in s.flows
    with pytest.raises(KeyError):
        s.flows["no_such_flow"]
    # every flow formed (the rest by the balance's order), the same values again
    np.testing.assert_allclose(s["source"], s["lra_damper"] + s["skin_damper"], rtol=1e-9)
    np.testing.assert_allclose(s.flows["supply"], expected["supply"], rtol=1e-10)


@pytest.mark.parametrize("kwargs, match", [
    ({"frequency_hz": 0.0}, "frequency_hz must be finite and > 0 Hz"),
    ({"frequency_hz": np.nan}, "frequency_hz must be finite and > 0 Hz"),
    ({"frequency_hz": 150.0, "amplitude": 0.0}, "amplitude must be finite and > 0 N"),
])
def test_bad_steady_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        steady_state(draft(), **kwargs)


def test_unknown_names():
    s = steady_state(draft(), 150.0)
    with pytest.raises(KeyError, match="no state or signal 'v1'"):
        s.amplitude("v1")
    with pytest.raises(KeyError, match="no flow 'heat'"):
        s["heat"]


def test_the_operating_point_by_the_closed_form():
    # at the mode, ee of the three-mass model by hand: the skin damper's mean
    # power B3 |w X3|^2 / 2 over the actuator's f Re(conj(i w (X2 - X1))) / 2
    from lra_lib import closed_forms
    from lra_lib.analysis.operating import at_mode

    p = LRAParameters(zeta=0.03, n_contact=2)
    point = at_mode("draft", p)
    w = 2 * np.pi * point.frequency_hz
    x1, x2, x3 = closed_forms.three_mass_response(p, point.frequency_hz)
    work = 0.5 * np.real(np.conj(1j * w * (x2 - x1)))
    assert point.ee == pytest.approx(0.5 * p.b3 * abs(w * x3) ** 2 / work, rel=1e-9)
    voltage = steady_state(networks.draft(p).system("voltage"), point.frequency_hz)
    assert point.supply_to_skin_efficiency == pytest.approx(
        float(voltage["skin_damper"] / voltage["supply"]), rel=1e-12)
    # what a skin amplitude costs does not depend on the drive that makes it (linear)
    louder = steady_state(networks.draft(p).system("voltage"), point.frequency_hz, 3.0)
    assert float(metrics.supply_per_squared(louder, "x_skin")) == pytest.approx(
        float(metrics.supply_per_squared(voltage, "x_skin")), rel=1e-12)


def test_scaled_is_the_steady_state_under_a_scaled_drive():
    system = networks.draft(LRAParameters()).system("voltage")
    f = np.array([100.0, 151.0, 260.0])
    k = np.array([0.3, 2.0, 7.5])
    scaled = steady_state(system, f).scaled(k)
    fresh = steady_state(system, f, k)
    for name in ("x_case", "stroke", "current"):
        np.testing.assert_allclose(scaled.phasor(name), fresh.phasor(name), rtol=1e-12)
    for name in system.flows:
        np.testing.assert_allclose(scaled[name], fresh[name], rtol=1e-12, atol=1e-300)
    with pytest.raises(ValueError, match="finite and > 0"):
        steady_state(system, f).scaled(-1.0)
