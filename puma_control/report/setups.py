"""Pieces the studies share: the joint trajectory of the joint-space studies and the
setup helpers."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from puma_control.analysis.metrics import tracking_errors
from puma_control.model.protocol import RobotModel
from puma_control.model.run_kinematics import frame_positions
from puma_control.report.defaults import JOINT_TRAJECTORY_DURATION
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.simulation.result import SimulationResult
from puma_control.trajectories import QuinticViaPoints

T = TypeVar("T")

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


def report_joint_trajectory(duration: float = JOINT_TRAJECTORY_DURATION) -> QuinticViaPoints:
    """The smooth 3-joint trajectory shared by the computed-torque, adaptive and robust
    studies (C2 piecewise quintic through :data:`JOINT_TRAJECTORY_POINTS`).

    Args:
        duration: Its length, in [s] (the via points are time-scaled to it).
    """
    times = np.array(JOINT_TRAJECTORY_TIMES) * (duration / JOINT_TRAJECTORY_TIMES[-1])
    return QuinticViaPoints(times, np.array(JOINT_TRAJECTORY_POINTS))


def desired_ee_path(model: RobotModel, q_desired: np.ndarray) -> np.ndarray:
    """End-effector positions along desired joint positions, world, in [m], shape (N, 3).

    Args:
        model: The robot (its kinematics).
        q_desired: Desired joint positions, in [rad], shape (N, nq).
    """
    return frame_positions(model, q_desired)


@dataclass(frozen=True, kw_only=True)
class JointTrackingMetrics(StudyMetrics):
    """Tracking errors of a joint-space run.

    Attributes:
        rms_error_joint_rad: RMS error of each joint, in [rad].
        max_error_joint_rad: Largest absolute error of each joint, in [rad].
        rms_error_joints_rad: RMS over all joints, in [rad].
        rms_error_cartesian_m: RMS distance of the end-effector from its desired path (the
            forward kinematics of the desired joint positions), in [m].
        max_error_cartesian_m: Largest such distance, in [m].
    """

    rms_error_joint_rad: tuple[float, ...]
    max_error_joint_rad: tuple[float, ...]
    rms_error_joints_rad: float
    rms_error_cartesian_m: float
    max_error_cartesian_m: float


def joint_tracking(result: SimulationResult, model: RobotModel) -> JointTrackingMetrics:
    """RMS and max joint errors [rad] and Cartesian errors [m] of a joint-space run.

    Args:
        result: The run; its telemetry holds ``q_desired``.
        model: The plant (its kinematics give the desired end-effector path).
    """
    q_desired = result.telemetry["q_desired"]
    joint = tracking_errors(result.t, result.q, q_desired)
    cartesian = tracking_errors(result.t, result.ee_position, desired_ee_path(model, q_desired))
    return JointTrackingMetrics(
        rms_error_joint_rad=tuple(float(v) for v in joint.rms),
        max_error_joint_rad=tuple(float(v) for v in joint.max_abs),
        rms_error_joints_rad=float(joint.rms_overall),
        rms_error_cartesian_m=float(cartesian.rms_norm),
        max_error_cartesian_m=float(cartesian.max_norm),
    )


def joint_tracking_metrics(result: SimulationResult, model: RobotModel, prefix: str = "") -> dict[str, float]:
    """:func:`joint_tracking` as a flat dict (``rms_error_joint1_rad``, ...), each key prefixed.

    Args:
        result: The run; its telemetry holds ``q_desired``.
        model: The plant (its kinematics give the desired end-effector path).
        prefix: Prepended to every key.
    """
    return {prefix + key: value for key, value in joint_tracking(result, model).flat().items()}


def timed(function: Callable[[], T]) -> tuple[T, float]:
    """``(function(), wall time in [s])``.

    Args:
        function: What to run, without arguments.
    """
    started = time.perf_counter()
    value = function()
    return value, time.perf_counter() - started
