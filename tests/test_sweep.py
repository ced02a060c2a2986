"""The draft's grid study: batched results equal single runs, CSV round trip."""
import numpy as np
import pytest

from lra_lib import LRAParameters, drives
from lra_lib.ledger import energy_ledger
from lra_lib.simulate import simulate
from lra_lib.sweep import COLUMNS, SweepTable, sweep


def test_grid_and_columns():
    t = sweep(n_ratio=3, n_zeta=4, method="steady")
    assert set(t.columns) == set(COLUMNS)
    assert t.grid("ee").shape == (3, 4)
    np.testing.assert_allclose(t.ratios, np.geomspace(0.95, 1.05, 3))
    np.testing.assert_allclose(t.zetas, np.geomspace(0.01, 1.0, 4))
    np.testing.assert_allclose(t.grid("drive_frequency_hz")[:, 0], 150 * t.ratios)
    assert np.all(t["f_n_hz"] == 150.0)


def test_natural_experiment_sweeps_f_n_at_a_fixed_drive():
    t = sweep(n_ratio=3, n_zeta=2, method="steady", experiment="natural")
    assert np.all(t["drive_frequency_hz"] == 150.0)
    np.testing.assert_allclose(t.grid("f_n_hz")[:, 0], 150 * t.ratios)


@pytest.mark.parametrize("experiment", ["drive", "natural"])
@pytest.mark.parametrize("method", ["exact", "trapezoid"])
def test_batched_points_equal_single_simulations(experiment, method):
    table = sweep(n_ratio=3, n_zeta=3, drive="pulse", method=method, experiment=experiment,
                  cycles=100, rows_per_batch=2)
    t = drives.time_grid(100 / 150)
    for row in (0, 4, 8):
        p = LRAParameters(zeta=table["zeta"][row], f_n=table["f_n_hz"][row])
        u = drives.pulse_train(t, table["drive_frequency_hz"][row])
        traj = simulate(p, t, u)
        led = energy_ledger(traj, method=method)
        for col, val in [("source_energy_j", led.source), ("skin_damper_energy_j", led.skin_damper),
                         ("lra_damper_energy_j", led.lra_damper), ("ee", led.ee),
                         ("leak_percent", led.leak_percent)]:
            assert table[col][row] == pytest.approx(val, rel=1e-9), col
        start = int(len(t) * 0.75)
        x3 = traj["x3"][start:-1]
        assert table["x3_amplitude_m"][row] == pytest.approx(np.sqrt(2) * x3.std(), rel=1e-8)


def test_time_domain_sweep_agrees_with_steady_state():
    # After 400 cycles the transient is gone; what remains between the two is
    # the sampled drive (about 0.1 % at 150 Hz and 1e-4 s) and the window's
    # fraction of a period (energies only). Amplitude ratios are not affected.
    exact = sweep(n_ratio=4, n_zeta=4, method="exact")
    steady = sweep(n_ratio=4, n_zeta=4, method="steady")
    for col, rtol in [("gain", 2e-3), ("x1_amplitude_m", 3e-3), ("x3_amplitude_m", 3e-3),
                      ("source_energy_j", 1e-2), ("skin_damper_energy_j", 1e-2), ("ee", 1e-2)]:
        np.testing.assert_allclose(exact[col], steady[col], rtol=rtol, err_msg=col)


def test_csv_round_trip(tmp_path):
    t = sweep(n_ratio=2, n_zeta=3, method="steady")
    path = tmp_path / "s.csv"
    t.to_csv(path)
    back = SweepTable.from_csv(path)
    assert (back.n_ratio, back.n_zeta) == (2, 3)
    assert back.meta["method"] == "steady" and back.meta["params"]["m2"] == 0.225
    for name in t.columns:
        np.testing.assert_array_equal(back[name], t[name])


