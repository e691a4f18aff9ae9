"""The task-space dynamics helper against its defining identities."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_example_robot, load_puma
from puma_control.model import task_space_dynamics

TOL = 1e-9


def _states(model, seed=0, n=6):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        q = rng.uniform(-2.0, 2.0, model.nq)
        if np.linalg.svd(model.frame_jacobian(q)[:3], compute_uv=False)[-1] > 0.05:  # well away from singularities
            out.append((q, rng.uniform(-1.5, 1.5, model.nv)))
    return out


@pytest.mark.parametrize("variant", ["true", "planar"])
def test_square_position_task_matches_the_textbook_formulas(variant):
    model = load_puma(variant)
    for q, v in _states(model):
        ts = task_space_dynamics(model, q, v)
        jacobian = model.frame_jacobian(q)[:3]
        j_inv = np.linalg.inv(jacobian)
        mass = model.mass_matrix(q)
        coriolis_v = model.coriolis_matrix(q, v) @ v
        assert not ts.damped
        np.testing.assert_allclose(ts.inertia, j_inv.T @ mass @ j_inv, atol=TOL)
        np.testing.assert_allclose(
            ts.coriolis_force, j_inv.T @ (coriolis_v - mass @ j_inv @ ts.jacobian_dot_v), atol=TOL
        )
        np.testing.assert_allclose(ts.gravity_force, j_inv.T @ model.gravity(q), atol=TOL)
        np.testing.assert_allclose(ts.velocity, jacobian @ v, atol=TOL)


@pytest.mark.parametrize(
    "make, task",
    [
        (lambda: load_puma("true"), "position"),
        (lambda: load_puma("true", "free"), "pose"),
        (lambda: load_example_robot("panda"), "position"),
    ],
    ids=["puma3-position", "puma6-pose", "panda-position-redundant"],
)
def test_commanded_task_force_produces_the_commanded_task_acceleration(make, task):
    """tau = J^T (Hp a_x + Cp p' + Gp) gives p'' = J q'' + J' v = a_x, through the plant's ABA."""
    model = make()
    rows = slice(0, 3) if task == "position" else slice(0, 6)
    rng = np.random.default_rng(1)
    for q, v in _states(model, n=4):
        ts = task_space_dynamics(model, q, v, task=task)
        a_task = rng.normal(0.0, 2.0, ts.inertia.shape[0])
        tau = ts.joint_torque(ts.inertia @ a_task + ts.coriolis_force + ts.gravity_force)
        accel = model.forward_dynamics(q, v, tau)
        achieved = model.frame_jacobian(q)[rows] @ accel + model.frame_jacobian_dot_v(q, v)[rows]
        np.testing.assert_allclose(achieved, a_task, atol=1e-7)


def test_damped_near_the_stretched_singularity_and_always_finite():
    model = load_puma("true")
    qs = model.named_configurations["qs"]  # arm stretched out: the elbow singularity
    ts = task_space_dynamics(model, qs, np.array([0.1, -0.2, 0.3]))
    assert ts.damped and ts.min_singular_value < 1e-2
    for field in (ts.inertia, ts.coriolis_force, ts.gravity_force, ts.jacobian_inverse_transpose):
        assert np.isfinite(field).all()
    assert not task_space_dynamics(model, model.named_configurations["qn"], np.zeros(3)).damped
    # Continuity: just outside the threshold the damped and undamped results agree closely.
    q_edge = qs.copy()
    for offset in np.linspace(0.0, 0.2, 400):
        q_edge[2] = qs[2] + offset
        if np.linalg.svd(model.frame_jacobian(q_edge)[:3], compute_uv=False)[-1] > 1e-2:
            break
    just_out = task_space_dynamics(model, q_edge, np.zeros(3))
    just_in = task_space_dynamics(model, q_edge, np.zeros(3), singular_threshold=just_out.min_singular_value * 1.0001)
    assert just_in.damped and not just_out.damped
    np.testing.assert_allclose(just_in.inertia, just_out.inertia, rtol=1e-2)
