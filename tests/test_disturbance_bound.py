"""The end-effector force bound F(q) = |H^-1 J_ee^T| d_max and its constant maximum."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.errors import InvalidInputError, UnknownNameError
from puma_control.model.disturbance_bound import EndEffectorForceBound, bound_on_grid, maximum_bound

D_MAX = 200.0  # [N]
VERTICES = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))


@pytest.fixture(scope="module")
def planar():
    return load_puma("planar")


@pytest.fixture(scope="module")
def bound(planar):
    return EndEffectorForceBound(planar, D_MAX)


def _random_q(model, rng):
    return rng.uniform(model.lower_position_limit, model.upper_position_limit)


def test_bound_is_the_exact_worst_case_over_the_force_box(planar, bound):
    """F_j equals the largest |delta_j| over the box's vertices and is never exceeded inside."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = _random_q(planar, rng)
        rotation = planar.frame_pose(q)[:3, :3]
        mass = planar.mass_matrix(q)
        jacobian_world = planar.frame_jacobian(q)[:3]

        def acceleration(force_ee, mass=mass, jacobian_world=jacobian_world, rotation=rotation):
            # H dv = J_world^T f_world with f_world = R f_ee: the plant's view of the force.
            return np.linalg.solve(mass, jacobian_world.T @ (rotation @ force_ee))

        bound_q = bound(q)
        vertices = np.abs([acceleration(D_MAX * vertex) for vertex in VERTICES])
        np.testing.assert_allclose(bound_q, vertices.max(axis=0), rtol=1e-12)
        inside = np.abs([acceleration(force) for force in rng.uniform(-D_MAX, D_MAX, (200, 3))])
        assert (inside <= bound_q * (1 + 1e-12)).all()
        for j in range(3):
            np.testing.assert_allclose(abs(acceleration(bound.worst_force(q, j))[j]), bound_q[j], rtol=1e-12)


def test_jacobian_is_the_end_effector_frame_one(planar, bound):
    q = np.array([0.4, 0.9, -2.5])
    rotation = planar.frame_pose(q)[:3, :3]
    np.testing.assert_allclose(bound.jacobian(q), rotation.T @ planar.frame_jacobian(q)[:3], atol=1e-14)
    np.testing.assert_allclose(bound.matrix(q), np.linalg.solve(planar.mass_matrix(q), bound.jacobian(q).T), atol=1e-12)
    np.testing.assert_allclose(bound(q, planar.mass_matrix(q)), bound(q), rtol=1e-14)


def test_joint_one_does_not_change_the_end_effector_frame_bound(planar, bound):
    rng = np.random.default_rng(1)
    world = EndEffectorForceBound(planar, D_MAX, axes="world")
    world_change = 0.0
    for _ in range(20):
        q = _random_q(planar, rng)
        turned = q.copy()
        turned[0] = rng.uniform(planar.lower_position_limit[0], planar.upper_position_limit[0])
        np.testing.assert_allclose(bound(turned), bound(q), rtol=1e-12)
        world_change = max(world_change, float(np.max(np.abs(world(turned) - world(q)) / world(q))))
    assert world_change > 0.05  # a box in world axes does turn with respect to the arm


def test_constant_bound_is_the_maximum_over_joints_two_and_three(planar, bound):
    found = maximum_bound(bound)
    assert found.joints == (1, 2)
    assert (found.values >= found.grid_values).all()
    low, high = planar.lower_position_limit, planar.upper_position_limit
    for j in range(3):
        where = found.maximisers[j]
        assert (where >= low).all() and (where <= high).all()
        np.testing.assert_allclose(bound(where)[j], found.values[j], rtol=1e-12)
    rng = np.random.default_rng(2)
    samples = np.array([bound(_random_q(planar, rng)) for _ in range(300)])
    assert (samples <= found.values * (1 + 1e-9)).all()
    # q1 does not matter: the same maxima with joint 1 elsewhere, and a search over joint 1 as
    # well finds nothing larger (Nelder-Mead converges less tightly along the flat q1 direction).
    turned = maximum_bound(bound, q_fixed=np.array([1.5, 0.0, 0.0]))
    np.testing.assert_allclose(turned.values, found.values, rtol=1e-9)
    with_q1 = maximum_bound(bound, joints=(0, 1, 2), points=13)
    assert (with_q1.values <= found.values * (1 + 1e-9)).all()
    np.testing.assert_allclose(with_q1.values, found.values, rtol=1e-3)


def test_bound_grid_matches_direct_evaluation(planar, bound):
    grid = bound_on_grid(bound, (1, 2), points=5, q_fixed=np.array([0.7, 0.0, 0.0]))
    assert grid.values.shape == (5, 5, 3)
    q = np.array([0.7, grid.axis_a[3], grid.axis_b[1]])
    np.testing.assert_allclose(grid.values[3, 1], bound(q), rtol=1e-14)
    assert grid.axis_a[0] == planar.lower_position_limit[1] and grid.axis_b[-1] == planar.upper_position_limit[2]


def test_wrench_box_for_the_six_dof_arm():
    model = load_puma("true", "free")
    bound = EndEffectorForceBound(model, np.array([200.0, 200.0, 200.0, 10.0, 10.0, 10.0]))
    q = model.named_configurations["qn"]
    assert bound.matrix(q).shape == (6, 6)
    force_only = EndEffectorForceBound(model, 200.0)
    assert (bound(q) > force_only(q)).all()  # the torques add to every joint's worst case


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"d_max": -1.0}, InvalidInputError),
        ({"d_max": np.ones(4)}, InvalidInputError),
        ({"axes": "base"}, InvalidInputError),
        ({"frame": "nope"}, UnknownNameError),
    ],
)
def test_construction_validates(planar, kwargs, error):
    with pytest.raises(error):
        EndEffectorForceBound(planar, **kwargs)
