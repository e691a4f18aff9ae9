"""Extra tables of the reproduction's report: the analogue of the source report's Table 2 and
the joint-space tracking comparison, from this run's typed metrics."""

from __future__ import annotations

from puma_control.errors import StudyNotRunError
from puma_control.report.claims import Metrics
from puma_control.report.setups import JointTrackingMetrics
from puma_control.report.writer import Table

REPORT_TABLE2 = ((0.7808, 0.2562), (1.4635, 0.3003), (0.9608, 0.2737))
"""The source report's Table 2: RMS |s| [rad/s] per joint, (constant F, state-varying F)."""


def table2_analogue(m: Metrics) -> Table:
    """Table 2: RMS distance from the sliding surface, ours and the report's.

    Args:
        m: This run's metrics.
    """
    from puma_control.report.studies.robust_varying import RobustVaryingMetrics

    run = m.get("robust-varying-150", RobustVaryingMetrics)
    rows = [
        [str(j), f"{c:.4f}", f"{v:.4f}", f"{r[0]:.4f}", f"{r[1]:.4f}"]
        for j, c, v, r in zip(
            (1, 2, 3),
            run.table2_constant_rms_s_joint_rad_per_s,
            run.table2_varying_rms_s_joint_rad_per_s,
            REPORT_TABLE2,
            strict=True,
        )
    ]
    header = ("joint", "constant F (ours)", "state-varying F (ours)", "constant F (report)", "state-varying F (report)")
    return Table("Table 2: RMS distance from the sliding surface [rad/s], 150 N", header, rows)


def tracking_table(m: Metrics) -> Table:
    """RMS joint errors of the joint-space controllers on the true plant.

    Args:
        m: This run's metrics.
    """
    from puma_control.report.studies.adaptive import AdaptiveMetrics
    from puma_control.report.studies.ct_disturbed import CtDisturbedMetrics
    from puma_control.report.studies.robust import RobustRunMetrics

    rows: list[tuple[str, float]] = [
        ("computed torque", m.get("ct-mismatched", JointTrackingMetrics).rms_error_joints_rad),
        ("sliding adaptive, P = 1000", m.get("adaptive-p1000", AdaptiveMetrics).tracking.rms_error_joints_rad),
        ("sliding adaptive, P = 1", m.get("adaptive-p1", AdaptiveMetrics).tracking.rms_error_joints_rad),
        (
            "sliding robust (constant F), 150 N disturbance",
            m.get("robust-constant-150", RobustRunMetrics).tracking.rms_error_joints_rad,
        ),
        (
            "computed torque, 150 N disturbance",
            m.get("ct-disturbed-150", CtDisturbedMetrics).tracking.rms_error_joints_rad,
        ),
    ]
    return Table(
        "Joint tracking, true plant and planar model: RMS joint error [rad]",
        ("controller", "RMS error [rad]"),
        [[label, f"{value:.3e}"] for label, value in rows],
    )


def report_tables(m: Metrics) -> list[Table]:
    """The tables whose studies ran (a table whose study failed is left out).

    Args:
        m: This run's metrics.
    """
    tables = []
    for make in (table2_analogue, tracking_table):
        try:
            tables.append(make(m))
        except StudyNotRunError:
            continue
    return tables
