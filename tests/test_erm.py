"""The ERM motor: its steady state against closed forms and control.forced_response,
its click against a numerical integration, and its refusals."""

import dataclasses

import control
import numpy as np
import pytest
from scipy import integrate

from lra_lib import closed_forms, erm, networks
from lra_lib.analysis.actuators import actuator
from lra_lib.elements.parameters import LRAParameters

MOTOR = erm.DEV_3408E03


@pytest.mark.parametrize("name, impedance", [("draft", closed_forms.skin_impedance_series),
                                             ("kelvin_voigt",
                                              closed_forms.skin_impedance_parallel)])
def test_case_motion_matches_the_closed_form(name, impedance):
    # the housing feels m e W^2 less the counterweight's share of its own acceleration:
    # (j W (M2 + m) + Z_skin) v = m e W^2
    p = LRAParameters()
    f = np.array([60.0, 151.0, 240.0, 400.0])
    st = erm.steady(MOTOR, networks.build(name, p), f)
    w = 2 * np.pi * f
    case = p.m2 + MOTOR.eccentric_mass     # the parallel skin's impedance has M3 in it
    v = MOTOR.unbalance * w**2 / (1j * w * case + impedance(p, f))
    np.testing.assert_allclose(st.amplitude("x_case"), np.abs(v) / w, rtol=1e-10)
    np.testing.assert_allclose(st.amplitude("stroke"), MOTOR.eccentricity, rtol=1e-12)
    # the skin takes all the vibration's power, two axes' worth
    np.testing.assert_allclose(st.skin_power, np.abs(v)**2 * impedance(p, f).real, rtol=1e-9)


def test_one_axis_against_control_forced_response():
    # the same axis as an external force m e W^2 cos(W t) on the case, case and counterweight
    # moving together, integrated by python-control from rest to its steady state
    p = LRAParameters()
    f = 151.0
    w = 2 * np.pi * f
    mc = p.m2 + MOTOR.eccentric_mass
    a = [[0, 1, 0, 0], [-p.k2 / mc, 0, p.k2 / mc, 0],
         [0, 0, 0, 1], [p.k2 / p.m3, 0, -p.k2 / p.m3, -p.b3 / p.m3]]
    sys = control.ss(a, [[0], [1 / mc], [0], [0]], np.eye(4), 0)
    t = np.arange(0, 0.4, 1 / (f * 200))
    out = control.forced_response(sys, t, MOTOR.unbalance * w**2 * np.cos(w * t))
    last = t > t[-1] - 5 / f
    st = erm.steady(MOTOR, networks.draft(p), f)
    x_case, v_skin = out.outputs[0][last], out.outputs[3][last]
    np.testing.assert_allclose(0.5 * np.ptp(x_case), st.amplitude("x_case"), rtol=1e-3)
    # the skin damper's mean power over whole periods, against one axis's share
    np.testing.assert_allclose(np.mean(p.b3 * v_skin**2), st.skin_power / 2, rtol=2e-3)


def test_power_balance_and_the_vibration_share():
    p = LRAParameters()
    st = erm.steady(MOTOR, networks.draft(p), np.array([80.0, 150.0, 300.0]))
    # the unbalance's power is what the skin's damper takes (the network's own balance)
    np.testing.assert_allclose(st.vibration_power, st.skin_power, rtol=1e-9)
    # the vibration's torque is a thousandth of the friction's or less (what click() leaves out)
    assert np.all(st.vibration_power < 1e-3 * st.friction_loss)
    # at the rated speed, the rated voltage and current come back
    rated = erm.steady(MOTOR, networks.draft(p), MOTOR.rated_speed / (2 * np.pi))
    assert rated.voltage == pytest.approx(MOTOR.rated_voltage, rel=1e-5)
    assert rated.current == pytest.approx(MOTOR.running_current, rel=1e-5)


def test_the_matched_lra_and_the_supply_ratio():
    from lra_lib.analysis.steady import steady_state

    p = actuator("g1040003d", LRAParameters())
    net = networks.draft(p)
    f = np.array([120.0, 167.0, 250.0])
    spin = erm.steady(MOTOR, net, f)
    lra = erm.matched_lra(spin, net)
    # the LRA solved afresh at the voltage the match names moves the case as the ERM does
    fresh = steady_state(net.system("voltage"), f, np.abs(lra.input))
    np.testing.assert_allclose(fresh.amplitude("x_case"), spin.amplitude("x_case"), rtol=1e-12)
    np.testing.assert_allclose(erm.supply_ratio(MOTOR, net, f), spin.supply / fresh["supply"],
                               rtol=1e-12)
    with pytest.raises(ValueError, match="no coil"):
        erm.matched_lra(spin, net.without(coil=None, drive="force"))


