"""The pixel envelope of dense time series: per column it keeps the extremes and the first
and last samples exactly, it changes nothing for short series, paths or gaps, and a figure
drawn from it looks like the one drawn from every sample."""

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from puma_control.analysis.figures_decimation import (
    SAMPLES_PER_COLUMN,
    envelope_indices,
    plot_series,
    sample_columns,
)

RNG_SEED = 20261223
COLUMNS = 50
SAME_PIXEL_LEVEL = 64
"""Largest difference of one pixel's colour channel [0-255] still counted as the same
pixel between a figure drawn from the envelope and one drawn from every sample (antialiased
edges shift by a fraction of a pixel)."""
DIFFERENT_PIXELS_FRACTION = 2e-3
"""Largest fraction of the figure's pixels allowed to differ by more than SAME_PIXEL_LEVEL."""


def _series():
    rng = np.random.default_rng(RNG_SEED)
    t = np.linspace(0.0, 10.0, 10001)
    y = np.sin(t) + 0.2 * rng.standard_normal(t.size) + np.where(t > 6.0, 3.0, 0.0)  # noise and a step
    return t, y


def test_each_column_keeps_its_extremes_first_and_last_samples():
    t, y = _series()
    kept = envelope_indices(t, y, COLUMNS)
    assert np.all(np.diff(kept) > 0)
    assert kept[0] == 0 and kept[-1] == t.size - 1
    assert kept.size <= SAMPLES_PER_COLUMN * COLUMNS
    column = sample_columns(t, COLUMNS)
    assert np.array_equal(np.unique(column), np.arange(COLUMNS))
    width = (t[-1] - t[0]) / COLUMNS
    for c in range(COLUMNS):  # equal-width columns, in order
        inside = t[column == c]
        assert t[0] + c * width - 1e-12 <= inside[0] and inside[-1] <= t[0] + (c + 1) * width + 1e-12
    kept_column = column[kept]
    for c in range(COLUMNS):
        inside = np.flatnonzero(column == c)
        mine = kept[kept_column == c]
        assert y[mine].min() == y[inside].min() and y[mine].max() == y[inside].max()
        assert mine[0] == inside[0] and mine[-1] == inside[-1]


def test_short_series_paths_and_gaps_are_kept_whole():
    t, y = _series()
    short = SAMPLES_PER_COLUMN * COLUMNS
    assert np.array_equal(envelope_indices(t[:short], y[:short], COLUMNS), np.arange(short))
    assert np.array_equal(envelope_indices(t[::-1], y, COLUMNS), np.arange(t.size))  # not a time series
    gap = y.copy()
    gap[500] = np.nan
    assert np.array_equal(envelope_indices(t, gap, COLUMNS), np.arange(t.size))


def test_a_log_axis_keeps_the_smallest_positive_value():
    t = np.linspace(0.0, 1.0, 10001)
    y = np.abs(np.sin(40.0 * t)) + 1.0
    y[0], y[1] = 0.0, 1e-3  # the lowest positive value sits next to a zero in one column
    assert 1 not in envelope_indices(t, y, COLUMNS)
    assert 1 in envelope_indices(t, y, COLUMNS, log=True)


@pytest.mark.parametrize("log", [False, True])
def test_the_drawn_figure_is_the_same(log):
    t, y = _series()
    y = np.abs(y) + 1e-3 if log else y
    images = []
    for thin in (False, True):
        figure = Figure(figsize=(8.0, 3.0))
        axis = figure.add_subplot()
        if thin:
            plot_series(axis, t, y, log=log, label="signal")
        else:
            (axis.semilogy if log else axis.plot)(t, y, label="signal")
        assert len(axis.get_lines()[0].get_xdata()) < t.size if thin else True
        canvas = FigureCanvasAgg(figure)
        canvas.draw()
        images.append(np.asarray(canvas.buffer_rgba())[..., :3].astype(int))
    different = np.abs(images[0] - images[1]).max(axis=2) > SAME_PIXEL_LEVEL
    assert different.mean() < DIFFERENT_PIXELS_FRACTION
