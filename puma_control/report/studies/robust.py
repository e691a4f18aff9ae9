"""The sliding robust studies' shared setup (report Figs. 9, 14-23, Table 2).

Setup: the 3-DOF PUMA with the true centre-of-mass positions as the plant, the planar-COM
model as the controller's model, the shared joint trajectory
(:func:`~puma_control.report.setups.report_joint_trajectory`), 1 ms RK4 steps, a 1 kHz
controller, and a constant force on the end-effector along all three axes of the
end-effector frame (:class:`~puma_control.environment.wrench.AppliedWrench`, ``frame="ee"``).
The controller (:class:`~puma_control.controllers.sliding_robust.SlidingRobust`) uses the
report's ``Λ = 50 I`` [1/s] and ``η = 1`` [rad/s²], and a bound designed for forces up to
``d_max = 200`` N per axis (:class:`~puma_control.model.disturbance_bound.
EndEffectorForceBound` on the controller's model): constant (its maximum over the ranges of
joints 2 and 3) or state-varying.

The studies: ``robust-bound`` (:mod:`.robust_bound`), ``robust-constant-250`` /
``robust-constant-150`` / ``robust-matched-150`` (:mod:`.robust_constant`),
``robust-varying-150`` (:mod:`.robust_varying`), ``ct-disturbed-150`` (:mod:`.ct_disturbed`),
``robust-sign-150`` (:mod:`.robust_sign`).

What the physics says, and where it departs from the report:

- Inside the layer s is the same low-pass of the uncertainty whatever F is (the law and its
  guarantee ``|e| <= φ/λ``: :class:`~puma_control.controllers.sliding_robust.SlidingRobust`,
  docs/controllers.md). A constant and a state-varying F give the same s (to round-off) as
  long as both stay inside; the state-varying F only draws a thinner layer, a sharper bound.
- The constant F is the worst case over all configurations and all vertices of the force
  box. Along the trajectory the force (+d, +d, +d) in the end-effector frame causes only part
  of F (``peak_disturbance_over_bound_*``); at the configuration and force direction that
  attain a joint's bound, 250 N does push that joint out and 150 N does not (``worst_case_*``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from puma_control.analysis.boundary_layer import boundary_layer_statistics
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.sliding_robust import SlidingRobust
from puma_control.environment.base import EnvironmentElement
from puma_control.environment.wrench import AppliedWrench
from puma_control.model.disturbance_bound import EndEffectorForceBound, maximum_bound
from puma_control.model.protocol import RobotModel
from puma_control.report.defaults import DT, joint_run_duration
from puma_control.report.setups import JointTrackingMetrics, joint_tracking, report_joint_trajectory, timed
from puma_control.report.studies.computed_torque import KD, KP
from puma_control.report.typed_metrics import StudyMetrics, inline
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant

LAM = 50.0
"""Sliding-surface slope Λ, in [1/s] (times I), the report's."""
ETA = 1.0
"""Reaching margin η, in [rad/s^2], the report's."""
D_MAX = 200.0
"""The design's force bound per end-effector axis, in [N]."""
REPORT_BOUND = (254.0, 341.0, 1826.0)
"""The report's constant F with its model, in [rad/s^2]."""
WORST_CASE_DURATION = 1.0
"""Length of each worst-case run, in [s]."""
SETUP = (
    "3-DOF PUMA 560, true-COM plant; sliding robust control with the planar-COM model, Lambda = 50 I, eta = 1, a "
    "bound designed for 200 N per end-effector axis; the shared 10 s joint trajectory; a constant force along the "
    "three end-effector axes; 1 ms RK4 steps, 1 kHz control"
)


@lru_cache(maxsize=4)
def _constant_bound(model_variant: str, d_max: float) -> tuple[tuple[float, ...], tuple[tuple[float, ...], ...]]:
    found = maximum_bound(EndEffectorForceBound(load_puma(model_variant), d_max))
    return tuple(found.values.tolist()), tuple(tuple(row) for row in found.maximisers.tolist())


def constant_bound(model_variant: str = "planar", d_max: float = D_MAX) -> tuple[np.ndarray, np.ndarray]:
    """The constant F [rad/s²] (nv,) of the 3-DOF PUMA variant and where each entry is
    attained, (nv, nq) [rad]; computed once per process.

    Args:
        model_variant: ``"planar"`` (the controller's) or ``"true"``.
        d_max: Force bound per end-effector axis, in [N].
    """
    values, maximisers = _constant_bound(model_variant, float(d_max))
    return np.array(values), np.array(maximisers)


def _force(magnitude: float) -> list[EnvironmentElement]:
    return [AppliedWrench([magnitude] * 3, frame="ee", name="disturbance")]