def test_current_per_g_at_the_datasheets_point():
    # the documented point's G1040003D reads 1.9 G rms on the jig at its rating: TI's measure is
    # the battery's current for that supply power, per those 1.9 g
    from lra_lib.analysis.actuators import G1040003D, G1040003D_POINT, identify
    from lra_lib.analysis.steady import steady_state

    jig = networks.jig(identify(**G1040003D_POINT)).system("voltage")
    s = steady_state(jig, G1040003D.f0, G1040003D.voltage_rms * np.sqrt(2))
    per_g = erm.current_per_g(s["supply"], s.amplitude(jig.roles.sensor_acceleration), 3.6)
    assert per_g == pytest.approx(1e3 * s["supply"] / 3.6 / G1040003D_POINT["acceleration_grms"],
                                  rel=1e-9)


def test_the_datasheet_supports_coulomb_friction():
    # the starting voltage over the resistance is within 5 % of the running current
    assert MOTOR.starting_current == pytest.approx(MOTOR.running_current, rel=0.05)


def test_click_matches_a_numerical_integration():
    k, r, j, tau_f = (MOTOR.speed_constant, MOTOR.resistance, MOTOR.rotor_inertia,
                      MOTOR.friction_torque)
    v, duration = 3.3, 0.05

    def rhs(t, y):
        omega, _ = y
        i = (v - k * omega) / r
        return [(k * i - tau_f) / j, i]

    sol = integrate.solve_ivp(rhs, (0, duration), [0.0, 0.0], rtol=1e-11, atol=1e-14)
    c = erm.click(MOTOR, duration, v)
    assert c.final_speed == pytest.approx(sol.y[0, -1], rel=1e-7)
    assert c.charge == pytest.approx(sol.y[1, -1], rel=1e-7)
    assert c.energy == pytest.approx(v * c.charge)
    # friction alone stops it: J Omega / tau_f
    assert c.coast_time == pytest.approx(j * c.final_speed / tau_f)
    # at the rated voltage it heads for the rated speed
    assert erm.click(MOTOR, 1.0).steady_speed == pytest.approx(MOTOR.rated_speed, rel=1e-12)


def test_counterweight_against_quadrature():
    r, length = 2.0e-3, 3.0e-3
    mass, ecc, inertia = erm.counterweight(r, length)
    # a half-disc y >= 0 of radius r, extruded along the shaft, in polar coordinates
    def over_half_disc(g):
        return integrate.dblquad(lambda rho, phi: g(rho, phi) * rho, 0, np.pi, 0, r,
                                 epsabs=0, epsrel=1e-12)[0]

    area = over_half_disc(lambda rho, phi: 1.0)
    first = over_half_disc(lambda rho, phi: rho * np.sin(phi))
    second = over_half_disc(lambda rho, phi: rho**2)
    assert mass == pytest.approx(erm.TUNGSTEN * area * length, rel=1e-10)
    assert ecc == pytest.approx(first / area, rel=1e-10)
    assert inertia == pytest.approx(erm.TUNGSTEN * second * length, rel=1e-10)


def test_rotor_network_on_the_jig():
    p = actuator("g1040003d", LRAParameters())
    jig = networks.jig(p)
    rotor = erm.rotor_network(jig, MOTOR)
    assert "lra_spring" not in [s.name for s in rotor.springs]
    assert "lra_damper" not in [d.name for d in rotor.dampers]
    assert rotor.coil is None and rotor.drive == "force"
    assert rotor.values()["lra.m"] == pytest.approx(MOTOR.eccentric_mass)
    st = erm.steady(MOTOR, jig, 150.0)
    assert st.amplitude("stroke") == pytest.approx(MOTOR.eccentricity, rel=1e-12)
    # no skin on the jig: the foam takes the vibration, and the skin's power is zero
    assert st.skin_power == 0.0
    assert st.amplitude(rotor.system().roles.sensor_acceleration) > 0


