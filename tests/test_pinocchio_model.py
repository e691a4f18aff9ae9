"""Model quantities against independent computations, over seeded random states, for the
four PUMA models and two other arms from example-robot-data."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUMA_CASES, random_state

from puma_control import RobotModel, load_example_robot, load_puma
from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import frame_dynamics_terms, frame_pose_and_jacobian, without_input_checks

N_STATES = 8
# Identities that hold exactly up to round-off of O(1) quantities (H ~ 1-10 kg m^2).
IDENTITY_TOL = 1e-10
# Central finite differences with step 1e-6: truncation ~h^2 ~ 1e-12, round-off ~eps/h ~ 1e-10.
FD_STEP = 1e-6
FD_TOL = 1e-6

EXAMPLE_ROBOTS = ["ur5", "panda"]


def _models():
    return [pytest.param(case, id=f"puma-{case[0]}-{case[1]}") for case in PUMA_CASES] + [
        pytest.param(name, id=name) for name in EXAMPLE_ROBOTS
    ]


_CACHE: dict = {}


def _load(case):
    if case not in _CACHE:
        _CACHE[case] = load_example_robot(case) if isinstance(case, str) else load_puma(*case)
    return _CACHE[case]


@pytest.fixture(params=_models())
def model(request):
    return _load(request.param)


def _states(model, seed=0):
    rng = np.random.default_rng(seed)
    return [random_state(model, rng) for _ in range(N_STATES)]


def test_satisfies_protocol(model):
    assert isinstance(model, RobotModel)


def test_mass_matrix_symmetric_positive_definite(model):
    for q, _, _ in _states(model):
        mass = model.mass_matrix(q)
        np.testing.assert_array_equal(mass, mass.T)
        assert np.linalg.eigvalsh(mass).min() > 0


def test_equation_of_motion_matches_rnea(model):
    for q, v, a in _states(model):
        lhs = model.mass_matrix(q) @ a + model.coriolis_matrix(q, v) @ v + model.gravity(q)
        np.testing.assert_allclose(lhs, model.inverse_dynamics(q, v, a), atol=IDENTITY_TOL)
        np.testing.assert_allclose(
            model.nonlinear_effects(q, v), model.inverse_dynamics(q, v, np.zeros(model.nv)), atol=IDENTITY_TOL
        )


def test_aba_inverts_rnea(model):
    for q, v, a in _states(model):
        tau = model.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(model.forward_dynamics(q, v, tau), a, atol=1e-8)


def test_forward_dynamics_external_force_enters_through_jacobian(model):
    rng = np.random.default_rng(3)
    for q, v, a in _states(model):
        wrench = rng.normal(0.0, 10.0, 6)
        tau = model.inverse_dynamics(q, v, a)
        expected = np.linalg.solve(
            model.mass_matrix(q), tau + model.frame_jacobian(q).T @ wrench - model.nonlinear_effects(q, v)
        )
        np.testing.assert_allclose(model.forward_dynamics(q, v, tau, f_ext=wrench), expected, atol=1e-8)
        force_only = model.forward_dynamics(q, v, tau, f_ext=wrench[:3])
        np.testing.assert_allclose(
            force_only, model.forward_dynamics(q, v, tau, f_ext=np.r_[wrench[:3], 0, 0, 0]), atol=1e-12
        )


def test_regressor_times_parameters_is_rnea(model):
    parameters = model.parameters()
    for q, v, a in _states(model):
        np.testing.assert_allclose(
            model.regressor(q, v, a) @ parameters, model.inverse_dynamics(q, v, a), atol=IDENTITY_TOL
        )


def test_with_parameters_is_linear_in_parameters(model):
    doubled = model.with_parameters(2.0 * model.parameters())
    same = model.with_parameters(model.parameters())
    for q, v, a in _states(model):
        np.testing.assert_allclose(
            doubled.inverse_dynamics(q, v, a), 2.0 * model.inverse_dynamics(q, v, a), atol=IDENTITY_TOL
        )
        np.testing.assert_allclose(same.inverse_dynamics(q, v, a), model.inverse_dynamics(q, v, a), atol=IDENTITY_TOL)


def test_mass_matrix_derivative_minus_twice_coriolis_is_skew(model):
    for q, v, _ in _states(model):
        dmass_dt = (model.mass_matrix(q + FD_STEP * v) - model.mass_matrix(q - FD_STEP * v)) / (2 * FD_STEP)
        skew = dmass_dt - 2.0 * model.coriolis_matrix(q, v)
        np.testing.assert_allclose(skew + skew.T, 0.0, atol=FD_TOL)


def _rotation_log(rotation):
    """Rotation vector of a rotation matrix (independent of Pinocchio's log3)."""
    angle = np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0))
    axis_times_sin = 0.5 * np.array(
        [rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]]
    )
    return axis_times_sin if angle < 1e-12 else axis_times_sin * angle / np.sin(angle)


