"""The state-space model and its modes, against closed forms."""
import math

import control
import numpy as np
import pytest
import scipy.linalg

from lra_lib import LRAParameters, drives, model
from lra_lib.draft import draft_system
from lra_lib.ledger import store_forms
from lra_lib.simulate import simulate


@pytest.mark.parametrize("zeta", [0.0, 0.01, 1.0])
def test_matrices_equal_the_drafts_listing_1(zeta):
    p = LRAParameters(zeta=zeta)
    a, b = model.state_matrices(p)
    sys, _ = draft_system(p)
    # the same entries, up to the order of one division
    np.testing.assert_allclose(a, sys.A, rtol=1e-15, atol=0)
    np.testing.assert_allclose(b, sys.B, rtol=1e-15, atol=0)


def test_state_space_has_every_state_as_output():
    sys = model.state_space(LRAParameters())
    assert isinstance(sys, control.StateSpace)
    assert sys.noutputs == 6 and sys.ninputs == 1
    assert sys.output_labels == list(model.STATE_NAMES)
    np.testing.assert_array_equal(sys.C, np.eye(6))


def test_second_order_form_matches_the_state_matrix():
    p = LRAParameters(zeta=0.3)
    m, c, k = model.mass_matrix(p), model.damping_matrix(p), model.stiffness_matrix(p)
    a, b = model.state_matrices(p)
    minv = np.linalg.inv(m)
    np.testing.assert_allclose(a[1::2, 0::2], -minv @ k, rtol=1e-14)
    np.testing.assert_allclose(a[1::2, 1::2], -minv @ c, rtol=1e-14)
    np.testing.assert_allclose(b[1::2, 0], minv @ model.FORCE_DIRECTIONS, rtol=1e-14)


def test_undamped_modes_against_eigh():
    # With no damping, the eigenvalues of A are +-j omega_i, omega_i^2 the
    # generalised eigenvalues of (K, M); one of them is the rigid-body 0.
    p = LRAParameters(zeta=0.0, b_skin=0.0)
    w2 = scipy.linalg.eigh(model.stiffness_matrix(p), model.mass_matrix(p), eigvals_only=True)
    f_eigh = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    f = model.undamped_frequencies(p)
    np.testing.assert_allclose(f[1:], f_eigh[1:], rtol=1e-12)
    assert f[0] == 0.0
    lam = model.modes(p).eigenvalues
    nonzero = np.sort(np.abs(lam.imag[lam.imag > 0])) / (2 * np.pi)
    np.testing.assert_allclose(nonzero, f_eigh[1:], rtol=1e-9)


def test_two_mass_closed_form_without_skin():
    # Skin removed (k_skin tiny): M1 against M2 through K1 at the reduced mass,
    # f = f_n sqrt(1 + M1/M2), and the coupled damping ratio zeta sqrt(1 + M1/M2).
    p = LRAParameters(zeta=0.05, k_skin=1e-9, b_skin=0.0)
    m = model.modes(p)
    ratio = math.sqrt(1 + p.m1 / p.m2)
    assert m.lra_frequency_hz == pytest.approx(p.f_n * ratio, rel=1e-9)
    assert m.lra_damping_ratio == pytest.approx(p.zeta * ratio, rel=1e-9)


def test_the_lra_mode_is_not_at_f_n():
    m = model.modes(LRAParameters())
    # 151.67 Hz: 1.1 % above f_n, because the case moves (reduced mass), and a
    # little more because the skin spring stiffens the case's mount.
    assert m.lra_frequency_hz == pytest.approx(151.667, abs=1e-3)
    assert m.lra_frequency_hz > 150 * math.sqrt(1 + 0.005 / 0.225)
    assert m.kind[m.lra_index] == "oscillatory"
    assert m.lra_share[m.lra_index] > 0.95


def test_rigid_body_eigenvalue_is_zero_and_listed():
    m = model.modes(LRAParameters())
    assert m.eigenvalues[0] == 0 and m.kind[0] == "rigid-body"
    assert np.isnan(m.damping_ratio[0])
    records = m.as_records()
    assert len(records) == 6 and records[0]["damping_ratio"] is None
    assert sum(r["is_lra_mode"] for r in records) == 1


def test_eigenvalues_are_those_of_control():
    p = LRAParameters(zeta=0.2)
    expected = np.sort_complex(control.poles(model.state_space(p)))
    got = np.sort_complex(model.modes(p).eigenvalues)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


def test_overdamped_lra_at_zeta_one():
    m = model.modes(LRAParameters(zeta=1.0))
    assert m.kind[m.lra_index] == "overdamped"


def test_free_decay_single_dof_limit():
    # Case made immovable (M2 = 1e9 kg) and no skin: x1 decays as a 1-DOF
    # oscillator, x(t) = x0 e^{-zeta w t} (cos wd t + zeta/sqrt(1-zeta^2) sin wd t).
    p = LRAParameters(zeta=0.05, m2=1e9, k_skin=1e-9, b_skin=0.0)
    t = drives.time_grid(0.05, 1e-5)
    x0 = np.array([1e-3, 0, 0, 0, 0, 0])
    traj = simulate(p, t, np.zeros_like(t), x0)
    w, z = p.omega_n, p.zeta
    wd = w * math.sqrt(1 - z**2)
    expected = 1e-3 * np.exp(-z * w * t) * (np.cos(wd * t) + z / math.sqrt(1 - z**2) * np.sin(wd * t))
    np.testing.assert_allclose(traj["x1"], expected, rtol=0, atol=1e-12)


def test_energy_is_conserved_without_damping_or_force():
    # No dampers, no force: kinetic plus potential energy is constant.
    p = LRAParameters(zeta=0.0, b_skin=0.0)
    t = drives.time_grid(0.2, 1e-4)
    x0 = np.array([1e-4, 0.0, -2e-6, 0.01, 0.0, 0.0])
    traj = simulate(p, t, np.zeros_like(t), x0)
    e = np.einsum("ki,sij,kj->k", traj.x, store_forms(p), traj.x)
    assert np.ptp(e) <= 1e-11 * e[0]


def test_critical_damping_without_skin():
    # two masses: the coupled damping ratio is zeta sqrt(1 + M1/M2)
    p = LRAParameters(k_skin=1e-9, b_skin=0.0)
    assert model.critical_damping_ratio(p) == pytest.approx(1 / math.sqrt(1 + p.m1 / p.m2),
                                                            rel=1e-6)
    z = model.critical_damping_ratio(LRAParameters())
    assert 0.95 < z < 1.0
    assert model.modes(LRAParameters(zeta=z * 0.999)).kind[
        model.modes(LRAParameters(zeta=z * 0.999)).lra_index] == "oscillatory"
