"""Bounds on the joint accelerations that a bounded end-effector force can cause.

A force ``d`` applied at the end-effector, given in the end-effector frame's axes, enters the
dynamics as ``H(q) dv/dt + C v + g = tau + J_ee(q)ᵀ d`` with ``J_ee = Rᵀ J_world`` (the
linear rows of the frame Jacobian in the frame's own axes; R is the frame's rotation
frame -> world). The acceleration it adds is ``δ(q) = H(q)⁻¹ J_ee(q)ᵀ d``. Over the box of
forces ``|d_i| <= d_max,i`` the exact worst case per joint is the row sum of absolute values

    F_j(q) = Σ_i |(H⁻¹ J_eeᵀ)_ji| d_max,i          [rad/s²],

reached at ``d_i = d_max,i sign((H⁻¹ J_eeᵀ)_ji)`` (a linear function on a box is extreme at a
vertex). This is the uncertainty bound F of the sliding robust controller
(:mod:`puma_control.controllers.sliding_robust`): ``|f - f̂| <= F``.

For a fixed-base serial arm neither H nor the end-effector-frame Jacobian depends on the first
joint (turning joint 1 turns the whole arm rigidly), so F depends on joints 2..n only; for the
3-DOF PUMA it is a function of ``(q2, q3)`` (the report's Fig. 9). With ``axes="world"`` the box
is in world axes and joint 1 does matter.

A constant bound is the maximum of each F_j over the joint ranges:
:func:`~puma_control.model.bound_maximum.maximum_bound` does a grid search, then a bounded
Nelder–Mead refinement (F is only piecewise smooth: the row sums have kinks where an entry
changes sign) from the best grid points.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.model.bound_maximum import BoundGrid, BoundMaximum, bound_on_grid, maximum_bound
from puma_control.model.dense import solve
from puma_control.model.protocol import RobotModel, frame_pose_and_jacobian, without_input_checks
from puma_control.model.run_kinematics import frame_rotations_and_jacobians, mass_matrices
from puma_control.validation import as_broadcast_vector, as_vector

__all__ = ["AXES", "BoundGrid", "BoundMaximum", "EndEffectorForceBound", "bound_on_grid", "maximum_bound"]

AXES = ("ee", "world")
"""Axes of the force box: the end-effector frame's (the report's) or the world's."""


