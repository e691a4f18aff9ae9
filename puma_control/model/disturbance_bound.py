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

A constant bound is the maximum of each F_j over the joint ranges: :func:`maximum_bound` does a
grid search, then a bounded Nelder–Mead refinement (F is only piecewise smooth: the row sums
have kinks where an entry changes sign) from the best grid points.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize

from puma_control.errors import InvalidInputError
from puma_control.model.dense import solve
from puma_control.model.protocol import RobotModel, frame_pose_and_jacobian, without_input_checks
from puma_control.validation import as_broadcast_vector, as_vector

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

    def __call__(self, q: np.ndarray, mass_matrix: np.ndarray | None = None) -> np.ndarray:
        """F(q) in [rad/s²], shape (nv,)."""
        return np.abs(self.matrix(q, mass_matrix)).dot(self.d_max)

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


@dataclass(frozen=True, eq=False)
class BoundMaximum:
    """The constant bound: the maximum of each F_j over a box of joint positions.

    Attributes:
        values: ``max F_j`` per joint, in [rad/s²], shape (nv,).
        maximisers: The configuration that attains each maximum, in [rad], shape (nv, nq)
            (row j for joint j).
        joints: Indices of the joints searched over (the others held at ``q_fixed``).
        grid_values: The grid's best value per joint before refinement, in [rad/s²], (nv,).
    """

    values: np.ndarray
    maximisers: np.ndarray
    joints: tuple[int, ...]
    grid_values: np.ndarray


@dataclass(frozen=True, eq=False)
class BoundGrid:
    """F on a grid of two joints (the report's Fig. 9 surfaces).

    Attributes:
        joints: The two joint indices ``(a, b)``.
        axis_a: Grid values of joint a, in [rad], shape (na,).
        axis_b: Grid values of joint b, in [rad], shape (nb,).
        values: F at ``(axis_a[i], axis_b[k])``, in [rad/s²], shape (na, nb, nv).
    """

    joints: tuple[int, int]
    axis_a: np.ndarray
    axis_b: np.ndarray
    values: np.ndarray


def _joint_box(model: RobotModel, joints: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    low = np.asarray(model.lower_position_limit, dtype=np.float64)[list(joints)]
    high = np.asarray(model.upper_position_limit, dtype=np.float64)[list(joints)]
    if not (np.isfinite(low).all() and np.isfinite(high).all()):
        raise InvalidInputError(f"joints {joints} need finite position limits for a maximum over their range")
    return low, high


def _joints_and_base(bound: EndEffectorForceBound, joints, q_fixed) -> tuple[tuple[int, ...], np.ndarray]:
    model = bound.model
    if joints is None:
        joints = tuple(range(1, model.nv)) if bound.axes == "ee" else tuple(range(model.nv))
    joints = tuple(int(j) for j in joints)
    if not joints or any(j < 0 or j >= model.nq for j in joints) or len(set(joints)) != len(joints):
        raise InvalidInputError(f"joints must be distinct indices in [0, {model.nq}), got {joints}")
    base = np.zeros(model.nq) if q_fixed is None else as_vector(q_fixed, model.nq, "q_fixed").copy()
    return joints, base


def bound_on_grid(
    bound: EndEffectorForceBound,
    joints: tuple[int, ...] = (1, 2),
    points: int = 61,
    q_fixed: np.ndarray | None = None,
) -> BoundGrid:
    """F over a ``points x points`` grid of two joints within their limits (others at
    ``q_fixed``, default zero).

    Args:
        bound: The bound to evaluate.
        joints: Two joint indices (default joints 2 and 3: indices 1 and 2).
        points: Grid points per joint (>= 2).
        q_fixed: Positions of the other joints, in [rad], shape (nq,).
    """
    if len(joints) != 2 or points < 2:
        raise InvalidInputError(f"need two joints and points >= 2, got joints={joints}, points={points}")
    joints, base = _joints_and_base(bound, joints, q_fixed)
    low, high = _joint_box(bound.model, joints)
    axis_a, axis_b = np.linspace(low[0], high[0], points), np.linspace(low[1], high[1], points)
    values = np.empty((points, points, bound.model.nv))
    q = base.copy()
    for i, qa in enumerate(axis_a):
        q[joints[0]] = qa
        for k, qb in enumerate(axis_b):
            q[joints[1]] = qb
            values[i, k] = bound(q)
    return BoundGrid((joints[0], joints[1]), axis_a, axis_b, values)


def maximum_bound(
    bound: EndEffectorForceBound,
    *,
    joints: tuple[int, ...] | None = None,
    points: int | None = None,
    q_fixed: np.ndarray | None = None,
    starts: int = 3,
) -> BoundMaximum:
    """The constant bound ``max_q F_j(q)`` per joint, over the joint ranges.

    Args:
        bound: The state-varying bound.
        joints: Joints to search over (default: all but the first for ``axes="ee"``, which
            does not change F; all for ``axes="world"``).
        points: Grid points per searched joint (default: 61 for one or two joints, fewer for
            more, about 20 000 grid points in all).
        q_fixed: Positions of the other joints, in [rad] (default zero).
        starts: Number of best grid points refined with bounded Nelder–Mead per joint.

    Returns:
        The maxima, where they are, and the grid's values for comparison.
    """
    joints, base = _joints_and_base(bound, joints, q_fixed)
    model = bound.model
    low, high = _joint_box(model, joints)
    if points is None:
        points = 61 if len(joints) <= 2 else max(5, int(20000 ** (1.0 / len(joints))))
    if points < 2:
        raise InvalidInputError(f"points must be >= 2, got {points}")
    axes = [np.linspace(a, b, points) for a, b in zip(low, high, strict=True)]
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(joints))
    q = base.copy()
    grid = np.empty((mesh.shape[0], model.nv))
    for row, values in enumerate(mesh):
        q[list(joints)] = values
        grid[row] = bound(q)

    def configuration(x: np.ndarray) -> np.ndarray:
        out = base.copy()
        out[list(joints)] = np.clip(x, low, high)
        return out

    maxima = np.empty(model.nv)
    maximisers = np.empty((model.nv, model.nq))
    for j in range(model.nv):
        best = np.argsort(grid[:, j])[::-1][: max(1, int(starts))]
        value, where = grid[best[0], j], mesh[best[0]]
        spacing = (high - low) / (points - 1)
        for start in best:
            step = np.where(mesh[start] + spacing > high, -spacing, spacing)  # stay inside the box
            simplex = np.vstack([mesh[start], mesh[start] + np.diag(step)])
            found = scipy.optimize.minimize(
                lambda x, j=j: -bound(configuration(x))[j],
                mesh[start],
                method="Nelder-Mead",
                bounds=list(zip(low, high, strict=True)),
                options={"initial_simplex": simplex, "xatol": 1e-7, "fatol": 1e-9, "maxiter": 4000},
            )
            if -found.fun > value:
                value, where = -found.fun, np.clip(found.x, low, high)
        maxima[j] = value
        maximisers[j] = configuration(where)
    return BoundMaximum(values=maxima, maximisers=maximisers, joints=joints, grid_values=grid.max(axis=0))
