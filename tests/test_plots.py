"""Heatmaps: labelled axes and colour bars, the values drawn."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lra_lib.plots import HEATMAP_QUANTITIES, plot_heatmap  # noqa: E402
from lra_lib.sweep import sweep  # noqa: E402


@pytest.fixture(scope="module")
def table():
    return sweep(n_ratio=4, n_zeta=3, method="steady")


@pytest.mark.parametrize("quantity", sorted(HEATMAP_QUANTITIES))
def test_every_quantity_plots_with_labels(table, quantity):
    ax = plot_heatmap(table, quantity)
    assert "[-]" in ax.get_xlabel() and "ζ" in ax.get_ylabel()
    cbar_label = ax.figure.axes[-1].get_ylabel()
    assert cbar_label == HEATMAP_QUANTITIES[quantity][0]
    mesh = ax.collections[0]
    np.testing.assert_allclose(np.asarray(mesh.get_array()).reshape(3, 4),
                               table.grid(quantity).T)
    assert len(ax.texts) == 12
    plt.close(ax.figure)


def test_log_scale_for_energies(table):
    ax = plot_heatmap(table, "source_energy_j")
    assert isinstance(ax.collections[0].norm, matplotlib.colors.LogNorm)
    plt.close(ax.figure)


def test_draws_on_given_axes(table):
    fig, axes = plt.subplots(1, 2)
    assert plot_heatmap(table, "ee", ax=axes[1], annotate=False) is axes[1]
    assert len(axes[1].texts) == 0
    plt.close(fig)


def test_unknown_quantity(table):
    with pytest.raises(ValueError, match="unknown quantity 'power'"):
        plot_heatmap(table, "power")


def test_schematic_names_every_element():
    from lra_lib.plots import draw_schematic
    ax = draw_schematic()
    texts = " ".join(t.get_text() for t in ax.texts)
    for label in ("M1", "M2", "M3", "K1", "K2", "B1", "B3", "x1", "x2", "x3", "-f", "+f"):
        assert label in texts, label
    plt.close(ax.figure)
