"""Dense time series thinned to a figure's pixel resolution before they are drawn.

A 10 s run logged at 1 kHz has 10001 samples; a 6.75-inch panel saved at 100 dpi has 675
pixel columns. Drawing every sample costs time (transforming, clipping and simplifying the
path, and the legend's search for an empty spot) for nothing the eye can see. Per column of
width ``1 / ENVELOPE_DPI`` inch, :func:`envelope_indices` keeps the first and last samples and
those of the smallest and largest values (the "M4" envelope of line-chart rendering), in
their original order: every extreme and every step stays exactly where it was, and the drawn
line covers the same pixels.
"""

from __future__ import annotations

from typing import Any

import numpy as np

ENVELOPE_DPI = 220.0
"""Envelope columns per inch of the panel: two per pixel at the figures' largest saved
resolution (110 dpi, ``run --plot``; ``reproduce`` saves at 100), so a column never spans more
than half a pixel."""

SAMPLES_PER_COLUMN = 4
"""A series with no more than this many samples per column is drawn as it is: the envelope
keeps up to four samples per column, so it could not be shorter."""


def envelope_indices(x: np.ndarray, y: np.ndarray, columns: int, *, log: bool = False) -> np.ndarray:
    """Indices of the samples to draw: per column of ``x``, the first, the last, the smallest
    and the largest ``y``, sorted (so the line is drawn in its original order).

    On a logarithmic axis the order of the values is the same (values <= 0 fall below every
    other), so the envelope is too; ``log`` also keeps the smallest positive value, which sets
    such an axis's lower limit.

    The identity (every index) for a short series (at most ``SAMPLES_PER_COLUMN * columns``
    samples), for ``x`` that is not non-decreasing (a path, not a time series) and for ``y``
    with non-finite values (gaps a line must keep).

    Args:
        x: Abscissae, e.g. times in [s], shape (N,).
        y: Ordinates, any unit, shape (N,).
        columns: Number of equal-width columns over ``[x[0], x[-1]]``, at least 1.
        log: ``y`` is drawn on a logarithmic axis.

    Returns:
        Increasing indices into ``x`` and ``y``, always with ``0`` and ``N - 1``.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    count = x.shape[0]
    every = np.arange(count)
    if count <= SAMPLES_PER_COLUMN * max(columns, 1) or x.shape != y.shape:
        return every
    span = x[-1] - x[0]
    if not (span > 0.0 and np.all(np.diff(x) >= 0.0) and np.all(np.isfinite(y))):
        return every
    column = sample_columns(x, columns)
    starts = np.flatnonzero(np.r_[True, column[1:] != column[:-1]])
    ends = np.r_[starts[1:], count] - 1
    by_value = np.lexsort((y, column))  # within each column (contiguous, as x is sorted): by y
    lowest = by_value[starts]
    highest = by_value[ends]
    kept = [starts, ends, lowest, highest]
    if log and np.any(y > 0.0):
        kept.append(np.array([np.argmin(np.where(y > 0.0, y, np.inf))]))
    return np.unique(np.concatenate(kept))


def sample_columns(x: np.ndarray, columns: int) -> np.ndarray:
    """The column (0 to ``columns - 1``) of each sample, for ``columns`` equal-width columns
    over ``[x[0], x[-1]]``; the last sample belongs to the last column.

    Args:
        x: Non-decreasing abscissae with ``x[-1] > x[0]``, shape (N,).
        columns: Number of columns, at least 1.
    """
    x = np.asarray(x, dtype=np.float64)
    return np.minimum((columns * ((x - x[0]) / (x[-1] - x[0]))).astype(np.int64), columns - 1)


def panel_columns(axis: Any) -> int:
    """Envelope columns for a panel: its width, in [inch], times :data:`ENVELOPE_DPI`.

    Args:
        axis: A matplotlib ``Axes`` (its position in the figure sets the width; under a
            layout engine, which places it only when drawn, the figure's width is used).
    """
    figure = axis.get_figure()
    width = figure.get_figwidth()
    if figure.get_layout_engine() is None:
        width *= axis.get_position().width
    return max(int(np.ceil(width * ENVELOPE_DPI)), 1)


def plot_series(axis: Any, x: np.ndarray, y: np.ndarray, *fmt: str, log: bool = False, **style: Any):
    """``axis.plot(x, y, *fmt, **style)`` with the series thinned to its pixel envelope
    (:func:`envelope_indices` over the panel's :func:`panel_columns`); with ``log``, on a
    logarithmic y axis (``axis.semilogy``).

    Args:
        axis: The matplotlib ``Axes`` to draw in.
        x: Abscissae, e.g. times in [s], shape (N,).
        y: Ordinates, shape (N,).
        fmt: An optional matplotlib format string (``"o"``).
        log: Draw on a logarithmic y axis.
        style: Line properties (``label``, ``color``, ...).

    Returns:
        The list of ``Line2D`` that ``axis.plot`` returns.
    """
    x = np.asarray(x)
    y = np.asarray(y)
    keep = envelope_indices(x, y, panel_columns(axis), log=log)
    draw = axis.semilogy if log else axis.plot
    return draw(x[keep], y[keep], *fmt, **style)
