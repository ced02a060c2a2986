"""The coil: voltage and current drive, electrical ledger and steady state."""
import control
import numpy as np
import pytest

from lra_lib import LRAParameters, drives, model
from lra_lib.electrical import (electrical_ledger, electrical_steady_state,
                                motional_impedance, voltage_drive_matrices)
from lra_lib.ledger import energy_ledger
from lra_lib.simulate import simulate
from lra_lib.steady import steady_state

FREQS = np.array([60.0, 140.0, 150.0, 151.667, 170.0, 400.0])


def test_voltage_model_equals_coil_fed_back_through_control():
    # Independent construction with python-control: the coil's admittance
    # 1/(L s + R) takes V - e; its current gives f = Bl i on the mechanics;
    # the back-EMF e = Bl (v2 - v1) is fed back.
    p = LRAParameters(zeta=0.05)
    mech = model.state_space(p)                                 # f -> 6 states
    rel_velocity = control.ss([], [], [], [[0, -1, 0, 1, 0, 0]])   # states -> v2 - v1
    coil = control.tf([1.0], [p.l_e, p.r_e])                   # (V - e) -> i
    open_loop = p.bl * mech * coil                               # (V - e) -> states
    closed = control.feedback(open_loop, p.bl * rel_velocity, sign=-1)
    a, b = voltage_drive_matrices(p)
    ours = control.ss(a, b, np.eye(7)[:6], np.zeros((6, 1)))
    w = 2 * np.pi * FREQS
    np.testing.assert_allclose(control.frequency_response(ours, w).complex,
                               control.frequency_response(closed, w).complex, rtol=1e-8)


@pytest.mark.parametrize("zeta", [0.01, 1.0])
def test_current_drive_reproduces_the_mechanical_model(zeta):
    p = LRAParameters(zeta=zeta, bl=2.5)
    s_force = steady_state(p, FREQS, force=2.5 * 0.4)
    s_coil = electrical_steady_state(p, FREQS, "current", amplitude=0.4).mechanical
    for name in ("source_power", "lra_damper_power", "skin_damper_power", "x1", "x3"):
        np.testing.assert_allclose(getattr(s_coil, name), getattr(s_force, name), rtol=1e-12)
    # and the voltage drive that needs exactly that current gives the same motion
    z_v = electrical_steady_state(p, FREQS, "current", 0.4).voltage
    for k, f in enumerate(FREQS):
        s_v = electrical_steady_state(p, f, "voltage", amplitude=abs(z_v[k]))
        np.testing.assert_allclose(abs(s_v.current), 0.4, rtol=1e-12)
        assert float(s_v.mechanical.skin_damper_power) == pytest.approx(
            float(s_force.skin_damper_power[k]), rel=1e-10)


def test_steady_power_balance():
    s = electrical_steady_state(LRAParameters(), FREQS, "voltage", amplitude=2.0)
    np.testing.assert_allclose(s.residual_power, 0, atol=1e-12 * s.supply_power.max())
    np.testing.assert_allclose(s.supply_power, s.copper_loss_power + s.mechanical_power,
                               rtol=1e-10)


def test_single_dof_motional_resistance():
    # Case immovable, no skin: R_mot = Bl^2 b / (b^2 + (m w - k/w)^2) and the
    # electrical-to-mechanical efficiency is R_mot / (R_mot + R_e).
    p = LRAParameters(zeta=0.05, m2=1e9, k_skin=1e-9, b_skin=0.0, bl=1.3, r_e=11.0)
    w = 2 * np.pi * FREQS
    b, m, k = p.b1, p.m1, p.k1
    r_mot = p.bl**2 * b / (b**2 + (m * w - k / w) ** 2)
    np.testing.assert_allclose(np.real(motional_impedance(p, FREQS)), r_mot, rtol=1e-6)
    for mode in ("current", "voltage"):
        eta = electrical_steady_state(p, FREQS, mode).supply_to_mechanical_efficiency
        np.testing.assert_allclose(eta, r_mot / (r_mot + p.r_e), rtol=1e-6)


@pytest.mark.parametrize("zeta", [0.01, 0.3, 1.0])
@pytest.mark.parametrize("drive", ["sine", "pulse"])
def test_voltage_ledger_closes(zeta, drive, draft_grid):
    p = LRAParameters(zeta=zeta)
    traj = simulate(p, draft_grid, drives.make_drive(drive, draft_grid, 150.0, 2.0),
                    drive_mode="voltage")
    led = electrical_ledger(traj)
    assert led.relative_residual < 1e-9
    assert led.copper_loss > 0 and led.mechanical.lra_damper > 0
    assert 0 < led.supply_to_skin_efficiency < led.supply_to_mechanical_efficiency < 1


def test_current_ledger_supply_adds_up(draft_grid):
    p = LRAParameters()
    traj = simulate(p, draft_grid, drives.sine(draft_grid, 150.0))
    led = electrical_ledger(traj)
    mech = energy_ledger(traj)
    assert led.mechanical.source == mech.source
    assert led.supply == pytest.approx(led.copper_loss + led.magnetic_change + mech.source,
                                       rel=1e-14)
    assert abs(led.residual) < 1e-9 * led.supply


def test_voltage_time_domain_equals_steady_state():
    # Whole periods after the transient (125 Hz, 80 samples per period). The
    # mechanical powers see the held voltage's fundamental, sinc^2(f h) of the
    # sine's; the coil's copper loss also sees the hold's images (about
    # (w h)^4 of the power), hence its looser tolerance.
    p = LRAParameters(zeta=0.05)
    f, dt = 125.0, 1e-4
    t = drives.time_grid(400 / f + dt / 2, dt)
    led = electrical_ledger(simulate(p, t, drives.sine(t, f, 2.0), drive_mode="voltage"))
    s = electrical_steady_state(p, f, "voltage", 2.0)
    hold = np.sinc(f * dt) ** 4
    T = led.mechanical.duration
    assert led.mechanical.skin_damper / T == pytest.approx(
        hold * float(s.mechanical.skin_damper_power), rel=1e-7)
    assert led.supply / T == pytest.approx(float(s.supply_power), rel=2e-3)
    assert led.copper_loss / T == pytest.approx(hold * float(s.copper_loss_power), rel=1e-4)


def test_voltage_trajectory_states():
    p = LRAParameters()
    t = drives.time_grid(0.01)
    traj = simulate(p, t, drives.sine(t, 150.0), drive_mode="voltage")
    assert traj.x.shape == (len(t), 7) and traj.state_names[-1] == "i"
    np.testing.assert_array_equal(traj["i"], traj.x[:, 6])
    with pytest.raises(KeyError, match="no state 'q'"):
        traj["q"]


@pytest.mark.parametrize("kwargs, match", [
    ({"drive_mode": "power"}, "drive_mode must be current or voltage"),
    ({"amplitude": 0.0}, "amplitude must be finite and > 0 A"),
    ({"drive_mode": "voltage", "amplitude": -1.0}, "amplitude must be finite and > 0 V"),
])
def test_bad_electrical_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        electrical_steady_state(LRAParameters(), 150.0, **kwargs)


def test_bad_drive_mode_in_simulate():
    t = drives.time_grid(0.01)
    with pytest.raises(ValueError, match="drive_mode must be current or voltage"):
        simulate(LRAParameters(), t, np.zeros_like(t), drive_mode="power")