def test_refusals():
    with pytest.raises(ValueError, match="running current"):
        dataclasses.replace(MOTOR, running_current=0.2)
    with pytest.raises(ValueError, match="rated_speed_spread_rpm must be a finite number >= 0"):
        dataclasses.replace(MOTOR, rated_speed_spread_rpm=-1.0)
    with pytest.raises(ValueError, match="rated_voltage"):
        dataclasses.replace(MOTOR, rated_voltage=-1.0)
    with pytest.raises(ValueError, match="eccentricity"):
        dataclasses.replace(MOTOR, eccentricity=float("nan"))
    with pytest.raises(ValueError, match="starting voltage"):
        dataclasses.replace(MOTOR, starting_voltage=5.0)
    with pytest.raises(ValueError, match="does not start"):
        erm.click(MOTOR, 0.05, 2.0)
    with pytest.raises(ValueError, match="duration"):
        erm.click(MOTOR, 0.0)
    for voltage in (float("nan"), 1e6):
        with pytest.raises(ValueError, match="at most ten times the DEV-3408E03's rated 3.6 V"):
            erm.click(MOTOR, 0.05, voltage)
    with pytest.raises(ValueError, match="over ten times"):
        erm.steady(MOTOR, networks.draft(), 1e4)
    with pytest.raises(ValueError, match="speed"):
        erm.steady(MOTOR, networks.draft(), -5.0)
    with pytest.raises(ValueError, match="radius"):
        erm.counterweight(0.0, 1e-3)


def _jig():
    from lra_lib.analysis.actuators import G1040003D, STANDARD_GRAVITY
    from lra_lib.analysis.steady import steady_state

    jig = networks.jig(actuator("g1040003d", LRAParameters()))
    sensor = jig.system().roles.sensor_acceleration

    def g_rms(state):
        return float(state.amplitude(sensor)) / np.sqrt(2) / STANDARD_GRAVITY

    rated = steady_state(jig.system("voltage"), G1040003D.f0,
                         G1040003D.voltage_rms * np.sqrt(2))
    lra_ma_per_g = 1e3 * float(rated["supply"]) / 3.6 / g_rms(rated)
    return jig, g_rms, lra_ma_per_g


def test_the_calibrated_unbalance_reproduces_each_of_tis_figures():
    # each estimate, put back into the motor, gives its figure: recomputed here from the
    # battery's current and the jig's acceleration, not with the calibration's own helpers
    from lra_lib.analysis.actuators import TI_SLOA194A

    cal = erm.calibrate_unbalance()
    jig, g_rms, lra_ma_per_g = _jig()
    motor = erm.counterweights()["nominal"]
    buzz, ratio, *clicks = cal.estimates
    for me, scale in ((buzz.rms, 1.0), (buzz.peak, np.sqrt(2))):
        spin = erm.steady(motor.with_unbalance(me), jig, motor.rated_speed / (2 * np.pi))
        ma_per_g = 1e3 * float(spin.supply) / 3.6 / g_rms(spin)
        assert ma_per_g == pytest.approx(TI_SLOA194A["erm_ma_per_g"] * scale, rel=1e-9)
    spin = erm.steady(motor.with_unbalance(ratio.rms), jig, motor.rated_speed / (2 * np.pi))
    assert 1e3 * float(spin.supply) / 3.6 / g_rms(spin) / lra_ma_per_g == pytest.approx(
        TI_SLOA194A["erm_ma_per_g"] / TI_SLOA194A["lra_ma_per_g"], rel=1e-9)
    assert ratio.peak == ratio.rms                  # a ratio of two g's reads alike either way
    assert len(clicks) == len(TI_SLOA194A["erm_clicks"])
    for est, (_, duration, g, uah) in zip(clicks, TI_SLOA194A["erm_clicks"]):
        m = motor.with_unbalance(est.rms)
        c = erm.click(m, duration)
        end = erm.steady(m, jig, c.final_speed / (2 * np.pi))
        assert c.charge / 3.6e-3 / g_rms(end) == pytest.approx(uah / g, rel=1e-9)
        assert est.peak == pytest.approx(est.rms / np.sqrt(2), rel=1e-12)


