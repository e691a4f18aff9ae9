"""The force-control studies' shared setup, and the parallel motion/force study (report
Figs. 29-32).

Setup shared with :mod:`puma_control.report.studies.hybrid_force`:

- start :data:`FORCE_START_CONFIGURATION` ``[0, 65, -155] deg``: arm in the x-z plane facing
  +x, forearm horizontal, flange at ``(0.614, -0.150, 1.043)`` m, ``Hp_xx = 10.5`` kg, well
  away from the stretched-arm singularity along the whole motion (smallest singular value of
  J above 0.15 m/rad);
- a :class:`~puma_control.environment.SpringWall` (1 kg wall body on a 1000 N/m, 10 N s/m
  spring-damper to ground, contact stiffness 1e4 N/m, the environment package's defaults)
  whose surface rests 50 mm in front of the flange, normal ``-x``, sliding along x;
- a minimum-jerk position reference along ``+x`` over 1.5 s to 30 mm beyond the wall's rest
  surface: the flange hits the wall at about 0.85 s; the tool pushes along ``+x``.

The controller uses the planar-COM model; the plant is the true-COM PUMA, and the planar
plant is run too.

``parallel-force``: :class:`~puma_control.controllers.parallel_force.ParallelForceMotion`
with the report's ``Hm = 20 I`` [kg], ``D = 50 I`` [N s/m], ``K = 500 I`` [N/m],
``K_V = 95 I`` [N s/m], ``K_A = 20 I`` [N s^2/m]; desired contact force 0 N, then 25 N from
2 s, 15 N from 6 s and 0 N from 10 s (14 s in all).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.force_figures import (
    arm_poses_figure,
    filter_states_figure,
    force_tracking_figure,
    joint_deviation_figure,
)
from puma_control.analysis.metrics import step_response
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.environment import SpringWall, Steps
from puma_control.model.kinematics import joint_path
from puma_control.report.registry import ScenarioRun, scenario
from puma_control.report.setups import timed
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import MinimumJerk

FORCE_START_CONFIGURATION = np.radians([0.0, 65.0, -155.0])
"""Start of the force-control studies, in [rad]."""
WALL_GAP = 0.05
"""Distance from the flange's start to the wall's rest surface along +x, in [m]."""
REFERENCE_TRAVEL = 0.08
"""Length of the reference motion along +x, in [m]: it ends 30 mm inside the wall's rest surface."""
APPROACH_DURATION = 1.5
"""Duration of the reference motion, in [s]."""
PUSH_DIRECTION = np.array([1.0, 0.0, 0.0])
"""Direction the tool pushes into the wall (minus the wall's outward normal)."""
DT = 1e-3
"""Integration step and control period, in [s]."""

PARALLEL_GAINS = {"inertia": 20.0, "damping": 50.0, "stiffness": 500.0, "filter_inertia": 20.0, "filter_damping": 95.0}
"""The report's Hm [kg], D [N s/m], K [N/m], K_A [N s^2/m], K_V [N s/m] (times I)."""
FORCE_LEVELS = (25.0, 15.0, 0.0)
"""Desired contact force from each step time on, in [N] (0 N before the first)."""
STEP_TIMES = (2.0, 6.0, 10.0)
"""Times of the desired-force steps, in [s]."""
PARALLEL_DURATION = 14.0
"""Length of the parallel run, in [s]."""
QUICK_STEP_TIMES = (1.5, 4.5, 7.5)
QUICK_PARALLEL_DURATION = 10.5

REPORT_SETTLING_S = 2.0
"""The report: "the settling time for force tracking is just over 2 seconds for all transients"."""


@dataclass(frozen=True)
class ForceStudySetup:
    """The geometry of the force-control studies.

    Attributes:
        q0: Start joint positions, in [rad], (3,).
        p0: Start flange position, world, in [m], (3,).
        wall_point: A point of the wall's rest surface, world, in [m], (3,).
        reference: The position reference ``p_d(t)`` along +x.
    """

    q0: np.ndarray
    p0: np.ndarray
    wall_point: np.ndarray
    reference: MinimumJerk

    @property
    def wall_normal(self) -> np.ndarray:
        """The wall's outward normal (toward the robot), world axes."""
        return -PUSH_DIRECTION

    def wall(self, *, undamped_ground: bool = False) -> SpringWall:
        """A fresh wall body (its state lives in the simulator): the environment package's
        default spring wall, or with ``undamped_ground`` the same wall without its ground
        damper (a lightly damped environment)."""
        if undamped_ground:
            return SpringWall(self.wall_point, self.wall_normal, ground_damping=0.0)
        return SpringWall(self.wall_point, self.wall_normal)


