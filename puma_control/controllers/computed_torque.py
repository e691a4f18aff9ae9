"""Computed torque (inverse dynamics) control in joint space.

    tau = H(q) u + C(q, v) v + g(q),      u = q''_d - Kd (v - v_d) - Kp (q - q_d)

with H, C, g from the controller's own model. If that model is the plant's, the closed loop is
``e'' + Kd e' + Kp e = 0`` with ``e = q - q_d``: exponentially stable for positive-definite
Kp, Kd, and perfect tracking from zero initial error. A model mismatch leaves the residual
``H_model^-1 ((H - H_model) q'' + (h - h_model))`` acting as a disturbance on that loop.
"""

from __future__ import annotations

import numpy as np

from puma_control.controllers.base import Measurement, gain_matrix, joint_reference
from puma_control.model.pinocchio_model import unchecked
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory


class ComputedTorque:
    """Joint-space computed-torque controller.

    Args:
        model: The controller's model of the robot (may differ from the plant).
        reference: Joint trajectory ``q_d(t)`` with velocity and acceleration, in [rad].
        kp: Position gain Kp, in [1/s^2]: scalar, vector (nv,) or SPD matrix (nv, nv).
        kd: Velocity gain Kd, in [1/s]: same forms.
    """

    def __init__(self, model: RobotModel, reference: Trajectory, kp: object = 100.0, kd: object = 20.0) -> None:
        self.model = model
        self._model = unchecked(model)  # measurements come checked; skip per-call checks
        self.reference = joint_reference(reference, model)
        self.kp = gain_matrix(kp, model.nv, "kp")
        self.kd = gain_matrix(kd, model.nv, "kd")
        self._error = np.zeros(model.nv)
        self._desired = np.zeros(model.nq)

    def reset(self, t0: float, measurement: Measurement) -> None:
        self.update(t0, measurement)

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        q, v = measurement.q, measurement.v
        desired = self.reference.evaluate(t)
        error = q - desired.position
        u = desired.acceleration - self.kd @ (v - desired.velocity) - self.kp @ error
        self._error, self._desired = error, desired.position
        # H u + C v + g in one RNEA call.
        return self._model.inverse_dynamics(q, v, u)

    def telemetry(self) -> dict[str, np.ndarray]:
        """Desired joint positions ``q_desired`` and the error ``q - q_d`` (``q_error``), [rad]."""
        return {"q_desired": self._desired, "q_error": self._error}

    def describe(self) -> dict[str, object]:
        return {
            "controller": "ComputedTorque",
            "model": self.model.name,
            "kp": self.kp.tolist(),
            "kd": self.kd.tolist(),
        }
