"""Figures of the sliding-mode studies: boundary layers, parameter estimates, Lyapunov
functions and the disturbance-bound surfaces.

Like :mod:`puma_control.analysis.figures` they use the object-oriented matplotlib API and
return ``matplotlib.figure.Figure`` objects (no pyplot state, no GUI backend).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from puma_control.analysis.figures import DESIRED_STYLE, finish_panels, legend_width, stacked_axes
from puma_control.analysis.figures_decimation import plot_series
from puma_control.analysis.figures_margins import finish_layout

PARAMETER_NAMES = ("m", "m cx", "m cy", "m cz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
"""Pinocchio's order of the 10 inertial parameters of a body."""

PARAMETER_LEGEND_FONTSIZE = "x-small"
"""Font size of the parameter estimates' legends (right of their panels)."""

SURFACE_AXES_RECT = (0.3, 0.12, 4.2)
"""Left, bottom and side of the first surface's (square) axes box, in [inch], with room for
the panel titles and the figure title above (a fixed box costs no layout pass)."""

SURFACE_PANEL_PITCH = 4.95
"""Distance between the surfaces' axes boxes, in [inch]: the last panel's z label stays
inside the figure, which is 5 inches wide per panel."""

LAYER_STYLE: dict[str, Any] = {"color": "black", "linestyle": "--", "linewidth": 1.0}
"""The boundary layer's edges ``±φ``."""


def sliding_surface_figure(
    t: np.ndarray,
    s: np.ndarray,
    phi: np.ndarray,
    title: str,
    *,
    joints: Sequence[int] | None = None,
    log_scale: bool = False,
) -> Figure:
    """The sliding variable s and the boundary layer ``±φ`` per joint (report Figs. 15, 17,
    19, 22), in [rad/s].

    Args:
        t: Times, in [s], shape (N,).
        s: Sliding variable, in [rad/s], shape (N, nv).
        phi: Boundary-layer width, in [rad/s], shape (N, nv) or (nv,).
        title: Figure title.
        joints: Joint indices to show (default all).
        log_scale: Plot ``|s|`` and ``φ`` on a logarithmic axis instead (report Fig. 20).
    """
    s = np.asarray(s)
    phi = np.broadcast_to(np.asarray(phi, dtype=np.float64), s.shape)
    joints = list(range(s.shape[1])) if joints is None else list(joints)
    figure, axes = stacked_axes(len(joints))
    for axis, j in zip(axes, joints, strict=True):
        if log_scale:
            plot_series(axis, t, np.abs(s[:, j]), log=True, color="tab:red", label="|s|")
            plot_series(axis, t, phi[:, j], log=True, label="φ", **LAYER_STYLE)
        else:
            plot_series(axis, t, s[:, j], color="tab:red", label="s")
            plot_series(axis, t, phi[:, j], label="±φ", **LAYER_STYLE)
            plot_series(axis, t, -phi[:, j], **LAYER_STYLE)
    return finish_panels(figure, axes, [f"s{j + 1} [rad/s]" for j in joints], title)


def parameter_estimate_figure(
    t: np.ndarray,
    estimates: np.ndarray,
    title: str,
    *,
    true_values: np.ndarray | None = None,
    names: Sequence[str] | None = None,
    per_panel: int = 10,
) -> Figure:
    """Parameter estimates over time, ``per_panel`` parameters per panel (one body of
    standard parameters), true values dashed in the same colour.

    Args:
        t: Times, in [s], shape (N,).
        estimates: â over time, shape (N, n) (units per parameter: kg, kg m, kg m²).
        title: Figure title.
        true_values: The plant's values, shape (n,), drawn dashed.
        names: One label per parameter (default: Pinocchio's names with the body number).
        per_panel: Parameters per panel.
    """
    estimates = np.asarray(estimates)
    count = estimates.shape[1]
    if names is None:
        names = [f"{PARAMETER_NAMES[i % 10]} (body {i // 10 + 1})" for i in range(count)]
    panels = int(np.ceil(count / per_panel))
    figure, axes = stacked_axes(panels, height=2.6, right_margin=legend_width(names, PARAMETER_LEGEND_FONTSIZE))
    colours = [f"C{i}" for i in range(10)]
    for panel, axis in enumerate(axes):
        for offset, index in enumerate(range(panel * per_panel, min(count, (panel + 1) * per_panel))):
            colour = colours[offset % len(colours)]
            plot_series(axis, t, estimates[:, index], color=colour, label=names[index])
            if true_values is not None:
                axis.axhline(true_values[index], color=colour, linestyle=":", linewidth=1.0)
        axis.set_ylabel("estimate [SI]")
        axis.grid(alpha=0.3)
        axis.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=PARAMETER_LEGEND_FONTSIZE)
    axes[-1].set_xlabel("time [s]")
    figure.suptitle(title + ("  (dotted: true values)" if true_values is not None else ""))
    finish_layout(figure)
    return figure


