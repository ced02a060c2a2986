"""The draft's experiment: a grid of frequency ratios and damping ratios.

Two experiments, since the draft's text and its Listing 1 differ (erratum 11):

``"drive"`` (the text, Section 4)
    The LRA's natural frequency is held at ``params.f_n`` and the drive
    frequency swept: ``ratio = f_drive / f_n``.
``"natural"`` (Listing 1 as written)
    The drive is held at ``params.f_n`` (150 Hz) and the LRA's natural
    frequency swept through K1: ``ratio = f_n(LRA) / f_drive``.

Each grid point is simulated for ``cycles / params.f_n`` seconds (400 cycles
of 150 Hz, 2.67 s, as the draft) and its energy flows taken over the final
``window`` fraction, by the exact ledger, the draft's trapezoid sums, or the
periodic steady state (sine drive only). The time-domain methods are batched:
all systems of a block of grid rows are simulated at once, and the analysis
window's states are never formed: its moments
(:func:`lra_lib.moments.window_moments`) are all the ledger needs.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field

import numpy as np

from .drives import make_drive, time_grid, DRIVES
from .electrical import (DRIVE_MODES, coil_energies, electrical_steady_state,
                         mechanical_forms, voltage_drive_matrices)
from .ledger import (flow_forms, form_energies, ledger_from_moments, store_forms, window_start,
                     METHODS as LEDGER_METHODS)
from .model import N_STATES, state_matrices
from .moments import window_moments
from .parameters import LRAParameters
from .simulate import discretize

__all__ = ["EXPERIMENTS", "SWEEP_METHODS", "COLUMNS", "SweepTable", "sweep"]

EXPERIMENTS = ("drive", "natural")
SWEEP_METHODS = LEDGER_METHODS + ("steady",)

#: Every column of a sweep table: name -> (description, unit).
COLUMNS = {
    "ratio": ("frequency ratio (drive/f_n, or f_n/drive for 'natural')", "-"),
    "zeta": ("LRA damping ratio", "-"),
    "drive_frequency_hz": ("drive frequency", "Hz"),
    "f_n_hz": ("LRA natural frequency", "Hz"),
    "source_energy_j": ("energy from the actuator", "J"),
    "lra_mass_input_energy_j": ("actuator work on M1", "J"),
    "case_input_energy_j": ("actuator work on the case M2", "J"),
    "lra_damper_energy_j": ("dissipation in B1", "J"),
    "skin_input_energy_j": ("work on the skin through K2", "J"),
    "skin_damper_energy_j": ("dissipation in the skin B3", "J"),
    "stored_energy_change_j": ("change of stored energy", "J"),
    "residual_j": ("ledger residual", "J"),
    "relative_residual": ("|residual| / source energy", "-"),
    "leak_percent": ("draft's leak 100 (E_so - E_B1 - E_B3)/E_so", "%"),
    "ee": ("energy efficiency E_sk / E_so", "-"),
    "eo_displacement_m_per_n": ("skin displacement per force", "m/N"),
    "eo_velocity_m_s_per_n": ("skin velocity per force", "m/(s N)"),
    "gain": ("skin displacement / LRA-mass displacement", "-"),
    "x1_amplitude_m": ("LRA-mass displacement amplitude", "m"),
    "x2_amplitude_m": ("case displacement amplitude", "m"),
    "x3_amplitude_m": ("skin displacement amplitude", "m"),
    "x21_amplitude_m": ("LRA stroke x2 - x1 amplitude", "m"),
    "current_amplitude_a": ("coil current amplitude", "A"),
    "voltage_amplitude_v": ("coil voltage amplitude", "V"),
    "supply_energy_j": ("energy from the electrical supply", "J"),
    "copper_loss_j": ("dissipation in the coil's resistance", "J"),
    "supply_to_skin_efficiency": ("E_B3 / E_supply", "-"),
    "supply_to_mechanical_efficiency": ("E_mech / E_supply", "-"),
    "exceeds_stroke_limit": ("1 where the stroke amplitude exceeds params.stroke_limit", "-"),
}


@dataclass(frozen=True)
class SweepTable:
    """A labelled table of a sweep: one row per grid point, ratio-major.

    Attributes
    ----------
    columns : dict of str -> ndarray, shape (n_ratio * n_zeta,)
        The values of every column of :data:`COLUMNS`.
    n_ratio, n_zeta : int
        Grid size.
    meta : dict
        How the table was made: experiment, drive, method, cycles, dt,
        window, force, and the base parameters.
    """

    columns: dict
    n_ratio: int
    n_zeta: int
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}")
        return self.columns[name]

    def grid(self, name: str) -> np.ndarray:
        """A column as a (n_ratio, n_zeta) array."""
        return self[name].reshape(self.n_ratio, self.n_zeta)

    @property
    def ratios(self) -> np.ndarray:
        """The grid's frequency ratios, shape (n_ratio,)."""
        return self.grid("ratio")[:, 0]

    @property
    def zetas(self) -> np.ndarray:
        """The grid's damping ratios, shape (n_zeta,)."""
        return self.grid("zeta")[0, :]

    def to_csv(self, path) -> None:
        """Write the table as CSV, with ``meta`` as a leading ``# {json}`` line."""
        with open(path, "w", newline="") as fh:
            fh.write("# " + json.dumps({"n_ratio": self.n_ratio, "n_zeta": self.n_zeta,
                                         **self.meta}) + "\n")
            writer = csv.writer(fh)
            names = list(self.columns)
            writer.writerow(names)
            for row in zip(*(self.columns[n] for n in names)):
                writer.writerow([repr(float(v)) for v in row])

    @classmethod
    def from_csv(cls, path) -> "SweepTable":
        """Read a table written by :meth:`to_csv`.

        Raises
        ------
        ValueError
            If the file is not such a table.
        """
        with open(path, newline="") as fh:
            first = fh.readline()
            if not first.startswith("# "):
                raise ValueError(f"{path}: not a sweep table (no '# {{...}}' header line)")
            try:
                meta = json.loads(first[2:])
                n_ratio, n_zeta = int(meta.pop("n_ratio")), int(meta.pop("n_zeta"))
            except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
                raise ValueError(f"{path}: bad sweep table header ({exc})") from None
            rows = list(csv.reader(fh))
        if not rows or len(rows) - 1 != n_ratio * n_zeta:
            raise ValueError(f"{path}: expected {n_ratio * n_zeta} rows of data, "
                             f"found {max(len(rows) - 1, 0)}")
        names = rows[0]
        try:
            data = np.array(rows[1:], dtype=float)
        except ValueError as exc:
            raise ValueError(f"{path}: non-numeric data ({exc})") from None
        return cls(columns={n: data[:, i] for i, n in enumerate(names)},
                   n_ratio=n_ratio, n_zeta=n_zeta, meta=meta)