def test_frame_jacobian_matches_finite_differences(model):
    frame = model.ee_frame
    for q, _, _ in _states(model):
        jacobian = model.frame_jacobian(q, frame)
        for joint in range(model.nv):
            step = np.zeros(model.nq)
            step[joint] = FD_STEP
            plus, minus = model.frame_pose(q + step, frame), model.frame_pose(q - step, frame)
            linear = (plus[:3, 3] - minus[:3, 3]) / (2 * FD_STEP)
            angular = _rotation_log(plus[:3, :3] @ minus[:3, :3].T) / (2 * FD_STEP)  # world axes
            np.testing.assert_allclose(jacobian[:3, joint], linear, atol=FD_TOL)
            np.testing.assert_allclose(jacobian[3:, joint], angular, atol=FD_TOL)


def test_frame_velocity_is_jacobian_times_v(model):
    for q, v, _ in _states(model):
        np.testing.assert_allclose(model.frame_velocity(q, v), model.frame_jacobian(q) @ v, atol=IDENTITY_TOL)


def test_jacobian_dot_v_matches_finite_differences(model):
    for q, v, _ in _states(model):
        expected = (model.frame_jacobian(q + FD_STEP * v) @ v - model.frame_jacobian(q - FD_STEP * v) @ v) / (
            2 * FD_STEP
        )
        np.testing.assert_allclose(model.frame_jacobian_dot_v(q, v), expected, atol=FD_TOL)


def test_results_are_fresh_arrays(model):
    (q1, v1, a1), (q2, v2, a2) = _states(model)[:2]
    mass, jacobian, tau = model.mass_matrix(q1), model.frame_jacobian(q1), model.inverse_dynamics(q1, v1, a1)
    kept = mass.copy(), jacobian.copy(), tau.copy()
    model.mass_matrix(q2), model.frame_jacobian(q2), model.inverse_dynamics(q2, v2, a2)
    for before, after in zip(kept, (mass, jacobian, tau), strict=False):
        np.testing.assert_array_equal(before, after)