def force_study_setup() -> ForceStudySetup:
    """The shared start, wall and reference of the force-control studies."""
    model = load_puma("planar")
    q0 = FORCE_START_CONFIGURATION.copy()
    p0 = model.frame_position(q0)
    reference = MinimumJerk(p0, p0 + REFERENCE_TRAVEL * PUSH_DIRECTION, APPROACH_DURATION)
    return ForceStudySetup(q0, p0, p0 + WALL_GAP * PUSH_DIRECTION, reference)


def run_parallel_force(plant_variant: str, *, quick: bool = False) -> tuple[SimulationResult, float]:
    """The parallel motion/force run (planar controller model).

    Args:
        plant_variant: ``"true"`` or ``"planar"`` plant.
        quick: Steps at 1.5, 4.5, 7.5 s and 10.5 s in all, instead of 2, 6, 10 and 14 s.

    Returns:
        ``(result, wall_time [s])``.
    """
    setup = force_study_setup()
    times, duration = (QUICK_STEP_TIMES, QUICK_PARALLEL_DURATION) if quick else (STEP_TIMES, PARALLEL_DURATION)
    controller = ParallelForceMotion(
        load_puma("planar"),
        setup.reference,
        Steps(times, FORCE_LEVELS),
        force_direction=PUSH_DIRECTION,
        **PARALLEL_GAINS,
    )
    simulator = Simulator(load_puma(plant_variant), controller, dt=DT, environment=[setup.wall()])
    result, wall_time = timed(lambda: simulator.run(duration, q0=setup.q0))
    result.metadata["step_times"] = list(times)
    return result, wall_time


def desired_joint_path(result: SimulationResult, q0: np.ndarray) -> np.ndarray:
    """Inverse kinematics of the controller's position reference ``p_desired`` (telemetry),
    warm-started from ``q0``, in [rad], shape (N, 3): the "desired joint positions" of a
    task-space reference."""
    return joint_path(load_puma("planar"), result.telemetry["p_desired"], q0)


def parallel_metrics(result: SimulationResult, setup: ForceStudySetup, prefix: str) -> dict[str, float]:
    """Per desired-force step: settling time (2 % band), overshoot, force error and joint
    deviation ``|q - IK(p_d)|`` over the last 0.2 s of the step; the flange's gap to the wall
    and the reference's depth inside it at the end; the filter's offset at the end of step 2."""
    t = result.t
    force = result.contact_force @ PUSH_DIRECTION
    times = list(result.metadata["step_times"]) + [float(t[-1])]
    levels = (0.0, *FORCE_LEVELS)
    deviation = np.linalg.norm(result.q - desired_joint_path(result, setup.q0), axis=1)  # |q - IK(p_d)|, [rad]
    metrics: dict[str, float] = {}
    for i, (start, end) in enumerate(zip(times[:-1], times[1:], strict=True), start=1):
        window = (t >= start - 1e-9) & (t <= end - 1e-9)
        response = step_response(t[window], force[window], t_step=start, y_initial=levels[i - 1], y_final=levels[i])
        end_window = (t >= end - 0.2) & (t < end - 1e-9)
        metrics[f"{prefix}settling_time_step{i}_s"] = response.settling_time
        metrics[f"{prefix}overshoot_step{i}_percent"] = response.overshoot
        metrics[f"{prefix}force_error_end_step{i}_N"] = float(np.mean(levels[i] - force[end_window]))
        metrics[f"{prefix}joint_deviation_end_step{i}_rad"] = float(np.mean(deviation[end_window]))
    depth = result.environment["spring_wall.depth"]
    metrics[f"{prefix}flange_gap_to_wall_end_mm"] = float(-1e3 * depth[-1])
    p_d = result.telemetry["p_desired"][-1]
    wall_surface = setup.wall_point + result.environment["spring_wall.offset"][-1] * setup.wall_normal
    metrics[f"{prefix}reference_inside_wall_end_mm"] = float(1e3 * (p_d - wall_surface) @ PUSH_DIRECTION)
    metrics[f"{prefix}filter_position_end_step2_mm"] = float(
        1e3 * result.telemetry["filter_position"][np.searchsorted(t, times[2]) - 1] @ PUSH_DIRECTION
    )
    return metrics


