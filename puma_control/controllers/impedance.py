"""Task-space impedance control: the end-effector behaves as a mass-spring-damper around its
reference, without a force sensor.

Task ``p``: the position of a frame's origin (the tool flange ``"ee"`` by default), world
axes, in [m]. With ``Hp, Cp p', Gp`` of the controller's model
(:func:`~puma_control.model.task_space.task_space_dynamics`) and the reference
``(p_d, v_d, a_d)``:

    F   = Hp a_d + D (v_d - p') + K (p_d - p) + Cp p' + Gp,      tau = J^T F.

The plant's task-space dynamics are ``Hp p'' + Cp p' + Gp = F + f_ext``, with ``f_ext`` the
force the environment applies to the end-effector (world axes, [N]). If the model is the
plant's, ``Hp``, ``Cp p'`` and ``Gp`` cancel and the closed loop is

    Hp(q) e'' + D e' + K e = f_ext,      e = p - p_d,

the promised impedance: a static force gives ``e = K^-1 f_ext`` (a wall pushing 20 N against
``K_xx = 100 N/m`` moves the end-effector 200 mm), and along one axis, for ``Hp`` nearly
constant and diagonal, a second-order response with ``zeta = D / (2 sqrt(K Hp))``. Two things
stay from the arm: the apparent inertia is the arm's own ``Hp(q)`` (it is not shaped, since
that would need the force measurement), and it changes with the configuration and couples the
axes through its off-diagonal terms. A model mismatch leaves
``(Hp - Hp_model) p'' + (Cp - Cp_model) p' + (Gp - Gp_model)`` acting as an extra force.
"""

from __future__ import annotations

import numpy as np

from puma_control.controllers.base import Measurement, gain_matrix
from puma_control.controllers.task_space_base import TASK_DIM, TaskSpaceBase, as_task_reference
from puma_control.controllers.task_space_compiled import impedance_law
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory


class TaskSpaceImpedance(TaskSpaceBase):
    """Task-space impedance controller (no force measurement).

    Args:
        model: The controller's model of the robot (may differ from the plant).
        reference: Task-space trajectory ``p_d(t)`` of the frame origin, world axes, in [m]
            (3 components, with velocity [m/s] and acceleration [m/s^2]).
        stiffness: K, in [N/m]: scalar, vector (3,) or SPD matrix (3, 3), world axes.
        damping: D, in [N s/m]: same forms.
        frame: Task frame (default: the model's end-effector frame).
        singular_threshold: Smallest singular value of J [m/rad] below which the task-space
            inverse is damped (reported as telemetry ``singular``).
        singular_damping: Dimensionless damping factor at the singularity.

    Raises:
        GainError: A gain of the wrong shape, not symmetric or not positive definite.
        InvalidInputError: A reference that is not a 3-component trajectory.

    Telemetry (world axes): ``p_desired`` [m], ``p_error`` ``p - p_d`` [m], ``task_force`` F [N],
    ``task_inertia`` Hp [kg] (3, 3), ``singular`` (1.0 if the damped inverse was used),
    ``min_singular_value`` [m/rad].
    """

    _compiled_builder = staticmethod(impedance_law)  # compiled_law(): the law of native/task_space_laws.hpp

    def __init__(
        self,
        model: RobotModel,
        reference: Trajectory,
        stiffness: object,
        damping: object,
        *,
        frame: str | None = None,
        singular_threshold: float = 1e-2,
        singular_damping: float = 0.1,
    ) -> None:
        super().__init__(model, frame, singular_threshold, singular_damping)
        self.reference = as_task_reference(reference)
        self.stiffness = gain_matrix(stiffness, TASK_DIM, "stiffness")
        self.damping = gain_matrix(damping, TASK_DIM, "damping")
        self._desired = np.full(TASK_DIM, np.nan)
        self._error = np.full(TASK_DIM, np.nan)
        self._force = np.full(TASK_DIM, np.nan)
        self._inertia = np.full((TASK_DIM, TASK_DIM), np.nan)

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Nothing to initialise (the controller has no state); computes the first output."""
        self.update(t0, measurement)

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Joint torques ``J^T F``, in [N m], shape (nv,)."""
        state = self._task_state(measurement.q, measurement.v)
        ts = state.dynamics
        desired = self._reference_at(t)
        error = state.position - desired.position
        force = (
            ts.inertia.dot(desired.acceleration)
            + self.damping.dot(desired.velocity - state.velocity)
            - self.stiffness.dot(error)
            + ts.coriolis_force
            + ts.gravity_force
        )
        self._desired, self._error, self._force, self._inertia = desired.position, error, force, ts.inertia
        return ts.jacobian.T.dot(force)

    def telemetry(self) -> dict[str, object]:
        """``p_desired``, ``p_error``, ``task_force``, ``task_inertia``, ``singular``,
        ``min_singular_value`` (see the class docstring)."""
        return {
            "p_desired": self._desired,
            "p_error": self._error,
            "task_force": self._force,
            "task_inertia": self._inertia,
            **self._singularity_telemetry(),
        }

    def describe(self) -> dict[str, object]:
        return self._describe("TaskSpaceImpedance", stiffness=self.stiffness, damping=self.damping)
