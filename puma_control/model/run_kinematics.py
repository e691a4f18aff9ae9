"""Kinematics and mass matrices at every sample of a run, for post-run metrics: the same
numbers as the per-sample :class:`~puma_control.model.protocol.RobotModel` methods, stacked.

For a :class:`~puma_control.model.pinocchio_model.PinocchioModel` each sample costs the same
Pinocchio calls as the per-sample method, made on a workspace of its own (the model's is left
alone) and written into preallocated arrays, without the per-call argument checks; the
samples are checked once. Any other model goes through its own methods, one sample at a time.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_base import LOCAL_WORLD_ALIGNED
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import RobotModel, frame_pose_and_jacobian


def _samples(model: RobotModel, q: object) -> np.ndarray:
    samples = np.asarray(q, dtype=np.float64)
    if samples.ndim != 2 or samples.shape[1] != model.nq:
        raise InvalidInputError(f"q must have shape (N, {model.nq}), one row per sample, got {samples.shape}")
    if not np.isfinite(samples).all():
        raise InvalidInputError("q contains NaN or inf; pass finite joint positions")
    return np.ascontiguousarray(samples)


def _pinocchio(model: RobotModel, frame: str | None = None) -> tuple[pin.Model, pin.Data, int] | None:
    """The Pinocchio model, a fresh workspace and the frame's index, for the Pinocchio backend
    itself (a subclass may compute differently, so it takes the per-sample path).

    Raises:
        UnknownNameError: No such frame (the model's own lookup and message).
    """
    if type(model) is not PinocchioModel:
        return None
    pin_model = model.pinocchio_model
    return pin_model, pin_model.createData(), model._frame_id(frame)


def frame_positions(model: RobotModel, q: object, frame: str | None = None) -> np.ndarray:
    """Origin of ``frame`` at each sample, world axes, in [m], shape (N, 3): the rows of
    ``model.frame_position(q[k], frame)``.

    Args:
        model: The robot model.
        q: Joint positions, in [rad] (or [m]), shape (N, nq).
        frame: Frame name (default: the model's end-effector frame).

    Raises:
        InvalidInputError: ``q`` is not (N, nq) or not finite.
    """
    samples = _samples(model, q)
    backend = _pinocchio(model, frame)
    if backend is None:
        return np.array([model.frame_position(row, frame) for row in samples]).reshape(len(samples), 3)
    pin_model, data, frame_id = backend
    out = np.empty((len(samples), 3))
    forward, placement = pin.forwardKinematics, pin.updateFramePlacement
    for k, row in enumerate(samples):
        forward(pin_model, data, row)
        out[k] = placement(pin_model, data, frame_id).translation
    return out


def mass_matrices(model: RobotModel, q: object) -> np.ndarray:
    """The joint-space inertia matrix H at each sample, in [kg m^2] (SI mix for prismatic
    joints), shape (N, nv, nv): ``model.mass_matrix(q[k])`` stacked.

    Args:
        model: The robot model.
        q: Joint positions, in [rad] (or [m]), shape (N, nq).

    Raises:
        InvalidInputError: ``q`` is not (N, nq) or not finite.
    """
    samples = _samples(model, q)
    backend = _pinocchio(model)
    if backend is None:
        return np.array([model.mass_matrix(row) for row in samples]).reshape(len(samples), model.nv, model.nv)
    pin_model, data, _ = backend
    out = np.empty((len(samples), model.nv, model.nv))
    crba = pin.crba
    for k, row in enumerate(samples):
        out[k] = crba(pin_model, data, row)
    lower = np.tril_indices(model.nv, -1)
    out[:, lower[0], lower[1]] = out[:, lower[1], lower[0]]  # crba fills only the upper triangle
    return out


def frame_rotations_and_jacobians(
    model: RobotModel, q: object, frame: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Rotation frame -> world and world-axes Jacobian ``[linear; angular]`` of ``frame`` at
    each sample, shapes (N, 3, 3) and (N, 6, nv): the pieces of
    :func:`~puma_control.model.protocol.frame_pose_and_jacobian` at ``q[k]``.

    Args:
        model: The robot model.
        q: Joint positions, in [rad] (or [m]), shape (N, nq).
        frame: Frame name (default: the model's end-effector frame).

    Raises:
        InvalidInputError: ``q`` is not (N, nq) or not finite.
    """
    samples = _samples(model, q)
    rotations, jacobians = np.empty((len(samples), 3, 3)), np.empty((len(samples), 6, model.nv))
    backend = _pinocchio(model, frame)
    if backend is None:
        for k, row in enumerate(samples):
            pose, jacobians[k] = frame_pose_and_jacobian(model, row, frame)
            rotations[k] = pose[:3, :3]
        return rotations, jacobians
    pin_model, data, frame_id = backend
    jacobian, placement = pin.computeFrameJacobian, data.oMf[frame_id]  # a view of data.oMf[frame_id]
    for k, row in enumerate(samples):
        jacobians[k] = jacobian(pin_model, data, row, frame_id, LOCAL_WORLD_ALIGNED)
        rotations[k] = placement.rotation  # the call updated oMf[frame_id]
    return rotations, jacobians
