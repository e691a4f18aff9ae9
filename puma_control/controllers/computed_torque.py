"""Computed torque (inverse dynamics) control in joint space.

    tau = H(q) u + C(q, v) v + g(q),      u = q''_d - Kd (v - v_d) - Kp (q - q_d)

with H, C, g from the controller's own model. If that model is the plant's, the closed loop is
``e'' + Kd e' + Kp e = 0`` with ``e = q - q_d``: exponentially stable for positive-definite
Kp, Kd, and perfect tracking from zero initial error. A model mismatch leaves the residual
``H_model^-1 ((H - H_model) q'' + (h - h_model))`` acting as a disturbance on that loop.
"""

from __future__ import annotations

import numpy as np

from puma_control.controllers.base import Measurement, diagonal_of, gain_matrix
from puma_control.controllers.compiled_spec import CompiledLaw, FinalControl, NativeKit
from puma_control.controllers.joint_space_base import JointSpaceController
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory


class ComputedTorque(JointSpaceController):
    """Joint-space computed-torque controller.

    Args:
        model: The controller's model of the robot (may differ from the plant).
        reference: Joint trajectory ``q_d(t)`` with velocity and acceleration, in [rad].
        kp: Position gain Kp, in [1/s^2]: scalar, vector (nv,) or SPD matrix (nv, nv).
        kd: Velocity gain Kd, in [1/s]: same forms.

    Raises:
        GainError: A gain of the wrong shape, not symmetric or not positive definite.
        InvalidInputError: A reference that is not a trajectory of ``model.nq`` components.

    Telemetry (each control step): ``q_desired`` and ``q_error`` (``q - q_d``), in [rad].
    """

    def __init__(self, model: RobotModel, reference: Trajectory, kp: object = 100.0, kd: object = 20.0) -> None:
        super().__init__(model, reference)
        self.kp = gain_matrix(kp, model.nv, "kp")
        self.kd = gain_matrix(kd, model.nv, "kd")
        self._kp_diagonal, self._kd_diagonal = diagonal_of(self.kp), diagonal_of(self.kd)

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Nothing to initialise (the law has no state); computes the first output.

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        super().reset(t0, measurement)
        self.update(t0, measurement)

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Joint torques ``H u + C v + g``, in [N m], shape (nv,).

        Args:
            t: Time, in [s].
            measurement: Measured state at ``t``.
        """
        q, v, desired, error = self._track(t, measurement)
        kp, kd = self._kp_diagonal, self._kd_diagonal
        if kp is not None and kd is not None:
            u = desired.acceleration - kd * (v - desired.velocity) - kp * error
        else:
            u = desired.acceleration - self.kd.dot(v - desired.velocity) - self.kp.dot(error)
        # H u + C v + g in one RNEA call.
        return self._dynamics.inverse_dynamics(q, v, u)

    def compiled_law(self, native: NativeKit) -> CompiledLaw | None:
        """This law compiled, for the simulator's compiled loop
        (:mod:`puma_control.simulation.compiled_law`); None for a subclass (whose update may
        differ), matrix gains, continuous joints, a model without a compiled twin or a
        reference not prepared for the run.

        Args:
            native: The compiled extension and the compiled twin of a model.
        """
        if type(self) is not ComputedTorque or self._samples is None or self._nq != self._nv:
            return None
        if self._kp_diagonal is None or self._kd_diagonal is None:
            return None
        twin = native.plant(self.model)
        if twin is None:
            return None
        q_d, v_d, a_d = self._samples.table()
        law = native.module.ComputedTorqueLaw(twin, q_d, v_d, a_d, self._kp_diagonal, self._kd_diagonal)
        n = self._nv
        return CompiledLaw(law, self.model, (("q_desired", (n,)), ("q_error", (n,))), finish=self._finish_compiled)

    def _finish_compiled(self, law: object, last: FinalControl) -> None:
        """The telemetry of the last compiled update, as after the same updates in Python."""
        self._desired, self._error = last.telemetry["q_desired"].copy(), last.telemetry["q_error"].copy()

    def describe(self) -> dict[str, object]:
        """The gains and the model name, as plain values."""
        return self._describe("ComputedTorque", kp=self.kp.tolist(), kd=self.kd.tolist())
