"""``ct-disturbed-150``: computed torque (Kp = 100, Kd = 20) under 150 N per end-effector
axis, measured against the constant-F robust design's layer (report Figs. 21-22), and the
end-effector paths of both controllers (Fig. 23); claims C16 and C17."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.figures import cartesian_path_figure, joint_tracking_figure
from puma_control.analysis.sliding_figures import joint_comparison_figure, sliding_surface_figure
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import (
    JointTrackingMetrics,
    desired_ee_path,
    joint_tracking,
    report_joint_trajectory,
)
from puma_control.report.studies.robust import (
    ETA,
    LAM,
    LayerMetrics,
    constant_bound,
    layer_metrics,
    run_ct_disturbed,
    run_robust,
    sliding_variable,
)
from puma_control.report.typed_metrics import StudyMetrics, inline
from puma_control.robots.puma560 import load_puma

FORCE = 150.0
"""Force per end-effector axis, in [N]."""


@dataclass(frozen=True, kw_only=True)
class CtDisturbedMetrics(StudyMetrics):
    """Computed torque under the force (keys without prefix) and the robust run (``robust_``).

    Attributes:
        tracking: Computed torque's tracking errors.
        layer: Computed torque's s = de + Λ e against the robust constant-F layer.
        robust: The sliding robust run's tracking errors under the same force.
        q3_min_deg: Computed torque's lowest q3, in [deg].
        q3_lower_limit_deg: q3's lower limit, in [deg].
        joints_beyond_limits_count: Joints that computed torque drives past a limit.
    """

    tracking: JointTrackingMetrics = inline()
    layer: LayerMetrics = inline()
    robust: JointTrackingMetrics
    q3_min_deg: float
    q3_lower_limit_deg: float
    joints_beyond_limits_count: float


def _beyond_limits(result, plant) -> list[int]:
    low, high = plant.lower_position_limit, plant.upper_position_limit
    return [j + 1 for j in range(plant.nq) if result.q[:, j].min() < low[j] or result.q[:, j].max() > high[j]]


def simulate(quick: bool) -> StudyRun:
    """``ct-disturbed-150``.

    Args:
        quick: Shortened runs.
    """
    ct, plant, wall = run_ct_disturbed(FORCE, quick=quick)
    robust, _, robust_wall = run_robust(FORCE, bound="constant", quick=quick)
    phi = (constant_bound()[0] + ETA) / LAM
    s = sliding_variable(ct, report_joint_trajectory())
    ct.telemetry["s"] = s
    metrics = CtDisturbedMetrics(
        tracking=joint_tracking(ct, plant),
        layer=layer_metrics(ct.t, s, phi),
        robust=joint_tracking(robust, plant),
        q3_min_deg=float(np.degrees(ct.q[:, 2].min())),
        q3_lower_limit_deg=float(np.degrees(plant.lower_position_limit[2])),
        joints_beyond_limits_count=float(len(_beyond_limits(ct, plant))),
    )
    return StudyRun({"main": ct, "robust_constant_F": robust}, metrics, wall + robust_wall)


def figures(results: Results, metrics: CtDisturbedMetrics) -> dict[str, object]:
    """Report Figs. 21-23 and the joint comparison.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    main, other = results["main"], results["robust_constant_F"]
    desired = desired_ee_path(load_puma("true"), main.telemetry["q_desired"])
    phi = (constant_bound()[0] + ETA) / LAM
    return {
        "fig21_ct_disturbed_150_joints": joint_tracking_figure(
            main, "Computed torque, 150 N: measured and desired joint positions"
        ),
        "fig22_ct_disturbed_150_sliding": sliding_surface_figure(
            main.t, main.telemetry["s"], phi, "Computed torque, 150 N: s and the robust design's layer"
        ),
        "fig23_disturbed_150_cartesian": cartesian_path_figure(
            desired,
            {"computed torque": main.ee_position, "sliding robust": other.ee_position},
            "End-effector paths under 150 N",
        ),
        "ct_disturbed_150_joint_comparison": joint_comparison_figure(
            main.t,
            main.telemetry["q_desired"],
            {"computed torque": main.q, "sliding robust": other.q},
            "Joint positions under 150 N",
        ),
    }


def notes(metrics: CtDisturbedMetrics) -> list[str]:
    """Notes of ``ct-disturbed-150``.

    Args:
        metrics: Its metrics.
    """
    inside = metrics.layer.in_layer_after_reaching_joint_percent
    left = [j for j, value in enumerate(inside, start=1) if value < 100.0]
    values = {
        "what": "computed torque, 150 N, measured against the constant-F robust layer",
        "status": "every joint stays inside its boundary layer" if not left else f"joint(s) {left} leave the layer",
        "inside": joined(inside, ".1f", "%"),
        "ratios": joined(metrics.layer.max_s_over_phi_joint_ratio, ".2f"),
        "ct_rms": f"{metrics.tracking.rms_error_joints_rad:.3g}",
        "robust_rms": f"{metrics.robust.rms_error_joints_rad:.3g}",
        "beyond": f"{metrics.joints_beyond_limits_count:.0f}",
        "q3_min": f"{metrics.q3_min_deg:.0f}",
        "q3_low": f"{metrics.q3_lower_limit_deg:.0f}",
    }
    items = render_notes("robust", values, sections=["layer", "computed torque"])
    return items if metrics.joints_beyond_limits_count else items[:-1]


def check_ct_leaves(m: Metrics) -> Verdict:
    """C16: computed torque's s leaves the robust layer on every joint.

    Args:
        m: This run's metrics.
    """
    inside = m.get("ct-disturbed-150", CtDisturbedMetrics).layer.in_layer_after_reaching_joint_percent
    return Verdict(
        f"time inside the robust layer: [{joined(inside, '.3g')}] %", "below 100 % on every joint", max(inside) < 100.0
    )


def check_robust_path_better(m: Metrics) -> Verdict:
    """C17: the robust controller's Cartesian path is closer to the desired one.

    Args:
        m: This run's metrics.
    """
    run = m.get("ct-disturbed-150", CtDisturbedMetrics)
    ct, robust = run.tracking.rms_error_cartesian_m, run.robust.rms_error_cartesian_m
    return Verdict(
        f"RMS Cartesian error robust {1e3 * robust:.1f} mm, computed torque {1e3 * ct:.1f} mm",
        "robust < computed torque",
        robust < ct,
    )


CLAIMS = (
    Claim(
        "C16",
        "Figs. 21-22",
        "Computed torque under 150 N leaves the robust boundary layer on all three joints",
        "all joints outside",
        check_ct_leaves,
    ),
    Claim(
        "C17",
        "Fig. 23",
        "Under 150 N the robust controller's Cartesian path is closer to the desired one than computed torque's",
        "robust path closer",
        check_robust_path_better,
    ),
)

register(
    Study(
        "ct-disturbed-150",
        "computed torque under 150 N per end-effector axis, against the robust layer (report Figs. 21-23)",
        "3-DOF PUMA 560, true-COM plant; computed torque (Kp = 100, Kd = 20) with the planar-COM model under 150 N "
        "per end-effector axis, its s = de + Lambda e against the constant-F robust layer; the sliding robust run "
        "under the same force for the paths",
        simulate,
        CtDisturbedMetrics,
        figures,
        notes,
        CLAIMS,
        order=1200,
    )
)