def test_the_calibrations_central_value_and_interval():
    cal = erm.calibrate_unbalance()
    rms = np.array([e.rms for e in cal.estimates])
    peak = np.array([e.peak for e in cal.estimates])
    # the central value is the least-squares fit of log m e to every figure alike: found
    # here by scipy's solver, not by the mean the library takes
    from scipy.optimize import least_squares

    fit = least_squares(lambda x: x[0] - np.log(rms), x0=[0.0], xtol=1e-15, ftol=1e-15)
    assert cal.central == pytest.approx(np.exp(fit.x[0]), rel=1e-9)
    assert cal.low == pytest.approx(min(peak.min(), rms.min()))
    assert cal.high == pytest.approx(max(peak.max(), rms.max()))
    assert cal.low < cal.central < cal.high
    assert set(cal.residuals()) == {e.figure for e in cal.estimates}
    # the calibration keeps the counterweight's mass and the rotor's inertia
    motors = cal.motors()
    nominal = erm.counterweights()["nominal"]
    for m in motors.values():
        assert m.eccentric_mass == nominal.eccentric_mass
        assert m.rotor_inertia == nominal.rotor_inertia
    assert motors["low"].unbalance == pytest.approx(cal.low)
    assert motors["high"].unbalance == pytest.approx(cal.high)
    assert erm.calibrated()["calibrated"].unbalance == pytest.approx(cal.central)
    # so a click's charge does not depend on it
    assert erm.click(motors["low"], 0.045).charge == pytest.approx(
        erm.click(motors["high"], 0.045).charge, rel=1e-12)


def test_the_supply_ratio_goes_as_one_over_the_unbalance_squared():
    net = networks.draft(actuator("g1040003d", LRAParameters()))
    motors = erm.calibrate_unbalance().motors()
    r = {k: float(erm.supply_ratio(m, net, 170.0)) for k, m in motors.items()}
    for k in ("low", "high"):
        assert r[k] / r["calibrated"] == pytest.approx(
            (motors["calibrated"].unbalance / motors[k].unbalance) ** 2, rel=0.01)


def test_calibration_refusals():
    with pytest.raises(ValueError, match="unbalance must be finite and > 0"):
        MOTOR.with_unbalance(0.0)
    with pytest.raises(ValueError, match="unbalance must be finite and > 0"):
        MOTOR.with_unbalance(float("nan"))
    with pytest.raises(ValueError, match="battery's voltage"):
        erm.calibrate_unbalance(battery=-1.0)
    with pytest.raises(ValueError, match="battery's voltage"):
        erm.calibrate_unbalance(battery=True)
    # the draft's phone as the jig: no unbalance gives TI's figures on it, and it says so
    with pytest.raises(ValueError, match="no unbalance from .* reproduces TI's ERM buzz"):
        erm.calibrate_unbalance(jig_network=networks.draft(LRAParameters()))


def test_cheaper_band_finds_the_crossings_of_a_ratio():
    """A log-ratio piecewise linear between the grid's points crosses 1 exactly where
    the interpolation puts the band's edges."""
    f = np.arange(0.0, 10.01, 0.5)
    ratio = np.exp(1.35 - np.abs(f - 5.2))           # above 1 from 3.85 to 6.55
    inside, (low, high) = erm.cheaper_band(f, ratio)
    np.testing.assert_array_equal(inside, np.arange(8, 14))       # 4.0 to 6.5
    assert low == pytest.approx(3.85, abs=1e-12) and high == pytest.approx(6.55, abs=1e-12)
    _, edges = erm.cheaper_band(f, np.exp(5.25 - f))  # cheaper from the grid's start
    assert np.isnan(edges[0]) and edges[1] == pytest.approx(5.25, abs=1e-12)
    none, edges = erm.cheaper_band(f, np.full(f.size, 0.5))   # nowhere cheaper: no band
    assert none.size == 0 and np.all(np.isnan(edges))
    with pytest.raises(ValueError, match="finite and > 0"):
        erm.cheaper_band(f, np.where(f > 5, np.nan, 2.0))
    with pytest.raises(ValueError, match="one size"):
        erm.cheaper_band(f, ratio[:-1])


def test_a_steady_spin_reports_the_unbalance_it_spun():
    """Given an unbalance per point, the result carries it (and the case moves as it
    says: linearly in m e); without one, the motor's own."""
    net = networks.draft(LRAParameters())
    me = MOTOR.unbalance * np.array([0.5, 1.0, 2.0])
    st = erm.steady(MOTOR, net, 150.0, unbalance=me)
    np.testing.assert_allclose(st.unbalance, me, rtol=1e-12)
    x = st.amplitude("x_case")
    np.testing.assert_allclose(x / x[1], [0.5, 1.0, 2.0], rtol=1e-12)
    assert erm.steady(MOTOR, net, 150.0).unbalance == pytest.approx(MOTOR.unbalance, rel=1e-12)
