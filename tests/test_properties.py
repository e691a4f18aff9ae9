"""Property-based tests (hypothesis) of the model and the controllers over random valid states,
gains and parameters: finite outputs of the right shape, and the identities of rigid-body
dynamics and of the control laws.

Hypothesis runs derandomised (the same examples on every run, so CI is reproducible) with
``MAX_EXAMPLES`` examples per property.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from puma_control import load_puma
from puma_control.controllers import ComputedTorque, Measurement, SlidingAdaptive, SlidingRobust, TaskSpaceImpedance
from puma_control.controllers.base import gain_matrix
from puma_control.trajectories import Constant

MAX_EXAMPLES = 60
PROPERTY = settings(max_examples=MAX_EXAMPLES, deadline=None, derandomize=True)

IDENTITY_RTOL = 1e-9
"""Relative tolerance of exact identities (round-off of a few hundred flops on O(100) N m)."""

FD_STEP = 1e-6
"""Central finite-difference step, in [rad]; its error is O(step^2) = 1e-12 against
round-off of O(1e-16 / step) = 1e-10."""

FD_TOL = 1e-6
"""Absolute tolerance of finite-difference checks, in the checked quantity's unit."""


@lru_cache(maxsize=2)
def puma(wrist: str = "locked"):
    return load_puma("true", wrist)


def vectors(n: int, bound: float):
    return arrays(np.float64, n, elements=st.floats(-bound, bound, allow_nan=False, width=64))


def states(n: int = 3):
    """``(q, v, a)`` with joints within +-pi, speeds within 3 rad/s, accelerations within 10 rad/s^2."""
    return st.tuples(vectors(n, np.pi), vectors(n, 3.0), vectors(n, 10.0))


def close(actual, expected, rtol=IDENTITY_RTOL):
    scale = max(1.0, float(np.abs(expected).max()))
    np.testing.assert_allclose(actual, expected, rtol=0.0, atol=rtol * scale)


@PROPERTY
@given(states(), st.sampled_from(["locked", "free"]))
def test_mass_matrix_is_symmetric_positive_definite(state, wrist):
    model = puma(wrist)
    q = np.resize(state[0], model.nq)
    mass = model.mass_matrix(q)
    assert mass.shape == (model.nv, model.nv) and np.isfinite(mass).all()
    np.testing.assert_array_equal(mass, mass.T)
    assert np.linalg.eigvalsh(mass).min() > 0


@PROPERTY
@given(states(), vectors(3, 200.0))
def test_forward_dynamics_inverts_inverse_dynamics(state, tau):
    model = puma()
    q, v, _ = state
    a = model.forward_dynamics(q, v, tau)
    assert a.shape == (3,) and np.isfinite(a).all()
    close(model.inverse_dynamics(q, v, a), tau)


@PROPERTY
@given(states())
def test_inverse_dynamics_is_mass_coriolis_gravity(state):
    model = puma()
    q, v, a = state
    expected = model.mass_matrix(q) @ a + model.coriolis_matrix(q, v) @ v + model.gravity(q)
    close(model.inverse_dynamics(q, v, a), expected)
    close(model.nonlinear_effects(q, v), model.inverse_dynamics(q, v, np.zeros(3)))
    close(model.gravity(q), model.inverse_dynamics(q, np.zeros(3), np.zeros(3)))


@PROPERTY
@given(states())
def test_regressor_times_parameters_is_the_torque(state):
    model = puma()
    q, v, a = state
    regressor = model.regressor(q, v, a)
    assert regressor.shape == (3, model.parameters().shape[0])
    close(regressor @ model.parameters(), model.inverse_dynamics(q, v, a))


@PROPERTY
@given(states())
def test_mass_matrix_derivative_minus_twice_coriolis_is_skew(state):
    model = puma()
    q, v, _ = state
    mass_dot = (model.mass_matrix(q + FD_STEP * v) - model.mass_matrix(q - FD_STEP * v)) / (2 * FD_STEP)
    skew = mass_dot - 2.0 * model.coriolis_matrix(q, v)
    np.testing.assert_allclose(skew + skew.T, 0.0, atol=FD_TOL * max(1.0, np.abs(skew).max()))


@PROPERTY
@given(states())
def test_jacobian_is_the_derivative_of_the_frame_position(state):
    model = puma()
    q, v, _ = state
    velocity = (model.frame_position(q + FD_STEP * v) - model.frame_position(q - FD_STEP * v)) / (2 * FD_STEP)
    np.testing.assert_allclose(model.frame_jacobian(q)[:3] @ v, velocity, atol=FD_TOL)


