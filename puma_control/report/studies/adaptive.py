"""The source report's sliding adaptive study (Figs. 7-8) and the unknown-payload case.

Setup: the 3-DOF PUMA with the true centre-of-mass positions as the plant, the planar-COM
model as the controller's model (and so as the initial parameter estimate), the shared joint
trajectory :func:`~puma_control.report.setups.report_joint_trajectory`, 1 ms RK4 steps and
a 1 kHz controller, no disturbance and no drive-train effects. The Slotine–Li controller
(:class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive`) adapts all 30 standard
parameters with the report's gains ``K = 10 I`` [N m s/rad] and ``P = 1000 I`` (Fig. 7) or
``P = I`` (Fig. 8).

Choice of Λ (the report does not give it): ``Λ = 10 I`` [1/s]. On the sliding surface each
error decays as ``exp(-10 t)``, the natural frequency of the computed-torque study's error
dynamics (``Kp = 100``, ``Kd = 20``: ``ω_n = 10`` rad/s, critically damped), so the two studies
ask for the same bandwidth and the comparison is about the model, not the gains. With
``K = 10`` the feedback ``-K s = -K de - K Λ e`` is a PD of 10 N m s/rad and 100 N m/rad,
weaker than computed torque's ``H (Kd de + Kp e)``: what P = 1000 gains over computed torque
comes from the adaptation.

The regressor of the planar model is exactly the true plant's (same kinematics), so the
theory holds: the Lyapunov function V of
:class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive` must not rise along the
run (reported as ``lyapunov_*``). The estimates move only as far as tracking needs: they do not converge to
the true parameters on this trajectory (``base_parameter_error_*``), as the report warns.
The sampled ``s``–``ã`` loop's stability limit is discussed in
:class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive`. The claims of this
study are in :mod:`~puma_control.report.studies.adaptive_claims`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.signal_measures import largest_rise
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.model.base_parameters import base_parameters
from puma_control.model.protocol import RobotModel
from puma_control.report.defaults import DT, joint_run_duration
from puma_control.report.setups import JointTrackingMetrics, joint_tracking, report_joint_trajectory, timed
from puma_control.report.typed_metrics import StudyMetrics, inline
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

K = 10.0
"""Sliding gain, in [N m s/rad] (times I), the report's."""
LAM = 10.0
"""Sliding-surface slope Λ, in [1/s] (times I), ours (see the module docstring)."""
P_HIGH = 1000.0
"""Adaptation gain of the report's Fig. 7 (times I)."""
P_LOW = 1.0
"""Adaptation gain of the report's Fig. 8 (times I)."""
PAYLOAD_MASS = 2.0
"""Point mass at the flange, unknown to the controller, in [kg]."""


def run_adaptive(
    adaptation_gain: float, *, payload: float = 0.0, quick: bool = False, base: bool = False
) -> tuple[SimulationResult, RobotModel, SlidingAdaptive, float]:
    """Run the sliding adaptive controller on the shared trajectory.

    Args:
        adaptation_gain: P (scalar: ``P I``).
        payload: Point mass at the flange of the plant, unknown to the controller, in [kg].
        quick: Run only the first 2 s of the same trajectory (tests).
        base: Adapt only the base parameters.

    Returns:
        ``(result, plant, controller, wall_time [s])``.
    """
    reference = report_joint_trajectory()
    plant = load_puma("true")
    if payload:
        plant = plant.with_payload(payload)
    controller = SlidingAdaptive(
        load_puma("planar"), reference, k=K, lam=LAM, adaptation_gain=adaptation_gain, base_parameters=base
    )
    q0 = reference.evaluate(0.0).position
    result, wall = timed(lambda: Simulator(plant, controller, dt=DT).run(joint_run_duration(quick), q0=q0))
    return result, plant, controller, wall


@dataclass(frozen=True, kw_only=True)
class AdaptiveRunMetrics(StudyMetrics):
    """Metrics of one sliding adaptive run.

    Attributes:
        tracking: Joint and Cartesian tracking errors (keys without prefix).
        lyapunov_initial_J: V at the start, in [J].
        lyapunov_final_J: V at the end, in [J].
        lyapunov_max_rise_J: Largest rise of V above its running minimum, in [J].
        base_parameter_error_initial_percent: Relative error of the base parameters at the
            start, ``100 |β̂ - β| / |β|``, in [%].
        base_parameter_error_final_percent: The same at the end, in [%].
    """

    tracking: JointTrackingMetrics = inline()
    lyapunov_initial_J: float
    lyapunov_final_J: float
    lyapunov_max_rise_J: float
    base_parameter_error_initial_percent: float
    base_parameter_error_final_percent: float


@dataclass(frozen=True, kw_only=True)
class AdaptiveMetrics(AdaptiveRunMetrics):
    """A sliding adaptive run and computed torque on the same plant (``ct_`` keys).

    Attributes:
        ct: Computed torque's tracking errors on the same plant and trajectory.
    """

    ct: JointTrackingMetrics


@dataclass(frozen=True, kw_only=True)
class AdaptiveComparisonMetrics(AdaptiveMetrics):
    """``adaptive-p1000``: also the P = I run (``p1_`` keys).

    Attributes:
        p1: The same metrics of the P = I run.
    """

    p1: AdaptiveRunMetrics


def adaptive_run_metrics(
    result: SimulationResult, plant: RobotModel, controller: SlidingAdaptive
) -> AdaptiveRunMetrics:
    """Tracking errors, the Lyapunov function's start, end and largest rise [J], and the
    relative error of the base parameters at the start and the end [%]; stores V along the
    run in ``result.telemetry["lyapunov_J"]`` (for the figures).

    Args:
        result: The run.
        plant: The simulated robot.
        controller: The controller that ran.
    """
    lyapunov = controller.lyapunov(result, plant)
    result.telemetry["lyapunov_J"] = lyapunov
    base = controller.base or base_parameters(plant)
    truth = base.from_standard(plant.parameters())
    estimates = result.telemetry["parameter_estimate"]
    errors = []
    for row in (0, -1):
        estimate = estimates[row] if controller.base is not None else base.from_standard(estimates[row])
        errors.append(float(100.0 * np.linalg.norm(estimate - truth) / np.linalg.norm(truth)))
    result.metadata["true_parameters"] = [float(v) for v in plant.parameters()]
    return AdaptiveRunMetrics(
        tracking=joint_tracking(result, plant),
        lyapunov_initial_J=float(lyapunov[0]),
        lyapunov_final_J=float(lyapunov[-1]),
        lyapunov_max_rise_J=largest_rise(lyapunov),
        base_parameter_error_initial_percent=errors[0],
        base_parameter_error_final_percent=errors[1],
    )
