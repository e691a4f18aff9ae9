"""The source report's first study: computed torque on the 3-DOF PUMA (Figs. 3-5).

- ``ct-matched``: planar plant, planar controller model: perfect tracking (Fig. 3).
- ``ct-mismatched``: true-COM plant, planar controller model (Figs. 4-5).
- ``ct-payload``: a 2 kg point mass at the flange that the controller's model does not know.

All three follow :func:`~puma_control.report.setups.report_joint_trajectory` with
``Kp = 100 I``, ``Kd = 20 I`` (critically damped error dynamics, natural frequency 10 rad/s;
the report does not give its gains), 1 ms RK4 steps and a 1 kHz controller.
"""

from __future__ import annotations

from puma_control.analysis.figures import cartesian_path_figure, joint_error_figure, joint_tracking_figure
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import RobotModel
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.defaults import DT, joint_run_duration
from puma_control.report.prose import render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import (
    JointTrackingMetrics,
    desired_ee_path,
    joint_tracking,
    report_joint_trajectory,
    timed,
)
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

KP = 100.0
"""Position gain, in [1/s^2] (times I)."""
KD = 20.0
"""Velocity gain, in [1/s] (times I)."""
PAYLOAD_MASS = 2.0
"""Unknown point mass at the flange in ``ct-payload``, in [kg]."""
SETUP = (
    "3-DOF PUMA 560 (wrist locked); computed torque with the planar-COM model, Kp = 100 I, Kd = 20 I; the shared "
    "10 s joint trajectory; 1 ms RK4 steps, 1 kHz control; quick runs: its first 2 s"
)


def run_computed_torque(
    plant_variant: str | PinocchioModel, model_variant: str = "planar", *, payload: float = 0.0, quick: bool = False
) -> tuple[SimulationResult, RobotModel, float]:
    """Run computed torque on the shared joint trajectory.

    Args:
        plant_variant: ``"true"`` or ``"planar"`` PUMA as the plant, or a plant model (the
            claims Monte Carlo's drawn plants).
        model_variant: The controller's model.
        payload: Unknown point mass at the flange, in [kg] (plant only).
        quick: Run only the first 2 s of the same trajectory (tests).

    Returns:
        ``(result, plant, wall_time [s])``.
    """
    reference = report_joint_trajectory()
    plant = load_puma(plant_variant) if isinstance(plant_variant, str) else plant_variant
    if payload:
        plant = plant.with_payload(payload)
    controller = ComputedTorque(load_puma(model_variant), reference, kp=KP, kd=KD)
    q0 = reference.evaluate(0.0).position
    result, wall = timed(lambda: Simulator(plant, controller, dt=DT).run(joint_run_duration(quick), q0=q0))
    return result, plant, wall


def _simulate(plant_variant: str, payload: float, quick: bool) -> StudyRun:
    result, plant, wall = run_computed_torque(plant_variant, payload=payload, quick=quick)
    return StudyRun({"main": result}, joint_tracking(result, plant), wall)


def simulate_matched(quick: bool) -> StudyRun:
    """``ct-matched``: planar plant.

    Args:
        quick: Shortened run.
    """
    return _simulate("planar", 0.0, quick)


def simulate_mismatched(quick: bool) -> StudyRun:
    """``ct-mismatched``: true-COM plant.

    Args:
        quick: Shortened run.
    """
    return _simulate("true", 0.0, quick)


def simulate_payload(quick: bool) -> StudyRun:
    """``ct-payload``: planar plant with an unknown 2 kg payload.

    Args:
        quick: Shortened run.
    """
    return _simulate("planar", PAYLOAD_MASS, quick)


def tracking_figures(results: Results, name: str, title: str, stems: tuple[str, str, str]) -> dict[str, object]:
    """Joint positions, joint errors and the end-effector path of a computed-torque run.

    Args:
        results: The study's results (``"main"``).
        name: The study's name (the error figure's legend).
        title: Figure title prefix.
        stems: File stems of the joint, error and Cartesian figures.
    """
    result = results["main"]
    desired = desired_ee_path(load_puma("true"), result.telemetry["q_desired"])  # same kinematics in every variant
    return {
        stems[0]: joint_tracking_figure(result, f"{title}: measured and desired joint positions"),
        stems[1]: joint_error_figure({name: result}, f"{title}: joint errors"),
        stems[2]: cartesian_path_figure(desired, {"actual": result.ee_position}, f"{title}: end-effector path"),
    }