def _check_range(name, bounds):
    lo, hi = (float(v) for v in bounds)
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo <= hi):
        raise ValueError(f"{name} must be two finite numbers 0 < low <= high, got {bounds!r}")
    return lo, hi


def _check_count(name, n):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {n!r}")
    return int(n)


def _distinct(grid):
    """``grid`` reduced to length 1 along each axis on which it is constant."""
    if np.all(grid == grid[:1, :]):
        grid = grid[:1, :]
    if np.all(grid == grid[:, :1]):
        grid = grid[:, :1]
    return grid


def _pick(i, n=N_STATES):
    """Weights that pick entry ``i`` of the interval vector ``[x, u, du/dt]`` (n states)."""
    c = np.zeros(n + 2)
    c[i] = 1.0
    return c


def sweep(params: LRAParameters | None = None, n_ratio: int = 10, n_zeta: int = 10,
          ratio_range=(0.95, 1.05), zeta_range=(0.01, 1.0), drive: str = "sine",
          method: str = "exact", experiment: str = "drive", cycles: float = 400,
          dt: float = 1.0e-4, window: float = 0.25, force: float = 1.0,
          rows_per_batch: int = 10, progress=None, drive_mode: str = "current",
          voltage: float = 1.0) -> SweepTable:
    """Run the draft's study on an ``n_ratio`` x ``n_zeta`` grid.

    Parameters
    ----------
    params : LRAParameters, optional
        Base parameters (their ``zeta``, and ``f_n`` in the "natural"
        experiment, are replaced by the grid's); the draft's by default.
    n_ratio, n_zeta : int
        Grid size; the draft's ``npar`` = 10 for both.
    ratio_range, zeta_range : (float, float)
        Ranges, spaced geometrically as Listing 1 (``np.geomspace``).
    drive : str
        ``"sine"`` or ``"pulse"`` (Listing 1's pulse train), amplitude ``force``.
    method : str
        ``"exact"``, ``"trapezoid"`` or ``"steady"`` (sine only).
    experiment : str
        ``"drive"`` or ``"natural"`` (see the module docstring).
    cycles : float
        Run length in cycles of ``params.f_n``. [-]
    dt : float
        Time step. [s]
    window : float
        Final fraction of the run used for the energies. [-]
    force : float
        Force amplitude, current drive. [N]
    rows_per_batch : int
        Grid rows simulated per batch (bounds memory).
    progress : callable, optional
        Called as ``progress(done_rows, n_ratio)`` after each batch.
    drive_mode : str
        ``"current"`` (the force ``Bl i`` prescribed; the default) or
        ``"voltage"`` (the coil's voltage prescribed, :mod:`lra_lib.electrical`).
    voltage : float
        Voltage amplitude, voltage drive. [V]

    Returns
    -------
    SweepTable
        Energies are over the window for the time-domain methods, and mean
        power times the window's duration for ``"steady"``. Amplitudes are
        RMS about the mean times sqrt(2) in the time domain (the amplitude,
        for a sine), and ``eo`` is skin RMS per RMS force.
    """
    params = LRAParameters() if params is None else params
    n_ratio, n_zeta = _check_count("n_ratio", n_ratio), _check_count("n_zeta", n_zeta)
    rows_per_batch = _check_count("rows_per_batch", rows_per_batch)
    ratios = np.geomspace(*_check_range("ratio_range", ratio_range), num=n_ratio)
    zetas = np.geomspace(*_check_range("zeta_range", zeta_range), num=n_zeta)
    if drive not in DRIVES:
        raise ValueError(f"drive must be one of {', '.join(DRIVES)}, got {drive!r}")
    if method not in SWEEP_METHODS:
        raise ValueError(f"method must be one of {', '.join(SWEEP_METHODS)}, got {method!r}")
    if experiment not in EXPERIMENTS:
        raise ValueError(f"experiment must be one of {', '.join(EXPERIMENTS)}, got {experiment!r}")
    if method == "steady" and drive != "sine":
        raise ValueError("method 'steady' needs the sine drive (a steady state of one frequency)")
    if not (np.isfinite(force) and force > 0):
        raise ValueError(f"force must be finite and > 0 N, got {force!r}")
    if drive_mode not in DRIVE_MODES:
        raise ValueError(f"drive_mode must be current or voltage, got {drive_mode!r}")
    if not (np.isfinite(voltage) and voltage > 0):
        raise ValueError(f"voltage must be finite and > 0 V, got {voltage!r}")
    amplitude = force if drive_mode == "current" else voltage
    if not (np.isfinite(cycles) and cycles > 0):
        raise ValueError(f"cycles must be finite and > 0, got {cycles!r}")

    r, z = np.meshgrid(ratios, zetas, indexing="ij")
    if experiment == "drive":
        f_drive, f_n = params.f_n * r, np.full_like(r, params.f_n)
    else:
        f_drive, f_n = np.full_like(r, params.f_n), params.f_n * r

    t = time_grid(cycles / params.f_n, dt)
    start = window_start(len(t), window)
    duration = (len(t) - 1 - start) * dt
    out = {"ratio": r, "zeta": z, "drive_frequency_hz": f_drive, "f_n_hz": f_n}
    if method == "steady":
        out.update(_steady_columns(params, f_drive, f_n, z, drive_mode, amplitude, duration))
        if progress is not None:
            progress(n_ratio, n_ratio)
    else:
        out.update(_time_domain_columns(params, f_drive, f_n, z, t, start, drive, method,
                                        drive_mode, amplitude, rows_per_batch, progress))
    meta = {"experiment": experiment, "drive": drive, "method": method,
            "drive_mode": drive_mode, "cycles": cycles, "dt": dt, "window": window,
            "force": force if drive_mode == "current" else None,
            "voltage": voltage if drive_mode == "voltage" else None,
            "window_duration_s": duration, "params": params.as_dict()}
    out["exceeds_stroke_limit"] = (np.asarray(out["x21_amplitude_m"]) > params.stroke_limit)
    return SweepTable(columns={k: np.asarray(v, dtype=float).ravel() for k, v in out.items()},
                      n_ratio=n_ratio, n_zeta=n_zeta, meta=meta)


