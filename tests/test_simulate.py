"""Exact simulation against control.forced_response and the plain recursion."""
import control
import numpy as np
import pytest

from lra_lib import LRAParameters, drives, model
from lra_lib.simulate import advance, discretize, propagate, simulate
from tests.conftest import relative_to_kind


@pytest.mark.parametrize("zeta", [0.01, 0.1, 1.0])
@pytest.mark.parametrize("drive", ["sine", "pulse"])
def test_equals_forced_response(zeta, drive, draft_grid):
    p = LRAParameters(zeta=zeta)
    u = drives.make_drive(drive, draft_grid, 150.0 * 1.03)
    traj = simulate(p, draft_grid, u)
    _, y = control.forced_response(model.state_space(p), draft_grid, u)
    assert relative_to_kind(traj.x, y.T).max() < 1e-12


def test_nonzero_initial_state_and_short_grid():
    p = LRAParameters(zeta=0.2)
    t = drives.time_grid(0.0123, 1e-4)
    u = drives.tone_burst(t, 150.0, 1.5)
    x0 = np.array([1e-4, 0.0, 0.0, -0.01, 0.0, 0.0])
    _, y = control.forced_response(model.state_space(p), t, u, initial_state=x0)
    assert relative_to_kind(simulate(p, t, u, x0).x, y.T).max() < 1e-12


def _plain_recursion(phi, g0, g1, u):
    x = np.zeros((len(u), phi.shape[0]))
    for k in range(len(u) - 1):
        x[k + 1] = phi @ x[k] + g0 * u[k] + g1 * u[k + 1]
    return x


@pytest.mark.parametrize("block", [1, 3, 16, 64, 2000])
@pytest.mark.parametrize("first", [0, 1, 15, 16, 17, 999])
def test_block_recursion_is_the_recursion(block, first):
    p = LRAParameters(zeta=0.05)
    t = drives.time_grid(0.1, 1e-4)
    u = drives.pulse_train(t, 150.0)
    phi, g0, g1 = discretize(*model.state_matrices(p), 1e-4)
    ref = _plain_recursion(phi, g0, g1, u)
    got = propagate(phi, g0, g1, u, block=block, first=first)
    assert got.shape == (len(t) - first, 6)
    assert relative_to_kind(got, ref[first:]).max() < 1e-13
    np.testing.assert_allclose(advance(phi, g0, g1, u, first, block=block), ref[first],
                               rtol=0, atol=1e-13 * np.abs(ref).max())


def test_batched_systems_and_inputs_broadcast():
    t = drives.time_grid(0.05, 1e-4)
    ps = [LRAParameters(zeta=z) for z in (0.01, 0.5)]
    a = np.stack([model.state_matrices(p)[0] for p in ps])
    b = np.stack([model.state_matrices(p)[1] for p in ps])
    phi, g0, g1 = discretize(a, b, 1e-4)
    u = np.stack([drives.sine(t, f) for f in (140.0, 150.0, 160.0)])
    x = propagate(phi[None], g0[None], g1[None], u[:, None, :])
    assert x.shape == (3, 2, len(t), 6)
    for i, f in enumerate((140.0, 150.0, 160.0)):
        for j, p in enumerate(ps):
            ref = simulate(p, t, drives.sine(t, f)).x
            assert relative_to_kind(x[i, j], ref).max() < 1e-13


def test_discretize_matches_forced_response_construction():
    # Phi = e^{Ah}; Gamma0 + Gamma1 = int_0^h e^{As} ds B (zero-order-hold input matrix)
    p = LRAParameters(zeta=0.3)
    a, b = model.state_matrices(p)
    phi, g0, g1 = discretize(a, b, 1e-4)
    zoh = control.c2d(control.ss(a, b, np.eye(6), 0), 1e-4, method="zoh")
    np.testing.assert_allclose(phi, zoh.A, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(g0 + g1, zoh.B[:, 0], rtol=1e-10, atol=1e-18)


@pytest.mark.parametrize("t, u, match", [
    (np.array([0.0, 1e-4, 3e-4]), np.zeros(3), "uniformly spaced"),
    (np.array([0.0]), np.zeros(1), "at least 2 samples"),
    (np.linspace(0, 1e-3, 11), np.zeros(10), "u must have the shape of t"),
    (np.linspace(0, 1e-3, 11), np.full(11, np.nan), "u must be finite"),
])
def test_bad_inputs(t, u, match):
    with pytest.raises(ValueError, match=match):
        simulate(LRAParameters(), t, u)


def test_bad_initial_state():
    t = drives.time_grid(0.01)
    with pytest.raises(ValueError, match="x0 must be 6 finite numbers"):
        simulate(LRAParameters(), t, np.zeros_like(t), np.zeros(5))


def test_trajectory_access():
    t = drives.time_grid(0.01)
    traj = simulate(LRAParameters(), t, drives.sine(t, 150.0))
    np.testing.assert_array_equal(traj["v3"], traj.x[:, 5])
    assert traj.dt == pytest.approx(1e-4)
