"""Position inverse kinematics of a frame, for any :class:`RobotModel`: one point, or a path
warm-started point by point (used to build joint references from task-space paths)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError, ModelError
from puma_control.model.dense import solve
from puma_control.model.pinocchio_base import LOCAL_WORLD_ALIGNED
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import RobotModel
from puma_control.validation import as_vector

TOLERANCE = 1e-10
"""Default position error at which the Newton iteration stops, in [m]."""
MAX_ITERATIONS = 100
"""Default number of Newton steps before giving up."""


def position_inverse_kinematics(
    model: RobotModel,
    target: object,
    q_guess: object,
    frame: str | None = None,
    *,
    tolerance: float = TOLERANCE,
    max_iterations: int = MAX_ITERATIONS,
) -> np.ndarray:
    """Joint positions that put ``frame``'s origin at ``target`` (damped Newton steps).

    Iterates ``q <- q + J^T (J J^T + lambda^2 I)^-1 (target - p(q))`` on the position rows of
    the frame Jacobian, with a small ``lambda`` that only matters near a singularity. For a
    3-DOF arm the solution is the one of the posture branch ``q_guess`` lies on.

    Args:
        model: Robot model.
        target: Desired frame origin, world axes, in [m], shape (3,).
        q_guess: Start of the iteration, in [rad], shape (nq,).
        frame: Frame (default: the model's end-effector frame).
        tolerance: Position error, in [m], at which to stop.
        max_iterations: Newton steps before giving up.

    Raises:
        ModelError: No convergence (the target is out of reach, or a singularity is in the way).
    """
    goal = as_vector(target, 3, "target")
    q = as_vector(q_guess, model.nq, "q_guess").copy()
    return _newton(_FrameKinematics(model, frame), goal, q, tolerance, max_iterations)


DAMPING = 1e-6
"""Damping ``lambda^2`` of the Newton steps, in [m^2]: only matters near a singularity."""


class _FrameKinematics:
    """Position and position Jacobian of one frame, checked once: the Pinocchio backend's own
    calls without the per-call checks, any other model through its methods."""

    def __init__(self, model: RobotModel, frame: str | None) -> None:
        self.model, self.frame = model, frame
        self._pinocchio = False
        if type(model) is PinocchioModel:
            self._pinocchio = True
            self._pin_model, self._data = model.pinocchio_model, model.pinocchio_model.createData()
            self._frame_id = model._frame_id(frame)  # the model's lookup and its error for an unknown name

    def position(self, q: np.ndarray) -> np.ndarray:
        if not self._pinocchio:
            return self.model.frame_position(q, self.frame)
        pin.forwardKinematics(self._pin_model, self._data, q)
        return pin.updateFramePlacement(self._pin_model, self._data, self._frame_id).translation

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        if not self._pinocchio:
            return self.model.frame_jacobian(q, self.frame)[:3]
        return pin.computeFrameJacobian(self._pin_model, self._data, q, self._frame_id, LOCAL_WORLD_ALIGNED)[:3]


def _newton(
    kinematics: _FrameKinematics, goal: np.ndarray, q: np.ndarray, tolerance: float, iterations: int
) -> np.ndarray:
    """The damped Newton iteration of :func:`position_inverse_kinematics` from ``q``."""
    damping = DAMPING * np.eye(3)
    for _ in range(iterations):
        error = goal - kinematics.position(q)
        if math.sqrt(error.dot(error)) <= tolerance:  # numpy.linalg.norm's own formula for a vector
            return q
        jacobian = kinematics.jacobian(q)
        q = q + jacobian.T @ solve(jacobian @ jacobian.T + damping, error)
    raise ModelError(
        f"inverse kinematics did not reach {goal.tolist()} within {tolerance} m in {iterations} steps "
        f"(remaining error {np.linalg.norm(error):.3g} m); the point may be out of reach or at a singularity"
    )


def joint_path(model: RobotModel, positions: object, q_start: object, frame: str | None = None) -> np.ndarray:
    """Joint positions along a path of frame positions, each solution warm-started from the
    previous one (so the arm stays on ``q_start``'s posture branch).

    Args:
        model: Robot model.
        positions: Frame origins, world axes, in [m], shape (N, 3).
        q_start: Joint positions near the first point, in [rad], shape (nq,).
        frame: Frame (default: the model's end-effector frame).

    Returns:
        Joint positions, in [rad], shape (N, nq).
    """
    path = np.asarray(positions, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 3:
        raise InvalidInputError(f"positions must have shape (N, 3), got {path.shape}")
    out = np.empty((path.shape[0], model.nq))
    q = as_vector(q_start, model.nq, "q_start")
    if not np.isfinite(path).all():
        raise InvalidInputError("positions contain NaN or inf; pass finite frame positions")
    kinematics = _FrameKinematics(model, frame)
    if not len(path):
        return out
    moves = np.flatnonzero(np.r_[True, np.any(path[1:] != path[:-1], axis=1)])  # a held point keeps its solution
    for start, end in zip(moves, [*moves[1:], path.shape[0]], strict=True):
        q = _newton(kinematics, path[start], q, TOLERANCE, MAX_ITERATIONS)
        out[start:end] = q
    return out
