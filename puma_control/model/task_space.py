"""Task-space (operational-space) dynamics of a frame, for any :class:`RobotModel`.

For a task ``p`` (the frame's position, or its position and orientation) with Jacobian
``J = dp/dq`` the joint-space dynamics ``H q'' + C q' + g = tau + J^T f`` become

    Hp p'' + Cp p' + Gp = F + f,      tau = J^T F,

with, for a square non-singular J,

    Hp = J^-T H J^-1,   Cp p' = J^-T (C v - H J^-1 J' v),   Gp = J^-T g.

This module computes them through the dynamically consistent generalized inverse
``Jbar = H^-1 J^T Hp`` with ``Hp = (J H^-1 J^T)^-1``, which equals ``J^-1`` when J is square
and regular, and also serves a redundant arm (more joints than task coordinates):
``Cp p' = Jbar^T C v - Hp J' v`` and ``Gp = Jbar^T g``.

Near a singularity (smallest singular value of J below ``singular_threshold``) the inverse of
``J H^-1 J^T`` is damped: ``Hp = (J H^-1 J^T + rho I)^-1`` with
``rho = damping^2 (1 - (sigma_min / singular_threshold)^2) trace(J H^-1 J^T) / m``, which grows
smoothly from zero at the threshold. The result says so (``damped``) so that a controller can
report it in its telemetry; it is always finite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.model.dense import inverse, singular_values, solve
from puma_control.model.protocol import RobotModel, frame_dynamics_terms

TASKS = {"position": slice(0, 3), "pose": slice(0, 6)}
"""Task choices: the frame origin's position (3 rows of the Jacobian) or its full pose (6)."""


@dataclass(frozen=True)
class TaskSpaceDynamics:
    """Task-space dynamics of a frame at one state. World axes; ``m`` task coordinates.

    Attributes:
        position: Frame origin, world, in [m], shape (3,).
        jacobian: Task Jacobian J, shape (m, nv).
        jacobian_dot_v: Drift term J' v, in [m/s^2] (and [rad/s^2]), shape (m,).
        velocity: Task velocity p' = J v, in [m/s] (and [rad/s]), shape (m,).
        inertia: Task-space inertia Hp, in [kg] (and [kg m^2]), shape (m, m).
        coriolis_force: Cp p', in [N] (and [N m]), shape (m,).
        gravity_force: Gp, in [N] (and [N m]), shape (m,).
        jacobian_inverse_transpose: Jbar^T, maps joint torques to task forces, shape (m, nv).
        min_singular_value: Smallest singular value of J.
        damped: True if the damped inverse was used (near a singularity).
    """

    position: np.ndarray
    jacobian: np.ndarray
    jacobian_dot_v: np.ndarray
    velocity: np.ndarray
    inertia: np.ndarray
    coriolis_force: np.ndarray
    gravity_force: np.ndarray
    jacobian_inverse_transpose: np.ndarray
    min_singular_value: float
    damped: bool

    def joint_torque(self, task_force: np.ndarray) -> np.ndarray:
        """Joint torques ``J^T F`` that produce the task force ``F``, in [N m], shape (nv,).

        Args:
            task_force: Task force F, world axes, in [N] (and [N m]), shape (m,).
        """
        return self.jacobian.T.dot(task_force)


def task_space_dynamics(
    model: RobotModel,
    q: np.ndarray,
    v: np.ndarray,
    frame: str | None = None,
    *,
    task: str = "position",
    singular_threshold: float = 1e-2,
    damping: float = 0.1,
) -> TaskSpaceDynamics:
    """Task-space dynamics of ``frame`` at state ``(q, v)``.

    Args:
        model: Robot model (the controller's model).
        q: Joint positions, in [rad], shape (nq,).
        v: Joint velocities, in [rad/s], shape (nv,).
        frame: Task frame (default: the model's end-effector frame).
        task: ``"position"`` (3 coordinates) or ``"pose"`` (6: position and orientation).
        singular_threshold: Smallest singular value of J, in the Jacobian's units (m/rad for
            positions), below which the inverse is damped.
        damping: Dimensionless damping factor at the singularity itself.
    """
    if task not in TASKS:
        raise InvalidInputError(f"task must be one of {sorted(TASKS)}, got {task!r}")
    rows = TASKS[task]
    m = rows.stop - rows.start
    if m > model.nv:
        raise InvalidInputError(
            f"a {task!r} task has {m} coordinates but the model has only {model.nv} joints; use task='position'"
        )
    terms = frame_dynamics_terms(model, q, v, frame)
    jacobian = terms.jacobian[rows]
    jacobian_dot_v = terms.jacobian_dot_v[rows]
    gravity = terms.gravity
    coriolis = terms.nonlinear_effects - gravity

    sigma_min = float(singular_values(jacobian)[-1])
    h_inv_jt = solve(terms.mass_matrix, jacobian.T)  # H^-1 J^T
    mobility = jacobian.dot(h_inv_jt)  # J H^-1 J^T (ndarray.dot: less overhead than @)
    damped = sigma_min < singular_threshold
    if damped:
        rho = damping**2 * (1.0 - (sigma_min / singular_threshold) ** 2) * np.trace(mobility) / m
        mobility = mobility + rho * np.eye(m)
    inertia = inverse(mobility)
    inertia = 0.5 * (inertia + inertia.T)
    jbar_t = inertia.dot(h_inv_jt.T)  # Jbar^T = Hp J H^-1
    return TaskSpaceDynamics(
        position=terms.pose[:3, 3].copy(),
        jacobian=jacobian,
        jacobian_dot_v=jacobian_dot_v,
        velocity=jacobian.dot(np.asarray(v, dtype=np.float64)),
        inertia=inertia,
        coriolis_force=jbar_t.dot(coriolis) - inertia.dot(jacobian_dot_v),
        gravity_force=jbar_t.dot(gravity),
        jacobian_inverse_transpose=jbar_t,
        min_singular_value=sigma_min,
        damped=bool(damped),
    )
