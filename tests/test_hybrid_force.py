"""Hybrid motion/force control: selection projectors, the contact switch, the control law's
identities, its sign and equilibrium, the optional integral term, singularities, and the
linear normal-loop model used to cross-check the K_df sweep."""

from __future__ import annotations

import json

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers.base import Measurement
from puma_control.controllers.hybrid_force import HybridForceMotion, selection_projectors
from puma_control.environment import AppliedWrench
from puma_control.errors import GainError, InvalidInputError
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.studies.force_control import PUSH_DIRECTION, force_study_setup
from puma_control.report.studies.hybrid_force import (
    FORCE_SELECTION,
    GAINS,
    POSITION_SELECTION,
    ROTATION,
    normal_loop_decay_rate,
    normal_loop_spectral_radius,
)
from puma_control.simulation import Simulator
from puma_control.trajectories import Constant

X = np.array([1.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def planar():
    return load_puma("planar")


def _controller(model, reference=None, **overrides):
    q0 = model.named_configurations["qn"]
    reference = Constant(model.frame_position(q0)) if reference is None else reference
    options = {
        "position_selection": POSITION_SELECTION,
        "force_selection": FORCE_SELECTION,
        "rotation": ROTATION,
        **GAINS,
    }
    options.update(overrides)
    return HybridForceMotion(
        model, reference, options.pop("desired", 25.0), force_direction=options.pop("direction", X), **options
    )


def test_the_reports_constraint_frame_gives_its_projectors():
    omega_p, omega_f = selection_projectors(ROTATION, np.diag(POSITION_SELECTION), FORCE_SELECTION)
    np.testing.assert_allclose(omega_p, np.diag([0.0, 1.0, 1.0]), atol=1e-15)
    np.testing.assert_allclose(omega_f, np.diag([1.0, 0.0, 0.0]), atol=1e-15)
    # The constraint frame's z axis (the force axis) is world -x: the wall's outward normal.
    np.testing.assert_array_equal(np.array(ROTATION)[:, 2], [-1.0, 0.0, 0.0])


@pytest.mark.parametrize(
    "rotation, s_p, s_f, match",
    [
        (np.diag([1.0, 1.0, -1.0]), (1, 1, 0), (0, 0, 1), "proper rotation"),
        (2 * np.eye(3), (1, 1, 0), (0, 0, 1), "proper rotation"),
        (np.eye(3), (1, 1, 1), (0, 0, 1), "both motion- and force"),
        (np.eye(3), (1, 0.5, 0), (0, 0, 1), "0/1"),
        (np.eye(3), np.ones((3, 3)), (0, 0, 1), "diagonal"),
    ],
)
def test_bad_selections_and_rotations_are_refused(rotation, s_p, s_f, match):
    with pytest.raises(InvalidInputError, match=match):
        selection_projectors(rotation, s_p, s_f)


def test_gains_thresholds_and_sensor_are_validated(planar):
    with pytest.raises(GainError, match="kf"):
        _controller(planar, kf=-30.0)
    with pytest.raises(GainError, match="kdf"):
        _controller(planar, kdf=-1.0)
    _controller(planar, kdf=0.0, ki=0.0)  # semi-definite gains are allowed where the law allows them
    with pytest.raises(InvalidInputError, match="below engage_force"):
        _controller(planar, engage_force=1.0, release_force=2.0)
    with pytest.raises(InvalidInputError, match="no axis"):
        _controller(planar, force_selection=(0, 0, 0))
    with pytest.raises(InvalidInputError, match="contact force"):
        _controller(planar).reset(0.0, Measurement(0.0, planar.named_configurations["qn"], np.zeros(3)))
    json.dumps(_controller(planar).describe())


def test_contact_switch_has_hysteresis(planar):
    q = planar.named_configurations["qn"]
    controller = _controller(planar, engage_force=1.0, release_force=0.1)
    controller.reset(0.0, Measurement(0.0, q, np.zeros(3), np.zeros(3)))
    sequence = [(0.0, False), (0.9, False), (1.5, True), (0.5, True), (0.05, False), (0.5, False), (2.0, True)]
    for k, (normal, engaged) in enumerate(sequence):
        # A tangential force (y) is not in the force subspace: it never engages the switch.
        controller.update(1e-3 * k, Measurement(1e-3 * k, q, np.zeros(3), np.array([normal, 50.0, 0.0])))
        assert controller.engaged is engaged, (k, normal)
    assert controller.telemetry()["engagements"] == 2.0


def test_law_in_and_out_of_contact_gives_the_stated_task_acceleration(planar):
    """Matched model: out of contact p'' = u_p on every axis; in contact
    p'' = Omega_p u_p + Hp^-1 (Omega_f u_f - f) with f the tool's contact force."""
    rng = np.random.default_rng(11)
    q0 = planar.named_configurations["qn"]
    controller = _controller(planar, kdf=200.0)
    omega_p, omega_f = controller.omega_p, controller.omega_f
    p_d = controller.reference.evaluate(0.0).position
    for normal in (0.0, 20.0):
        for _ in range(3):
            q = q0 + rng.uniform(-0.2, 0.2, 3)
            v = rng.uniform(-0.5, 0.5, 3)
            f = np.array([normal, 0.0, 0.0])
            controller.reset(0.0, Measurement(0.0, q, v, f))
            tau = controller.update(0.0, Measurement(0.0, q, v, f))
            accel = planar.forward_dynamics(q, v, tau, -f)
            p_ddot = planar.frame_jacobian(q)[:3] @ accel + planar.frame_jacobian_dot_v(q, v)[:3]
            ts = task_space_dynamics(planar, q, v)
            u_p = -50.0 * ts.velocity + 500.0 * (p_d - planar.frame_position(q))
            if normal:
                assert controller.engaged
                u_f = 25.0 * X + 30.0 * (25.0 * X - f) - 200.0 * ts.velocity
                expected = omega_p @ u_p + np.linalg.solve(ts.inertia, omega_f @ u_f - f)
            else:
                assert not controller.engaged
                expected = u_p
            np.testing.assert_allclose(p_ddot, expected, atol=1e-8)


def test_sign_the_desired_force_is_the_equilibrium(planar):
    """At rest on the reference with the measured contact force equal to the desired one (the
    tool pushing +25 N along x), the robot's task force is Gp + f: the arm holds still
    against the wall's reaction. A smaller measured force pushes harder, a larger one less."""
    q = planar.named_configurations["qn"]
    controller = _controller(planar)
    jacobian = planar.frame_jacobian(q)[:3]
    gravity_task = np.linalg.solve(jacobian.T, planar.gravity(q))
    task_force = {}
    for measured in (20.0, 25.0, 30.0):
        f = measured * X
        controller.reset(0.0, Measurement(0.0, q, np.zeros(3), f))
        tau = controller.update(0.0, Measurement(0.0, q, np.zeros(3), f))
        task_force[measured] = np.linalg.solve(jacobian.T, tau) - gravity_task
    np.testing.assert_allclose(task_force[25.0], 25.0 * X, atol=1e-9)
    assert task_force[20.0][0] - 20.0 > 0 > task_force[30.0][0] - 30.0  # net push into the wall when short of f_d


def test_integral_term_removes_the_error_an_unmodelled_normal_force_leaves():
    """A constant 5 N pull away from the wall that the controller does not know (not a contact,
    so not sensed): without K_i the force settles F_u / (1 + K_f) = 0.161 N short; K_i removes it."""
    setup = force_study_setup()
    pull = 5.0
    errors = {}
    for ki in (0.0, 300.0):
        controller = HybridForceMotion(
            load_puma("planar"),
            setup.reference,
            25.0,
            force_direction=PUSH_DIRECTION,
            position_selection=POSITION_SELECTION,
            force_selection=FORCE_SELECTION,
            rotation=ROTATION,
            kdf=1000.0,
            ki=ki,
            **GAINS,
        )
        environment = [setup.wall(), AppliedWrench(-pull * PUSH_DIRECTION, name="pull")]
        result = Simulator(load_puma("planar"), controller, environment=environment).run(3.0, q0=setup.q0)
        tail = result.t >= 2.5
        errors[ki] = float(np.mean(25.0 - result.contact_force[tail] @ PUSH_DIRECTION))
    assert errors[0.0] == pytest.approx(pull / (1.0 + GAINS["kf"]), rel=0.02)
    assert abs(errors[300.0]) < 0.01


def test_finite_torques_and_a_flag_at_the_stretched_singularity(planar):
    qs = planar.named_configurations["qs"]
    controller = _controller(planar, Constant(planar.frame_position(qs)), kdf=100.0, ki=5.0)
    measurement = Measurement(0.0, qs, np.array([0.2, -0.1, 0.1]), np.array([10.0, 0.0, 0.0]))
    controller.reset(0.0, measurement)
    for t in (0.0, 0.001):
        tau = controller.update(t, Measurement(t, qs, measurement.v, measurement.contact_force))
    assert np.isfinite(tau).all()
    assert controller.telemetry()["singular"] == 1.0 and controller.engaged


def test_linear_normal_loop_is_stable_in_continuous_time_and_not_when_sampled_with_high_damping():
    wall = force_study_setup().wall()
    for kdf in (0.0, 1e2, 1e3, 1e4, 1e5, 1e6):
        assert normal_loop_decay_rate(14.0, 30.0, kdf, wall) > 0
    assert (
        normal_loop_spectral_radius(14.0, 30.0, 1e3, wall, 1e-3)
        < 1
        < normal_loop_spectral_radius(14.0, 30.0, 5e4, wall, 1e-3)
    )
