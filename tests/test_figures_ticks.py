"""Panels make only the ticks they draw: the same pixels from fewer ticks, and a later change
of scale still gets that scale's own ticks."""

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator

from puma_control.analysis.figures_ticks import InViewLocator, in_view_ticks


def _panels(trim: bool):
    figure = Figure(figsize=(8.0, 5.0))
    axes = figure.subplots(2, 1, sharex=True)
    t = np.linspace(0.0, 10.0, 501)
    axes[0].plot(t, 3.7 * np.sin(t))
    axes[1].semilogy(t, np.exp(t / 2.0))
    for axis in axes:
        axis.grid(alpha=0.3)
    if trim:
        in_view_ticks(figure)
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    return figure, np.asarray(canvas.buffer_rgba()).copy()


def test_the_same_pixels_from_fewer_ticks():
    (full, full_pixels), (trimmed, trimmed_pixels) = _panels(False), _panels(True)
    assert np.array_equal(full_pixels, trimmed_pixels)
    made = [len(panel.yaxis.majorTicks) + len(panel.xaxis.majorTicks) for panel in (full.axes[0], trimmed.axes[0])]
    assert made[1] < made[0]
    low, high = trimmed.axes[0].yaxis.get_view_interval()
    assert all(low <= loc <= high for loc in trimmed.axes[0].yaxis.get_majorticklocs())


def test_wrapping_is_done_once_and_a_new_scale_brings_its_own_locator():
    figure, _ = _panels(True)
    in_view_ticks(figure)
    locator = figure.axes[0].yaxis.get_major_locator()
    assert isinstance(locator, InViewLocator) and not isinstance(locator.base, InViewLocator)
    figure.axes[0].set_yscale("log")
    assert isinstance(figure.axes[0].yaxis.get_major_locator(), LogLocator)
