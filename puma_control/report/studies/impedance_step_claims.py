"""The typed metrics of ``impedance-step`` and its claims C21-C24."""

from __future__ import annotations

from dataclasses import dataclass

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.studies.impedance import REPORT_HP_XX, REPORT_VALUES
from puma_control.report.typed_metrics import StudyMetrics

ZETA_TOLERANCE = 0.005
"""C21: how close to the report's damping ratio ours must be."""
OVERSHOOT_TOLERANCE = 0.1
"""C21: how close to the report's 5.13 % the predicted overshoot must be, in [percentage points]."""
PREDICTION_TOLERANCE = 1.0
"""C22: how close the simulated overshoot must be to the prediction, in [percentage points]."""
TRUE_EXCESS = 1.0
"""C23: by how much the true plant's overshoot must exceed the planar's, in [percentage points]."""
LINEAR_TOLERANCE = 0.5
"""C24: how close the simulated 2 N overshoot must be to the linear model's, in [percentage points]."""


@dataclass(frozen=True, kw_only=True)
class StepMetrics(StudyMetrics):
    """Overshoots of the step runs and of their predictions.

    Attributes:
        hp_xx_start_kg: ``Hp_xx(q0)``, planar model, in [kg].
        damping_ratio_scalar: ``D / (2 sqrt(K_xx Hp_xx(q0)))``.
        overshoot_scalar_prediction_percent: Second-order overshoot at that ratio, in [%].
        overshoot_of_report_zeta_percent: The same formula at the report's zeta, in [%].
        overshoot_linear_coupled_percent: Coupled linear model at q0, 2 N step, in [%].
        overshoot_planar_20N_percent: Simulated, planar plant, 20 N, in [%].
        peak_time_planar_20N_s: Its peak time after the step, in [s].
        hp_xx_at_peak_planar_20N_kg: ``Hp_xx`` at the peak, in [kg].
        overshoot_true_20N_percent: The same, true plant, 20 N.
        peak_time_true_20N_s: The same.
        hp_xx_at_peak_true_20N_kg: The same.
        overshoot_planar_2N_percent: The same, planar plant, 2 N.
        peak_time_planar_2N_s: The same.
        hp_xx_at_peak_planar_2N_kg: The same.
        overshoot_true_2N_percent: The same, true plant, 2 N.
        peak_time_true_2N_s: The same.
        hp_xx_at_peak_true_2N_kg: The same.
        overshoot_linear_check_pose_planar_2N_percent: The same, planar plant, 2 N, at the pose
            where ``Hp_xx`` is stationary along x.
        peak_time_linear_check_pose_planar_2N_s: The same.
        hp_xx_at_peak_linear_check_pose_planar_2N_kg: The same.
        overshoot_linear_coupled_check_pose_percent: Coupled linear model at that pose, in [%].
        hp_xx_check_pose_kg: ``Hp_xx`` there, in [kg].
        static_displacement_planar_20N_mm: Final displacement along the push, planar, in [mm].
        static_displacement_true_20N_mm: The same, true plant.
    """

    hp_xx_start_kg: float
    damping_ratio_scalar: float
    overshoot_scalar_prediction_percent: float
    overshoot_of_report_zeta_percent: float
    overshoot_linear_coupled_percent: float
    overshoot_planar_20N_percent: float
    peak_time_planar_20N_s: float
    hp_xx_at_peak_planar_20N_kg: float
    overshoot_true_20N_percent: float
    peak_time_true_20N_s: float
    hp_xx_at_peak_true_20N_kg: float
    overshoot_planar_2N_percent: float
    peak_time_planar_2N_s: float
    hp_xx_at_peak_planar_2N_kg: float
    overshoot_true_2N_percent: float
    peak_time_true_2N_s: float
    hp_xx_at_peak_true_2N_kg: float
    overshoot_linear_check_pose_planar_2N_percent: float
    peak_time_linear_check_pose_planar_2N_s: float
    hp_xx_at_peak_linear_check_pose_planar_2N_kg: float
    overshoot_linear_coupled_check_pose_percent: float
    hp_xx_check_pose_kg: float
    static_displacement_planar_20N_mm: float
    static_displacement_true_20N_mm: float


