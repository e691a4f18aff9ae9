"""Matplotlib figures of simulation results.

Figures are built with the object-oriented API (``matplotlib.figure.Figure``), so no GUI
backend or global pyplot state is involved: ``fig.savefig("x.png")`` works anywhere, and a
notebook displays the returned figure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import text_to_path

from puma_control.analysis.figures_decimation import plot_series
from puma_control.analysis.figures_margins import finish_layout
from puma_control.simulation.result import SimulationResult

DESIRED_STYLE: dict[str, Any] = {"color": "tab:green", "linestyle": "--", "linewidth": 1.6}
"""Desired signals are green dashed throughout, as in the source report."""


PANEL_MARGINS = {"left": 1.0, "right": 0.25, "bottom": 0.6, "top": 0.55, "gap": 0.25}
"""Fixed margins of stacked panels, in [inch]: room for tick labels of up to about 8
characters and the y label (left), the time label (bottom), the title (top) and between
panels (gap; inner panels share the time axis, so they have no x tick labels). Fixed margins
instead of the constrained layout: the layout solver took about half of a figure's drawing."""

PATH_AXES_RECT = (0.67, 0.04, 5.66)
"""Left, bottom and side of the 3-D path's (square) axes box in its 7 x 6 inch figure, in
[inch]: where the constrained layout put it (a fixed box costs no layout pass), leaving room
for the title above and the z label right."""

LEGEND_SLACK_PT = 6.0
"""Room kept beside a legend outside the panels, in [pt] (rounding of text extents, kerning)."""


def stacked_axes(
    count: int, height: float = 2.2, width: float = 8.0, sharex: bool = True, *, right_margin: float | None = None
):
    """A figure with ``count`` panels stacked vertically, with the :data:`PANEL_MARGINS`.

    Args:
        count: Number of panels.
        height: Height per panel, in [inch].
        width: Figure width, in [inch].
        sharex: Share the x (time) axis.
        right_margin: Room right of the panels, in [inch], for legends placed there (see
            :func:`legend_width`); default the margin of legends inside the panels.

    Returns:
        ``(figure, axes)``.
    """
    total = height * count + 0.6
    figure = fixed_margin_figure(width, total, count, right_margin=right_margin)
    axes = figure.subplots(count, 1, sharex=sharex, squeeze=False)[:, 0]
    return figure, axes


def fixed_margin_figure(width: float, height: float, count: int = 1, *, right_margin: float | None = None) -> Figure:
    """A figure whose ``count`` stacked panels (made next by ``figure.subplots(count, 1)``)
    get the :data:`PANEL_MARGINS`.

    Args:
        width: Figure width, in [inch].
        height: Figure height, in [inch].
        count: Number of panels stacked vertically.
        right_margin: Room right of the panels, in [inch] (default ``PANEL_MARGINS["right"]``).
    """
    m = PANEL_MARGINS
    right = m["right"] if right_margin is None else right_margin
    figure = Figure(figsize=(width, height))
    panels_height = max(height - m["bottom"] - m["top"] - m["gap"] * (count - 1), 1e-3)
    figure.subplots_adjust(
        left=m["left"] / width,
        right=1.0 - right / width,
        bottom=m["bottom"] / height,
        top=1.0 - m["top"] / height,
        hspace=m["gap"] * count / panels_height,
    )
    return figure


def legend_width(labels: Sequence[str], fontsize: str | float) -> float:
    """Width of a legend of ``labels`` (line handles, matplotlib's default paddings) placed
    just outside a panel with ``loc="center left", bbox_to_anchor=(1.0, 0.5)``, in [inch]:
    the right margin it needs.

    Args:
        labels: The legend's entries.
        fontsize: Its font size, in [pt] or a matplotlib size name (``"x-small"``).
    """
    font = FontProperties(size=fontsize)
    points = font.get_size_in_points()
    widest = max(
        (text_to_path.get_text_width_height_descent(label, font, ismath=False)[0] for label in labels), default=0.0
    )
    # borderaxespad + 2 borderpad + handlelength + handletextpad, in font sizes, and a slack
    paddings = (0.5 + 2 * 0.4 + 2.0 + 0.8) * points + LEGEND_SLACK_PT
    return (widest + paddings) / 72.0


def legend_right(figure: Figure, axis: Any, fontsize: str | float = "medium") -> None:
    """Put ``axis``'s legend right of it (centred on its height), in a figure made wider by
    the legend's :func:`legend_width`, so the panel keeps its size: for a panel whose data
    leave no corner free.

    Args:
        figure: The figure, with fixed margins (:func:`fixed_margin_figure`).
        axis: The panel whose labelled lines the legend lists.
        fontsize: The legend's font size, in [pt] or a matplotlib size name.
    """
    finish_layout(figure)
    width, height = figure.get_size_inches()
    left = figure.subplotpars.left * width
    panels = (figure.subplotpars.right - figure.subplotpars.left) * width
    room = legend_width(axis.get_legend_handles_labels()[1], fontsize)
    wider = left + panels + room
    figure.set_size_inches(wider, height)
    figure.subplots_adjust(left=left / wider, right=(left + panels) / wider)
    axis.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=fontsize)


