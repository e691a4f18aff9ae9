"""Matplotlib figures of the interaction studies: arm poses against a wall, displacement and
step responses, force tracking, normalised force/position errors, force-filter states, joint
deviations and stability sweeps.

Like :mod:`puma_control.analysis.figures` (whose :func:`time_series_figure` several of these
build on), every function returns a ``matplotlib.figure.Figure`` made with the object-oriented
API: no GUI backend, no global pyplot state. Units are in the axis labels; positions and
forces are in world axes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from puma_control.analysis.figures import DESIRED_STYLE, fixed_margin_figure, legend_right, time_series_figure
from puma_control.analysis.figures_decimation import plot_series
from puma_control.analysis.figures_margins import finish_layout
from puma_control.model.protocol import RobotModel
from puma_control.simulation.result import SimulationResult

ARM_CHAIN_FRAMES = ("base_link", "joint2", "joint3", "joint4", "ee")
"""PUMA 560 frames whose origins, joined in this order, draw the arm: base, shoulder, elbow,
forearm start (after the lateral offset d3), tool flange."""

_AXES = {"x": 0, "y": 1, "z": 2}


def arm_poses_figure(
    model: RobotModel,
    configurations: Mapping[str, np.ndarray],
    title: str,
    *,
    walls: Mapping[str, float] | None = None,
    frames: Sequence[str] = ARM_CHAIN_FRAMES,
) -> Figure:
    """Side view (world x-z plane) of the arm in several configurations, as stick figures.

    Args:
        model: Robot model (for the frame positions).
        configurations: Label -> joint positions [rad], shape (nq,).
        title: Figure title.
        walls: Label -> x position [m] of a wall surface (normal along x), drawn as a
            vertical line.
        frames: Frames joined in order to draw the arm.
    """
    figure = fixed_margin_figure(6.5, 5.5)
    axis = figure.add_subplot()
    for index, (label, q) in enumerate(configurations.items()):
        points = np.array([model.frame_position(np.asarray(q, dtype=np.float64), name) for name in frames])
        axis.plot(points[:, 0], points[:, 2], "-o", color=f"C{index}", label=label, markersize=4)
    for label, x in (walls or {}).items():
        axis.axvline(x, color="0.3", linewidth=3, alpha=0.6)
        axis.annotate(label, (x, axis.get_ylim()[1]), rotation=90, va="top", ha="right", fontsize=8)
    axis.set_xlabel("x [m]")
    axis.set_ylabel("z [m]")
    axis.set_aspect("equal", adjustable="datalim")
    axis.grid(alpha=0.3)
    axis.legend(loc="lower left")
    figure.suptitle(title)
    finish_layout(figure)
    return figure


def displacement_figure(
    result: SimulationResult, title: str, *, axis: str = "x", expected: float | None = None, unit: str = "mm"
) -> Figure:
    """End-effector displacement from its start along one world axis against time, with the
    expected static displacement (green dashed) if given.

    Args:
        result: The run.
        title: Figure title.
        axis: ``"x"``, ``"y"`` or ``"z"``.
        expected: Expected displacement in ``unit`` (signed).
        unit: ``"mm"`` or ``"m"``.
    """
    scale = 1e3 if unit == "mm" else 1.0
    column = _AXES[axis]
    displacement = scale * (result.ee_position[:, column] - result.ee_position[0, column])
    desired = None if expected is None else [np.full_like(result.t, expected)]
    return time_series_figure(
        result.t, [(f"{axis} displacement [{unit}]", {"end-effector": displacement})], title, desired=desired
    )


def step_comparison_figure(
    responses: Mapping[str, tuple[np.ndarray, np.ndarray]],
    title: str,
    *,
    final: float | None = None,
    ylabel: str = "x [mm]",
) -> Figure:
    """Several step responses on one axis; the final value dashed.

    Args:
        responses: Label -> ``(t [s], y)``.
        title: Figure title.
        final: The static value, drawn dashed.
        ylabel: y-axis label.
    """
    figure = fixed_margin_figure(8.0, 4.2)
    axis = figure.add_subplot()
    for label, (t, y) in responses.items():
        plot_series(axis, t, y, label=label)
    if final is not None:
        axis.axhline(final, label="static value", **DESIRED_STYLE)
    axis.set_xlabel("time since the step [s]")
    axis.set_ylabel(ylabel)
    axis.grid(alpha=0.3)
    axis.legend(loc="best")
    figure.suptitle(title)
    finish_layout(figure)
    return figure


def force_tracking_figure(results: Mapping[str, SimulationResult], title: str, *, axis: str = "x") -> Figure:
    """Measured contact force (the force the tool applies, world axes) along one axis for
    several runs, with the first run's desired force (telemetry ``force_desired``) dashed.

    Args:
        results: Label -> run.
        title: Figure title.
        axis: ``"x"``, ``"y"`` or ``"z"``.
    """
    column = _AXES[axis]
    first = next(iter(results.values()))
    figure, ax = _single(title)
    for label, result in results.items():
        plot_series(ax, result.t, result.contact_force[:, column], label=label)
    if "force_desired" in first.telemetry:
        plot_series(ax, first.t, first.telemetry["force_desired"][:, column], label="desired", **DESIRED_STYLE)
    ax.set_ylabel(f"contact force {axis} [N]")
    ax.legend(loc="best")
    finish_layout(figure)
    return figure


def normalised_errors_figure(
    result: SimulationResult, title: str, *, force_axis: str = "x", position_axis: str = "z"
) -> Figure:
    """Force error ``f_d - f`` along ``force_axis`` and position error ``p - p_d`` along
    ``position_axis``, each divided by its largest magnitude, on one plot (the report's
    Fig. 36): out-of-phase curves show the two loops fighting. They fill the panel, so the
    legend sits right of it.

    Args:
        result: A hybrid run (telemetry ``force_desired``, ``p_error``).
        title: Figure title.
        force_axis: Axis of the force error.
        position_axis: Axis of the position error.
    """
    force_error = result.telemetry["force_error"][:, _AXES[force_axis]]
    position_error = result.telemetry["p_error"][:, _AXES[position_axis]]
    figure, ax = _single(title)
    for signal, label in (
        (force_error, f"force error {force_axis}"),
        (position_error, f"position error {position_axis}"),
    ):
        peak = float(np.nanmax(np.abs(signal))) or 1.0
        plot_series(ax, result.t, signal / peak, label=f"{label} / {peak:.3g} {'N' if 'force' in label else 'm'}")
    ax.set_ylabel("normalised error [-]")
    legend_right(figure, ax)
    return figure


def filter_states_figure(result: SimulationResult, title: str, *, axis: str = "x") -> Figure:
    """The parallel controller's force-filter states along one axis: ``p_f`` [mm],
    ``p_f'`` [mm/s], ``p_f''`` [mm/s^2] (telemetry ``filter_*``).

    Args:
        result: A parallel run.
        title: Figure title.
        axis: ``"x"``, ``"y"`` or ``"z"``.
    """
    column = _AXES[axis]
    panels = [
        (f"p_f {axis} [mm]", {"position": 1e3 * result.telemetry["filter_position"][:, column]}),
        (f"p_f' {axis} [mm/s]", {"velocity": 1e3 * result.telemetry["filter_velocity"][:, column]}),
        (f"p_f'' {axis} [mm/s^2]", {"acceleration": 1e3 * result.telemetry["filter_acceleration"][:, column]}),
    ]
    return time_series_figure(result.t, panels, title)


def joint_deviation_figure(t: np.ndarray, q: np.ndarray, q_desired: np.ndarray, title: str) -> Figure:
    """Measured and desired joint positions, one panel per joint, in [deg]; the desired ones
    (green dashed) are, for a task-space reference, its inverse kinematics.

    Args:
        t: Sample times, in [s], shape (N,).
        q: Measured joint positions, in [rad], shape (N, nq).
        q_desired: Desired joint positions, in [rad], shape (N, nq).
        title: Figure title.
    """
    panels = [(f"q{j + 1} [deg]", {"measured": np.degrees(q[:, j])}) for j in range(q.shape[1])]
    desired = [np.degrees(q_desired[:, j]) for j in range(q.shape[1])]
    return time_series_figure(t, panels, title, desired=desired)


def stability_sweep_figure(
    sweeps: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
    title: str,
    *,
    thresholds: Mapping[str, float] | None = None,
    xlabel: str = "K_df [N s/m]",
    ylabel: str = "late oscillation [N]",
) -> Figure:
    """A gain sweep: stable runs as filled dots, unstable ones as crosses, thresholds as
    vertical lines; the legend (two entries per sweep and one per threshold) right of the
    panel, where it hides no point.

    Args:
        sweeps: Label -> ``(gains, measure, stable)``, arrays of one length (gains in the
            x axis' unit, the measure in the y axis', stable as bools).
        title: Figure title.
        thresholds: Label -> threshold gain, drawn as a vertical line.
        xlabel: x-axis label.
        ylabel: y-axis label.
    """
    figure, ax = _single(title, xlabel=xlabel)
    colours = {label: f"C{index}" for index, label in enumerate(sweeps)}
    for label, (gains, measure, stable) in sweeps.items():
        order = np.argsort(gains)
        gains = np.asarray(gains, dtype=np.float64)[order]
        measure = np.maximum(np.asarray(measure, dtype=np.float64)[order], 1e-6)  # a settled run on the log axis
        stable = np.asarray(stable, dtype=bool)[order]
        colour = colours[label]
        ax.plot(gains, measure, color=colour, alpha=0.4)
        ax.plot(gains[stable], measure[stable], "o", color=colour, label=f"{label}: stable")
        ax.plot(gains[~stable], measure[~stable], "x", color=colour, label=f"{label}: unstable")
    for label, value in (thresholds or {}).items():
        if np.isfinite(value):
            ax.axvline(value, color=colours.get(label, "0.3"), linestyle=":", label=f"{label} threshold {value:.4g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylabel(ylabel)
    legend_right(figure, ax, fontsize=8)
    return figure


def _single(title: str, *, xlabel: str = "time [s]"):
    figure = fixed_margin_figure(8.0, 4.2)
    axis = figure.add_subplot()
    axis.set_xlabel(xlabel)
    axis.grid(alpha=0.3)
    figure.suptitle(title)
    return figure, axis
