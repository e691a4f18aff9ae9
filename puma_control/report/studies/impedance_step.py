"""``impedance-step``: a 20 N force step on the impedance-controlled flange; its overshoot
against the scalar second-order prediction from ``Hp_xx(q0)`` and the coupled linear model
``Hp(q0) p'' + D p' + K p = f`` (report Fig. 27); claims C21-C24."""

from __future__ import annotations

import math

import numpy as np

from puma_control.analysis.force_figures import step_comparison_figure
from puma_control.analysis.metrics import step_response
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.defaults import DT
from puma_control.report.prose import render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.studies.impedance import (
    DAMPING,
    LINEAR_CHECK_CONFIGURATION,
    PUSH_DIRECTION,
    REPORT_VALUES,
    SMALL_FORCE,
    STIFFNESS,
    WALL_FORCE,
    damping_ratio,
    final_displacement,
    linear_impedance_step,
    report_start_configuration,
    run_impedance_step,
    second_order_overshoot,
)
from puma_control.report.studies.impedance_step_claims import CLAIMS, StepMetrics
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult

LINEAR_DURATION = 5.0
"""Length of the linear model's step response, in [s]."""
STEP_LABELS = ("planar_20N", "true_20N", "planar_2N", "true_2N", "linear_check_pose_planar_2N")


def step_measures(result: SimulationResult, force: float) -> tuple[float, float, float]:
    """``(overshoot [%], peak time [s], Hp_xx at the peak [kg])`` of the displacement along the push.

    Args:
        result: A step run (metadata ``t_step``, telemetry ``task_inertia``).
        force: The step's size, in [N].
    """
    t_step = result.metadata["t_step"]
    x = (result.ee_position - result.ee_position[0]) @ PUSH_DIRECTION
    response = step_response(result.t, x, t_step=t_step, y_initial=0.0, y_final=force / STIFFNESS[0])
    peak = int(np.searchsorted(result.t, t_step + response.peak_time))
    return response.overshoot, response.peak_time, float(result.telemetry["task_inertia"][peak, 0, 0])


def step_run_values(label: str, result: SimulationResult) -> dict[str, float]:
    """One step run's fields of :class:`StepMetrics`.

    Args:
        label: The run's label, ending in its force (``"true_20N"``, ``"planar_2N"``).
        result: The run.

    Returns:
        ``overshoot_<label>_percent``, ``peak_time_<label>_s`` and ``hp_xx_at_peak_<label>_kg``.
    """
    overshoot, peak_time, hp_peak = step_measures(result, WALL_FORCE if label.endswith("20N") else SMALL_FORCE)
    return {
        f"overshoot_{label}_percent": overshoot,
        f"peak_time_{label}_s": peak_time,
        f"hp_xx_at_peak_{label}_kg": hp_peak,
    }


def linear_overshoot(configuration: np.ndarray, duration: float) -> tuple[float, np.ndarray, np.ndarray]:
    """The coupled linear model ``Hp(q) p'' + D p' + K p = f`` at ``configuration``, 2 N step.

    Args:
        configuration: Joint positions where Hp is taken, in [rad], (3,).
        duration: Response length, in [s].

    Returns:
        ``(overshoot [%], t [s], displacement along the push per newton [m/N])``.
    """
    inertia = task_space_dynamics(load_puma("planar"), configuration, np.zeros(3)).inertia
    t = np.arange(0.0, duration + 0.5 * DT, DT)
    response = linear_impedance_step(inertia, DAMPING * np.eye(3), np.diag(STIFFNESS), SMALL_FORCE * PUSH_DIRECTION, t)
    x = response @ PUSH_DIRECTION
    overshoot = step_response(t, x, t_step=0.0, y_initial=0.0, y_final=SMALL_FORCE / STIFFNESS[0]).overshoot
    return overshoot, t, x / SMALL_FORCE


def simulate(quick: bool) -> StudyRun:
    """``impedance-step``.

    Args:
        quick: Shortened runs (step at 0.5 s, 3.5 s in all).
    """
    runs = {
        "planar_20N": run_impedance_step("planar", WALL_FORCE, quick=quick),
        "true_20N": run_impedance_step("true", WALL_FORCE, quick=quick),
        "planar_2N": run_impedance_step("planar", SMALL_FORCE, quick=quick),
        "true_2N": run_impedance_step("true", SMALL_FORCE, quick=quick),
        "linear_check_pose_planar_2N": run_impedance_step(
            "planar", SMALL_FORCE, configuration=LINEAR_CHECK_CONFIGURATION, quick=quick
        ),
    }
    results = {label: result for label, (result, _) in runs.items()}
    model = load_puma("planar")
    mass = float(task_space_dynamics(model, report_start_configuration(), np.zeros(3)).inertia[0, 0])
    zeta = damping_ratio(DAMPING, STIFFNESS[0], mass)
    values: dict[str, float] = {}
    for label, result in results.items():
        values.update(step_run_values(label, result))
    metrics = StepMetrics(
        hp_xx_start_kg=mass,
        damping_ratio_scalar=zeta,
        overshoot_scalar_prediction_percent=second_order_overshoot(zeta),
        overshoot_of_report_zeta_percent=second_order_overshoot(REPORT_VALUES["damping_ratio"]),
        overshoot_linear_coupled_percent=linear_overshoot(report_start_configuration(), LINEAR_DURATION)[0],
        overshoot_linear_coupled_check_pose_percent=linear_overshoot(LINEAR_CHECK_CONFIGURATION, LINEAR_DURATION)[0],
        hp_xx_check_pose_kg=float(task_space_dynamics(model, LINEAR_CHECK_CONFIGURATION, np.zeros(3)).inertia[0, 0]),
        static_displacement_planar_20N_mm=float(1e3 * final_displacement(results["planar_20N"]) @ PUSH_DIRECTION),
        static_displacement_true_20N_mm=float(1e3 * final_displacement(results["true_20N"]) @ PUSH_DIRECTION),
        **values,
    )
    return StudyRun(results, metrics, sum(w for _, w in runs.values()))


