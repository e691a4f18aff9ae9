"""``parallel-force``: parallel motion/force control against a spring wall, desired force
0-25-15-0 N (report Figs. 29-32); claims C25-C28. The setup is in
:mod:`~puma_control.report.studies.force_control`."""

from __future__ import annotations

import numpy as np

from puma_control.analysis.force_figures import (
    arm_poses_figure,
    filter_states_figure,
    force_tracking_figure,
    joint_deviation_figure,
)
from puma_control.analysis.metrics import step_response
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.environment import Steps
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.force_control import (
    DT,
    FORCE_LEVELS,
    PARALLEL_DURATION,
    PARALLEL_GAINS,
    PUSH_DIRECTION,
    QUICK_PARALLEL_DURATION,
    QUICK_STEP_TIMES,
    REPORT_SETTLING_S,
    STEP_TIMES,
    ForceStudySetup,
    desired_joint_path,
    force_study_setup,
)
from puma_control.report.studies.parallel_force_claims import CLAIMS, ParallelMetrics, ParallelRunMetrics
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

END_WINDOW = 0.2
"""Window at the end of each step over which errors are averaged, in [s]."""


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
        **PARALLEL_GAINS,  # type: ignore[arg-type]
    )
    simulator = Simulator(load_puma(plant_variant), controller, dt=DT, environment=[setup.wall()])
    result, wall_time = timed(lambda: simulator.run(duration, q0=setup.q0))
    result.metadata["step_times"] = list(times)
    return result, wall_time


def parallel_metrics(result: SimulationResult, setup: ForceStudySetup) -> ParallelRunMetrics:
    """Per desired-force step: settling time (2 % band), overshoot, force error, joint
    deviation ``|q - IK(p_d)|`` and contact over the last 0.2 s of the step; the gap to the wall
    and the reference's depth inside it at the end; the filter's state at the end of step 2.

    Args:
        result: A parallel run (metadata ``step_times``).
        setup: The force studies' setup.
    """
    t = result.t
    force = result.contact_force @ PUSH_DIRECTION
    times = list(result.metadata["step_times"]) + [float(t[-1])]
    levels = (0.0, *FORCE_LEVELS)
    deviation = np.linalg.norm(result.q - desired_joint_path(result, setup.q0), axis=1)
    in_contact = result.environment["spring_wall.in_contact"] > 0.5
    settling, overshoot, error, joint, contact = [], [], [], [], []
    for i, (start, end) in enumerate(zip(times[:-1], times[1:], strict=True), start=1):
        window = (t >= start - 1e-9) & (t <= end - 1e-9)
        response = step_response(t[window], force[window], t_step=start, y_initial=levels[i - 1], y_final=levels[i])
        end_window = (t >= end - END_WINDOW) & (t < end - 1e-9)
        settling.append(response.settling_time)
        overshoot.append(response.overshoot)
        error.append(float(np.mean(levels[i] - force[end_window])))
        joint.append(float(np.mean(deviation[end_window])))
        contact.append(float(100.0 * np.mean(in_contact[end_window])))
    wall_surface = setup.wall_point + result.environment["spring_wall.offset"][-1] * setup.wall_normal
    end2 = np.searchsorted(t, times[2]) - 1
    window2 = (t >= times[2] - END_WINDOW) & (t < times[2] - 1e-9)
    step2 = (t >= times[1]) & (t < times[2] - 1e-9)
    speed = 1e3 * np.abs(result.telemetry["filter_velocity"] @ PUSH_DIRECTION)
    acceleration = 1e3 * np.abs(result.telemetry["filter_acceleration"] @ PUSH_DIRECTION)
    return ParallelRunMetrics(
        settling_time_step_s=tuple(settling),
        overshoot_step_percent=tuple(overshoot),
        force_error_end_step_N=tuple(error),
        joint_deviation_end_step_rad=tuple(joint),
        in_contact_end_step_percent=tuple(contact),
        flange_gap_to_wall_end_mm=float(-1e3 * result.environment["spring_wall.depth"][-1]),
        reference_inside_wall_end_mm=float(1e3 * (result.telemetry["p_desired"][-1] - wall_surface) @ PUSH_DIRECTION),
        filter_position_end_step2_mm=float(1e3 * result.telemetry["filter_position"][end2] @ PUSH_DIRECTION),
        filter_speed_end_step2_mm_per_s=float(speed[window2].max()),
        filter_speed_peak_step2_mm_per_s=float(speed[step2].max()),
        filter_acceleration_end_step2_mm_per_s2=float(acceleration[window2].max()),
        filter_acceleration_peak_step2_mm_per_s2=float(acceleration[step2].max()),
    )


