"""The optional methods of the :class:`~puma_control.model.protocol.RobotModel` protocol,
reached through functions of the same name that fall back to the required methods when a
model lacks them (see the protocol's module docstring): every backend works, a fast one is
used fast.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

if TYPE_CHECKING:  # the protocol module re-exports these functions
    from puma_control.model.protocol import RobotModel


def frame_pose_and_jacobian(
    model: RobotModel, q: np.ndarray, frame: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``(frame_pose, frame_jacobian)`` of any :class:`RobotModel`: in one kinematics pass
    where the model offers ``frame_pose_and_jacobian``, else from the two separate calls.

    Args:
        model: The robot model.
        q: Joint positions, in [rad] (or [m]), shape (nq,).
        frame: Frame name (default: the model's end-effector frame).

    Returns:
        The frame -> world transform, shape (4, 4), translation in [m], and the world-axes
        Jacobian ``[linear; angular]``, shape (6, nv).
    """
    fused = getattr(model, "frame_pose_and_jacobian", None)
    if fused is not None:
        return fused(q, frame)
    return model.frame_pose(q, frame), model.frame_jacobian(q, frame)


def without_input_checks(model: RobotModel) -> RobotModel:
    """The model's ``without_input_checks()`` twin where it offers one, else the model itself
    (whose methods then keep whatever checks they have).

    Only for callers that pass arrays they made or checked themselves: float64, the model's
    sizes, finite.

    Args:
        model: The robot model.
    """
    twin = getattr(model, "without_input_checks", None)
    return twin() if twin is not None else model


class FrameDynamicsTerms(NamedTuple):
    """Everything task-space dynamics needs at one state ``(q, v)``, for one frame."""

    pose: np.ndarray
    """Frame -> world transform, shape (4, 4), translation in [m]."""
    jacobian: np.ndarray
    """World-axes Jacobian ``[linear; angular]``, shape (6, nv)."""
    jacobian_dot_v: np.ndarray
    """Drift ``J' v``, world axes, in [m/s^2] and [rad/s^2], shape (6,)."""
    mass_matrix: np.ndarray
    """H(q), in [kg m^2], shape (nv, nv)."""
    nonlinear_effects: np.ndarray
    """``C(q, v) v + g(q)``, in [N m], shape (nv,)."""
    gravity: np.ndarray
    """g(q), in [N m], shape (nv,)."""


def frame_dynamics_terms(
    model: RobotModel, q: np.ndarray, v: np.ndarray, frame: str | None = None
) -> FrameDynamicsTerms:
    """:class:`FrameDynamicsTerms` of any :class:`RobotModel`: from one pass where the model
    offers ``frame_dynamics_terms``, else from the separate required methods.

    Args:
        model: The robot model.
        q: Joint positions, in [rad] (or [m]), shape (nq,).
        v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
        frame: Frame name (default: the model's end-effector frame).
    """
    fused = getattr(model, "frame_dynamics_terms", None)
    if fused is not None:
        return fused(q, v, frame)
    pose, jacobian = frame_pose_and_jacobian(model, q, frame)
    return FrameDynamicsTerms(
        pose,
        jacobian,
        model.frame_jacobian_dot_v(q, v, frame),
        model.mass_matrix(q),
        model.nonlinear_effects(q, v),
        model.gravity(q),
    )
