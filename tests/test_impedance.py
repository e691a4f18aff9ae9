"""Task-space impedance control: the promised closed loop, its gains, singularities and the
step response against the linear model it promises."""

from __future__ import annotations

import json

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.analysis.metrics import step_response
from puma_control.controllers.base import Measurement
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.errors import GainError, InvalidInputError, UnknownNameError
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.studies.impedance import (
    DAMPING,
    LINEAR_CHECK_CONFIGURATION,
    PUSH_DIRECTION,
    REPORT_HP_XX,
    STIFFNESS,
    damping_ratio,
    linear_impedance_step,
    report_start_configuration,
    run_impedance_step,
    second_order_overshoot,
)
from puma_control.trajectories import Constant, MinimumJerk

K = np.diag(STIFFNESS)
OVERSHOOT_TOLERANCE = 0.5  # [percentage points], the bar for "agrees with the linear model"


@pytest.fixture(scope="module")
def planar():
    return load_puma("planar")


def _controller(model, reference=None, **kwargs):
    reference = Constant(model.frame_position(model.named_configurations["qn"])) if reference is None else reference
    return TaskSpaceImpedance(model, reference, kwargs.pop("stiffness", K), kwargs.pop("damping", DAMPING), **kwargs)


def test_gains_and_reference_are_validated(planar):
    with pytest.raises(GainError, match="stiffness"):
        _controller(planar, stiffness=-1.0)
    with pytest.raises(GainError, match="damping"):
        _controller(planar, damping=np.ones((2, 2)))
    with pytest.raises(GainError, match="symmetric"):
        _controller(planar, stiffness=np.array([[100, 5, 0], [0, 100, 0], [0, 0, 100.0]]))
    with pytest.raises(InvalidInputError, match="3 components"):
        _controller(planar, reference=Constant(np.zeros(2)))
    with pytest.raises(UnknownNameError, match="frame"):
        _controller(planar, frame="nope")
    controller = _controller(planar, stiffness=[1.0, 2.0, 3.0], damping=4.0)
    np.testing.assert_array_equal(controller.stiffness, np.diag([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(controller.damping, 4.0 * np.eye(3))
    json.dumps(controller.describe())


def test_matched_model_gives_the_promised_task_acceleration(planar):
    """With the plant equal to the model, Hp p'' = Hp a_d + D (v_d - p') + K (p_d - p) + f_ext
    at any state (checked through the plant's ABA with an external force)."""
    rng = np.random.default_rng(3)
    q0 = planar.named_configurations["qn"]
    p0 = planar.frame_position(q0)
    reference = MinimumJerk(p0, p0 + [0.05, -0.03, 0.02], 2.0)
    controller = _controller(
        planar, reference, stiffness=np.array([[300, 20, 0], [20, 500, 10], [0, 10, 800.0]]), damping=[30, 40, 50]
    )
    for _ in range(5):
        q = q0 + rng.uniform(-0.3, 0.3, 3)
        v = rng.uniform(-1.0, 1.0, 3)
        t = float(rng.uniform(0.0, 2.0))
        f_ext = rng.normal(0.0, 20.0, 3)
        tau = controller.update(t, Measurement(t, q, v))
        accel = planar.forward_dynamics(q, v, tau, f_ext)
        p_ddot = planar.frame_jacobian(q)[:3] @ accel + planar.frame_jacobian_dot_v(q, v)[:3]
        ts = task_space_dynamics(planar, q, v)
        desired = reference.evaluate(t)
        expected = desired.acceleration + np.linalg.solve(
            ts.inertia,
            controller.damping @ (desired.velocity - ts.velocity)
            + controller.stiffness @ (desired.position - planar.frame_position(q))
            + f_ext,
        )
        np.testing.assert_allclose(p_ddot, expected, atol=1e-8)
        np.testing.assert_allclose(
            controller.telemetry()["p_error"], planar.frame_position(q) - desired.position, atol=1e-12
        )


def test_finite_torques_and_a_flag_at_the_stretched_singularity(planar):
    qs = planar.named_configurations["qs"]
    controller = _controller(planar, Constant(planar.frame_position(qs) + [-0.05, 0.0, 0.0]))
    tau = controller.update(0.0, Measurement(0.0, qs, np.array([0.1, -0.2, 0.3])))
    telemetry = controller.telemetry()
    assert np.isfinite(tau).all() and np.abs(tau).max() < 1e4
    assert telemetry["singular"] == 1.0 and telemetry["min_singular_value"] < 1e-2
    controller.update(0.0, Measurement(0.0, planar.named_configurations["qn"], np.zeros(3)))
    assert controller.telemetry()["singular"] == 0.0


def test_linear_model_matches_the_scalar_formula_when_decoupled():
    """The independent linear model: for a diagonal Hp its x response is the textbook
    second-order one (overshoot from zeta), a check of the reference the tests compare with."""
    mass = 13.42
    t = np.arange(0.0, 6.0, 1e-3)
    response = linear_impedance_step(np.diag([mass, 5.0, 2.0]), DAMPING * np.eye(3), K, np.array([-2.0, 0.0, 0.0]), t)
    overshoot = step_response(t, -response[:, 0], t_step=0.0, y_initial=0.0, y_final=0.02).overshoot
    zeta = damping_ratio(DAMPING, STIFFNESS[0], mass)
    assert zeta == pytest.approx(0.6824, abs=1e-4)
    assert overshoot == pytest.approx(second_order_overshoot(zeta), abs=1e-3)
    np.testing.assert_allclose(response[-1], [-0.02, 0.0, 0.0], atol=1e-6)


def test_report_start_configuration_has_the_reports_apparent_mass():
    q0 = report_start_configuration()
    for variant in ("planar", "true"):
        inertia = task_space_dynamics(load_puma(variant), q0, np.zeros(3)).inertia
        assert inertia[0, 0] == pytest.approx(REPORT_HP_XX, abs=1e-6 if variant == "planar" else 1e-3)
    assert q0[0] == 0.0 and q0[1] + q0[2] == pytest.approx(-np.pi / 2)  # facing +x, forearm horizontal


def _overshoot(result, force):
    x = (result.ee_position - result.ee_position[0]) @ PUSH_DIRECTION
    return step_response(
        result.t, x, t_step=result.metadata["t_step"], y_initial=0.0, y_final=force / STIFFNESS[0]
    ).overshoot


def _linear_overshoot(q0):
    inertia = task_space_dynamics(load_puma("planar"), q0, np.zeros(3)).inertia
    t = np.arange(0.0, 4.0, 1e-3)
    x = linear_impedance_step(inertia, DAMPING * np.eye(3), K, 2.0 * PUSH_DIRECTION, t) @ PUSH_DIRECTION
    return step_response(t, x, t_step=0.0, y_initial=0.0, y_final=0.02).overshoot


def test_small_step_overshoot_agrees_with_the_coupled_linear_model():
    """2 N step, matched models, at a pose where Hp is stationary along x: the simulated
    overshoot is the linear model's ``Hp(q0) p'' + D p' + K p = f``."""
    result, _ = run_impedance_step("planar", 2.0, configuration=LINEAR_CHECK_CONFIGURATION, quick=True)
    assert abs(_overshoot(result, 2.0) - _linear_overshoot(LINEAR_CHECK_CONFIGURATION)) < OVERSHOOT_TOLERANCE


def test_at_the_report_pose_the_gap_to_the_linear_model_is_hp_varying_along_the_path():
    """At the report's start Hp_xx falls steeply along -x; the overshoot's gap to the linear
    model is first order in the displacement: a quarter of the step gives a quarter of the gap,
    and the quarter step agrees within the tolerance."""
    q0 = report_start_configuration()
    linear = _linear_overshoot(q0)
    gaps = []
    for force in (2.0, 0.5):
        result, _ = run_impedance_step("planar", force, quick=True)
        gaps.append(linear - _overshoot(result, force))
    assert gaps[0] > OVERSHOOT_TOLERANCE  # Hp_xx 13.42 -> 12.0 kg within the 20 mm
    assert gaps[1] < OVERSHOOT_TOLERANCE
    assert gaps[0] / gaps[1] == pytest.approx(4.0, rel=0.15)
