"""Posture (null-space) task of the task-space controllers, for redundant arms.

A position task has 3 coordinates; an arm with ``nv > 3`` joints (the 6-DOF PUMA, a UR5, a
Panda) has ``nv - 3`` more that the task does not see: the self-motion. Left alone it drifts
(the null-space part of gravity pulls it, nothing damps it). The posture task controls it
without disturbing the task, through the dynamically consistent null-space projector
(Khatib 1987):

    Jbar = H^-1 J^T Hp,   N = I - Jbar J,   N^T = I - J^T Jbar^T,
    tau  = J^T F + N^T (H a0 + C v + g),      a0 = -Kp (q - q_n) - Kd v,

with ``Hp = (J H^-1 J^T)^-1`` and ``Kp = omega^2``, ``Kd = 2 zeta omega`` (in [1/s^2] and
[1/s]). ``N^T`` passes no force to the task: ``Jbar^T N^T = 0``, so the task-space closed
loop is the controller's own. The joint accelerations become
``q'' = Jbar (p''_cmd - J' v) + N a0``: the self-motion follows the posture reference
``q_n`` (default: the configuration at :meth:`reset`) as a damped second-order system, and
the null-space parts of gravity and of the velocity terms are compensated (the task force
``F`` already contains ``Jbar^T (C v + g)``; together the two give all of ``C v + g``).

Near a singularity ``task_space_dynamics`` damps ``Hp``; ``N^T`` is then no longer an exact
projector and a small part of the posture torque, proportional to the damping, reaches the
task. The torque stays finite. On a non-redundant arm (``nv = 3``) with a regular Jacobian the
projector is zero, so the task does nothing there.
"""

from __future__ import annotations

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.errors import InvalidInputError
from puma_control.model.configuration import difference
from puma_control.model.protocol import RobotModel
from puma_control.model.task_space import TaskSpaceDynamics, task_space_dynamics
from puma_control.validation import as_positive_scalar, as_vector

DEFAULT_POSTURE_BANDWIDTH = 5.0
"""omega of the posture task, in [rad/s]."""


class PostureTask:
    """Null-space posture task: a joint-space PD acting only in the task's null space.

    Args:
        reference: Posture ``q_n``, shape (nq,); default: the configuration at
            :meth:`reset`.
        bandwidth: omega, in [rad/s].
        damping_ratio: zeta.
    """

    def __init__(
        self,
        reference: np.ndarray | None = None,
        bandwidth: float = DEFAULT_POSTURE_BANDWIDTH,
        damping_ratio: float = 1.0,
    ) -> None:
        self.reference = None if reference is None else np.asarray(reference, dtype=np.float64).copy()
        self.bandwidth = as_positive_scalar(bandwidth, "bandwidth")
        self.damping_ratio = as_positive_scalar(damping_ratio, "damping_ratio")
        self.kp = self.bandwidth**2
        self.kd = 2.0 * self.damping_ratio * self.bandwidth
        self._target: np.ndarray | None = self.reference

    def reset(self, model: RobotModel, q0: np.ndarray) -> None:
        """Take ``q0`` as the posture unless a reference was given.

        Args:
            model: The controller's model.
            q0: Configuration at the start, shape (nq,).
        """
        if self.reference is not None:
            self._target = as_vector(self.reference, model.nq, "posture reference")
        else:
            self._target = np.array(q0, dtype=np.float64)

    def error(self, model: RobotModel, q: np.ndarray) -> np.ndarray:
        """``q - q_n`` in the tangent space, in [rad], shape (nv,).

        Args:
            model: The controller's model.
            q: Configuration, shape (nq,).
        """
        if self._target is None:
            self.reset(model, q)
        target = self._target if self._target is not None else q
        return difference(model, target, q)

    def torque(self, model: RobotModel, q: np.ndarray, v: np.ndarray, dynamics: TaskSpaceDynamics) -> np.ndarray:
        """``N^T (H a0 + C v + g)``, in [N m], shape (nv,).

        Args:
            model: The controller's model.
            q: Configuration, shape (nq,).
            v: Joint velocities, in [rad/s], shape (nv,).
            dynamics: The task-space dynamics of this update (J and Jbar^T).
        """
        a0 = -self.kp * self.error(model, q) - self.kd * v
        joint_torque = model.inverse_dynamics(q, v, a0)  # H a0 + C v + g in one RNEA pass
        return joint_torque - dynamics.jacobian.T @ (dynamics.jacobian_inverse_transpose @ joint_torque)

    def describe(self) -> dict[str, object]:
        """Plain-JSON description: bandwidth, damping ratio, reference."""
        return {
            "bandwidth": self.bandwidth,
            "damping_ratio": self.damping_ratio,
            "reference": None if self._target is None else np.asarray(self._target).tolist(),
        }


