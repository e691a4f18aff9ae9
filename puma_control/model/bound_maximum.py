"""The constant disturbance bound: the maximum of each ``F_j(q)`` of an
:class:`~puma_control.model.disturbance_bound.EndEffectorForceBound` over the joint ranges
(grid search, then bounded Nelder–Mead from the best grid points: F is only piecewise smooth,
with kinks where an entry of ``H⁻¹ Jᵀ`` changes sign), and F on a grid of two joints (the
report's Fig. 9 surfaces)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.optimize

from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel
from puma_control.validation import as_vector

if TYPE_CHECKING:
    from puma_control.model.disturbance_bound import EndEffectorForceBound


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
    samples = np.repeat(base[None, :], points * points, axis=0)
    samples[:, joints[0]] = np.repeat(axis_a, points)  # row i * points + k is (axis_a[i], axis_b[k])
    samples[:, joints[1]] = np.tile(axis_b, points)
    values = bound.values(samples).reshape(points, points, bound.model.nv)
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
    samples = np.repeat(base[None, :], mesh.shape[0], axis=0)
    samples[:, list(joints)] = mesh
    grid = bound.values(samples)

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