def simulate(quick: bool) -> StudyRun:
    """``parallel-force``: true and planar plants.

    Args:
        quick: Shortened runs.
    """
    setup = force_study_setup()
    runs = {variant: run_parallel_force(variant, quick=quick) for variant in ("true", "planar")}
    results = {label: result for label, (result, _) in runs.items()}
    wall = setup.wall()
    metrics = ParallelMetrics(
        true=parallel_metrics(results["true"], setup),
        planar=parallel_metrics(results["planar"], setup),
        environment_stiffness_N_per_m=1.0 / (1.0 / wall.stiffness + 1.0 / wall.ground_stiffness),
    )
    return StudyRun(results, metrics, sum(w for _, w in runs.values()))


def figures(results: Results, metrics: ParallelMetrics) -> dict[str, object]:
    """Report Figs. 29-32.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    setup = force_study_setup()
    true = results["true"]
    in_contact = int(np.searchsorted(true.t, true.metadata["step_times"][1])) - 1
    return {
        "fig29_parallel_poses": arm_poses_figure(
            load_puma("true"),
            {"start": true.q[0], "pressing 25 N": true.q[in_contact], "end (0 N)": true.q[-1]},
            "Parallel motion/force control: flange positions (true plant)",
            walls={"wall at rest": float(setup.wall_point[0])},
        ),
        "fig30_parallel_force_tracking": force_tracking_figure(
            {"true plant": true, "planar plant": results["planar"]},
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


def notes(metrics: ParallelMetrics) -> list[str]:
    """Notes of ``parallel-force``.

    Args:
        metrics: Its metrics.
    """
    gains, k_e = PARALLEL_GAINS, metrics.environment_stiffness_N_per_m
    rate = gains["filter_damping"] / (2.0 * gains["filter_inertia"])
    true = metrics.true
    values = {
        "report_settling": f"{REPORT_SETTLING_S:g}",
        "settling": joined(true.settling_time_step_s, ".2f", " s"),
        "k_e": f"{k_e:.0f}",
        "rate": f"{rate:.2g}",
        "settle_estimate": f"{4.0 / rate:.2g}",
        "k_critical": f"{gains['filter_damping'] ** 2 / (4.0 * gains['filter_inertia']):.0f}",
        "worst": f"{max(abs(e) for e in true.force_error_end_step_N[:2]):.2g}",
        "gap": f"{true.flange_gap_to_wall_end_mm:.1f}",
        "inside": f"{true.reference_inside_wall_end_mm:.1f}",
        "deviations": joined(true.joint_deviation_end_step_rad, ".3f"),
    }
    return render_notes("parallel_force", values)


register(
    Study(
        "parallel-force",
        "parallel motion/force control against a spring wall: 0-25-15-0 N steps (report Figs. 29-32)",
        "3-DOF PUMA 560, true-COM and planar-COM plants; parallel motion/force control with the planar-COM model, "
        "Hm = 20 I kg, D = 50 I N s/m, K = 500 I N/m, K_V = 95 I N s/m, K_A = 20 I N s^2/m; a 1 kg wall on a 1000 N/m "
        "spring 50 mm in front of the flange; a minimum-jerk approach 80 mm along +x over 1.5 s; desired force "
        "0 N, 25 N from 2 s, 15 N from 6 s, 0 N from 10 s (14 s in all)",
        simulate,
        ParallelMetrics,
        figures,
        notes,
        CLAIMS,
        order=1600,
    )
)