class WithPosture:
    """A task-space controller with a posture task in its null space:
    ``tau = tau_task + N^T (H a0 + C v + g)``.

    Works with every task-space controller of the package (impedance, parallel and hybrid
    force control, full-pose impedance): it reads the controller's model, frame, task
    (``"position"`` unless the controller says ``task = "pose"``) and singularity settings and adds
    the posture torque to its output; telemetry and description are the controller's, plus
    ``posture_error`` ([rad], (nv,)) and ``null_space_torque`` ([N m], (nv,)).

    Args:
        controller: A task-space controller (with ``model``, ``frame``,
            ``singular_threshold`` and ``singular_damping``).
        posture: The posture task (default: hold the start configuration at
            :data:`DEFAULT_POSTURE_BANDWIDTH`, critically damped).
    """

    def __init__(self, controller: object, posture: PostureTask | None = None) -> None:
        for name in ("model", "frame", "singular_threshold", "singular_damping", "update", "reset"):
            if not hasattr(controller, name):
                raise InvalidInputError(
                    f"{type(controller).__name__} is not a task-space controller (no {name!r}); wrap a task-space controller"
                )
        self.controller = controller
        self.model: RobotModel = controller.model  # type: ignore[attr-defined]
        self.posture = posture if posture is not None else PostureTask()
        self._error = np.zeros(self.model.nv)
        self._torque = np.zeros(self.model.nv)

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Take the posture reference (default: the measured configuration) and reset the
        controller.

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        self.posture.reset(self.model, measurement.q)
        self.controller.reset(t0, measurement)  # type: ignore[attr-defined]

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """The controller's torque plus the null-space posture torque, in [N m], (nv,).

        Args:
            t: Time, in [s].
            measurement: Measured state at ``t``.
        """
        tau = np.asarray(self.controller.update(t, measurement), dtype=np.float64)  # type: ignore[attr-defined]
        q, v = measurement.q, measurement.v
        dynamics = task_space_dynamics(
            self.model,
            q,
            v,
            self.controller.frame,  # type: ignore[attr-defined]
            task=getattr(self.controller, "task", "position"),
            singular_threshold=self.controller.singular_threshold,  # type: ignore[attr-defined]
            damping=self.controller.singular_damping,  # type: ignore[attr-defined]
        )
        self._error = self.posture.error(self.model, q)
        self._torque = self.posture.torque(self.model, q, v, dynamics)
        return tau + self._torque

    def telemetry(self) -> dict[str, object]:
        """The controller's telemetry, ``posture_error`` and ``null_space_torque``."""
        inner = getattr(self.controller, "telemetry", None)
        out = dict(inner()) if inner is not None else {}
        out.update({"posture_error": self._error, "null_space_torque": self._torque})
        return out

    def describe(self) -> dict[str, object]:
        """The controller's description with the posture task's."""
        inner = getattr(self.controller, "describe", None)
        out = dict(inner()) if inner is not None else {"controller": type(self.controller).__name__}
        out["posture"] = self.posture.describe()
        return out
