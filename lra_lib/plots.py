"""Plots of sweep tables and steady-state responses.

Every function takes results, draws on ``ax`` (a new figure's axes when
``None``) and returns the axes. Colour maps are colour-blind safe
(``cividis`` for magnitudes, ``PuOr`` for signed quantities).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm, TwoSlopeNorm

from .sweep import COLUMNS, SweepTable

__all__ = ["HEATMAP_QUANTITIES", "plot_heatmap", "draw_schematic"]

#: Quantities of the draft's Figures 2-6 (and eo), with a label and scale.
#: name -> (colour-bar label, logarithmic colour scale)
HEATMAP_QUANTITIES = {
    "leak_percent": ("draft's energy leak (E_so - E_B1 - E_B3)/E_so [%]", False),
    "relative_residual": ("|ledger residual| / E_so [-]", True),
    "source_energy_j": ("actuator energy output E_so [J]", True),
    "skin_damper_energy_j": ("energy dissipated in the skin E_B3 [J]", True),
    "skin_input_energy_j": ("energy into the skin E_sk [J]", True),
    "lra_damper_energy_j": ("energy dissipated in the LRA damper E_B1 [J]", True),
    "ee": ("energy efficiency ee = E_sk / E_so [-]", True),
    "eo_displacement_m_per_n": ("eo: skin displacement per force [m/N]", True),
    "eo_velocity_m_s_per_n": ("eo: skin velocity per force [m/(s N)]", True),
    "gain": ("gain: skin / LRA-mass displacement [-]", False),
    "x1_amplitude_m": ("LRA-mass displacement amplitude [m]", True),
    "x3_amplitude_m": ("skin displacement amplitude [m]", True),
    "x21_amplitude_m": ("LRA stroke amplitude |x2 - x1| [m]", True),
}


def _edges(centres):
    """Cell edges for geometrically spaced centres."""
    c = np.log(np.asarray(centres, dtype=float))
    if c.size == 1:
        return np.exp(c[0] + np.array([-0.01, 0.01]))
    mid = (c[1:] + c[:-1]) / 2
    return np.exp(np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]]))


def plot_heatmap(table: SweepTable, quantity: str, ax=None, log: bool | None = None,
                 annotate: bool | None = None, cmap: str | None = None):
    """Heatmap of one column of a sweep over (frequency ratio, zeta).

    Parameters
    ----------
    table : SweepTable
        From :func:`lra_lib.sweep.sweep` or :meth:`SweepTable.from_csv`.
    quantity : str
        A column name; :data:`HEATMAP_QUANTITIES` lists the usual ones.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    log : bool, optional
        Logarithmic colour scale; by default as :data:`HEATMAP_QUANTITIES`.
    annotate : bool, optional
        Print each cell's value; by default for grids of at most 12 x 12.
    cmap : str, optional
        Colour map; ``cividis``, or ``PuOr`` for a quantity of both signs.

    Returns
    -------
    matplotlib.axes.Axes

    Raises
    ------
    ValueError
        If ``quantity`` is not a column of the table.
    """
    if quantity not in table.columns:
        raise ValueError(f"unknown quantity {quantity!r}; known: {', '.join(table.columns)}")
    description, unit = COLUMNS.get(quantity, (quantity, "-"))
    label, default_log = HEATMAP_QUANTITIES.get(quantity, (f"{description} [{unit}]", False))
    values = table.grid(quantity)
    log = default_log if log is None else log
    if log and not np.all(values > 0):
        log = False
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    signed = np.nanmin(values) < 0 < np.nanmax(values)
    if log:
        norm = LogNorm(vmin=np.nanmin(values), vmax=np.nanmax(values))
    elif signed:
        bound = np.nanmax(np.abs(values))
        norm = TwoSlopeNorm(0.0, -bound, bound)
    else:
        norm = None
    cmap = cmap or ("PuOr" if signed and not log else "cividis")
    mesh = ax.pcolormesh(_edges(table.ratios), _edges(table.zetas), values.T,
                         norm=norm, cmap=cmap, shading="flat")
    ax.set_xscale("log")
    ax.set_yscale("log")
    xt = table.ratios if table.n_ratio <= 12 else np.linspace(table.ratios[0], table.ratios[-1], 5)
    ax.set_xticks(xt, [f"{v:.3f}" for v in xt], minor=False)
    ax.set_xticks([], minor=True)
    experiment = table.meta.get("experiment", "drive")
    ax.set_xlabel("drive frequency / f_n [-]" if experiment == "drive"
                  else "LRA natural frequency / drive frequency [-]")
    ax.set_ylabel("LRA damping ratio ζ [-]")
    cbar = ax.figure.colorbar(mesh, ax=ax)
    cbar.set_label(label)
    annotate = (table.n_ratio <= 12 and table.n_zeta <= 12) if annotate is None else annotate
    if annotate:
        rgba = mesh.to_rgba(values)
        for i, r in enumerate(table.ratios):
            for j, z in enumerate(table.zetas):
                lum = 0.299 * rgba[i, j, 0] + 0.587 * rgba[i, j, 1] + 0.114 * rgba[i, j, 2]
                ax.text(r, z, f"{values[i, j]:.3g}", ha="center", va="center",
                        fontsize=7, color="black" if lum > 0.5 else "white")
    meta = table.meta
    if meta:
        ax.set_title(f"{meta.get('drive', '')} drive, {meta.get('method', '')} method",
                     fontsize=10)
    return ax


def _spring(ax, x0, x1, y, label, coils=6, height=0.12):
    xs = np.linspace(x0 + 0.1 * (x1 - x0), x1 - 0.1 * (x1 - x0), 2 * coils + 1)
    ys = y + height * np.array([0] + [(-1) ** i for i in range(2 * coils - 1)] + [0])
    ax.plot([x0, xs[0]], [y, y], "k", lw=1.2)
    ax.plot(xs, ys, "k", lw=1.2)
    ax.plot([xs[-1], x1], [y, y], "k", lw=1.2)
    ax.text((x0 + x1) / 2, y + height + 0.08, label, ha="center", va="bottom")


def _damper(ax, x0, x1, y, label, width=0.14):
    mid = (x0 + x1) / 2
    ax.plot([x0, mid + 0.05], [y, y], "k", lw=1.2)
    ax.plot([mid - 0.1, mid + 0.15, mid + 0.15, mid - 0.1],
            [y + width, y + width, y - width, y - width], "k", lw=1.2)
    ax.plot([mid + 0.05, mid + 0.05], [y - 0.8 * width, y + 0.8 * width], "k", lw=2)
    ax.plot([mid + 0.15, x1], [y, y], "k", lw=1.2)
    ax.text(mid, y - width - 0.08, label, ha="center", va="top")


def draw_schematic(ax=None):
    """The lumped model: M1 -(K1, B1)- M2 -(K2)- M3 -(B3)- hand.

    Positive displacements point right; the actuator force acts as -f on
    M1 and +f on M2. Returns the axes.
    """
    from matplotlib.patches import FancyArrowPatch, Rectangle

    if ax is None:
        _, ax = plt.subplots(figsize=(8, 2.6), layout="constrained")
    boxes = {"M1\nLRA mass": (0.0, 1.0), "M2\ncase": (2.2, 1.4), "M3\nskin": (5.0, 0.8)}
    y = 0.0
    for label, (x, w) in boxes.items():
        ax.add_patch(Rectangle((x, y - 0.5), w, 1.0, fc="#dde6f0", ec="k", lw=1.2))
        ax.text(x + w / 2, y, label, ha="center", va="center")
    _spring(ax, 1.0, 2.2, y + 0.25, "K1")
    _damper(ax, 1.0, 2.2, y - 0.25, "B1")
    _spring(ax, 3.6, 5.0, y, "K2")
    _damper(ax, 5.8, 7.0, y, "B3")
    ax.add_patch(Rectangle((7.0, -0.6), 0.15, 1.2, fc="none", ec="k", hatch="///", lw=0))
    ax.plot([7.0, 7.0], [-0.6, 0.6], "k", lw=1.5)
    ax.text(7.25, 0.0, "hand\n(fixed)", ha="left", va="center")
    for x, w, name in ((0.0, 1.0, "x1"), (2.2, 1.4, "x2"), (5.0, 0.8, "x3")):
        ax.add_patch(FancyArrowPatch((x + 0.1, 0.75), (x + 0.7, 0.75),
                                     arrowstyle="-|>", mutation_scale=12, lw=1.2))
        ax.text(x + 0.75, 0.75, name, ha="left", va="center")
    ax.add_patch(FancyArrowPatch((0.8, -0.75), (0.2, -0.75), arrowstyle="-|>",
                                 mutation_scale=12, lw=1.5, color="C3"))
    ax.text(0.5, -0.95, "-f", ha="center", va="top", color="C3")
    ax.add_patch(FancyArrowPatch((2.4, -0.75), (3.0, -0.75), arrowstyle="-|>",
                                 mutation_scale=12, lw=1.5, color="C3"))
    ax.text(2.7, -0.95, "+f", ha="center", va="top", color="C3")
    ax.set_xlim(-0.3, 8.2)
    ax.set_ylim(-1.3, 1.1)
    ax.set_aspect("equal")
    ax.axis("off")
    return ax
