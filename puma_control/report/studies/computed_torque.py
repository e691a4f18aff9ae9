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
from puma_control.report.registry import ScenarioRun, scenario
from puma_control.report.setups import desired_ee_path, joint_tracking_metrics, report_joint_trajectory, timed
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator

KP = 100.0
KD = 20.0
PAYLOAD_MASS = 2.0  # [kg] at the flange
DT = 1e-3  # [s]


def run_computed_torque(
    plant_variant: str, model_variant: str = "planar", *, payload: float = 0.0, quick: bool = False
):
    """Run computed torque on the shared joint trajectory.

    Args:
        plant_variant: ``"true"`` or ``"planar"`` PUMA as the plant.
        model_variant: The controller's model.
        payload: Unknown point mass at the flange, in [kg] (plant only).
        quick: Run only the first 2 s of the same trajectory (tests).

    Returns:
        ``(result, plant, wall_time)``.
    """
    duration = 2.0 if quick else 10.0
    reference = report_joint_trajectory()
    plant = load_puma(plant_variant)
    if payload:
        plant = plant.with_payload(payload)
    controller = ComputedTorque(load_puma(model_variant), reference, kp=KP, kd=KD)
    q0 = reference.evaluate(0.0).position
    result, wall = timed(lambda: Simulator(plant, controller, dt=DT).run(duration, q0=q0))
    return result, plant, wall


def _figures(title: str, stems: dict[str, str]):
    """Figure maker for a computed-torque run; ``stems`` names the joint, error and Cartesian
    figures (report figure numbers where the report has them)."""

    def make(run: ScenarioRun):
        result = run.results["main"]
        plant = load_puma("true")  # same kinematics in every variant
        desired = desired_ee_path(plant, result.telemetry["q_desired"])
        return {
            stems["joints"]: joint_tracking_figure(result, f"{title}: measured and desired joint positions"),
            stems["errors"]: joint_error_figure({run.name: result}, f"{title}: joint errors"),
            stems["cartesian"]: cartesian_path_figure(
                desired, {"actual": result.ee_position}, f"{title}: end-effector path"
            ),
        }

    return make


def _run(
    name: str, plant_variant: str, payload: float, quick: bool, title: str, note: str, stems: dict[str, str]
) -> ScenarioRun:
    result, plant, wall = run_computed_torque(plant_variant, payload=payload, quick=quick)
    metrics = joint_tracking_metrics(result, plant)
    return ScenarioRun(name, {"main": result}, metrics, [note], _figures(title, stems), wall)


@scenario("ct-matched", "computed torque, planar plant and planar model: perfect tracking (report Fig. 3)")
def ct_matched(quick: bool = False) -> ScenarioRun:
    stems = {"joints": "fig03_ct_matched_joints", "errors": "ct_matched_errors", "cartesian": "ct_matched_cartesian"}
    return _run(
        "ct-matched",
        "planar",
        0.0,
        quick,
        "Computed torque, matched models",
        "models match: the error is the zero-order hold's",
        stems,
    )


@scenario("ct-mismatched", "computed torque, true-COM plant and planar model (report Figs. 4-5)")
def ct_mismatched(quick: bool = False) -> ScenarioRun:
    return _run(
        "ct-mismatched",
        "true",
        0.0,
        quick,
        "Computed torque, true plant / planar model",
        "the planar model underestimates H11 (link 2's COM 7.7 cm closer to the joint-1 axis); gravity is the same",
        {
            "joints": "fig04_ct_mismatched_joints",
            "errors": "ct_mismatched_errors",
            "cartesian": "fig05_ct_mismatched_cartesian",
        },
    )


@scenario("ct-payload", "computed torque with an unknown 2 kg payload at the flange")
def ct_payload(quick: bool = False) -> ScenarioRun:
    return _run(
        "ct-payload",
        "planar",
        PAYLOAD_MASS,
        quick,
        "Computed torque, unknown 2 kg payload",
        "the unmodelled payload's gravity torque is a constant-like disturbance that PD feedback only reduces",
        {"joints": "ct_payload_joints", "errors": "ct_payload_errors", "cartesian": "ct_payload_cartesian"},
    )