def finish_panels(figure: Figure, axes: Sequence[Any], ylabels: Sequence[str], title: str) -> Figure:
    """Label stacked time panels: each panel's y label and grid, the legend on the first, the
    time axis [s] on the last, and the title.

    Args:
        figure: The figure of :func:`stacked_axes`.
        axes: Its panels, top to bottom.
        ylabels: One y-axis label per panel, with its unit.
        title: Figure title.

    Returns:
        ``figure``.
    """
    for axis, label in zip(axes, ylabels, strict=True):
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("time [s]")
    figure.suptitle(title)
    finish_layout(figure)
    return figure


def joint_tracking_figure(result: SimulationResult, title: str, *, desired_key: str = "q_desired") -> Figure:
    """Measured and desired joint positions, one panel per joint, in [deg].

    Args:
        result: A joint-space run.
        title: Figure title.
        desired_key: Telemetry key of the desired joint positions.
    """
    q_desired = result.telemetry[desired_key]
    figure, axes = stacked_axes(result.q.shape[1])
    for j, axis in enumerate(axes):
        plot_series(axis, result.t, np.degrees(result.q[:, j]), color="tab:red", label="measured")
        plot_series(axis, result.t, np.degrees(q_desired[:, j]), label="desired", **DESIRED_STYLE)
    return finish_panels(figure, axes, [f"q{j + 1} [deg]" for j in range(len(axes))], title)


def joint_error_figure(results: Mapping[str, SimulationResult], title: str, *, error_key: str = "q_error") -> Figure:
    """Joint tracking errors ``q - q_d`` of several runs, one panel per joint, in [mrad].

    Args:
        results: Label -> run.
        title: Figure title.
        error_key: Telemetry key of the joint errors.
    """
    first = next(iter(results.values()))
    figure, axes = stacked_axes(first.q.shape[1])
    for label, result in results.items():
        for j, axis in enumerate(axes):
            plot_series(axis, result.t, 1e3 * result.telemetry[error_key][:, j], label=label)
    return finish_panels(figure, axes, [f"e{j + 1} [mrad]" for j in range(len(axes))], title)


def cartesian_path_figure(desired: np.ndarray, actual: Mapping[str, np.ndarray], title: str) -> Figure:
    """Desired (green) and actual end-effector paths in 3-D, world axes, in [m].

    Args:
        desired: Desired path, in [m], shape (N, 3).
        actual: Label -> path, in [m], shape (N, 3).
        title: Figure title.
    """
    width, height = 7.0, 6.0
    figure = Figure(figsize=(width, height))
    left, bottom, side = PATH_AXES_RECT
    axis: Any = figure.add_axes((left / width, bottom / height, side / width, side / height), projection="3d")
    axis.plot(*desired.T, label="desired", **DESIRED_STYLE)
    colours = ["tab:red", "gold", "tab:blue", "tab:purple"]
    for (label, path), colour in zip(actual.items(), colours, strict=False):
        axis.plot(*path.T, color=colour, label=label)
    axis.set_xlabel("x [m]")
    axis.set_ylabel("y [m]")
    axis.set_zlabel("z [m]")
    axis.legend(loc="best")
    figure.suptitle(title)
    return figure


def time_series_figure(
    t: np.ndarray,
    panels: Sequence[tuple[str, Mapping[str, np.ndarray]]],
    title: str,
    *,
    desired: Sequence[np.ndarray | None] | None = None,
) -> Figure:
    """Generic stacked panels against time, an optional desired signal per panel green dashed.

    Args:
        t: Sample times, in [s], shape (N,).
        panels: Per panel ``(ylabel, {label: signal})``, signals of shape (N,).
        title: Figure title.
        desired: Per panel a desired signal (N,) or None.
    """
    figure, axes = stacked_axes(len(panels))
    for index, (axis, (ylabel, signals)) in enumerate(zip(axes, panels, strict=False)):
        for label, signal in signals.items():
            plot_series(axis, t, signal, label=label)
        wanted = None if desired is None else desired[index]
        if wanted is not None:
            plot_series(axis, t, wanted, label="desired", **DESIRED_STYLE)
        axis.set_ylabel(ylabel)
        axis.grid(alpha=0.3)
        if len(signals) > 1 or desired is not None:
            axis.legend(loc="best")
    axes[-1].set_xlabel("time [s]")
    figure.suptitle(title)
    finish_layout(figure)
    return figure