def run_robust(
    force: float, *, bound: str = "constant", switching: str = "sat", quick: bool = False, plant_variant: str = "true"
) -> tuple[SimulationResult, RobotModel, float]:
    """Sliding robust control on the shared trajectory under ``force`` [N] along each
    end-effector axis.

    Args:
        force: Force per end-effector axis, in [N].
        bound: ``"constant"`` or ``"varying"`` F (designed for :data:`D_MAX`).
        switching: ``"sat"`` or ``"sign"``.
        quick: Run only the first 2 s of the same trajectory (tests).
        plant_variant: ``"true"`` (the study's plant) or ``"planar"`` (the controller's model:
            the matched case the theory's guarantee is about).

    Returns:
        ``(result, plant, wall_time [s])``.
    """
    reference = report_joint_trajectory()
    plant, model = load_puma(plant_variant), load_puma("planar")
    values = constant_bound()[0] if bound == "constant" else EndEffectorForceBound(model, D_MAX)
    controller = SlidingRobust(model, reference, values, lam=LAM, eta=ETA, switching=switching)
    q0 = reference.evaluate(0.0).position
    simulator = Simulator(plant, controller, dt=DT, environment=_force(force))
    result, wall = timed(lambda: simulator.run(joint_run_duration(quick), q0=q0))
    return result, plant, wall


def run_ct_disturbed(force: float, *, quick: bool = False) -> tuple[SimulationResult, RobotModel, float]:
    """Computed torque (planar model) on the true plant under ``force`` [N] per end-effector axis.

    Args:
        force: Force per end-effector axis, in [N].
        quick: Shortened run.

    Returns:
        ``(result, plant, wall_time [s])``.
    """
    reference = report_joint_trajectory()
    plant = load_puma("true")
    controller = ComputedTorque(load_puma("planar"), reference, kp=KP, kd=KD)
    q0 = reference.evaluate(0.0).position
    simulator = Simulator(plant, controller, dt=DT, environment=_force(force))
    result, wall = timed(lambda: simulator.run(joint_run_duration(quick), q0=q0))
    return result, plant, wall


def sliding_variable(result: SimulationResult, reference) -> np.ndarray:
    """``s = de + Λ e`` of any joint-space run (for computed torque, which has no s), in
    [rad/s], shape (N, nv).

    Args:
        result: The run (telemetry ``q_error``).
        reference: Its joint reference (``sample(t).velocity``).
    """
    velocity = reference.sample(result.t).velocity
    return (result.v - velocity) + LAM * result.telemetry["q_error"]


def disturbance_peak(result: SimulationResult, plant: RobotModel, force: float) -> np.ndarray:
    """Largest ``|H⁻¹ J_eeᵀ d|`` of the applied force ``d = (force, force, force)`` [N] along a
    run, with the plant's H and J: the disturbance the bound has to cover, in [rad/s²], (nv,).

    Args:
        result: The run.
        plant: The simulated robot.
        force: Force per end-effector axis, in [N].
    """
    effect = EndEffectorForceBound(plant, 1.0)
    d = np.full(3, float(force))
    matrices = effect.matrices(result.q)
    effects = sum(matrices[:, :, i] * d[i] for i in range(3))  # the per-sample product's order of sums
    return np.max(np.abs(effects), axis=0)


@dataclass(frozen=True, kw_only=True)
class LayerMetrics(StudyMetrics):
    """How the sliding variable sat in the boundary layer, per joint.

    Attributes:
        reach_time_joint_s: First time inside the layer, in [s].
        in_layer_after_reaching_joint_percent: Share of the samples after it inside, in [%].
        rms_s_joint_rad_per_s: RMS of s over the run, in [rad/s].
        max_s_over_phi_joint_ratio: Largest ``|s| / φ`` after reaching.
        mean_phi_joint_rad_per_s: Mean layer width φ, in [rad/s].
    """

    reach_time_joint_s: tuple[float, ...]
    in_layer_after_reaching_joint_percent: tuple[float, ...]
    rms_s_joint_rad_per_s: tuple[float, ...]
    max_s_over_phi_joint_ratio: tuple[float, ...]
    mean_phi_joint_rad_per_s: tuple[float, ...]


