"""Position inverse kinematics of a frame, for any :class:`RobotModel`: one point, or a path
warm-started point by point (used to build joint references from task-space paths)."""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError, ModelError
from puma_control.model.protocol import RobotModel
from puma_control.validation import as_vector


def position_inverse_kinematics(
    model: RobotModel,
    target: object,
    q_guess: object,
    frame: str | None = None,
    *,
    tolerance: float = 1e-10,
    max_iterations: int = 100,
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
    damping = 1e-6
    for _ in range(max_iterations):
        error = goal - model.frame_position(q, frame)
        if float(np.linalg.norm(error)) <= tolerance:
            return q
        jacobian = model.frame_jacobian(q, frame)[:3]
        q = q + jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + damping * np.eye(3), error)
    raise ModelError(
        f"inverse kinematics did not reach {goal.tolist()} within {tolerance} m in {max_iterations} steps "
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
    previous = None
    for k, point in enumerate(path):
        if previous is None or not np.array_equal(point, previous):
            q = position_inverse_kinematics(model, point, q, frame)
        out[k] = q
        previous = point
    return out
