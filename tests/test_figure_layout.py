"""Figures use fixed margins instead of the constrained layout: nothing they draw may fall
outside the figure (clipped), even with wide tick labels, with legends placed right of the
panels, and for the 3-D paths and surfaces."""

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.ticker import FuncFormatter

from puma_control.analysis.figures import PANEL_MARGINS, cartesian_path_figure, fixed_margin_figure, time_series_figure
from puma_control.analysis.figures_margins import fit_left_margin
from puma_control.analysis.force_figures import stability_sweep_figure, step_comparison_figure
from puma_control.analysis.sliding_figures import bound_surface_figure, parameter_estimate_figure

INSIDE_TOLERANCE = 0.5
"""Slack of the figure's extent check, in [pixel] (rounding of text extents)."""


def _drawn_extent_inside(figure) -> bool:
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    renderer = canvas.get_renderer()
    drawn = figure.get_tightbbox(renderer)  # in [inch]
    width, height = figure.get_size_inches()
    slack = INSIDE_TOLERANCE / figure.dpi
    return drawn.x0 >= -slack and drawn.y0 >= -slack and drawn.x1 <= width + slack and drawn.y1 <= height + slack


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1.5e5])
def test_stacked_panels_fit_in_the_figure(scale):
    t = np.linspace(0.0, 10.0, 2001)
    panels = [(f"signal {k} [unit]", {"a": -scale * np.sin(t + k), "b": scale * np.cos(t)}) for k in range(3)]
    figure = time_series_figure(t, panels, "A title as long as the report's longest figure title here")
    assert figure.get_layout_engine() is None
    assert _drawn_extent_inside(figure)


@pytest.mark.parametrize("names", [None, [f"a much longer parameter name {k}" for k in range(10)]])
def test_legends_right_of_the_panels_fit_in_the_figure(names):
    t = np.linspace(0.0, 1.0, 101)
    figure = parameter_estimate_figure(t, np.outer(t, np.arange(1.0, 11.0)), "estimates", names=names)
    assert figure.get_layout_engine() is None
    assert _drawn_extent_inside(figure)


def test_three_dimensional_figures_fit_in_the_figure():
    s = np.linspace(0.0, 1.0, 201)
    path = np.column_stack([0.45 + 0.2 * s, 0.4 * np.sin(6.0 * s), 0.5 + 0.16 * s**2])
    paths = cartesian_path_figure(path, {"actual": path + 1e-3}, "A title as long as the report's longest path title")
    a, b = np.linspace(-1.0, 4.0, 21), np.linspace(-4.0, 1.0, 25)
    values = np.stack([np.add.outer(a, b) ** 2 * 10.0**k for k in range(3)], axis=2)
    surfaces = bound_surface_figure(a, b, values, "Disturbance bound surfaces")
    for figure in (paths, surfaces):
        assert figure.get_layout_engine() is None
        assert _drawn_extent_inside(figure)


def test_single_panel_figures_fit_in_the_figure():
    gains = np.geomspace(4e3, 4e4, 9)
    sweep = stability_sweep_figure(
        {"run": (gains, np.geomspace(1e-6, 20.0, 9), gains < 2e4)}, "sweep", thresholds={"run": 2.079e4}
    )
    t = np.linspace(0.0, 5.0, 501)
    step = step_comparison_figure({"a": (t, 2e5 * (1 - np.exp(-t)))}, "step", final=2e5)
    for figure in (sweep, step):
        assert figure.get_layout_engine() is None
        assert _drawn_extent_inside(figure)


def test_a_legend_right_of_a_full_panel_hides_nothing_and_keeps_the_panel_size():
    gains = np.geomspace(4e3, 4e4, 9)
    figure = stability_sweep_figure(
        {name: (gains, np.geomspace(1e-6, 20.0, 9), gains < 2e4) for name in ("true_1ms", "planar_1ms", "true_2ms")},
        "sweep",
        thresholds={"true_1ms": 2.079e4, "planar_1ms": 2.079e4, "true_2ms": 7972.0},
    )
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    axis = figure.axes[0]
    legend = axis.get_legend().get_window_extent(canvas.get_renderer())
    panel = axis.get_window_extent(canvas.get_renderer())
    assert legend.x0 >= panel.x1  # beside the panel, not over its data
    panel_width = panel.width / figure.dpi  # in [inch]
    assert panel_width == pytest.approx(8.0 - PANEL_MARGINS["left"] - PANEL_MARGINS["right"])
    assert _drawn_extent_inside(figure)


def test_the_left_margin_widens_for_wide_tick_labels_only():
    def figure_with_labels(width_chars):
        figure = fixed_margin_figure(8.0, 4.2)
        axis = figure.add_subplot()
        axis.plot([0.0, 1.0], [0.0, 1.0])
        axis.set_ylabel("signal [unit]")
        axis.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:.{width_chars - 2}f}"))
        return figure

    narrow, wide = figure_with_labels(6), figure_with_labels(14)  # "0.0000" and "0.000000000000"
    assert not _drawn_extent_inside(wide)  # the fixed margin alone cuts them off
    fit_left_margin(narrow)
    fit_left_margin(wide)
    assert narrow.subplotpars.left == pytest.approx(PANEL_MARGINS["left"] / 8.0)  # unchanged
    assert _drawn_extent_inside(narrow) and _drawn_extent_inside(wide)
