"""Pieces the studies share: the joint trajectory of the joint-space studies and the
setup helpers."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from puma_control.analysis.metrics import tracking_errors
from puma_control.model.protocol import RobotModel
from puma_control.simulation.result import SimulationResult
from puma_control.trajectories import QuinticViaPoints

JOINT_TRAJECTORY_TIMES = (0.0, 2.5, 5.0, 7.5, 10.0)
"""Times of the via points of the joint-space studies' trajectory, in [s]."""

JOINT_TRAJECTORY_POINTS = (
    (0.0, np.pi / 4, -np.pi),  # qn's arm joints (q3 = -pi, the same as qn's pi, inside the limits)
    (0.8, 0.3, -2.6),
    (0.2, 0.9, -3.6),
    (-0.6, 0.5, -2.9),
    (0.0, np.pi / 4, -np.pi),
)
"""Via points of the 3-DOF arm, in [rad]: a 10 s loop that moves all three joints by 0.5-1.4
rad, starting and ending at rest in the nominal pose, away from singularities."""


def report_joint_trajectory(duration: float = 10.0) -> QuinticViaPoints:
    """The smooth 3-joint trajectory shared by the computed-torque, adaptive and robust
    studies (C2 piecewise quintic through :data:`JOINT_TRAJECTORY_POINTS`), time-scaled to
    ``duration`` seconds."""
    times = np.array(JOINT_TRAJECTORY_TIMES) * (duration / JOINT_TRAJECTORY_TIMES[-1])
    return QuinticViaPoints(times, np.array(JOINT_TRAJECTORY_POINTS))


def desired_ee_path(model: RobotModel, q_desired: np.ndarray) -> np.ndarray:
    """End-effector positions along desired joint positions, world, in [m], shape (N, 3)."""
    return np.array([model.frame_position(q) for q in q_desired])


def joint_tracking_metrics(result: SimulationResult, model: RobotModel, prefix: str = "") -> dict[str, float]:
    """RMS and max joint error per joint [rad] and Cartesian error [m] of a joint-space run."""
    q_desired = result.telemetry["q_desired"]
    joint = tracking_errors(result.t, result.q, q_desired)
    cartesian = tracking_errors(result.t, result.ee_position, desired_ee_path(model, q_desired))
    metrics = {}
    for j, (rms, peak) in enumerate(zip(joint.rms, joint.max_abs, strict=False), start=1):
        metrics[f"{prefix}rms_error_joint{j}_rad"] = float(rms)
        metrics[f"{prefix}max_error_joint{j}_rad"] = float(peak)
    metrics[f"{prefix}rms_error_joints_rad"] = float(joint.rms_overall)
    metrics[f"{prefix}rms_error_cartesian_m"] = float(cartesian.rms_norm)
    metrics[f"{prefix}max_error_cartesian_m"] = float(cartesian.max_norm)
    return metrics


def timed(function: Callable[[], object]) -> tuple[object, float]:
    """``(function(), wall time in [s])``."""
    started = time.perf_counter()
    value = function()
    return value, time.perf_counter() - started
