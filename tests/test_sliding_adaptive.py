"""Sliding adaptive control: the Slotine–Li regressor, base parameters, the discrete update and
the Lyapunov function along the mismatched run."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUMA_CASES, random_state

from puma_control import load_puma
from puma_control.controllers.base import Measurement
from puma_control.controllers.sliding_adaptive import REGRESSOR_METHODS, SlidingAdaptive, slotine_li_regressor
from puma_control.environment import AppliedWrench
from puma_control.errors import GainError, InvalidInputError
from puma_control.model.base_parameters import base_parameters
from puma_control.report.setups import report_joint_trajectory
from puma_control.report.studies.adaptive import run_adaptive
from puma_control.simulation import Simulator

IDENTITY_TOL = 1e-10  # [N m]: the identity is exact; torques are O(100) N m, round-off O(1e-13)


def _random_reference_state(model, rng):
    q, v, a = random_state(model, rng, speed=3.0)
    return q, v, rng.uniform(-3.0, 3.0, model.nv), a


@pytest.mark.parametrize("method", REGRESSOR_METHODS)
@pytest.mark.parametrize("case", PUMA_CASES, ids=["-".join(c) for c in PUMA_CASES])
def test_slotine_li_regressor_identity(puma_models, case, method):
    """Y_SL pi == H a_r + C(q, v) v_r + g with Pinocchio's Christoffel C, 3- and 6-DOF, both
    PUMA variants, both ways of combining the regressor calls."""
    model = puma_models[case]
    rng = np.random.default_rng(7)
    for _ in range(10):
        q, v, v_r, a_r = _random_reference_state(model, rng)
        expected = model.mass_matrix(q) @ a_r + model.coriolis_matrix(q, v) @ v_r + model.gravity(q)
        y_sl = slotine_li_regressor(model, q, v, v_r, a_r, method=method)
        np.testing.assert_allclose(y_sl @ model.parameters(), expected, rtol=0, atol=IDENTITY_TOL)


def test_slotine_li_regressor_is_not_the_plain_regressor(puma_models):
    """The test above can fail: the plain Y(q, v, a_r) gives C(q, v) v, not C(q, v) v_r."""
    model = puma_models[("true", "locked")]
    q, v, v_r, a_r = _random_reference_state(model, np.random.default_rng(3))
    expected = model.mass_matrix(q) @ a_r + model.coriolis_matrix(q, v) @ v_r + model.gravity(q)
    assert np.abs(model.regressor(q, v, a_r) @ model.parameters() - expected).max() > 1e-3


def test_regressor_has_the_plants_structure(puma_models):
    """The planar model's regressor is the true plant's (only the parameters differ), so the
    adaptive law can represent the true plant exactly."""
    planar, true = puma_models[("planar", "locked")], puma_models[("true", "locked")]
    q, v, v_r, a_r = _random_reference_state(planar, np.random.default_rng(5))
    np.testing.assert_array_equal(
        slotine_li_regressor(planar, q, v, v_r, a_r), slotine_li_regressor(true, q, v, v_r, a_r)
    )
    assert np.abs(planar.parameters() - true.parameters()).max() > 0.1


@pytest.mark.parametrize("wrist", ["locked", "free"])
def test_base_parameters_reproduce_the_dynamics(puma_models, wrist):
    model = puma_models[("true", wrist)]
    base = base_parameters(model)
    assert base.rank < model.parameters().shape[0]
    assert base_parameters(puma_models[("planar", wrist)]).independent.tolist() == base.independent.tolist()
    beta = base.from_standard(model.parameters())
    np.testing.assert_allclose(base.matrix() @ model.parameters(), beta, atol=1e-14)
    rng = np.random.default_rng(11)  # states the QR did not see
    stacked = []
    for _ in range(10):
        q, v, v_r, a_r = _random_reference_state(model, rng)
        y_sl = slotine_li_regressor(model, q, v, v_r, a_r)
        np.testing.assert_allclose(base.regressor(y_sl) @ beta, y_sl @ model.parameters(), rtol=0, atol=IDENTITY_TOL)
        stacked.append(model.regressor(q, v, a_r))
    assert np.linalg.matrix_rank(np.vstack(stacked)) == base.rank  # the rank is the regressor's
    # Round trip: standard parameters rebuilt from beta act like the original ones.
    rebuilt = base.to_standard(beta, np.zeros(base.size))
    np.testing.assert_allclose(stacked[0] @ rebuilt, stacked[0] @ model.parameters(), atol=IDENTITY_TOL)


def _controller(**kwargs):
    reference = report_joint_trajectory(2.0)
    return SlidingAdaptive(load_puma("planar"), reference, **kwargs), reference


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"k": -1.0}, GainError),
        ({"lam": [[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}, GainError),  # not symmetric
        ({"adaptation_gain": np.ones(5)}, GainError),  # not one per parameter
        ({"adaptation_gain": 0.0}, GainError),
        ({"initial_estimate": np.zeros(4)}, InvalidInputError),
        ({"regressor": "one-call"}, InvalidInputError),
        ({"base_parameters": "yes"}, InvalidInputError),
    ],
)
def test_construction_validates(kwargs, error):
    with pytest.raises(error):
        _controller(**kwargs)


def test_discrete_update_integrates_over_the_control_period():
    controller, reference = _controller(adaptation_gain=np.linspace(1.0, 30.0, 30))
    model = controller.model
    rng = np.random.default_rng(2)
    q0 = reference.evaluate(0.0).position
    controller.reset(0.0, Measurement(0.0, q0, np.zeros(3)))
    controller.update(0.0, Measurement(0.0, q0, np.zeros(3)))
    np.testing.assert_array_equal(controller.estimate, model.parameters())  # dt = 0: unchanged
    t, dt = 0.3, 0.004
    controller.update(t - dt, Measurement(t - dt, q0, np.zeros(3)))
    before = controller.estimate
    q, v = reference.evaluate(t).position + rng.normal(0, 0.01, 3), rng.normal(0, 0.1, 3)
    tau = controller.update(t, Measurement(t, q, v))
    desired = reference.evaluate(t)
    e, de = q - desired.position, v - desired.velocity
    v_r, a_r = desired.velocity - 10.0 * e, desired.acceleration - 10.0 * de
    s = v - v_r
    y_sl = slotine_li_regressor(model, q, v, v_r, a_r, method="three-call")
    expected = before - dt * np.linspace(1.0, 30.0, 30) * (y_sl.T @ s)  # right-endpoint rule
    np.testing.assert_allclose(controller.estimate, expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(tau, y_sl @ expected - 10.0 * s, atol=1e-9)
    telemetry = controller.telemetry()
    assert set(telemetry) == {"q_desired", "q_error", "s", "parameter_estimate"}
    np.testing.assert_allclose(telemetry["s"], s, atol=1e-15)
    with pytest.raises(InvalidInputError, match="before the previous one"):
        controller.update(t - 0.1, Measurement(t - 0.1, q, v))


def test_on_the_reference_with_the_plants_parameters_the_torque_is_inverse_dynamics():
    controller, reference = _controller()
    desired = reference.evaluate(0.7)
    controller.reset(0.7, Measurement(0.7, desired.position, desired.velocity))
    tau = controller.update(0.7, Measurement(0.7, desired.position, desired.velocity))
    expected = controller.model.inverse_dynamics(desired.position, desired.velocity, desired.acceleration)
    np.testing.assert_allclose(tau, expected, atol=1e-10)


def test_base_parameter_controller_matches_the_full_one_on_the_first_step():
    """Both start from the same model, so their first torques agree; the base controller
    adapts fewer numbers (15 for the 3-DOF arm instead of 30)."""
    full, reference = _controller()
    base, _ = _controller(base_parameters=True)
    assert base.parameter_count == base.base.rank < full.parameter_count
    q, v = reference.evaluate(0.5).position + 0.01, np.full(3, 0.2)
    for c in (full, base):
        c.reset(0.5, Measurement(0.5, q, v))
    np.testing.assert_allclose(
        base.update(0.5, Measurement(0.5, q, v)), full.update(0.5, Measurement(0.5, q, v)), atol=1e-10
    )
    np.testing.assert_allclose(base.estimated_model().parameters(), base.estimated_parameters(), atol=1e-12)
    # No adaptation yet (dt = 0): the standard parameters rebuilt from beta are the model's.
    np.testing.assert_allclose(base.estimated_parameters(), base.model.parameters(), atol=1e-12)


# Lyapunov function along the mismatched run --------------------------------------------------
#
# In continuous time dV/dt = -s'Ks <= 0 exactly. The controller is sampled at 1 kHz (torque
# and estimate held over each period), which perturbs dV/dt by s'(tau_held - tau(t)) = O(dt).
# Tolerance: V may rise above its running minimum by at most 1 % of its total decrease over
# the run. Measured on the 10 s run: 0.1 % (4e-8 J against 4.3e-5 J). A 20 N force the
# regressor does not model makes it rise by about 25 times the decrease (the test can fail),
# and halving the control period shrinks the rise (it is integration error).

RISE_FRACTION = 0.01


@pytest.fixture(scope="module")
def mismatched_run():
    return run_adaptive(1000.0)


def test_lyapunov_function_does_not_increase_along_the_mismatched_run(mismatched_run):
    result, plant, controller, _ = mismatched_run
    initial_error = controller.initial_estimate - plant.parameters()
    assert np.linalg.norm(initial_error) > 0.5  # the planar estimate is wrong (m cz of link 2 alone by 1.35 kg m)
    lyapunov = controller.lyapunov(result, plant)
    drop = lyapunov[0] - lyapunov[-1]
    assert drop > 0
    rise = np.max(lyapunov - np.minimum.accumulate(lyapunov))
    assert rise <= RISE_FRACTION * drop, (
        f"V rose by {rise:.3g} J, more than {RISE_FRACTION:.0%} of its decrease {drop:.3g} J"
    )


def test_an_unmodelled_force_breaks_the_lyapunov_decrease():
    reference = report_joint_trajectory(10.0)
    plant = load_puma("true")
    controller = SlidingAdaptive(load_puma("planar"), reference, k=10.0, lam=10.0, adaptation_gain=1000.0)
    disturbance = [AppliedWrench([0.0, 0.0, -20.0], frame="world")]
    result = Simulator(plant, controller, environment=disturbance).run(10.0, q0=reference.evaluate(0.0).position)
    lyapunov = controller.lyapunov(result, plant)
    rise = np.max(lyapunov - np.minimum.accumulate(lyapunov))
    assert rise > 10 * RISE_FRACTION * abs(lyapunov[0] - lyapunov[-1])


def test_lyapunov_rise_is_integration_error():
    """With the unknown payload the start is violent (the unmodelled gravity at t = 0); the
    rise of V during it shrinks with the control period, as integration error does."""
    reference = report_joint_trajectory(2.0)
    plant = load_puma("true").with_payload(2.0)
    rises = []
    for dt in (1e-3, 5e-4):
        controller = SlidingAdaptive(load_puma("planar"), reference, k=10.0, lam=10.0, adaptation_gain=1000.0)
        result = Simulator(plant, controller, dt=dt).run(2.0, q0=reference.evaluate(0.0).position)
        lyapunov = controller.lyapunov(result, plant)
        rises.append(np.max(lyapunov - np.minimum.accumulate(lyapunov)))
    assert rises[1] < 0.6 * rises[0]


def test_base_parameter_adaptation_tracks_and_keeps_the_lyapunov_decrease():
    reference = report_joint_trajectory(10.0)
    plant = load_puma("true")
    controller = SlidingAdaptive(
        load_puma("planar"), reference, k=10.0, lam=10.0, adaptation_gain=1000.0, base_parameters=True
    )
    result = Simulator(plant, controller).run(10.0, q0=reference.evaluate(0.0).position)
    lyapunov = controller.lyapunov(result, plant)
    drop = lyapunov[0] - lyapunov[-1]
    assert drop > 0 and np.max(lyapunov - np.minimum.accumulate(lyapunov)) <= RISE_FRACTION * drop
    assert np.sqrt(np.mean(result.telemetry["q_error"] ** 2)) < 1e-4  # [rad], computed torque: 4e-4