def _parallel_figures(run: ScenarioRun):
    setup = force_study_setup()
    true = run.results["true"]
    times = true.metadata["step_times"]
    model = load_puma("true")
    in_contact = int(np.searchsorted(true.t, times[1])) - 1
    return {
        "fig29_parallel_poses": arm_poses_figure(
            model,
            {"start": true.q[0], "pressing 25 N": true.q[in_contact], "end (0 N)": true.q[-1]},
            "Parallel motion/force control: flange positions (true plant)",
            walls={"wall at rest": float(setup.wall_point[0])},
        ),
        "fig30_parallel_force_tracking": force_tracking_figure(
            {"true plant": true, "planar plant": run.results["planar"]},
            "Parallel motion/force control: x-axis force tracking",
        ),
        "fig31_parallel_joint_positions": joint_deviation_figure(
            true.t,
            true.q,
            desired_joint_path(true, setup.q0),
            "Parallel motion/force control: measured and desired joints",
        ),
        "fig32_parallel_filter_states": filter_states_figure(
            true, "Parallel motion/force control: force-trajectory filter, x"
        ),
    }


@scenario(
    "parallel-force", "parallel motion/force control against a spring wall: 0-25-15-0 N steps (report Figs. 29-32)"
)
def parallel_force(quick: bool = False) -> ScenarioRun:
    setup = force_study_setup()
    runs = {variant: run_parallel_force(variant, quick=quick) for variant in ("true", "planar")}
    results = {label: result for label, (result, _) in runs.items()}
    metrics: dict[str, float] = {}
    for label, result in results.items():
        metrics.update(parallel_metrics(result, setup, f"{label}_"))
    worst = max(abs(metrics[f"true_force_error_end_step{i}_N"]) for i in (1, 2, 3))
    settle = [metrics[f"true_settling_time_step{i}_s"] for i in (1, 2, 3)]
    m = metrics
    deviations = ", ".join(f"{m[f'true_joint_deviation_end_step{i}_rad']:.3f}" for i in (1, 2, 3))
    notes = [
        f"report: settling 'just over {REPORT_SETTLING_S:g} s' for every step; ours (true plant, 2 % band): "
        + ", ".join(f"{value:.2f} s" for value in settle)
        + "; with the contact force cancelled the flange follows p_r, so the force obeys "
        "K_A f'' + K_V f' + k_e f = k_e f_d, k_e ~ 909 N/m (contact 1e4 and ground 1e3 N/m in series): decay rate "
        "K_V / (2 K_A) = 2.4 1/s, settling ~4 / 2.4 = 1.7 s for any environment stiff enough to leave the loop "
        "underdamped (k_e > K_V^2 / (4 K_A) = 113 N/m); the report's 'just over 2 s' fits a softer environment "
        "(an overdamped, slower loop) or a tighter band",
        f"zero steady-state force error (the filter integrates the force error): worst end-of-step error "
        f"{worst:.2g} N (true plant); the planar plant alike: model errors only shape the transients",
        "force has priority: after the desired force drops to 0 the flange ends "
        f"{m['true_flange_gap_to_wall_end_mm']:.1f} mm outside the wall although p_d lies "
        f"{m['true_reference_inside_wall_end_mm']:.1f} mm inside it; the joint deviation from IK(p_d) at the end of "
        f"each step: {deviations} rad (largest after the release, as in the report)",
        "0-2 s: f_d = 0, so after the impact the filter also backs the flange off the wall (the report's early joint "
        "error); the first step starts with the flange just off the wall",
    ]
    wall_time = sum(w for _, w in runs.values())
    return ScenarioRun("parallel-force", results, metrics, notes, _parallel_figures, wall_time)