def layer_metrics(t: np.ndarray, s: np.ndarray, phi: np.ndarray) -> LayerMetrics:
    """Per joint: reaching time, time inside after it, RMS of s, largest ``|s|/φ``, mean φ.

    Args:
        t: Sample times, in [s], (N,).
        s: Sliding variable, in [rad/s], (N, nv).
        phi: Layer width, in [rad/s], (N, nv) or (nv,).
    """
    stats = boundary_layer_statistics(t, s, phi)

    def floats(values: np.ndarray, scale: float = 1.0) -> tuple[float, ...]:
        return tuple(float(scale * v) for v in values)

    return LayerMetrics(
        reach_time_joint_s=floats(stats.reach_time),
        in_layer_after_reaching_joint_percent=floats(stats.in_layer_fraction, 100.0),
        rms_s_joint_rad_per_s=floats(stats.rms_s),
        max_s_over_phi_joint_ratio=floats(stats.max_ratio),
        mean_phi_joint_rad_per_s=floats(np.broadcast_to(phi, s.shape).mean(axis=0)),
    )


@dataclass(frozen=True, kw_only=True)
class RobustRunMetrics(StudyMetrics):
    """One sliding robust run on the shared trajectory.

    Attributes:
        tracking: Tracking errors (keys without prefix).
        layer: Boundary-layer statistics (keys without prefix).
        constant_bound_joint_rad_per_s2: The constant F, in [rad/s^2].
        peak_disturbance_over_bound_joint_ratio: Largest ``|H⁻¹ Jᵀ d|`` along the run over F.
    """

    tracking: JointTrackingMetrics = inline()
    layer: LayerMetrics = inline()
    constant_bound_joint_rad_per_s2: tuple[float, ...]
    peak_disturbance_over_bound_joint_ratio: tuple[float, ...]


def robust_run(
    force: float, bound: str, quick: bool, plant_variant: str = "true", switching: str = "sat"
) -> tuple[SimulationResult, RobustRunMetrics, float]:
    """A sliding robust run and its metrics.

    Args:
        force: Force per end-effector axis, in [N].
        bound: ``"constant"`` or ``"varying"``.
        quick: Shortened run.
        plant_variant: The plant.
        switching: ``"sat"`` or ``"sign"``.

    Returns:
        ``(result, metrics, wall_time [s])``.
    """
    result, plant, wall = run_robust(force, bound=bound, quick=quick, plant_variant=plant_variant, switching=switching)
    values = constant_bound()[0]
    peak = disturbance_peak(result, plant, force)
    metrics = RobustRunMetrics(
        tracking=joint_tracking(result, plant),
        layer=layer_metrics(result.t, result.telemetry["s"], result.telemetry["phi"]),
        constant_bound_joint_rad_per_s2=tuple(float(v) for v in values),
        peak_disturbance_over_bound_joint_ratio=tuple(float(p / v) for p, v in zip(peak, values, strict=True)),
    )
    return result, metrics, wall


@dataclass(frozen=True, kw_only=True)
class WorstCaseMetrics(StudyMetrics):
    """Each joint held where its bound is largest, pushed by the force-box vertex that attains it.

    Attributes:
        worst_case_in_layer_joint_percent: Time inside the layer after reaching, in [%].
        worst_case_max_s_over_phi_joint_ratio: Largest ``|s|/φ`` after reaching.
    """

    worst_case_in_layer_joint_percent: tuple[float, ...]
    worst_case_max_s_over_phi_joint_ratio: tuple[float, ...]


def worst_case_runs(force: float) -> tuple[dict[str, SimulationResult], WorstCaseMetrics, float]:
    """Each joint held where its bound is largest, pushed by the box vertex that attains it,
    scaled to ``force``.

    Args:
        force: Force scale, in [N] (the vertex of a ``force`` box).

    Returns:
        ``(results by label, metrics, wall_time [s])``.
    """
    plant, model = load_puma("true"), load_puma("planar")
    values, maximisers = constant_bound()
    design = EndEffectorForceBound(model, D_MAX)
    results, inside, ratio, wall = {}, [], [], 0.0
    for j in range(model.nv):
        q_star = maximisers[j]
        vertex = design.worst_force(q_star, j) * (force / D_MAX)
        controller = SlidingRobust(model, Constant(q_star), values, lam=LAM, eta=ETA)
        environment: list[EnvironmentElement] = [AppliedWrench(vertex, frame="ee", name="disturbance")]
        simulator = Simulator(plant, controller, dt=DT, environment=environment)
        started = time.perf_counter()
        result = simulator.run(WORST_CASE_DURATION, q0=q_star)
        seconds = time.perf_counter() - started
        stats = boundary_layer_statistics(result.t, result.telemetry["s"], result.telemetry["phi"])
        inside.append(float(100.0 * stats.in_layer_fraction[j]))
        ratio.append(float(stats.max_ratio[j]))
        results[f"worst_case_joint{j + 1}"] = result
        wall += seconds
    metrics = WorstCaseMetrics(
        worst_case_in_layer_joint_percent=tuple(inside), worst_case_max_s_over_phi_joint_ratio=tuple(ratio)
    )
    return results, metrics, wall