def scalar_step(t: np.ndarray, mass: float) -> np.ndarray:
    """Unit step response of ``m x'' + D x' + K_xx x = K_xx`` from rest (underdamped).

    Args:
        t: Times from the step, in [s].
        mass: m, in [kg].
    """
    omega = math.sqrt(STIFFNESS[0] / mass)
    zeta = damping_ratio(DAMPING, STIFFNESS[0], mass)
    omega_d = omega * math.sqrt(1 - zeta * zeta)
    decay = np.exp(-zeta * omega * t)
    return 1.0 - decay * (np.cos(omega_d * t) + zeta / math.sqrt(1 - zeta * zeta) * np.sin(omega_d * t))


def figures(results: Results, metrics: StepMetrics) -> dict[str, object]:
    """Report Fig. 27: simulated steps against the linear and the scalar predictions.

    Args:
        results: The study's results.
        metrics: Its metrics (``Hp_xx(q0)``).
    """
    responses = {}
    for label in ("planar_20N", "true_20N"):
        result = results[label]
        after = result.t >= result.metadata["t_step"]
        responses[f"{label.replace('_20N', '')} plant, 20 N"] = (
            result.t[after] - result.metadata["t_step"],
            1e3 * (result.ee_position[after] - result.ee_position[0]) @ PUSH_DIRECTION,
        )
    _, t, per_newton = linear_overshoot(report_start_configuration(), float(responses["planar plant, 20 N"][0][-1]))
    final = 1e3 * WALL_FORCE / STIFFNESS[0]
    responses["linear model Hp(q0), 20 N"] = (t, 1e3 * WALL_FORCE * per_newton)
    responses["scalar 2nd order, Hp_xx(q0)"] = (t, final * scalar_step(t, metrics.hp_xx_start_kg))
    title = "Impedance control: 20 N step along -x, displacement along the push"
    figure = step_comparison_figure(responses, title, final=final, ylabel="displacement [mm]")
    return {"fig27_impedance_step_overshoot": figure}


def notes(metrics: StepMetrics) -> list[str]:
    """Notes of ``impedance-step``.

    Args:
        metrics: Its metrics.
    """
    m = metrics
    values = {
        "report_zeta": f"{REPORT_VALUES['damping_ratio']:g}",
        "report_predicted": f"{REPORT_VALUES['overshoot_predicted_percent']:g}",
        "report_planar": f"{REPORT_VALUES['overshoot_planar_percent']:g}",
        "report_true": f"{REPORT_VALUES['overshoot_true_percent']:g}",
        "zeta": f"{m.damping_ratio_scalar:.4f}",
        "predicted": f"{m.overshoot_scalar_prediction_percent:.2f}",
        "report_zeta_overshoot": f"{m.overshoot_of_report_zeta_percent:.2f}",
        "planar": f"{m.overshoot_planar_20N_percent:.2f}",
        "true": f"{m.overshoot_true_20N_percent:.2f}",
        "linear": f"{m.overshoot_linear_coupled_percent:.2f}",
        "hp": f"{m.hp_xx_start_kg:.2f}",
        "hp_peak": f"{m.hp_xx_at_peak_planar_20N_kg:.2f}",
        "zeta_peak": f"{damping_ratio(DAMPING, STIFFNESS[0], m.hp_xx_at_peak_planar_20N_kg):.2f}",
        "planar_2N": f"{m.overshoot_planar_2N_percent:.2f}",
        "hp_peak_2N": f"{m.hp_xx_at_peak_planar_2N_kg:.2f}",
        "hp_check": f"{m.hp_xx_check_pose_kg:.2f}",
        "check": f"{m.overshoot_linear_check_pose_planar_2N_percent:.3f}",
        "check_linear": f"{m.overshoot_linear_coupled_check_pose_percent:.3f}",
    }
    return render_notes("impedance", values, sections=["step"])


register(
    Study(
        "impedance-step",
        "task-space impedance, 20 N force step: overshoot vs the second-order prediction (report Fig. 27)",
        "3-DOF PUMA 560, planar-COM and true-COM plants; the impedance-wall study's controller and start; a 20 N "
        "force step along -x at 1 s (6 s in all), 2 N steps, and a 2 N step at a pose where Hp_xx is stationary",
        simulate,
        StepMetrics,
        figures,
        notes,
        CLAIMS,
        order=1500,
    )
)
