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

from puma_control.simulation.result import SimulationResult

DESIRED_STYLE: dict[str, Any] = {"color": "tab:green", "linestyle": "--", "linewidth": 1.6}
"""Desired signals are green dashed throughout, as in the source report."""


PANEL_MARGINS = {"left": 1.0, "right": 0.25, "bottom": 0.6, "top": 0.55, "gap": 0.25}
"""Fixed margins of stacked panels, in [inch]: room for tick labels of up to about 8
characters and the y label (left), the time label (bottom), the title (top) and between
panels (gap; inner panels share the time axis, so they have no x tick labels). Fixed margins
instead of the constrained layout: the layout solver took about half of a figure's drawing."""


def stacked_axes(
    count: int, height: float = 2.2, width: float = 8.0, sharex: bool = True, *, legend_outside: bool = False
):
    """A figure with ``count`` panels stacked vertically.

    Args:
        count: Number of panels.
        height: Height per panel, in [inch].
        width: Figure width, in [inch].
        sharex: Share the x (time) axis.
        legend_outside: Legends will sit outside the panels (right of them): the margins are
            then left to the constrained layout, which makes room for them.

    Returns:
        ``(figure, axes)``.
    """
    total = height * count + 0.6
    if legend_outside:
        figure = Figure(figsize=(width, total), layout="constrained")
    else:
        figure = fixed_margin_figure(width, total, count)
    axes = figure.subplots(count, 1, sharex=sharex, squeeze=False)[:, 0]
    return figure, axes


def fixed_margin_figure(width: float, height: float, count: int = 1) -> Figure:
    """A figure whose ``count`` stacked panels (made next by ``figure.subplots(count, 1)``)
    get the :data:`PANEL_MARGINS`, for panels whose legends sit inside them.

    Args:
        width: Figure width, in [inch].
        height: Figure height, in [inch].
        count: Number of panels stacked vertically.
    """
    m = PANEL_MARGINS
    figure = Figure(figsize=(width, height))
    panels_height = max(height - m["bottom"] - m["top"] - m["gap"] * (count - 1), 1e-3)
    figure.subplots_adjust(
        left=m["left"] / width,
        right=1.0 - m["right"] / width,
        bottom=m["bottom"] / height,
        top=1.0 - m["top"] / height,
        hspace=m["gap"] * count / panels_height,
    )
    return figure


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
        axis.plot(result.t, np.degrees(result.q[:, j]), color="tab:red", label="measured")
        axis.plot(result.t, np.degrees(q_desired[:, j]), label="desired", **DESIRED_STYLE)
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
            axis.plot(result.t, 1e3 * result.telemetry[error_key][:, j], label=label)
    return finish_panels(figure, axes, [f"e{j + 1} [mrad]" for j in range(len(axes))], title)


def cartesian_path_figure(desired: np.ndarray, actual: Mapping[str, np.ndarray], title: str) -> Figure:
    """Desired (green) and actual end-effector paths in 3-D, world axes, in [m].

    Args:
        desired: Desired path, in [m], shape (N, 3).
        actual: Label -> path, in [m], shape (N, 3).
        title: Figure title.
    """
    figure = Figure(figsize=(7.0, 6.0), layout="constrained")
    axis = figure.add_subplot(projection="3d")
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
            axis.plot(t, signal, label=label)
        if desired is not None and desired[index] is not None:
            axis.plot(t, desired[index], label="desired", **DESIRED_STYLE)
        axis.set_ylabel(ylabel)
        axis.grid(alpha=0.3)
        if len(signals) > 1 or desired is not None:
            axis.legend(loc="best")
    axes[-1].set_xlabel("time [s]")
    figure.suptitle(title)
    return figure