def _steady_columns(params, f_drive, f_n, z, drive_mode, amplitude, duration):
    prescribed = amplitude / params.bl if drive_mode == "current" else amplitude
    es = electrical_steady_state(params, f_drive, drive_mode, prescribed, zeta=z, f_n=f_n)
    s = es.mechanical
    energies = {
        "source_energy_j": s.source_power, "lra_mass_input_energy_j": s.lra_mass_input_power,
        "case_input_energy_j": s.case_input_power, "lra_damper_energy_j": s.lra_damper_power,
        "skin_input_energy_j": s.skin_input_power, "skin_damper_energy_j": s.skin_damper_power,
        "supply_energy_j": es.supply_power, "copper_loss_j": es.copper_loss_power,
    }
    cols = {k: v * duration for k, v in energies.items()}
    src = cols["source_energy_j"]
    residual = s.residual_power * duration
    cols.update(
        stored_energy_change_j=np.zeros_like(src), residual_j=residual,
        relative_residual=np.abs(residual) / src,
        leak_percent=100 * residual / src, ee=s.ee,
        eo_displacement_m_per_n=s.eo_displacement, eo_velocity_m_s_per_n=s.eo_velocity,
        gain=s.gain, x1_amplitude_m=s.amplitude("x1"), x2_amplitude_m=s.amplitude("x2"),
        x3_amplitude_m=s.amplitude("x3"), x21_amplitude_m=s.amplitude("x21"),
        current_amplitude_a=np.abs(es.current), voltage_amplitude_v=np.abs(es.voltage),
        supply_to_skin_efficiency=es.supply_to_skin_efficiency,
        supply_to_mechanical_efficiency=es.supply_to_mechanical_efficiency)
    return cols


