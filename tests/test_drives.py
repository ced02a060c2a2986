"""Drive signals, the draft's pulse train in particular."""
import numpy as np
import pytest

from lra_lib import drives


def _listing_1_pulses(T, fres, Ain=1.0, dt=1e-4):
    # Listing 1, lines 72-82, as written
    U = np.zeros(len(T))
    pf = 1 / fres
    p = int(pf / dt)
    for i, u in enumerate(U):
        if i % p == 0:
            U[i] = Ain
        if (i + 1) % p == 0:
            U[i] = Ain
        if (i + 2) % p == 0:
            U[i] = Ain
    return U


@pytest.mark.parametrize("f", [150.0, 142.5, 157.5])
def test_pulse_train_is_listing_1(f, draft_grid):
    np.testing.assert_array_equal(drives.pulse_train(draft_grid, f), _listing_1_pulses(draft_grid, f))


def test_pulse_period_is_66_samples_at_150_hz(draft_grid):
    u = drives.pulse_train(draft_grid, 150.0)
    starts = np.flatnonzero(np.diff(u) > 0) + 1
    assert set(np.diff(starts)) == {66}          # 151.5 Hz, erratum 13
    assert u.sum() == 1 + 3 * (len(draft_grid) // 66)


def test_time_grid_is_listings():
    t = drives.time_grid(400 / 150)
    np.testing.assert_array_equal(t, np.arange(0, 400 / 150, 1e-4))
    assert len(t) == 26667


def test_sine_and_burst():
    t = drives.time_grid(0.02, 1e-5)
    np.testing.assert_allclose(drives.sine(t, 150.0, 2.0), 2 * np.sin(2 * np.pi * 150 * t))
    b = drives.tone_burst(t, 150.0, 2, start=0.001)
    on = (t >= 0.001) & (t <= 0.001 + 2 / 150)
    assert np.all(b[~on] == 0)
    np.testing.assert_allclose(b[on], np.sin(2 * np.pi * 150 * (t[on] - 0.001)))


@pytest.mark.parametrize("call, match", [
    (lambda t: drives.sine(t, -1.0), "frequency must be a finite number > 0 Hz"),
    (lambda t: drives.pulse_train(t, 6000.0), "no longer than its 3-sample pulse"),
    (lambda t: drives.tone_burst(t, 150.0, 0), "n_cycles must be"),
    (lambda t: drives.make_drive("square", t, 150.0), "drive must be one of sine, pulse"),
    (lambda t: drives.time_grid(0.0), "duration must be"),
    (lambda t: drives.time_grid(1e-4, 1e-3), "fewer than 2 steps"),
])
def test_bad_drive_arguments(call, match):
    with pytest.raises(ValueError, match=match):
        call(drives.time_grid(0.01))
