"""The energy ledger: closure, identities, the draft's own sums, independent checks."""
import control
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lra_lib import LRAParameters, drives, model
from lra_lib.draft import draft_energy_flows, draft_system
from lra_lib.ledger import (energy_ledger, flow_forms, instantaneous_powers, leak_decomposition,
                             store_forms, stored_energies, window_start)
from lra_lib.moments import moments_from_states, window_moments
from lra_lib.simulate import discretize, simulate
from lra_lib.steady import steady_state
from lra_lib.sweep import sweep


@pytest.mark.parametrize("experiment", ["drive", "natural"])
@pytest.mark.parametrize("drive", ["sine", "pulse"])
def test_exact_ledger_closes_at_every_point_of_the_drafts_study(experiment, drive):
    # E_so = E_B1 + E_B3 + dE_stored to 1e-9 of E_so (the bound; we see ~1e-12).
    table = sweep(drive=drive, method="exact", experiment=experiment)
    assert table["relative_residual"].max() < 1e-9


@pytest.mark.parametrize("zeta", [0.01, 1.0])
@pytest.mark.parametrize("drive", ["sine", "pulse"])
def test_trapezoid_is_the_drafts_listing_2(zeta, drive, draft_grid):
    p = LRAParameters(zeta=zeta)
    u = drives.make_drive(drive, draft_grid, 150.0)
    sys, dpar = draft_system(p)
    _, yp = control.forced_response(sys, draft_grid, u)
    ref = draft_energy_flows(yp, u, dpar)
    led = energy_ledger(simulate(p, draft_grid, u), method="trapezoid")
    for ours, theirs in [(led.source, ref.eso), (led.case_input, ref.eca),
                         (led.lra_mass_input, ref.elm), (led.lra_damper, ref.eld),
                         (led.skin_damper, ref.ebs), (led.skin_input, ref.esk1)]:
        assert ours == pytest.approx(theirs, rel=1e-9)
    # The draft's Etot lacks the 1/2 of every store (erratum 8).
    assert led.stored_end == pytest.approx(ref.Etot / 2, rel=1e-9)


def test_draft_figure2_leakage():
    # Figure 2: "energy leakage is below 1.2 % for all combinations, with the
    # larger errors for less resonant systems". Listing 1's study (drive at
    # 150 Hz, pulse train, f_n swept) by its own trapezoid sums: 1.22 % at
    # zeta = 1, the figure's rounding of it.
    table = sweep(drive="pulse", method="trapezoid", experiment="natural")
    leak = table.grid("leak_percent")
    assert leak.max() == pytest.approx(1.2, abs=0.05)
    assert np.unravel_index(np.argmax(leak), leak.shape)[1] == table.n_zeta - 1
    assert np.all(leak[:, -1] > leak[:, 0])


def test_window_moments_equal_formed_states(draft_grid):
    p = LRAParameters(zeta=0.03)
    u = drives.pulse_train(draft_grid, 148.0)
    traj = simulate(p, draft_grid, u)
    start = window_start(len(draft_grid), 0.25)
    formed = moments_from_states(traj.x[start:], u[start:], traj.dt)
    phi, g0, g1 = discretize(*model.state_matrices(p), traj.dt)
    for block in (1, 16, 37):
        fast = window_moments(phi, g0, g1, u, start, traj.dt, block=block)
        assert fast.count == formed.count
        scale = np.sqrt(np.outer(np.diag(formed.gram), np.diag(formed.gram)))
        assert np.abs(fast.gram - formed.gram).max() / scale.max() < 1e-12
        np.testing.assert_allclose(fast.x_last, formed.x_last, rtol=0,
                                   atol=1e-12 * np.abs(traj.x).max())
        np.testing.assert_allclose(fast.z_penultimate, formed.z_penultimate, rtol=0,
                                   atol=1e-12 * np.abs(traj.x).max())


def test_skin_input_is_skin_damper_plus_skin_storage(draft_grid):
    # Power into the skin through K2 = B3 v3^2 + d/dt(1/2 K2 (x2-x3)^2 + 1/2 M3 v3^2),
    # an identity between flows the ledger integrates separately.
    p = LRAParameters(zeta=0.05)
    t = draft_grid[:4000]
    traj = simulate(p, t, drives.tone_burst(t, 150.0, 10))
    led = energy_ledger(traj, window=0.9)
    s = store_forms(p)
    start = window_start(len(t), 0.9)
    skin = lambda x: x @ (s[2] + s[4]) @ x
    stored = skin(traj.x[-1]) - skin(traj.x[start])
    assert led.skin_input == pytest.approx(led.skin_damper + stored, rel=1e-10)


