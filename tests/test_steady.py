"""Steady state: closed form against a linear solve and python-control."""
import control
import numpy as np
import pytest

from lra_lib import LRAParameters, model
from lra_lib.steady import steady_state, unit_force_response

FREQS = np.array([20.0, 140.0, 150.0, 151.667, 160.0, 400.0, 2000.0])


@pytest.mark.parametrize("zeta", [0.0, 0.01, 1.0])
def test_closed_form_equals_dynamic_stiffness_solve(zeta):
    # (K - w^2 M + j w C) X = F [-1, 1, 0]
    p = LRAParameters(zeta=zeta)
    m, c, k = model.mass_matrix(p), model.damping_matrix(p), model.stiffness_matrix(p)
    h = np.array(unit_force_response(p, FREQS))
    for i, f in enumerate(FREQS):
        w = 2 * np.pi * f
        x = np.linalg.solve(k - w**2 * m + 1j * w * c, model.FORCE_DIRECTIONS)
        np.testing.assert_allclose(h[:, i], x, rtol=1e-10)


def test_closed_form_equals_control_frequency_response():
    p = LRAParameters(zeta=0.05)
    sys = model.state_space(p)
    resp = control.frequency_response(sys, 2 * np.pi * FREQS)
    h = np.array(unit_force_response(p, FREQS))
    for state, row in (("x1", 0), ("x2", 1), ("x3", 2)):
        i = model.STATE_NAMES.index(state)
        np.testing.assert_allclose(h[row], resp.complex[i, 0, :], rtol=1e-9)


def test_power_balance_in_steady_state():
    # Mean power: source = B1 + B3, and the skin's input equals its dissipation.
    s = steady_state(LRAParameters(zeta=0.02), FREQS)
    np.testing.assert_allclose(s.residual_power, 0, atol=1e-12 * s.source_power.max())
    np.testing.assert_allclose(s.source_power, s.lra_damper_power + s.skin_damper_power,
                               rtol=1e-9)
    np.testing.assert_allclose(s.skin_input_power, s.skin_damper_power, rtol=1e-9)
    np.testing.assert_allclose(s.source_power, s.lra_mass_input_power + s.case_input_power,
                               rtol=1e-12)
    assert np.all(s.lra_damper_power > 0) and np.all(s.skin_damper_power > 0)


def test_single_dof_limit():
    # Case immovable, no skin: |X1| = F / |K1 - w^2 M1 + j w B1|.
    p = LRAParameters(zeta=0.1, m2=1e9, k_skin=1e-9, b_skin=0.0)
    w = 2 * np.pi * FREQS
    expected = 1.0 / np.abs(p.k1 - w**2 * p.m1 + 1j * w * p.b1)
    np.testing.assert_allclose(steady_state(p, FREQS).amplitude("x1"), expected, rtol=1e-8)


def test_momentum_sets_the_gain():
    # The actuator force is internal; the case's motion balances the moving
    # mass's: M1 x1 + M2 x2 ~ 0 (the skin's force is small), so
    # gain = |X3/X1| ~ (M1/M2) |K2 / (K2 - w^2 M3 + j w B3)|, whatever zeta.
    p = LRAParameters()
    s = [steady_state(p.replace(zeta=z), 150.0) for z in (0.01, 0.1, 1.0)]
    w = 2 * np.pi * 150
    approx = p.m1 / p.m2 * abs(p.k2 / (p.k2 - w**2 * p.m3 + 1j * w * p.b3))
    for si in s:
        assert si.gain == pytest.approx(approx, rel=0.03)
    assert s[0].gain == pytest.approx(s[2].gain, rel=1e-6)


def test_efficiencies_and_scaling():
    p = LRAParameters()
    s1, s2 = steady_state(p, 150.0, 1.0), steady_state(p, 150.0, 2.0)
    assert s2.source_power == pytest.approx(4 * s1.source_power, rel=1e-12)
    assert s2.ee == pytest.approx(s1.ee, rel=1e-12)
    assert s2.eo_displacement == pytest.approx(s1.eo_displacement, rel=1e-12)
    assert s1.eo_velocity == pytest.approx(2 * np.pi * 150 * s1.eo_displacement, rel=1e-12)
    assert s1.ee == pytest.approx(s1.skin_input_power / s1.source_power)


def test_broadcast_grid():
    f = np.geomspace(0.95, 1.05, 300)[:, None] * 150
    z = np.geomspace(0.01, 1, 200)[None, :]
    s = steady_state(LRAParameters(), f, zeta=z)
    assert s.ee.shape == (300, 200)
    one = steady_state(LRAParameters(zeta=float(z[0, 7])), float(f[11, 0]))
    assert s.ee[11, 7] == pytest.approx(one.ee, rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    ({"frequency_hz": 0.0}, "frequency_hz must be finite and > 0"),
    ({"frequency_hz": np.nan}, "frequency_hz must be finite and > 0"),
    ({"frequency_hz": 150.0, "force": 0.0}, "force must be finite and > 0 N"),
    ({"frequency_hz": 150.0, "zeta": -1.0}, "zeta must be finite and >= 0"),
    ({"frequency_hz": 150.0, "f_n": 0.0}, "f_n must be finite and > 0 Hz"),
])
def test_bad_steady_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        steady_state(LRAParameters(), **kwargs)


def test_amplitude_name_checked():
    with pytest.raises(ValueError, match="name must be x1, x2, x3 or x21"):
        steady_state(LRAParameters(), 150.0).amplitude("v1")


@pytest.mark.parametrize("zeta, f_n, f", [(0.01, 150.0, 150.0), (0.7, 180.0, 120.0),
                                          (0.0, 100.0, 300.0)])
def test_gain_follows_from_momentum_alone(zeta, f_n, f):
    from lra_lib.steady import case_motion_ratio, skin_transmissibility
    p = LRAParameters(zeta=zeta, f_n=f_n)
    s = steady_state(p, f)
    assert complex(s.x2 / s.x1) == pytest.approx(complex(case_motion_ratio(p, f)), rel=1e-9)
    assert complex(s.x3 / s.x2) == pytest.approx(complex(skin_transmissibility(p, f)), rel=1e-9)
    # independent of the LRA's K1 and B1:
    other = steady_state(p.replace(zeta=0.3, f_n=222.0), f)
    assert other.gain == pytest.approx(s.gain, rel=1e-9)


def test_energy_efficiency_closed_form():
    from lra_lib.steady import energy_efficiency_from_momentum
    p = LRAParameters()
    f = np.array([140.0, 150.0, 151.667, 160.0])[:, None]
    z = np.array([0.0005, 0.01, 0.3, 1.0])[None, :]
    s = steady_state(p, f, zeta=z)
    np.testing.assert_allclose(energy_efficiency_from_momentum(p, f, zeta=z), s.ee, rtol=1e-9)
    # small ee: inversely proportional to zeta
    e = energy_efficiency_from_momentum(p, 150.0, zeta=np.array([0.1, 1.0]))
    assert e[0] / e[1] == pytest.approx(10.0, rel=2e-3)
