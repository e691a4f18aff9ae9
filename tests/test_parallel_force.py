"""Parallel motion/force control: the compensation identity, the force filter's discrete
update, the sign convention, gains, missing sensors and singularities."""

from __future__ import annotations

import json

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers.base import Measurement
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.controllers.task_space_base import force_reference
from puma_control.environment import Steps
from puma_control.errors import GainError, InvalidInputError
from puma_control.model.task_space import task_space_dynamics
from puma_control.trajectories import Constant, MinimumJerk

GAINS = {"inertia": 20.0, "damping": 50.0, "stiffness": 500.0, "filter_inertia": 20.0, "filter_damping": 95.0}
X = np.array([1.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def planar():
    return load_puma("planar")


def _controller(model, desired=25.0, reference=None, **overrides):
    q0 = model.named_configurations["qn"]
    reference = Constant(model.frame_position(q0)) if reference is None else reference
    gains = {**GAINS, **overrides}
    direction = X if np.ndim(desired) == 0 or not hasattr(desired, "__len__") else None
    return ParallelForceMotion(model, reference, desired, force_direction=direction, **gains)


def test_gains_force_profile_and_sensor_are_validated(planar):
    with pytest.raises(GainError, match="filter_inertia"):
        _controller(planar, filter_inertia=-20.0)
    with pytest.raises(GainError, match="inertia"):
        _controller(planar, inertia=np.ones((3, 3)))  # singular, only semi-definite
    with pytest.raises(InvalidInputError, match="direction"):
        ParallelForceMotion(planar, Constant(np.zeros(3)), 25.0, **GAINS)
    with pytest.raises(InvalidInputError, match="only for a scalar"):
        ParallelForceMotion(planar, Constant(np.zeros(3)), [25.0, 0.0, 0.0], force_direction=X, **GAINS)
    q = planar.named_configurations["qn"]
    with pytest.raises(InvalidInputError, match="contact force"):
        _controller(planar).reset(0.0, Measurement(0.0, q, np.zeros(3)))
    json.dumps(_controller(planar).describe())


def test_force_reference_points_along_the_push_direction():
    profile = force_reference(Steps([2.0], [25.0]), direction=[2.0, 0.0, 0.0])
    np.testing.assert_array_equal(profile(1.0), np.zeros(3))
    np.testing.assert_array_equal(profile(2.0), [25.0, 0.0, 0.0])
    np.testing.assert_array_equal(force_reference([0.0, 3.0, 4.0])(7.0), [0.0, 3.0, 4.0])


def test_contact_force_is_compensated_so_the_task_acceleration_is_u0(planar):
    """tau = J^T (Hp u0 + Cp p' + Gp + f): with the plant feeling f_ext = -f (f the force the
    tool applies) the flange accelerates with u0 exactly, whatever the contact force."""
    rng = np.random.default_rng(5)
    q0 = planar.named_configurations["qn"]
    p0 = planar.frame_position(q0)
    reference = MinimumJerk(p0, p0 + [0.03, 0.02, -0.01], 1.0)
    controller = _controller(planar, 10.0, reference)
    for _ in range(4):
        q = q0 + rng.uniform(-0.2, 0.2, 3)
        v = rng.uniform(-0.5, 0.5, 3)
        f_contact = rng.normal(0.0, 30.0, 3)
        controller.reset(0.3, Measurement(0.3, q, v, f_contact))
        tau = controller.update(0.3, Measurement(0.3, q, v, f_contact))  # filter at rest: p_r = p_d
        accel = planar.forward_dynamics(q, v, tau, -f_contact)
        p_ddot = planar.frame_jacobian(q)[:3] @ accel + planar.frame_jacobian_dot_v(q, v)[:3]
        ts = task_space_dynamics(planar, q, v)
        desired = reference.evaluate(0.3)
        a_f = (10.0 * X - f_contact) / GAINS["filter_inertia"]  # K_A p_f'' = f_d - f at p_f' = 0
        u0 = (
            desired.acceleration
            + a_f
            + (
                GAINS["damping"] * (desired.velocity - ts.velocity)
                + GAINS["stiffness"] * (desired.position - planar.frame_position(q))
            )
            / GAINS["inertia"]
        )
        np.testing.assert_allclose(p_ddot, u0, atol=1e-8)


def test_filter_advances_by_the_elapsed_period_exactly(planar):
    """A constant force error e from rest: K_A p_f'' + K_V p_f' = e has
    p_f = (e / K_V) (t - tau (1 - exp(-t / tau))), tau = K_A / K_V; the zero-order-hold
    discretisation is exact for a held error, at any (even uneven) update times."""
    q = planar.named_configurations["qn"]
    measured = np.array([5.0, -2.0, 1.0])
    controller = _controller(planar, 25.0)
    controller.reset(0.0, Measurement(0.0, q, np.zeros(3), measured))
    error = 25.0 * X - measured
    times = np.concatenate([np.arange(0.0, 1.0, 1e-3), [1.0037, 1.5]])
    for t in times:
        controller.update(float(t), Measurement(float(t), q, np.zeros(3), measured))
    tau = GAINS["filter_inertia"] / GAINS["filter_damping"]
    t = times[-1]
    position, velocity, acceleration = controller.filter_state
    np.testing.assert_allclose(
        position, error / GAINS["filter_damping"] * (t - tau * (1 - np.exp(-t / tau))), rtol=1e-9
    )
    np.testing.assert_allclose(velocity, error / GAINS["filter_damping"] * (1 - np.exp(-t / tau)), rtol=1e-9)
    np.testing.assert_allclose(acceleration, error / GAINS["filter_inertia"] * np.exp(-t / tau), rtol=1e-9)
    telemetry = controller.telemetry()
    np.testing.assert_allclose(telemetry["p_reference"] - telemetry["p_desired"], position, atol=1e-15)
    with pytest.raises(InvalidInputError, match="reset"):
        controller.update(0.5, Measurement(0.5, q, np.zeros(3), measured))


def test_at_rest_with_the_desired_force_nothing_moves(planar):
    """Sign convention: measured contact force equal to the desired one (both the force the
    tool applies, +x into a wall) is the controller's equilibrium: no filter motion, and the
    torque holds the arm against gravity plus that contact force."""
    q = planar.named_configurations["qn"]
    controller = _controller(planar, 25.0)
    contact = 25.0 * X
    controller.reset(0.0, Measurement(0.0, q, np.zeros(3), contact))
    for t in (0.0, 0.001, 0.002):
        tau = controller.update(t, Measurement(t, q, np.zeros(3), contact))
    position, velocity, acceleration = controller.filter_state
    assert np.abs(np.concatenate([position, velocity, acceleration])).max() == 0.0
    jacobian = planar.frame_jacobian(q)[:3]
    np.testing.assert_allclose(tau, planar.gravity(q) + jacobian.T @ contact, atol=1e-9)


def test_finite_torques_and_a_flag_at_the_stretched_singularity(planar):
    qs = planar.named_configurations["qs"]
    controller = _controller(planar, 25.0, Constant(planar.frame_position(qs)))
    measurement = Measurement(0.0, qs, np.array([0.2, 0.1, -0.1]), np.array([3.0, 0.0, 0.0]))
    controller.reset(0.0, measurement)
    tau = controller.update(0.0, measurement)
    assert np.isfinite(tau).all()
    assert controller.telemetry()["singular"] == 1.0