def test_bad_csv(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a sweep table"):
        SweepTable.from_csv(path)
    path.write_text('# {"n_ratio": 2, "n_zeta": 2}\nratio,zeta\n1,2\n')
    with pytest.raises(ValueError, match="expected 4 rows of data, found 1"):
        SweepTable.from_csv(path)


def test_progress_is_reported():
    calls = []
    sweep(n_ratio=3, n_zeta=2, cycles=20, rows_per_batch=2,
          progress=lambda done, total: calls.append((done, total)))
    assert calls == [(2, 3), (3, 3)]


@pytest.mark.parametrize("kwargs, match", [
    ({"method": "steady", "drive": "pulse"}, "method 'steady' needs the sine drive"),
    ({"method": "euler"}, "method must be one of exact, trapezoid, steady"),
    ({"experiment": "both"}, "experiment must be one of drive, natural"),
    ({"drive": "square"}, "drive must be one of sine, pulse"),
    ({"n_ratio": 0}, "n_ratio must be an integer >= 1"),
    ({"zeta_range": (0.0, 1.0)}, "zeta_range must be two finite numbers"),
    ({"ratio_range": (1.1, 0.9)}, "ratio_range must be two finite numbers"),
    ({"force": -1.0}, "force must be finite and > 0 N"),
    ({"window": 0.0}, "window must be a fraction"),
])
def test_bad_sweep_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sweep(**kwargs)


def test_unknown_column():
    with pytest.raises(KeyError, match="no column 'power'"):
        sweep(n_ratio=1, n_zeta=1, method="steady")["power"]


@pytest.mark.parametrize("drive_mode", ["current", "voltage"])
def test_electrical_columns_equal_single_runs(drive_mode):
    from lra_lib.electrical import electrical_ledger
    table = sweep(n_ratio=2, n_zeta=2, drive="pulse", cycles=100, drive_mode=drive_mode,
                  voltage=2.0, force=0.5)
    t = drives.time_grid(100 / 150)
    amplitude = 0.5 if drive_mode == "current" else 2.0
    for row in range(4):
        p = LRAParameters(zeta=table["zeta"][row])
        u = drives.pulse_train(t, table["drive_frequency_hz"][row], amplitude)
        led = electrical_ledger(simulate(p, t, u, drive_mode=drive_mode))
        assert table["supply_energy_j"][row] == pytest.approx(led.supply, rel=1e-9)
        assert table["copper_loss_j"][row] == pytest.approx(led.copper_loss, rel=1e-9)
        assert table["skin_damper_energy_j"][row] == pytest.approx(led.mechanical.skin_damper,
                                                                   rel=1e-9)
        if drive_mode == "voltage":
            assert abs(led.residual) < 1e-9 * led.supply


@pytest.mark.parametrize("drive_mode", ["current", "voltage"])
def test_electrical_time_domain_sweep_agrees_with_steady_state(drive_mode):
    exact = sweep(n_ratio=3, n_zeta=3, drive_mode=drive_mode)
    steady = sweep(n_ratio=3, n_zeta=3, drive_mode=drive_mode, method="steady")
    for col in ("supply_to_skin_efficiency", "supply_to_mechanical_efficiency",
                "current_amplitude_a", "voltage_amplitude_v"):
        np.testing.assert_allclose(exact[col], steady[col], rtol=1e-2, err_msg=col)


def test_bad_drive_mode():
    with pytest.raises(ValueError, match="drive_mode must be current or voltage"):
        sweep(drive_mode="power")
    with pytest.raises(ValueError, match="voltage must be finite and > 0 V"):
        sweep(drive_mode="voltage", voltage=0.0)


def test_stroke_column():
    t = sweep(n_ratio=3, n_zeta=3, method="steady", params=LRAParameters(stroke_limit=1e-3))
    flagged = t["exceeds_stroke_limit"] == 1
    np.testing.assert_array_equal(flagged, t["x21_amplitude_m"] > 1e-3)
    assert flagged.any() and not flagged.all()
