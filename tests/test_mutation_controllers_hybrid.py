"""Hybrid force/motion control (issue 15: the controllers group's surviving mutants): the
selection projectors' checks at their edges and the names their messages give, and the law
with its integral term against the task acceleration the model's own terms give."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from puma_control.controllers.base import Measurement
from puma_control.controllers.hybrid_force import HybridForceMotion, selection_projectors
from puma_control.errors import InvalidInputError
from puma_control.robots import load_puma
from puma_control.trajectories import Constant

SEED = 2316
# p'' from forward dynamics against the stated law: O(1-100) m/s^2 through two solves.
ACCELERATION_ATOL = 1e-8  # [m/s^2]
X = np.array([1.0, 0.0, 0.0])


def rotation_about_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_a_proper_rotation_whose_determinant_rounds_below_one_is_accepted():
    """det R = +1 up to round-off: a rotation about z by 0.3 rad has det 1 - 1.1e-16 in doubles."""
    rotation = rotation_about_z(0.3)
    assert np.linalg.det(rotation) < 1.0  # the case is the one meant
    omega_p, omega_f = selection_projectors(rotation, (1, 1, 0), (0, 0, 1))
    np.testing.assert_allclose(omega_f, np.diag([0.0, 0.0, 1.0]), atol=1e-15)
    np.testing.assert_allclose(omega_p, rotation @ np.diag([1.0, 1.0, 0.0]) @ rotation.T, atol=1e-15)


@pytest.mark.parametrize(("skew", "accepted"), [(5e-10, True), (5e-9, False)])
def test_the_rotation_must_be_orthonormal_to_1e_9(skew, accepted):
    """R^T R = I to 1e-9 per entry: a column tilted by 5e-10 passes, by 5e-9 does not."""
    rotation = np.eye(3)
    rotation[0, 1] = skew  # (R^T R)_01 = skew, det R = 1
    if accepted:
        selection_projectors(rotation, (1, 1, 0), (0, 0, 1))
    else:
        with pytest.raises(InvalidInputError, match=r"^rotation must be a proper rotation matrix"):
            selection_projectors(rotation, (1, 1, 0), (0, 0, 1))


def test_the_projector_messages_name_their_argument():
    with pytest.raises(InvalidInputError, match=r"^rotation must have shape \(3, 3\)"):
        selection_projectors(np.eye(2), (1, 1, 0), (0, 0, 1))
    with pytest.raises(InvalidInputError, match=r"; pass an orthonormal matrix with determinant \+1$"):
        selection_projectors(np.diag([1.0, 1.0, -1.0]), (1, 1, 0), (0, 0, 1))
    with pytest.raises(InvalidInputError, match=r"^position_selection must be a diagonal of 0/1 entries"):
        selection_projectors(np.eye(3), (1, 0.5, 0), (0, 0, 1))
    with pytest.raises(InvalidInputError, match=r"^force_selection must be a diagonal of 0/1 entries"):
        selection_projectors(np.eye(3), (1, 1, 0), (0, 0, 2))
    with pytest.raises(InvalidInputError, match=r"^position_selection must be diagonal"):
        selection_projectors(np.eye(3), np.ones((3, 3)), (0, 0, 1))
    with pytest.raises(InvalidInputError, match=r"^force_selection must be diagonal"):
        selection_projectors(np.eye(3), (1, 1, 0), np.ones((3, 3)))
    with pytest.raises(InvalidInputError, match=r"; select each axis in one of them only$"):
        selection_projectors(np.eye(3), (1, 1, 1), (0, 0, 1))


def test_the_projectors_are_float64_for_any_numeric_selection():
    """Selections of exact fractions or booleans give the same float64 projectors as floats."""
    rotation = rotation_about_z(0.3)
    expected = selection_projectors(rotation, [1.0, 1.0, 0.0], [0.0, 0.0, 1.0])
    for s_p, s_f in (
        ([Fraction(1), Fraction(1), Fraction(0)], [Fraction(0), Fraction(0), Fraction(1)]),
        ([True, True, False], [False, False, True]),
    ):
        for actual, wanted in zip(selection_projectors(rotation, s_p, s_f), expected, strict=True):
            assert actual.dtype == np.float64
            np.testing.assert_array_equal(actual, wanted)


def hybrid_controller(model, ki: float):
    q0 = model.named_configurations["qn"]
    return HybridForceMotion(
        model,
        Constant(model.frame_position(q0)),
        25.0,
        force_direction=X,
        position_selection=(0.0, 1.0, 1.0),
        force_selection=(1.0, 0.0, 0.0),
        kp=500.0,
        kd=50.0,
        kf=30.0,
        kdf=20.0,
        ki=ki,
        engage_force=1.0,
        release_force=0.5,
    ), q0


def test_the_law_with_its_integral_gives_the_stated_task_acceleration():
    """In contact, p'' = Omega_p u_p + Lambda^-1 (Omega_f u_f - f) with
    u_f = f_d + K_f (f_d - f) - K_df p' + K_i I and I the sum of dt times the held force error;
    Lambda^-1 = J H^-1 J^T from the model's mass matrix and Jacobian, p'' from its forward
    dynamics with the contact force -f on the tool. Out of contact p'' = u_p - Lambda^-1 f (the
    law does not compensate f). The force command is in the telemetry, zero out of contact."""
    model = load_puma("planar")
    ki = 40.0
    controller, q0 = hybrid_controller(model, ki)
    p_d = model.frame_position(q0)
    rng = np.random.default_rng(SEED)
    controller.reset(0.0, Measurement(0.0, q0, np.zeros(3), np.zeros(3)))
    integral, held, t = np.zeros(3), np.zeros(3), 0.0
    pushes = [0.0, 20.0, 22.0, 24.0, 30.0, 0.2]  # out, engage, in contact, release
    for push in pushes:
        t += 0.002
        q = q0 + rng.uniform(-0.1, 0.1, 3)
        v = rng.uniform(-0.3, 0.3, 3)
        f = np.array([push, rng.uniform(-3.0, 3.0), 0.0])
        was_engaged = controller.engaged
        tau = controller.update(t, Measurement(t, q, v, f))
        if was_engaged:
            integral = integral + 0.002 * held
        jacobian = model.frame_jacobian(q)[:3]
        p_dot = jacobian @ v
        u_p = -50.0 * p_dot + 500.0 * (p_d - model.frame_position(q))
        accel = model.forward_dynamics(q, v, tau, -f)
        p_ddot = jacobian @ accel + model.frame_jacobian_dot_v(q, v)[:3]
        telemetry = controller.telemetry()
        inverse_inertia = jacobian @ np.linalg.solve(model.mass_matrix(q), jacobian.T)
        if controller.engaged:
            omega_f = np.diag(X)
            u_f = 25.0 * X + 30.0 * (25.0 * X - f) - 20.0 * p_dot + ki * integral
            command = omega_f @ u_f
            expected = np.diag([0.0, 1.0, 1.0]) @ u_p + inverse_inertia @ (command - f)
            held = omega_f @ (25.0 * X - f)
        else:
            command, expected, held = np.zeros(3), u_p - inverse_inertia @ f, np.zeros(3)
        np.testing.assert_allclose(p_ddot, expected, rtol=0, atol=ACCELERATION_ATOL)
        np.testing.assert_allclose(telemetry["force_command"], command, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(telemetry["force_integral"], integral, rtol=1e-12, atol=1e-15)
    assert np.abs(ki * integral).max() > 1e-2  # the integral term acted
    assert telemetry["engagements"] == 1.0 and not controller.engaged