def check_prediction(m: Metrics) -> Verdict:
    """C21: an input check (zeta follows from Hp_xx = 13.42 kg, for which q0 is solved) and the
    report's 5.13 % against the second-order formula.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-step", StepMetrics)
    zeta, overshoot = run.damping_ratio_scalar, run.overshoot_scalar_prediction_percent
    report_zeta, report_overshoot = REPORT_VALUES["damping_ratio"], REPORT_VALUES["overshoot_predicted_percent"]
    return Verdict(
        f"Hp_xx {run.hp_xx_start_kg:.2f} kg, zeta {zeta:.4f}, predicted overshoot {overshoot:.2f} % (the report's "
        f"zeta gives {run.overshoot_of_report_zeta_percent:.2f} %)",
        f"input check |zeta - {report_zeta:g}| < 0.005 at Hp_xx = {REPORT_HP_XX:g} kg, and the predicted overshoot "
        f"within 0.1 point of {report_overshoot:g} %",
        abs(zeta - report_zeta) < ZETA_TOLERANCE and abs(overshoot - report_overshoot) < OVERSHOOT_TOLERANCE,
    )


def check_planar(m: Metrics) -> Verdict:
    """C22: the planar plant's 20 N overshoot is within 1 point of the prediction.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-step", StepMetrics)
    simulated, predicted = run.overshoot_planar_20N_percent, run.overshoot_scalar_prediction_percent
    return Verdict(
        f"{simulated:.2f} % simulated vs {predicted:.2f} % predicted; Hp_xx {run.hp_xx_start_kg:.2f} kg at the start, "
        f"{run.hp_xx_at_peak_planar_20N_kg:.2f} kg at the peak",
        "within 1 percentage point of the prediction",
        abs(simulated - predicted) < PREDICTION_TOLERANCE,
    )


def check_true(m: Metrics) -> Verdict:
    """C23: the true plant overshoots more than the planar one.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-step", StepMetrics)
    true, planar = run.overshoot_true_20N_percent, run.overshoot_planar_20N_percent
    return Verdict(
        f"true {true:.2f} % vs planar {planar:.2f} %",
        "true exceeds planar by more than 1 percentage point",
        true > planar + TRUE_EXCESS,
    )


def check_linear(m: Metrics) -> Verdict:
    """C24: where Hp is flat, a small step follows the promised linear closed loop.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-step", StepMetrics)
    simulated, linear = (
        run.overshoot_linear_check_pose_planar_2N_percent,
        run.overshoot_linear_coupled_check_pose_percent,
    )
    return Verdict(
        f"{simulated:.3f} % simulated vs {linear:.3f} % linear",
        "within 0.5 percentage point (2 N step, Hp flat along x)",
        abs(simulated - linear) < LINEAR_TOLERANCE,
    )


CLAIMS = (
    Claim(
        "C21",
        "Fig. 27",
        "Input check and arithmetic: Hp_xx(q0) = 13.42 kg gives zeta = 0.6829, and the second-order prediction is "
        "a 5.13 % overshoot",
        "zeta 0.6829, 5.13 %",
        check_prediction,
        deviation="q0 is solved for Hp_xx = 13.42 kg, so zeta matches by construction; 100 exp(-pi zeta / "
        "sqrt(1 - zeta^2)) at the report's own zeta is not 5.13 % (see ours): an arithmetic slip in the report",
    ),
    Claim(
        "C22",
        "Fig. 27",
        "Planar plant, 20 N step: the overshoot is close to the prediction",
        "4.98 %",
        check_planar,
        deviation="Hp_xx falls along the 0.2 m path from our start pose (see ours), so the local damping ratio rises",
    ),
    Claim(
        "C23",
        "Fig. 27",
        "True plant, 20 N step: a larger overshoot than the planar plant's",
        "9.48 %",
        check_true,
        deviation="our two variants differ only in the lateral (joint-1) inertia; a step along x at q1 = 0 barely "
        "moves joint 1",
    ),
    Claim(
        "C24",
        "(theory)",
        "Matched models, small step where Hp is flat: the closed loop is Hp p'' + D p' + K p = f",
        "the impedance the controller promises",
        check_linear,
        guaranteed=True,
    ),
)