def _system(p, drive_mode):
    """State matrices and mechanical forms of one grid point."""
    if drive_mode == "voltage":
        return voltage_drive_matrices(p) + mechanical_forms(p)
    return state_matrices(p) + (flow_forms(p), store_forms(p))


def _electrical_columns(p, drive_mode, a, b, mom, method, led, u_ends):
    """Supply, copper loss and coil amplitudes of a batch (see lra_lib.electrical)."""
    n = a.shape[-1]
    supply, copper, _ = coil_energies(p, drive_mode, a, b, mom, method, u_ends, led.source)
    if drive_mode == "voltage":
        current = np.sqrt(2) * mom.rms(_pick(n - 1, n))
        voltage = np.sqrt(2) * mom.rms(_pick(n, n))
    else:
        current = np.sqrt(2) * mom.rms(_pick(n, n)) / p.bl
        weights = np.zeros(n + 2)
        weights[[1, 3]] = -p.bl, p.bl                       # back-EMF Bl (v2 - v1)
        weights[n], weights[n + 1] = p.r_e / p.bl, p.l_e / p.bl  # R i + L di/dt
        voltage = np.sqrt(2) * mom.rms(weights)
    return {"supply_energy_j": supply, "copper_loss_j": copper,
            "current_amplitude_a": current, "voltage_amplitude_v": voltage,
            "supply_to_skin_efficiency": led.skin_damper / supply,
            "supply_to_mechanical_efficiency": led.source / supply}


