"""Full-pose impedance: position and orientation of a frame held by a 6-D spring-damper.

Task: the frame's pose ``(p, R)`` in world axes; the twist ``[p'; w] = J v`` with the
6-row ``LOCAL_WORLD_ALIGNED`` Jacobian. The orientation error lives on SO(3):

    e_o = log3(R R_d^T)       (rotation vector, world axes, [rad]),

the rotation that takes the desired orientation to the actual one (Pinocchio's ``log3``;
``|e_o| <= pi``). With ``Hp, Cp nu, Gp`` of the 6-D task
(:func:`~puma_control.model.task_space.task_space_dynamics` with ``task="pose"``):

    F = Hp [a_d; 0] + D ([v_d; 0] - nu) - [K_p (p - p_d); K_o e_o] + Cp nu + Gp,   tau = J^T F.

With a matched model the closed loop is ``Hp nu' + D (nu - nu_d) + K e = f_ext``; for small
errors ``e_o' ~ w - w_d``, so each direction is a mass-spring-damper. Near ``|e_o| = pi`` the
error's direction flips (the shorter way round changes): keep orientation errors well below
pi. A 6-D task needs ``nv >= 6``; with ``nv > 6`` wrap the controller in
:class:`~puma_control.controllers.posture.WithPosture` for the self-motion. Near a singularity
of the 6-row Jacobian the inverse is damped as for the position task (telemetry ``singular``).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from puma_control.controllers.base import Measurement, gain_matrix
from puma_control.controllers.task_space_base import as_task_reference
from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel
from puma_control.model.task_space import task_space_dynamics
from puma_control.trajectories import Trajectory
from puma_control.validation import as_matrix, as_positive_scalar


def orientation_error(rotation: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """``log3(R R_d^T)``: the rotation vector from the desired to the actual orientation,
    world axes, in [rad], (3,).

    Args:
        rotation: Actual orientation R, frame -> world, (3, 3).
        desired: Desired orientation R_d, (3, 3).
    """
    return np.array(pin.log3(rotation @ desired.T))


class PoseImpedance:
    """Impedance on the full pose of a frame (position and orientation).

    Args:
        model: The controller's model, ``nv >= 6``.
        reference: Position trajectory ``p_d(t)``, world axes, in [m] (3 components).
        orientation: Desired orientation R_d (frame -> world), (3, 3), held constant.
        stiffness: K_p, in [N/m]: scalar, (3,) or SPD (3, 3).
        damping: D_p, in [N s/m]: same forms.
        rotational_stiffness: K_o, in [N m/rad]: same forms.
        rotational_damping: D_o, in [N m s/rad]: same forms.
        frame: Task frame (default: the model's end-effector frame).
        singular_threshold: Smallest singular value of the 6-row Jacobian below which the
            inverse is damped.
        singular_damping: Dimensionless damping factor at the singularity.

    Telemetry: ``p_desired``, ``p_error`` [m], ``orientation_error`` [rad] (3,),
    ``task_force`` [N, N m] (6,), ``singular``, ``min_singular_value``.
    """

    def __init__(
        self,
        model: RobotModel,
        reference: Trajectory,
        orientation: object,
        stiffness: object,
        damping: object,
        rotational_stiffness: object,
        rotational_damping: object,
        *,
        frame: str | None = None,
        singular_threshold: float = 1e-2,
        singular_damping: float = 0.1,
    ) -> None:
        if model.nv < 6:
            raise InvalidInputError(
                f"a full-pose task needs at least 6 joints, the model has {model.nv}; use TaskSpaceImpedance (position only)"
            )
        self.model = model
        self.task = "pose"
        self.frame = model.ee_frame if frame is None else frame
        self.reference = as_task_reference(reference)
        self.orientation = as_matrix(orientation, (3, 3), "orientation")
        if not np.allclose(self.orientation.T @ self.orientation, np.eye(3), atol=1e-9):
            raise InvalidInputError("orientation must be a rotation matrix (R^T R = I); pass an orthonormal 3x3 matrix")
        self.stiffness = np.zeros((6, 6))
        self.damping = np.zeros((6, 6))
        self.stiffness[:3, :3] = gain_matrix(stiffness, 3, "stiffness")
        self.stiffness[3:, 3:] = gain_matrix(rotational_stiffness, 3, "rotational_stiffness")
        self.damping[:3, :3] = gain_matrix(damping, 3, "damping")
        self.damping[3:, 3:] = gain_matrix(rotational_damping, 3, "rotational_damping")
        self.singular_threshold = as_positive_scalar(singular_threshold, "singular_threshold")
        self.singular_damping = as_positive_scalar(singular_damping, "singular_damping")
        self._telemetry: dict[str, object] = {}

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Compute the first output (the controller has no state).

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        self.update(t0, measurement)

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Joint torques ``J^T F``, in [N m], (nv,).

        Args:
            t: Time, in [s].
            measurement: Measured state at ``t``.
        """
        q, v = measurement.q, measurement.v
        dynamics = task_space_dynamics(
            self.model,
            q,
            v,
            self.frame,
            task="pose",
            singular_threshold=self.singular_threshold,
            damping=self.singular_damping,
        )
        pose = self.model.frame_pose(q, self.frame)
        desired = self.reference.evaluate(t)
        error = np.concatenate((pose[:3, 3] - desired.position, orientation_error(pose[:3, :3], self.orientation)))
        desired_twist = np.concatenate((desired.velocity, np.zeros(3)))
        desired_acceleration = np.concatenate((desired.acceleration, np.zeros(3)))
        force = (
            dynamics.inertia @ desired_acceleration
            + self.damping @ (desired_twist - dynamics.velocity)
            - self.stiffness @ error
            + dynamics.coriolis_force
            + dynamics.gravity_force
        )
        self._telemetry = {
            "p_desired": desired.position,
            "p_error": error[:3],
            "orientation_error": error[3:],
            "task_force": force,
            "singular": 1.0 if dynamics.damped else 0.0,
            "min_singular_value": dynamics.min_singular_value,
        }
        return dynamics.jacobian.T @ force

    def telemetry(self) -> dict[str, object]:
        """See the class docstring."""
        return dict(self._telemetry)

    def describe(self) -> dict[str, object]:
        """Plain-JSON description of the controller and its gains."""
        return {
            "controller": "PoseImpedance",
            "model": self.model.name,
            "frame": self.frame,
            "stiffness": self.stiffness.tolist(),
            "damping": self.damping.tolist(),
            "orientation": self.orientation.tolist(),
        }
