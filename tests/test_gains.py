"""Gains stated as bandwidth and damping ratio, and the sampled-stability condition of the
sliding adaptive law."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers import gains
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.errors import GainError, SimulationDivergedError
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Quintic

ROUND_OFF = 1e-9  # relative, for products of a handful of matrices
DT = 1e-3  # [s]
Q6 = np.array([0.1, 0.874, -2.445, 0.3, 0.6, 0.2])  # [rad], a regular 6-DOF PUMA pose inside the limits
Q3 = np.array([0.0, 0.874, -2.445])  # [rad], regular 3-DOF pose


@pytest.fixture(scope="module")
def puma6():
    return load_puma("true", "free")


def test_computed_torque_gains_are_the_second_order_coefficients():
    out = gains.computed_torque_gains(8.0, 0.7, 3)
    np.testing.assert_allclose(out.stiffness, 64.0 * np.eye(3))
    np.testing.assert_allclose(out.damping, 11.2 * np.eye(3))


def test_joint_gains_normalise_the_inertia(puma6):
    out = gains.joint_gains(puma6, Q6, 10.0, 1.0)
    scaled = np.linalg.solve(puma6.mass_matrix(Q6), out.stiffness)
    np.testing.assert_allclose(scaled, 100.0 * np.eye(6), atol=ROUND_OFF * 100)
    np.testing.assert_allclose(np.linalg.solve(puma6.mass_matrix(Q6), out.damping), 20.0 * np.eye(6), atol=1e-7)


def test_task_gains_of_a_square_arm_are_omega_squared_times_j_inv_t_h_j_inv():
    model = load_puma()
    jacobian = model.frame_jacobian(Q3)[:3]
    inverse = np.linalg.inv(jacobian)
    expected = inverse.T @ model.mass_matrix(Q3) @ inverse  # the textbook Hp of a square J
    out = gains.task_gains(model, Q3, 5.0, 0.8)
    np.testing.assert_allclose(out.stiffness, 25.0 * expected, rtol=ROUND_OFF)
    np.testing.assert_allclose(out.damping, 8.0 * expected, rtol=ROUND_OFF)
    # The apparent mass along x is 1 / (x^T Hp^-1 x), not the diagonal entry Hp_xx.
    along_x = gains.apparent_mass(model, Q3, [2.0, 0.0, 0.0])
    assert along_x == pytest.approx(1.0 / np.linalg.inv(expected)[0, 0], rel=ROUND_OFF)
    assert along_x <= expected[0, 0]


def test_task_gains_refuse_a_singular_start():
    with pytest.raises(GainError, match="near-singular"):
        gains.task_gains(load_puma(), [0.0, np.pi / 2, -np.pi / 2], 5.0, 1.0)  # arm straight up


def _hold(model, q0, k):
    """Sliding feedback alone (adaptation off) holding q0 from a 1 mrad offset for 0.5 s."""
    controller = SlidingAdaptive(model, Quintic(q0, q0, 1.0), k=k, lam=1.0, adaptation_gain=1e-12)
    return Simulator(model, controller, dt=DT).run(0.5, q0=q0 + 1e-3)


def test_held_feedback_diverges_exactly_past_the_sampled_stability_limit(puma6):
    """rho_K = dt lambda_max(H^-1 K) < 2 is the condition: 1.8 settles, 2.2 diverges."""
    mass = puma6.mass_matrix(Q6)
    stable, unstable = 1.8 / DT * mass, 2.2 / DT * mass
    assert gains.feedback_sampling_ratio(puma6, Q6, stable, DT) == pytest.approx(1.8, rel=1e-9)
    assert np.abs(_hold(puma6, Q6, stable).q[-1] - Q6).max() < 1e-3
    with pytest.raises(SimulationDivergedError):
        _hold(puma6, Q6, unstable)
    # The report's K = 10 N m s/rad is far past the limit on the 6-DOF wrist.
    assert gains.feedback_sampling_ratio(puma6, Q6, 10.0 * np.eye(6), DT) > 100.0


def test_sliding_adaptive_defaults_are_stable_at_the_control_rate(puma6):
    reference = Quintic(Q6, Q6 + 0.3, 2.0)
    chosen = gains.sliding_adaptive_gains(puma6, reference, DT)
    assert gains.feedback_sampling_ratio(puma6, Q6, chosen["k"], DT) == pytest.approx(
        gains.DEFAULT_SLIDING_BANDWIDTH * DT, rel=1e-9
    )
    eye = np.eye(puma6.parameters().shape[0]) * chosen["adaptation_gain"]
    for t in np.linspace(0.0, 2.0, 9):
        desired = reference.evaluate(t)
        ratio = gains.adaptation_sampling_ratio(
            puma6, desired.position, desired.velocity, desired.velocity, desired.acceleration, eye, DT
        )
        assert ratio <= gains.ADAPTATION_SAMPLING_TARGET * (1 + 1e-9)
    plant = puma6.with_payload(1.0)  # unknown to the controller
    result = Simulator(plant, SlidingAdaptive(puma6, reference, **chosen), dt=DT).run(3.0, q0=Q6)
    desired = np.array([reference.evaluate(t).position for t in result.t])
    assert np.sqrt(np.mean((result.q - desired) ** 2)) < 0.03  # [rad]
    with pytest.raises(GainError, match="must be < 1"):
        gains.sliding_adaptive_gains(puma6, reference, 0.1)