def lyapunov_figure(t: np.ndarray, values: Mapping[str, np.ndarray], title: str) -> Figure:
    """Lyapunov functions V(t) of several runs, in [J], each relative to its start
    (``V(t) - V(0)``), which the theory says never rises.

    Args:
        t: Sample times, in [s], shape (N,).
        values: Label -> V along the run, in [J], shape (N,).
        title: Figure title.
    """
    figure, axes = stacked_axes(1, height=3.0)
    for label, value in values.items():
        plot_series(axes[0], t, value - value[0], label=label)
    axes[0].set_ylabel("V(t) - V(0) [J]")
    axes[0].set_xlabel("time [s]")
    axes[0].grid(alpha=0.3)
    axes[0].legend(loc="best")
    figure.suptitle(title)
    finish_layout(figure)
    return figure


def bound_surface_figure(
    axis_a: np.ndarray, axis_b: np.ndarray, values: np.ndarray, title: str, *, joint_labels=("q2", "q3")
) -> Figure:
    """Surfaces ``F_j(q_a, q_b)`` of the disturbance bound, one panel per joint (report
    Fig. 9); axes in [deg], F in [rad/s²].

    Args:
        axis_a: Grid of the first joint, in [rad], shape (na,).
        axis_b: Grid of the second joint, in [rad], shape (nb,).
        values: F on the grid, in [rad/s²], shape (na, nb, nv).
        title: Figure title.
        joint_labels: Names of the two grid joints.
    """
    nv = values.shape[2]
    width, height = 5.0 * nv, 4.8
    figure = Figure(figsize=(width, height))
    left, bottom, side = SURFACE_AXES_RECT
    grid_a, grid_b = np.meshgrid(np.degrees(axis_a), np.degrees(axis_b), indexing="ij")
    for j in range(nv):
        rect = ((left + SURFACE_PANEL_PITCH * j) / width, bottom / height, side / width, side / height)
        axis: Any = figure.add_axes(rect, projection="3d")
        axis.plot_surface(grid_a, grid_b, values[:, :, j], cmap="viridis", linewidth=0, antialiased=True)
        axis.set_xlabel(f"{joint_labels[0]} [deg]")
        axis.set_ylabel(f"{joint_labels[1]} [deg]")
        axis.set_zlabel(f"F{j + 1} [rad/s²]")
        axis.set_title(f"joint {j + 1}: max {values[:, :, j].max():.0f} rad/s²")
    figure.suptitle(title)
    return figure


def joint_comparison_figure(t: np.ndarray, q_desired: np.ndarray, runs: Mapping[str, np.ndarray], title: str) -> Figure:
    """Joint positions of several runs against the desired ones (green dashed), in [deg].

    Args:
        t: Sample times, in [s], shape (N,).
        q_desired: Desired joint positions, in [rad], shape (N, nq).
        runs: Label -> joint positions, in [rad], shape (N, nq).
        title: Figure title.
    """
    figure, axes = stacked_axes(q_desired.shape[1])
    for j, axis in enumerate(axes):
        for label, q in runs.items():
            plot_series(axis, t, np.degrees(q[:, j]), label=label)
        plot_series(axis, t, np.degrees(q_desired[:, j]), label="desired", **DESIRED_STYLE)
    return finish_panels(figure, axes, [f"q{j + 1} [deg]" for j in range(len(axes))], title)
