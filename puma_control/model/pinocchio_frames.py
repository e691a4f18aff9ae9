"""Frame kinematics of :class:`~puma_control.model.pinocchio_model.PinocchioModel`: poses,
velocities, Jacobians and drifts of a named frame, in world axes (Pinocchio's
``LOCAL_WORLD_ALIGNED``), spatial vectors ordered ``[linear; angular]``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_base import LOCAL_WORLD_ALIGNED as _LWA
from puma_control.model.pinocchio_base import PinocchioBase
from puma_control.model.protocol import FrameDynamicsTerms
from puma_control.validation import as_vector


class PinocchioFrames(PinocchioBase):
    """The task-space methods of the :class:`~puma_control.model.protocol.RobotModel`
    protocol on Pinocchio, with the optional fused forms (one kinematics or dynamics pass).
    Constructor arguments: those of :class:`~puma_control.model.pinocchio_base.PinocchioBase`.
    """

    def frame_pose(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        pin.forwardKinematics(self._model, self._data, self._q(q))
        return pin.updateFramePlacement(self._model, self._data, frame_id).homogeneous

    def frame_position(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        return self.frame_pose(q, frame)[:3, 3].copy()

    def frame_velocity(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        pin.forwardKinematics(self._model, self._data, self._q(q), self._v(v))
        return pin.getFrameVelocity(self._model, self._data, frame_id, _LWA).vector

    def frame_jacobian(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        return pin.computeFrameJacobian(self._model, self._data, self._q(q), frame_id, _LWA)

    def frame_pose_and_jacobian(self, q: np.ndarray, frame: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`frame_pose` and :meth:`frame_jacobian` from one kinematics pass.

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            frame: Frame name (default: :attr:`ee_frame`).
        """
        frame_id = self._frame_id(frame)
        jacobian = pin.computeFrameJacobian(self._model, self._data, self._q(q), frame_id, _LWA)
        return self._data.oMf[frame_id].homogeneous, jacobian  # the call updated oMf[frame_id]

    def frame_positions_and_velocities(
        self, q: np.ndarray, v: np.ndarray, frame: str | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Origin and linear velocity of ``frame`` at many states, world axes (one forward
        kinematics pass per row).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (N, nq).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (N, nv).
            frame: Frame name (default: :attr:`ee_frame`).

        Returns:
            Positions in [m] and linear velocities in [m/s], each of shape (N, 3).
        """
        frame_id = self._frame_id(frame)
        model, data = self._model, self._data
        q, v = np.asarray(q, dtype=np.float64), np.asarray(v, dtype=np.float64)
        if q.ndim != 2 or q.shape[1] != model.nq or v.shape != (q.shape[0], model.nv):
            raise InvalidInputError(
                f"q and v must have shapes (N, {model.nq}) and (N, {model.nv}), got {q.shape} and {v.shape}"
            )
        if self._check_inputs and not (np.isfinite(q).all() and np.isfinite(v).all()):
            raise InvalidInputError("q or v contains NaN or inf; pass finite values")
        positions, velocities = np.empty((len(q), 3)), np.empty((len(q), 3))
        forward, placement, velocity = pin.forwardKinematics, pin.updateFramePlacement, pin.getFrameVelocity
        for k in range(len(q)):
            forward(model, data, q[k], v[k])
            positions[k] = placement(model, data, frame_id).translation
            velocities[k] = velocity(model, data, frame_id, _LWA).linear
        return positions, velocities

    def frame_dynamics_terms(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> FrameDynamicsTerms:
        """Pose, Jacobian, drift ``J' v``, H, ``C v + g`` and g from one ``computeAllTerms`` pass
        (see :class:`~puma_control.model.protocol.FrameDynamicsTerms`).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
            frame: Frame name (default: :attr:`ee_frame`).
        """
        frame_id = self._frame_id(frame)
        model, data = self._model, self._data
        pin.computeAllTerms(model, data, self._q(q), self._v(v))  # kinematics at zero joint acceleration
        pose = pin.updateFramePlacement(model, data, frame_id).homogeneous
        jacobian = pin.getFrameJacobian(model, data, frame_id, _LWA)
        drift = pin.getFrameClassicalAcceleration(model, data, frame_id, _LWA).vector
        mass = data.M.copy()
        mass[self._lower] = mass.T[self._lower]
        return FrameDynamicsTerms(pose, jacobian, drift, mass, data.nle.copy(), data.g.copy())

    def frame_jacobian_dot_v(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        q, v = self._q(q), self._v(v)
        pin.forwardKinematics(self._model, self._data, q, v, np.zeros(self._model.nv))
        return pin.getFrameClassicalAcceleration(self._model, self._data, frame_id, _LWA).vector

    def external_torque(self, q: np.ndarray, f_ext: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Joint torques ``J^T f_ext`` of a force (3,) or wrench (6,) that the environment
        applies at ``frame``'s origin, in world axes, in [N m].

        Args:
            f_ext: Force [N], shape (3,), or wrench [N; N m], shape (6,), applied by the
                environment, world axes.
        """
        force = np.asarray(f_ext, dtype=np.float64)
        if force.shape not in ((3,), (6,)):
            raise InvalidInputError(f"f_ext has shape {force.shape}; pass a force (3,) or a wrench (6,) in world axes")
        force = as_vector(force, force.shape[0], "f_ext")
        jacobian = self.frame_jacobian(q, frame)
        return jacobian[: force.shape[0]].T @ force