def test_exact_integrals_against_fine_simpson():
    # Independent check of the Van Loan integrals: the same first-order-hold
    # drive on a 20x finer grid (the linear interpolation is the same signal),
    # integrated by Simpson's rule, converges to the exact ledger.
    from scipy.integrate import simpson
    p = LRAParameters(zeta=0.2)
    t = drives.time_grid(0.04, 1e-4)
    u = drives.pulse_train(t, 150.0)
    led = energy_ledger(simulate(p, t, u), window=1.0)
    tf = np.linspace(t[0], t[-1], 20 * (len(t) - 1) + 1)
    uf = np.interp(tf, t, u)
    x = simulate(p, tf, uf).x
    z = np.column_stack([x, uf])
    q = flow_forms(p)
    power = np.einsum("ki,fij,kj->fk", z, q, z)
    # Simpson on each sample interval of the coarse grid (the power is smooth within)
    e = np.array([sum(simpson(pw[i * 20:(i + 1) * 20 + 1], x=tf[i * 20:(i + 1) * 20 + 1])
                      for i in range(len(t) - 1)) for pw in power])
    for i, name in enumerate(["lra_mass_input", "case_input", "lra_damper",
                              "skin_input", "skin_damper"]):
        assert getattr(led, name) == pytest.approx(e[i], rel=1e-7), name


@pytest.mark.parametrize("zeta", [0.01, 0.3, 1.0])
def test_mean_powers_equal_the_steady_state(zeta):
    # 125 Hz (80 samples per period) over whole periods after the transient.
    # The sampled, linearly interpolated sine has a fundamental sinc^2(wh/2)
    # times the sine's (the transform of the hold's triangle), so the mean
    # powers are sinc^4(wh/2) times the continuous steady state's.
    p = LRAParameters(zeta=zeta)
    f, dt = 125.0, 1e-4
    t = drives.time_grid(400 / f + dt / 2, dt)
    led = energy_ledger(simulate(p, t, drives.sine(t, f)), window=0.25)
    assert led.duration * f == pytest.approx(100, abs=1e-9)
    s = steady_state(p, f)
    hold = np.sinc(f * dt) ** 4              # np.sinc(x) = sin(pi x)/(pi x)
    for flow in ["source", "lra_damper", "skin_damper", "skin_input",
                 "lra_mass_input", "case_input"]:
        mean_power = getattr(led, flow) / led.duration
        assert mean_power == pytest.approx(hold * getattr(s, flow + "_power"), rel=1e-8), flow


def test_leak_percent_and_residual_definitions(draft_grid):
    led = energy_ledger(simulate(LRAParameters(), draft_grid, drives.sine(draft_grid, 150.0)))
    assert led.leak_percent == pytest.approx(
        100 * (led.source - led.lra_damper - led.skin_damper) / led.source, rel=1e-14)
    assert led.residual == pytest.approx(0.0, abs=1e-9 * led.source)
    assert led.ee == led.skin_input / led.source


def test_bad_ledger_arguments(draft_grid):
    traj = simulate(LRAParameters(), draft_grid[:100], np.zeros(100))
    with pytest.raises(ValueError, match="method must be one of exact, trapezoid"):
        energy_ledger(traj, method="simpson")
    with pytest.raises(ValueError, match=r"window must be a fraction in \(0, 1\]"):
        energy_ledger(traj, window=1.5)
    with pytest.raises(ValueError, match="fewer than 3 samples"):
        energy_ledger(traj, window=0.01)


params_strategy = st.builds(
    LRAParameters,
    f_n=st.floats(50, 400), zeta=st.floats(0.0, 2.0), m1=st.floats(5e-4, 0.02),
    m2=st.floats(0.02, 1.0), n_contact=st.integers(1, 6), k_skin=st.floats(50, 3000),
    b_skin=st.floats(0.0, 5.0), m_skin=st.floats(1e-6, 1e-3))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(p=params_strategy, ratio=st.floats(0.5, 2.0), drive=st.sampled_from(["sine", "pulse"]),
       force=st.floats(0.01, 10.0))
