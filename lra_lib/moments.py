r"""Second moments of a trajectory over an analysis window.

Every energy of the ledger is a quadratic form of the per-interval vector
``w_k = [x_k, u_k, (u_{k+1} - u_k)/h]`` (:mod:`lra_lib.ledger`), and every
RMS amplitude a mean of squares, so the ledger needs of a window only its
Gram matrix :math:`G = \sum_k w_k w_k^T`, the sum :math:`\sum_k w_k`, and the
states at its two ends. :class:`WindowMoments` holds them.

:func:`moments_from_states` computes them from a formed trajectory.
:func:`window_moments` computes them without forming it: in a block of
``L`` steps every :math:`w_{bL+j}` is a fixed linear map
:math:`N_j` of the block's data :math:`y_b = [s_b, u_{bL}, \dots, u_{bL+L}]`
(start state and input samples, :class:`lra_lib.simulate.BlockMaps`), so

.. math:: G = \sum_j N_j \Big(\sum_b y_b y_b^T\Big) N_j^T,

a small Gram matrix of the block data pushed through ``L`` small maps.
For the draft's 6,667-sample window this costs a few hundred multiply-adds
per sample instead of forming and storing every state, which is what makes a
sweep fast.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .simulate import advance, block_maps, block_starts, block_windows

__all__ = ["WindowMoments", "interval_vectors", "moments_from_states", "window_moments"]


@dataclass(frozen=True)
class WindowMoments:
    """What the ledger needs of a window of ``count`` sample intervals.

    Attributes
    ----------
    gram : ndarray, shape (..., n + 2, n + 2)
        :math:`\\sum_k w_k w_k^T` over the window's intervals ``k``.
    total : ndarray, shape (..., n + 2)
        :math:`\\sum_k w_k`.
    count : int
        Number of intervals (samples in the window minus one).
    x_first, x_last : ndarray, shape (..., n)
        States at the window's first and last samples.
    z_penultimate : ndarray, shape (..., n + 1)
        ``[x, u]`` at the window's second-to-last sample (the draft's
        trapezoid weights it by 1/2).
    dt : float
        Sample interval. [s]
    """

    gram: np.ndarray
    total: np.ndarray
    count: int
    x_first: np.ndarray
    x_last: np.ndarray
    z_penultimate: np.ndarray
    dt: float

    @property
    def duration(self) -> float:
        """Length of the window. [s]"""
        return self.count * self.dt

    def rms_about_mean(self, weights) -> np.ndarray:
        """RMS about the mean of a linear combination ``weights . w`` of ``w``.

        Parameters
        ----------
        weights : array_like, shape (n + 2,)
            E.g. a unit vector picks one state.
        """
        c = np.asarray(weights, dtype=float)
        mean_sq = np.einsum("i,...ij,j->...", c, self.gram, c) / self.count
        mean = np.einsum("i,...i->...", c, self.total) / self.count
        return np.sqrt(np.maximum(mean_sq - mean**2, 0.0))

    def rms(self, weights) -> np.ndarray:
        """RMS of ``weights . w`` over the window (mean not removed)."""
        c = np.asarray(weights, dtype=float)
        return np.sqrt(np.einsum("i,...ij,j->...", c, self.gram, c) / self.count)


def interval_vectors(x, u, dt):
    """``w_k = [x_k, u_k, (u_{k+1} - u_k)/h]`` of every sample interval, shape (..., M-1, n+2)."""
    return np.concatenate([x[..., :-1, :], u[..., :-1, None],
                           (np.diff(u, axis=-1) / dt)[..., None]], axis=-1)


def moments_from_states(x, u, dt: float) -> WindowMoments:
    """Moments of a formed window: states ``x`` (..., M, n), force ``u`` (..., M)."""
    x = np.asarray(x, dtype=float)
    u = np.broadcast_to(np.asarray(u, dtype=float), x.shape[:-1])
    w = interval_vectors(x, u, dt)
    return WindowMoments(gram=np.swapaxes(w, -1, -2) @ w, total=w.sum(axis=-2),
                         count=w.shape[-2], x_first=x[..., 0, :], x_last=x[..., -1, :],
                         z_penultimate=w[..., -1, :-1], dt=float(dt))


def window_moments(phi, gamma0, gamma1, u, start: int, dt: float,
                   x0=None, block: int = 16) -> WindowMoments:
    """Moments of the window from sample ``start`` to the end, states unformed.

    Parameters
    ----------
    phi, gamma0, gamma1 : ndarray
        From :func:`lra_lib.simulate.discretize` (batched over systems).
    u : ndarray, shape (..., N)
        Input samples of the whole run.
    start : int
        First sample of the window, ``0 <= start <= N - 2``.
    dt : float
        Sample interval. [s]
    x0 : ndarray, optional
        Initial state at sample 0; rest by default.
    block : int
        Steps per block inside the window.

    Returns
    -------
    WindowMoments
        Equal to :func:`moments_from_states` of the formed window, to round-off.
    """
    phi = np.asarray(phi, dtype=float)
    u = np.asarray(u, dtype=float)
    n = phi.shape[-1]
    n_int = u.shape[-1] - 1 - start
    if start < 0 or n_int < 1:
        raise ValueError(f"start must be in [0, {u.shape[-1] - 2}], got {start!r}")
    x_first = advance(phi, gamma0, gamma1, u, start, x0)
    u = u[..., start:]
    block = max(1, min(block, n_int))
    n_full, tail = divmod(n_int, block)
    maps = block_maps(phi, gamma0, gamma1, block)
    windows = block_windows(u, block, n_full + 1)
    starts = block_starts(maps.powers[..., block, :, :], maps.toeplitz[..., block, :, :],
                          windows[..., :n_full, :], x_first)

    # N_j: block data y = [s_b (n), u_b (L+1)] -> w at step j of the block.
    size = n + block + 1
    batch = maps.powers.shape[:-3]
    nmap = np.zeros(batch + (block, n + 2, size))
    nmap[..., :, :n, :n] = maps.powers[..., :block, :, :]
    nmap[..., :, :n, n:] = maps.toeplitz[..., :block, :, :]
    j = np.arange(block)
    nmap[..., j, n, n + j] = 1.0
    nmap[..., j, n + 1, n + j + 1] = 1.0 / dt
    nmap[..., j, n + 1, n + j] = -1.0 / dt

    full = np.concatenate(
        [starts[..., :n_full, :],
         np.broadcast_to(windows[..., :n_full, :], starts.shape[:-2] + (n_full, block + 1))],
        axis=-1)
    y_gram = np.swapaxes(full, -1, -2) @ full
    y_sum = full.sum(axis=-2)
    left = nmap @ y_gram[..., None, :, :]
    gram = np.einsum("...jad,...jbd->...ab", left, nmap)
    total = np.einsum("...jad,...d->...a", nmap, y_sum)

    y_tail = np.concatenate(
        [starts[..., n_full, :],
         np.broadcast_to(windows[..., n_full, :], starts.shape[:-2] + (block + 1,))], axis=-1)
    if tail:
        w_tail = np.einsum("...jad,...d->...ja", nmap[..., :tail, :, :], y_tail)
        gram = gram + np.swapaxes(w_tail, -1, -2) @ w_tail
        total = total + w_tail.sum(axis=-2)
        z_pen = w_tail[..., -1, :n + 1]
    else:
        y_prev = full[..., n_full - 1, :]
        z_pen = np.einsum("...ad,...d->...a", nmap[..., block - 1, :n + 1, :], y_prev)
    x_last = (np.einsum("...ij,...j->...i", maps.powers[..., tail, :, :], y_tail[..., :n])
              + np.einsum("...im,...m->...i", maps.toeplitz[..., tail, :, :], y_tail[..., n:]))
    return WindowMoments(gram=gram, total=total, count=n_int, x_first=x_first,
                         x_last=x_last, z_penultimate=z_pen, dt=float(dt))