def figures_matched(results: Results, metrics: JointTrackingMetrics) -> dict[str, object]:
    """Figures of ``ct-matched`` (report Fig. 3).

    Args:
        results: The study's results.
        metrics: Its metrics (unused: the figures show the signals).
    """
    stems = ("fig03_ct_matched_joints", "ct_matched_errors", "ct_matched_cartesian")
    return tracking_figures(results, "ct-matched", "Computed torque, matched models", stems)


def figures_mismatched(results: Results, metrics: JointTrackingMetrics) -> dict[str, object]:
    """Figures of ``ct-mismatched`` (report Figs. 4-5).

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    stems = ("fig04_ct_mismatched_joints", "ct_mismatched_errors", "fig05_ct_mismatched_cartesian")
    return tracking_figures(results, "ct-mismatched", "Computed torque, true plant / planar model", stems)


def figures_payload(results: Results, metrics: JointTrackingMetrics) -> dict[str, object]:
    """Figures of ``ct-payload``.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    stems = ("ct_payload_joints", "ct_payload_errors", "ct_payload_cartesian")
    return tracking_figures(results, "ct-payload", "Computed torque, unknown 2 kg payload", stems)


def notes_section(section: str):
    """The notes function of one section of ``computed_torque.md`` (the text holds no number).

    Args:
        section: The section's title (the study's name).
    """
    return lambda metrics: render_notes("computed_torque", {}, sections=[section])


PERFECT_RMS_RAD = 1e-4
"""C01: RMS joint error of "perfect" tracking, in [rad] (the zero-order hold's residual)."""
MISMATCH_FACTOR = 10.0
"""C02: how many times the matched run's errors the mismatched ones must exceed."""


def check_perfect(m: Metrics) -> Verdict:
    """C01: matched models track perfectly.

    Args:
        m: This run's metrics.
    """
    rms = m.get("ct-matched", JointTrackingMetrics).rms_error_joints_rad
    return Verdict(
        f"RMS joint error {rms:.2e} rad", "RMS < 1e-4 rad (the zero-order hold's residual)", rms < PERFECT_RMS_RAD
    )


def check_mismatch(m: Metrics) -> Verdict:
    """C02: the mismatched plant's joint and Cartesian errors are both far above the matched
    run's (the Cartesian error is measured against the desired path).

    Args:
        m: This run's metrics.
    """
    matched, mismatched = m.get("ct-matched", JointTrackingMetrics), m.get("ct-mismatched", JointTrackingMetrics)
    joint_ratio = mismatched.rms_error_joints_rad / matched.rms_error_joints_rad
    cartesian_ratio = mismatched.max_error_cartesian_m / matched.max_error_cartesian_m
    return Verdict(
        f"RMS {mismatched.rms_error_joints_rad:.2e} rad ({joint_ratio:.0f}x matched); max Cartesian error "
        f"{1e3 * mismatched.max_error_cartesian_m:.2f} mm ({cartesian_ratio:.0f}x matched)",
        "mismatched RMS joint error and max Cartesian error each > 10x matched",
        joint_ratio > MISMATCH_FACTOR and cartesian_ratio > MISMATCH_FACTOR,
        note=f"the path is off by {1e3 * mismatched.max_error_cartesian_m:.2f} mm at most: poor only against the "
        "matched case, not the report's visibly poor tracking (our variants differ only in two lateral COM offsets)",
    )


C01 = Claim(
    "C01",
    "Fig. 3",
    "Computed torque with the planar model on the planar plant tracks perfectly",
    "perfect tracking",
    check_perfect,
    guaranteed=True,
)
C02 = Claim(
    "C02",
    "Figs. 4-5",
    "With the true-COM plant, computed torque fails to track accurately (joints and Cartesian path)",
    "visibly poor tracking",
    check_mismatch,
    deviation="our planar and true models differ only in two lateral COM offsets, which change H but not g",
)

register(
    Study(
        "ct-matched",
        "computed torque, planar plant and planar model: perfect tracking (report Fig. 3)",
        SETUP + "; plant: planar PUMA (= the model)",
        simulate_matched,
        JointTrackingMetrics,
        figures_matched,
        notes_section("ct-matched"),
        (C01,),
        order=100,
    )
)
register(
    Study(
        "ct-mismatched",
        "computed torque, true-COM plant and planar model (report Figs. 4-5)",
        SETUP + "; plant: true-COM PUMA",
        simulate_mismatched,
        JointTrackingMetrics,
        figures_mismatched,
        notes_section("ct-mismatched"),
        (C02,),
        order=200,
    )
)
register(
    Study(
        "ct-payload",
        "computed torque with an unknown 2 kg payload at the flange",
        SETUP + "; plant: planar PUMA with a 2 kg point mass at the flange",
        simulate_payload,
        JointTrackingMetrics,
        figures_payload,
        notes_section("ct-payload"),
        order=300,
    )
)