def _time_domain_columns(params, f_drive, f_n, z, t, start, drive, method, drive_mode,
                         amplitude, rows_per_batch, progress):
    n_ratio, n_zeta = z.shape
    dt = float(t[1] - t[0])
    names = [c for c in list(COLUMNS)[4:] if c != "exceeds_stroke_limit"]
    cols = {name: np.empty((n_ratio, n_zeta)) for name in names}
    for r0 in range(0, n_ratio, rows_per_batch):
        rows = slice(r0, min(r0 + rows_per_batch, n_ratio))
        # Only distinct systems and drives are built; the batch broadcasts:
        # in the "drive" experiment a system depends on zeta alone and a
        # drive on the row; in "natural" every drive is the same.
        zz, ff = _distinct(z[rows]), _distinct(f_n[rows])
        zz, ff = np.broadcast_arrays(zz, ff)
        ps = [[params.replace(zeta=float(zv), f_n=float(fv)) for zv, fv in zip(zr, fr)]
              for zr, fr in zip(zz, ff)]
        parts = [[_system(p, drive_mode) for p in row] for row in ps]
        a, b, qf, qs = (np.array([[m[k] for m in row] for row in parts]) for k in range(4))
        n = a.shape[-1]
        fd = _distinct(f_drive[rows])
        u = np.array([[make_drive(drive, t, float(f), amplitude) for f in row] for row in fd])
        phi, g0, g1 = discretize(a, b, dt)
        mom = window_moments(phi, g0, g1, u, start, dt)
        led = ledger_from_moments(a, b, qf, qs, mom, method)
        amp = {name: np.sqrt(2) * mom.rms_about_mean(_pick(i, n))
               for name, i in (("x1", 0), ("x2", 2), ("x3", 4))}
        amp["x21"] = np.sqrt(2) * mom.rms_about_mean(_pick(2, n) - _pick(0, n))
        v3 = np.sqrt(2) * mom.rms_about_mean(_pick(5, n))
        force_index = n - 1 if drive_mode == "voltage" else n
        f_amp = np.sqrt(2) * mom.rms(_pick(force_index, n))
        if drive_mode == "voltage":
            f_amp = f_amp * params.bl
        block = {
            "source_energy_j": led.source, "lra_mass_input_energy_j": led.lra_mass_input,
            "case_input_energy_j": led.case_input, "lra_damper_energy_j": led.lra_damper,
            "skin_input_energy_j": led.skin_input, "skin_damper_energy_j": led.skin_damper,
            "stored_energy_change_j": led.stored_change, "residual_j": led.residual,
            "relative_residual": led.relative_residual, "leak_percent": led.leak_percent,
            "ee": led.ee, "eo_displacement_m_per_n": amp["x3"] / f_amp,
            "eo_velocity_m_s_per_n": v3 / f_amp, "gain": amp["x3"] / amp["x1"],
            "x1_amplitude_m": amp["x1"], "x2_amplitude_m": amp["x2"],
            "x3_amplitude_m": amp["x3"], "x21_amplitude_m": amp["x21"],
        }
        block.update(_electrical_columns(params, drive_mode, a, b, mom, method, led,
                                         u[..., [start, -1]]))
        for name in names:
            cols[name][rows] = np.broadcast_to(block[name], cols[name][rows].shape)
        if progress is not None:
            progress(rows.stop, n_ratio)
    return cols