@PROPERTY
@given(st.floats(0.0, 20.0), vectors(3, 0.2), states())
def test_a_payload_adds_its_mass_and_its_gravity_torque(mass, com, state):
    model = puma()
    q = state[0]
    loaded = model.with_payload(mass, com=com)
    assert np.isclose(np.sum(loaded.body_masses), np.sum(model.body_masses) + mass, rtol=1e-12)
    jacobian = loaded.frame_jacobian(q)[:3]
    point_jacobian = jacobian - _skew(loaded.frame_pose(q)[:3, :3] @ com) @ loaded.frame_jacobian(q)[3:]
    payload_gravity = -point_jacobian.T @ (mass * model.gravity_vector)
    close(loaded.gravity(q) - model.gravity(q), payload_gravity, rtol=1e-8)


def _skew(vector: np.ndarray) -> np.ndarray:
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


@PROPERTY
@given(st.floats(0.0, 0.95), st.integers(0, 2**32 - 1), states())
def test_a_perturbed_model_stays_physical(fraction, seed, state):
    model = puma()
    perturbed = model.perturbed(fraction, seed=seed)
    ratios = perturbed.body_masses / model.body_masses
    assert np.all(ratios >= 1 - fraction - 1e-12) and np.all(ratios <= 1 + fraction + 1e-12)
    assert np.linalg.eigvalsh(perturbed.mass_matrix(state[0])).min() > 0
    close(
        perturbed.with_parameters(perturbed.parameters()).inverse_dynamics(*state), perturbed.inverse_dynamics(*state)
    )


def gains():
    """A positive gain as a scalar, a vector or an SPD matrix."""
    positive = st.floats(0.5, 500.0)
    return st.one_of(
        positive,
        arrays(np.float64, 3, elements=positive),
        arrays(np.float64, (3, 3), elements=st.floats(-1.0, 1.0)).map(lambda a: a @ a.T + np.eye(3)),
    )


@PROPERTY
@given(gains())
def test_gain_matrix_is_symmetric_positive_definite_and_keeps_the_gain(gain):
    matrix = gain_matrix(gain, 3, "kp")
    assert np.linalg.eigvalsh(matrix).min() > 0
    expected = np.diag(np.broadcast_to(gain, 3)) if np.ndim(gain) < 2 else gain
    np.testing.assert_array_equal(matrix, expected)


@PROPERTY
@given(gains(), gains(), states(), vectors(3, 1.0))
def test_computed_torque_on_its_own_model_gives_the_commanded_acceleration(kp, kd, state, goal):
    model = puma()
    q, v, _ = state
    controller = ComputedTorque(model, Constant(goal), kp=kp, kd=kd)
    measurement = Measurement(0.0, q, v)
    controller.reset(0.0, measurement)
    tau = controller.update(0.0, measurement)
    assert tau.shape == (3,) and np.isfinite(tau).all()
    commanded = -gain_matrix(kd, 3, "kd") @ v - gain_matrix(kp, 3, "kp") @ (q - goal)
    close(model.forward_dynamics(q, v, tau), commanded, rtol=1e-7)


@PROPERTY
@given(gains(), gains(), states(), vectors(3, 1.0))
def test_sliding_adaptive_at_the_true_parameters_is_the_model_law(k, lam, state, goal):
    model = puma()
    q, v, _ = state
    lam_matrix = np.diag(np.diag(gain_matrix(lam, 3, "lam")))
    controller = SlidingAdaptive(
        model, Constant(goal), k=k, lam=np.diag(lam_matrix), initial_estimate=model.parameters()
    )
    measurement = Measurement(0.0, q, v)
    controller.reset(0.0, measurement)
    tau = controller.update(0.0, measurement)
    assert tau.shape == (3,) and np.isfinite(tau).all()
    v_r = -lam_matrix @ (q - goal)
    a_r = -lam_matrix @ v
    s = v - v_r
    expected = (
        model.mass_matrix(q) @ a_r + model.coriolis_matrix(q, v) @ v_r + model.gravity(q) - gain_matrix(k, 3, "k") @ s
    )
    close(tau, expected, rtol=1e-8)


@PROPERTY
@given(st.floats(0.0, 50.0), states(), vectors(3, 1.0))
def test_sliding_robust_torque_is_finite(bound, state, goal):
    controller = SlidingRobust(puma(), Constant(goal), bound)
    measurement = Measurement(0.0, state[0], state[1])
    controller.reset(0.0, measurement)
    tau = controller.update(0.0, measurement)
    assert tau.shape == (3,) and np.isfinite(tau).all()


@PROPERTY
@given(st.floats(10.0, 5000.0), st.floats(1.0, 500.0), states(), vectors(3, 0.05))
def test_impedance_torque_is_finite(stiffness, damping, state, offset):
    model = puma()
    q = np.clip(state[0], -2.5, 2.5)
    controller = TaskSpaceImpedance(model, Constant(model.frame_position(q) + offset), stiffness, damping)
    measurement = Measurement(0.0, q, state[1])
    controller.reset(0.0, measurement)
    tau = controller.update(0.0, measurement)
    assert tau.shape == (3,) and np.isfinite(tau).all()