class EndEffectorForceBound:
    """``F(q) = |H(q)⁻¹ J(q)ᵀ| d_max``: worst-case joint accelerations of a box of forces
    (or wrenches) at a frame.

    Args:
        model: The model whose H and J bound the effect (the controller's model).
        d_max: Largest magnitude of each component: a scalar (the same for the three force
            components), a (3,) force box in [N], or a (6,) wrench box ``[force; torque]`` in
            [N] and [N m]. Non-negative.
        frame: Frame where the force acts (default: the model's end-effector frame).
        axes: ``"ee"`` (components in the frame's own axes) or ``"world"``.

    Calling it, ``bound(q)`` returns F(q) in [rad/s²], shape (nv,). :meth:`matrix` gives
    ``H⁻¹ Jᵀ`` itself and :meth:`worst_force` the vertex of the box that attains F_j.
    """

    def __init__(self, model: RobotModel, d_max: object = 200.0, *, frame: str | None = None, axes: str = "ee") -> None:
        if axes not in AXES:
            raise InvalidInputError(f"axes must be one of {AXES}, got {axes!r}")
        size = 6 if np.asarray(d_max, dtype=object).shape == (6,) else 3  # a wrench box, else a force box
        values = as_broadcast_vector(d_max, size, "d_max", minimum=0.0, other_forms=("a (6,) wrench box",))
        self.model = model
        self.d_max = values
        self.frame = model.ee_frame if frame is None else frame
        self.axes = axes
        self._rows = values.shape[0]
        model.frame_jacobian(np.zeros(model.nq), self.frame)  # unknown frame: fail now, with the known names
        self._model = without_input_checks(model)  # public methods check q once

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """The Jacobian of the box's components, ``Rᵀ J_world`` (or ``J_world``), shape
        (3 or 6, nv); rows ``[linear; angular]``."""
        q = as_vector(q, self.model.nq, "q")
        if self.axes == "world":
            return self._model.frame_jacobian(q, self.frame)[: self._rows]
        pose, jacobian = frame_pose_and_jacobian(self._model, q, self.frame)  # one kinematics pass
        jacobian = jacobian[: self._rows]
        rotation = pose[:3, :3]
        out = np.empty_like(jacobian)
        out[:3] = rotation.T.dot(jacobian[:3])
        if self._rows == 6:
            out[3:] = rotation.T.dot(jacobian[3:])
        return out

    def matrix(self, q: np.ndarray, mass_matrix: np.ndarray | None = None) -> np.ndarray:
        """``H(q)⁻¹ J(q)ᵀ``: joint accelerations per unit force component, in [rad/(s² N)]
        (and [rad/(s² N m)]), shape (nv, 3 or 6).

        Args:
            q: Joint positions, in [rad], shape (nq,).
            mass_matrix: H(q) of ``model`` if already computed, in [kg m²], shape (nv, nv).
        """
        q = as_vector(q, self.model.nq, "q")
        mass = self._model.mass_matrix(q) if mass_matrix is None else mass_matrix
        return solve(mass, self.jacobian(q).T)

    def matrices(self, q: np.ndarray) -> np.ndarray:
        """:meth:`matrix` at every sample of a run, in [rad/(s² N)] (and [rad/(s² N m)]),
        shape (N, nv, 3 or 6): the Pinocchio calls per sample, the rotations and solves in
        one batch (a subclass, whose matrix may differ, calls :meth:`matrix` per sample).

        Args:
            q: Joint positions, in [rad], shape (N, nq).
        """
        if type(self) is not EndEffectorForceBound:
            return np.array([self.matrix(row) for row in np.asarray(q, dtype=np.float64)])
        rotations, jacobians = frame_rotations_and_jacobians(self.model, q, self.frame)
        jacobians = jacobians[:, : self._rows]
        if self.axes == "ee":
            turned = np.empty_like(jacobians)
            turned[:, :3] = np.matmul(rotations.transpose(0, 2, 1), jacobians[:, :3])
            if self._rows == 6:
                turned[:, 3:] = np.matmul(rotations.transpose(0, 2, 1), jacobians[:, 3:])
            jacobians = turned
        return np.linalg.solve(mass_matrices(self.model, q), jacobians.transpose(0, 2, 1))

    def __call__(self, q: np.ndarray, mass_matrix: np.ndarray | None = None) -> np.ndarray:
        """F(q) in [rad/s²], shape (nv,)."""
        return np.abs(self.matrix(q, mass_matrix)).dot(self.d_max)

    def values(self, q: np.ndarray) -> np.ndarray:
        """F at every sample, in [rad/s²], shape (N, nv): :meth:`__call__` row by row, from
        :meth:`matrices`, summed in the order of the per-sample product (the same numbers for
        a force box; a wrench box's may differ by round-off).

        Args:
            q: Joint positions, in [rad], shape (N, nq).
        """
        if type(self) is not EndEffectorForceBound:  # a subclass may compute F differently
            return np.array([self(row) for row in np.asarray(q, dtype=np.float64)])
        magnitudes = np.abs(self.matrices(q))
        total = magnitudes[:, :, 0] * self.d_max[0]
        for i in range(1, self._rows):
            total = total + magnitudes[:, :, i] * self.d_max[i]
        return total

    def worst_force(self, q: np.ndarray, joint: int) -> np.ndarray:
        """The force (wrench) of the box, in the box's axes, that attains ``F_joint(q)``.

        Args:
            joint: Index of the joint whose bound is attained, 0-based.
        """
        row = self.matrix(q)[joint]
        return np.where(row >= 0.0, 1.0, -1.0) * self.d_max

    def compile_into(self, law: Any, twin: Any | None, share_mass: bool) -> bool:
        """Hand this bound to a compiled sliding robust law (``_native.SlidingRobustLaw``, whose
        twin of :meth:`__call__` is ``native/sliding_laws_robust.cpp``).

        Args:
            law: The compiled law.
            twin: The compiled twin of this bound's model (the law's own twin where the
                controller's model is this bound's), or None if it has none.
            share_mass: Whether the law hands its H(q) to the bound (as
                :class:`~puma_control.controllers.sliding_robust.SlidingRobust` does with
                ``dynamics="matrices"`` on the bound's own model).

        Returns:
            False for a subclass (its F may differ), no twin or a model without Pinocchio frames.
        """
        pin_model = getattr(self.model, "pinocchio_model", None)
        if type(self) is not EndEffectorForceBound or twin is None or pin_model is None:
            return False
        placed = pin_model.frames[pin_model.getFrameId(self.frame)]
        law.set_force_bound(
            twin, int(placed.parentJoint), np.array(placed.placement.rotation), np.array(placed.placement.translation),
            self.d_max, self.axes == "world", share_mass,
        )  # fmt: skip
        return True

    def describe(self) -> dict[str, object]:
        return {
            "bound": "EndEffectorForceBound",
            "model": self.model.name,
            "d_max": self.d_max.tolist(),
            "frame": self.frame,
            "axes": self.axes,
        }

    def __repr__(self) -> str:
        return (
            f"EndEffectorForceBound({self.model.name!r}, d_max={self.d_max.tolist()}, "
            f"frame={self.frame!r}, axes={self.axes!r})"
        )
