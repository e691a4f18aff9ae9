"""The simulator's integrators on a linear system with a known answer (issue 15: the simulator
group of the mutation run): the joint-state steppers the loop uses without an environment
give the same numbers as the stacked-state steps, and each step is its textbook formula.
"""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.simulation.integrators import INTEGRATORS, JOINT_STEPPERS

SEED = 1516
N = 3
DT = 0.01


def linear_system(seed: int = SEED):
    """``a = A q + B v + tau`` with seeded A, B: a smooth field whose stages all differ."""
    rng = np.random.default_rng(seed)
    a_matrix, b_matrix = rng.uniform(-4.0, 1.0, (N, N)), rng.uniform(-2.0, 0.5, (N, N))

    def forward_dynamics(q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return a_matrix @ q + b_matrix @ v + tau

    def derivative(t: float, y: np.ndarray) -> np.ndarray:
        q, v = y[:N], y[N : 2 * N]
        return np.concatenate((v, forward_dynamics(q, v, tau_held), -0.5 * y[2 * N :]))

    tau_held = rng.uniform(-1.0, 1.0, N)
    return forward_dynamics, derivative, tau_held, rng.uniform(-1.0, 1.0, N), rng.uniform(-1.0, 1.0, N)


@pytest.mark.parametrize("integrator", sorted(JOINT_STEPPERS))
def test_joint_steppers_give_the_numbers_of_the_stacked_steps(integrator):
    forward_dynamics, derivative, tau, q, v = linear_system()
    step = JOINT_STEPPERS[integrator](N, DT)
    y = np.concatenate((q, v))
    for _ in range(5):
        q, v = step(forward_dynamics, q, v, tau)
        y = INTEGRATORS[integrator](derivative, 0.0, y, DT, N)
        np.testing.assert_array_equal(np.concatenate((q, v)), y)


def test_rk4_step_is_the_classical_formula():
    """k1..k4 at t, t + dt/2 (twice) and t + dt, weighted 1/6, 2/6, 2/6, 1/6; the time of each
    stage is checked with a field that depends on t."""
    rng = np.random.default_rng(SEED)
    a_matrix = rng.uniform(-2.0, 1.0, (4, 4))

    def field(t: float, y: np.ndarray) -> np.ndarray:
        return a_matrix @ y + np.sin(3.0 * t)

    y, t = rng.uniform(-1.0, 1.0, 4), 0.3
    k1 = field(t, y)
    k2 = field(t + DT / 2, y + DT / 2 * k1)
    k3 = field(t + DT / 2, y + DT / 2 * k2)
    k4 = field(t + DT, y + DT * k3)
    expected = y + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(INTEGRATORS["rk4"](field, t, y, DT, 2), expected, rtol=0, atol=1e-15)


def test_semi_implicit_euler_updates_v_first_then_q_with_the_new_v():
    rng = np.random.default_rng(SEED)
    a_matrix = rng.uniform(-2.0, 1.0, (5, 5))

    def field(t: float, y: np.ndarray) -> np.ndarray:
        return a_matrix @ y + t

    y, t = rng.uniform(-1.0, 1.0, 5), 0.3
    rate = field(t, y)
    v_next = y[2:4] + DT * rate[2:4]
    expected = np.concatenate((y[:2] + DT * v_next, v_next, y[4:] + DT * rate[4:]))
    np.testing.assert_allclose(INTEGRATORS["semi_implicit_euler"](field, t, y, DT, 2), expected, rtol=0, atol=1e-15)


def test_joint_friction_opposes_the_motion_with_the_level_of_its_direction():
    """-b v - c+ max(s, 0) + c- min(s, 0), s = tanh(v / smoothing), c- <= 0: by hand at speeds
    far above the smoothing (s = +-1), inside it, and at rest."""
    from puma_control.simulation.plant_effects import JointFriction

    friction = JointFriction(
        viscous=np.array([0.5, 0.25, 2.0, 1.0]),
        coulomb_positive=np.array([3.0, 1.5, 0.5, 2.0]),
        coulomb_negative=np.array([-2.0, -1.0, -0.25, -4.0]),
        smoothing=0.01,
    )
    v = np.array([2.0, -3.0, 0.005, 0.0])
    s = np.tanh(v / 0.01)
    expected = np.array(
        [-0.5 * 2.0 - 3.0, -0.25 * -3.0 + 1.0, -2.0 * 0.005 - 0.5 * s[2], 0.0]
    )  # v1 > 0: -c+; v2 < 0: c- * (-1) = +1; v3 inside the smoothing; v4 = 0
    np.testing.assert_allclose(friction.torque(v), expected, rtol=1e-12, atol=1e-15)
    assert s[0] == 1.0 and s[1] == -1.0 and 0.4 < s[2] < 0.5