def test_ledger_closes_for_random_parameters(p, ratio, drive, force):
    t = drives.time_grid(40 / p.f_n, 1e-4)
    u = drives.make_drive(drive, t, ratio * p.f_n, force)
    traj = simulate(p, t, u)
    led = energy_ledger(traj, window=0.5)
    # Round-off scales with the energy moved through the source both ways,
    # int |f (v2 - v1)| dt, which in a nearly lossless, off-resonance system
    # can be 1e4 times the net E_so; the bound is 1e-9 of that throughput.
    start = window_start(len(t), 0.5)
    throughput = np.sum(np.abs(u * (traj["v2"] - traj["v1"]))[start:]) * traj.dt
    assert abs(led.residual) <= 1e-9 * max(abs(led.source), throughput)
    assert led.lra_damper >= 0 and led.skin_damper >= 0
    # linear system: every energy scales with the force squared
    led2 = energy_ledger(simulate(p, t, 2 * u), window=0.5)
    for name in ("source", "lra_damper", "skin_damper", "stored_change"):
        assert getattr(led2, name) == pytest.approx(
            4 * getattr(led, name), rel=1e-9, abs=1e-9 * throughput), name


def test_instantaneous_powers_and_stores(draft_grid):
    p = LRAParameters(zeta=0.05)
    t = draft_grid[:3000]
    traj = simulate(p, t, drives.sine(t, 150.0))
    pw = instantaneous_powers(traj)
    v1, v2, v3 = traj["v1"], traj["v2"], traj["v3"]
    np.testing.assert_allclose(pw["source"], traj.u * (v2 - v1), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(pw["lra_damper"], p.b1 * (v2 - v1) ** 2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(pw["skin_input"], p.k2 * (traj["x2"] - traj["x3"]) * v2,
                               rtol=1e-12, atol=1e-15)
    st = stored_energies(traj)
    expected = 0.5 * (p.m1 * v1**2 + p.m2 * v2**2 + p.m3 * v3**2
                      + p.k1 * (traj["x1"] - traj["x2"])**2 + p.k2 * (traj["x2"] - traj["x3"])**2)
    np.testing.assert_allclose(st["total"], expected, rtol=1e-12, atol=1e-18)
    # dE/dt = P_so - P_B1 - P_B3 (central difference, second order in dt)
    dedt = np.gradient(st["total"], traj.dt)[1:-1]
    balance = (pw["source"] - pw["lra_damper"] - pw["skin_damper"])[1:-1]
    assert np.abs(dedt - balance).max() < 2e-3 * np.abs(pw["source"]).max()


@pytest.mark.parametrize("zeta, drive", [(0.01, "sine"), (1.0, "pulse")])
def test_leak_decomposition_adds_up(zeta, drive, draft_grid):
    p = LRAParameters(zeta=zeta)
    traj = simulate(p, draft_grid, drives.make_drive(drive, draft_grid, 150.0))
    d = leak_decomposition(traj)
    draft = energy_ledger(traj, method="trapezoid")
    assert d.leak == pytest.approx(draft.source - draft.lra_damper - draft.skin_damper, rel=1e-12)
    assert d.leak == pytest.approx(d.storage + d.quadrature + d.endpoints + d.residual,
                                   rel=1e-12)
    assert abs(d.residual) < 1e-9 * d.source
    assert d.percent("leak") == pytest.approx(draft.leak_percent, rel=1e-12)


def test_sine_quadrature_term_is_the_hold():
    # For a sine, the sampled power sees the samples of the force, the exact
    # ledger the held (interpolated) force, whose fundamental is sinc^2(f h)
    # smaller: the quadrature term is (1/sinc^2 - 1) ~ (w h)^2/12 of E_so.
    p = LRAParameters(zeta=1.0)
    f, dt = 125.0, 1e-4
    t = drives.time_grid(400 / f + dt / 2, dt)
    d = leak_decomposition(simulate(p, t, drives.sine(t, f)))
    assert d.quadrature / d.source == pytest.approx(1 - np.sinc(f * dt) ** 2, rel=2e-3)


def test_interval_energies_close_the_balance_at_every_instant():
    from lra_lib.ledger import interval_energies
    p = LRAParameters(zeta=0.01)
    t = drives.time_grid(0.1)
    traj = simulate(p, t, drives.sine(t, 150.0))
    e = interval_energies(traj)
    stored = stored_energies(traj)["total"]
    balance = np.cumsum(e["source"] - e["lra_damper"] - e["skin_damper"])
    np.testing.assert_allclose(balance, stored[1:] - stored[0], rtol=0,
                               atol=1e-11 * np.cumsum(np.abs(e["source"]))[-1])
    led = energy_ledger(traj, window=1.0)
    assert e["skin_damper"].sum() == pytest.approx(led.skin_damper, rel=1e-12)