def test_energy_balance_of_free_motion(model):
    """Without torque or friction, kinetic + potential energy is conserved (RK4, fine step)."""
    q, v, _ = _states(model, seed=5)[0]
    v = 0.5 * v
    nodes, weights = np.polynomial.legendre.leggauss(40)
    nodes, weights = 0.5 * (nodes + 1.0), 0.5 * weights  # Gauss-Legendre on [0, 1]

    def potential(q):
        # Independent of any energy routine: V(q) - V(0) = integral of g(s q) . q over s in [0, 1],
        # since dV/dq = g(q).
        return sum(w * model.gravity(s * q) @ q for s, w in zip(nodes, weights, strict=False))

    def energy(state):
        qs, vs = state[: model.nq], state[model.nq :]
        return 0.5 * vs @ model.mass_matrix(qs) @ vs + potential(qs)

    def derivative(state):
        qs, vs = state[: model.nq], state[model.nq :]
        return np.concatenate([vs, model.forward_dynamics(qs, vs, np.zeros(model.nv))])

    state, dt = np.concatenate([q, v]), 1e-3
    e0 = energy(state)
    for _ in range(200):
        k1 = derivative(state)
        k2 = derivative(state + 0.5 * dt * k1)
        k3 = derivative(state + 0.5 * dt * k2)
        k4 = derivative(state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    # RK4 drift over 0.2 s at 1 ms and the 40-node quadrature are both below 1e-8 J; a wrong
    # Coriolis or gravity term breaks the balance by far more than 1e-6 J.
    assert abs(energy(state) - e0) < 1e-6


def test_twin_without_input_checks_gives_the_same_numbers_and_its_own_data(model):
    fast = model.without_input_checks()
    assert fast.without_input_checks() is fast and not fast.check_inputs and model.check_inputs
    assert fast.pinocchio_model is model.pinocchio_model
    for q, v, a in _states(model)[:3]:
        np.testing.assert_array_equal(fast.inverse_dynamics(q, v, a), model.inverse_dynamics(q, v, a))
        np.testing.assert_array_equal(fast.frame_jacobian(q), model.frame_jacobian(q))
    q, v, _ = _states(model)[0]
    pose = model.frame_pose(q)
    fast.frame_pose(q + 0.3)  # its own Data: the checked model's results stay put
    np.testing.assert_array_equal(model.frame_pose(q), pose)


def test_input_checks_are_a_constructor_option(model):
    with pytest.raises(InvalidInputError, match="q must have shape"):
        model.gravity(np.zeros(model.nq + 1))
    with pytest.raises(InvalidInputError, match="NaN"):
        model.inverse_dynamics(np.zeros(model.nq), np.full(model.nv, np.nan), np.zeros(model.nv))
    trusting = PinocchioModel(model.pinocchio_model, check_inputs=False)
    q, v, a = _states(model)[0]
    np.testing.assert_array_equal(trusting.inverse_dynamics(q, v, a), model.inverse_dynamics(q, v, a))
    assert np.isnan(trusting.gravity(np.full(model.nq, np.nan))).all()  # no check: NaN in, NaN out


def test_pose_and_jacobian_in_one_pass_match_the_separate_calls(model):
    for q, _, _ in _states(model)[:3]:
        pose, jacobian = frame_pose_and_jacobian(model, q)
        np.testing.assert_array_equal(pose, model.frame_pose(q))
        np.testing.assert_array_equal(jacobian, model.frame_jacobian(q))


def test_dynamics_terms_in_one_pass_match_the_separate_calls(model):
    for q, v, _ in _states(model)[:3]:
        terms = model.frame_dynamics_terms(q, v)
        np.testing.assert_allclose(terms.pose, model.frame_pose(q), atol=IDENTITY_TOL)
        np.testing.assert_allclose(terms.jacobian, model.frame_jacobian(q), atol=IDENTITY_TOL)
        np.testing.assert_allclose(terms.jacobian_dot_v, model.frame_jacobian_dot_v(q, v), atol=IDENTITY_TOL)
        np.testing.assert_allclose(terms.mass_matrix, model.mass_matrix(q), atol=IDENTITY_TOL)
        np.testing.assert_array_equal(terms.mass_matrix, terms.mass_matrix.T)
        np.testing.assert_allclose(terms.nonlinear_effects, model.nonlinear_effects(q, v), atol=IDENTITY_TOL)
        np.testing.assert_allclose(terms.gravity, model.gravity(q), atol=IDENTITY_TOL)


class _SeparateCallsOnly:
    """A backend with only the protocol's required methods (here: two of them)."""

    def __init__(self, model):
        self._model = model

    def frame_pose(self, q, frame=None):
        return self._model.frame_pose(q, frame)

    def frame_jacobian(self, q, frame=None):
        return self._model.frame_jacobian(q, frame)

    def frame_jacobian_dot_v(self, q, v, frame=None):
        return self._model.frame_jacobian_dot_v(q, v, frame)

    def mass_matrix(self, q):
        return self._model.mass_matrix(q)

    def nonlinear_effects(self, q, v):
        return self._model.nonlinear_effects(q, v)

    def gravity(self, q):
        return self._model.gravity(q)


def test_optional_methods_fall_back_to_the_required_ones(model):
    plain = _SeparateCallsOnly(model)
    assert without_input_checks(plain) is plain
    q = _states(model)[0][0]
    pose, jacobian = frame_pose_and_jacobian(plain, q)
    np.testing.assert_array_equal(pose, model.frame_pose(q))
    np.testing.assert_array_equal(jacobian, model.frame_jacobian(q))
    v = _states(model)[0][1]
    separate, fused = frame_dynamics_terms(plain, q, v), model.frame_dynamics_terms(q, v)
    for name, value in separate._asdict().items():
        np.testing.assert_allclose(value, getattr(fused, name), atol=IDENTITY_TOL, err_msg=name)
