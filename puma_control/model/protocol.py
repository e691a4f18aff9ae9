"""The ``RobotModel`` protocol: the one interface controllers see.

Everything is in SI units and in joint space of size ``nv``. Task-space quantities are for a
named frame (default: the model's end-effector frame) and expressed in world axes
(Pinocchio's ``LOCAL_WORLD_ALIGNED``: the frame's origin, the world's axes). Spatial vectors
are ordered ``[linear; angular]``.

Force convention: ``f_ext`` is the force (or wrench) the environment applies to the
end-effector, in world axes; the dynamics are ``H(q) a + C(q, v) v + g(q) = tau + J(q)^T f_ext``.

Any object with these attributes and methods can stand in for :class:`PinocchioModel`, so a user
can plug in another dynamics backend.

**Optional methods.** A backend may also offer the faster forms below; the library reaches
them only through the functions of the same name in
:mod:`puma_control.model.optional_methods` (re-exported here), which fall back to the
required methods when a model lacks them, so every backend works and a fast one is used fast:

- ``frame_pose_and_jacobian(q, frame=None) -> (pose, jacobian)``: :meth:`RobotModel.frame_pose`
  and :meth:`RobotModel.frame_jacobian` from one kinematics pass.
- ``frame_dynamics_terms(q, v, frame=None) -> FrameDynamicsTerms``: the frame's pose,
  Jacobian and drift ``J' v`` with H, ``C v + g`` and g, from one dynamics pass.
- ``without_input_checks() -> RobotModel``: a model with the same dynamics whose methods do
  not check their arguments, for inner loops whose inputs are already checked (the
  simulator's integration stages, a controller's update after it checked the measurement).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from puma_control.model.optional_methods import (
    FrameDynamicsTerms,
    frame_dynamics_terms,
    frame_pose_and_jacobian,
    without_input_checks,
)

__all__ = [
    "FrameDynamicsTerms",
    "RobotModel",
    "frame_dynamics_terms",
    "frame_pose_and_jacobian",
    "without_input_checks",
]


@runtime_checkable
class RobotModel(Protocol):
    """Rigid-body model of a fixed-base manipulator with ``nq == nv`` revolute or prismatic
    joints."""

    name: str
    """Human-readable model name."""
    ee_frame: str
    """Name of the default end-effector frame for task-space methods."""

    @property
    def nq(self) -> int:
        """Size of the configuration vector q."""
        ...

    @property
    def nv(self) -> int:
        """Size of the velocity vector v (and of torques)."""
        ...

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the moving joints, in the order of q."""
        ...

    @property
    def frame_names(self) -> tuple[str, ...]:
        """Names of all frames that frame methods accept."""
        ...

    @property
    def lower_position_limit(self) -> np.ndarray:
        """Lower joint limits, in [rad] or [m], shape (nq,)."""
        ...

    @property
    def upper_position_limit(self) -> np.ndarray:
        """Upper joint limits, in [rad] or [m], shape (nq,)."""
        ...

    @property
    def velocity_limit(self) -> np.ndarray:
        """Joint speed limits, in [rad/s] or [m/s], shape (nv,)."""
        ...

    @property
    def effort_limit(self) -> np.ndarray:
        """Joint torque or force limits, in [N m] or [N], shape (nv,)."""
        ...

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Joint-space inertia matrix H(q), full and symmetric, in [kg m^2], shape (nv, nv).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
        """
        ...

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Christoffel-consistent Coriolis matrix C(q, v), so that dH/dt - 2C is
        skew-symmetric, shape (nv, nv).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
        """
        ...

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity torques g(q), in [N m], shape (nv,).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
        """
        ...

    def nonlinear_effects(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C(q, v) v + g(q), in [N m], shape (nv,).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
        """
        ...

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Joint torques H a + C v + g (RNEA), in [N m], shape (nv,).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
            a: Joint accelerations, in [rad/s^2] (or [m/s^2]), shape (nv,).
        """
        ...

    def forward_dynamics(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        f_ext: np.ndarray | None = None,
        frame: str | None = None,
    ) -> np.ndarray:
        """Joint accelerations (ABA), in [rad/s^2], shape (nv,).

        Args:
            q: Joint positions, shape (nq,).
            v: Joint velocities, shape (nv,).
            tau: Joint torques, in [N m], shape (nv,).
            f_ext: Force (3,) in [N] or wrench (6,) ``[force; torque]`` in [N], [N m] that the
                environment applies at ``frame``'s origin, in world axes.
            frame: Frame where ``f_ext`` acts (default: the end-effector frame).
        """
        ...

    def frame_pose(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Homogeneous transform frame -> world, shape (4, 4), translation in [m].

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            frame: Frame name (default: the model's end-effector frame).
        """
        ...

    def frame_position(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Origin of the frame in world coordinates, in [m], shape (3,).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            frame: Frame name (default: the model's end-effector frame).
        """
        ...

    def frame_velocity(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> np.ndarray:
        """``[linear; angular]`` velocity of the frame origin in world axes, in [m/s] and
        [rad/s], shape (6,).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
            frame: Frame name (default: the model's end-effector frame).
        """
        ...

    def frame_jacobian(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Jacobian J(q) with ``frame_velocity = J v``, world axes, shape (6, nv).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            frame: Frame name (default: the model's end-effector frame).
        """
        ...

    def frame_jacobian_dot_v(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Drift term dJ/dt v (the frame's classical acceleration at zero joint
        acceleration), world axes, in [m/s^2] and [rad/s^2], shape (6,).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
            frame: Frame name (default: the model's end-effector frame).
        """
        ...

    def regressor(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Joint torque regressor Y with ``inverse_dynamics(q, v, a) == Y @ parameters()``,
        shape (nv, 10 * number_of_bodies).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
            a: Joint accelerations, in [rad/s^2] (or [m/s^2]), shape (nv,).
        """
        ...

    def parameters(self) -> np.ndarray:
        """Inertial parameters, 10 per body in Pinocchio's order
        ``[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`` (inertia about the joint frame's
        origin, in joint-frame axes), shape (10 * number_of_bodies,)."""
        ...

    def with_parameters(self, parameters: np.ndarray, *, allow_nonphysical: bool = False) -> RobotModel:
        """A new model with the same kinematics and the given inertial parameters.

        Args:
            parameters: Inertial parameters in the order of :meth:`parameters`, shape
                (10 * number_of_bodies,).
            allow_nonphysical: Accept bodies with a negative mass or an inertia that is not
                positive semi-definite (with a warning) instead of raising
                :class:`~puma_control.errors.InvalidInputError`.
        """
        ...
