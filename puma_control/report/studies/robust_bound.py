"""``robust-bound``: the disturbance bound F(q2, q3) = |H⁻¹ J_eeᵀ| d_max for 200 N per
end-effector axis and its constant maximum (report Fig. 9), with claims C08 and C09."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.sliding_figures import bound_surface_figure
from puma_control.model.disturbance_bound import EndEffectorForceBound, bound_on_grid, maximum_bound
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.robust import D_MAX, REPORT_BOUND, constant_bound
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.robots.puma560 import load_puma

Q1_SAMPLES = 20
"""Random configurations at which turning joint 1 is checked to leave F unchanged."""
DEVIATION_FACTOR = 2.0
"""C08: a ratio between the report's F and ours beyond this is shown as a deviation."""


@dataclass(frozen=True, kw_only=True)
class BoundMetrics(StudyMetrics):
    """The constant disturbance bound.

    Attributes:
        constant_bound_joint_rad_per_s2: Constant F of the planar model (the controller's), in [rad/s^2].
        constant_bound_true_model_joint_rad_per_s2: The same with the true-COM model.
        report_bound_joint_rad_per_s2: The report's constant F.
        argmax_joint_q2_deg: q2 where each F_j is largest, in [deg].
        argmax_joint_q3_deg: q3 there, in [deg].
        q1_relative_change_max_ratio: Largest relative change of F when only q1 changes.
        figure_grid_points_count: Grid points per axis of the figure's surface.
    """

    constant_bound_joint_rad_per_s2: tuple[float, ...]
    constant_bound_true_model_joint_rad_per_s2: tuple[float, ...]
    report_bound_joint_rad_per_s2: tuple[float, ...]
    argmax_joint_q2_deg: tuple[float, ...]
    argmax_joint_q3_deg: tuple[float, ...]
    q1_relative_change_max_ratio: float
    figure_grid_points_count: float


def q1_relative_change(design: EndEffectorForceBound, samples: int = Q1_SAMPLES, seed: int = 0) -> float:
    """Largest relative change of ``design(q)`` when q1 alone is redrawn, over random ``q``.

    Args:
        design: The bound.
        samples: Random configurations.
        seed: Random seed.
    """
    model = design.model
    rng = np.random.default_rng(seed)
    change = 0.0
    for _ in range(samples):
        q = rng.uniform(model.lower_position_limit, model.upper_position_limit)
        turned = q.copy()
        turned[0] = rng.uniform(model.lower_position_limit[0], model.upper_position_limit[0])
        change = max(change, float(np.max(np.abs(design(turned) - design(q)) / design(q))))
    return change


def simulate(quick: bool) -> StudyRun:
    """``robust-bound`` (no simulation: the bound's maximum and its q1 independence).

    Args:
        quick: A coarser grid for the figure; the constant F is the same.
    """
    design = EndEffectorForceBound(load_puma("planar"), D_MAX)
    (values, maximisers), wall = timed(constant_bound)
    change, change_wall = timed(lambda: q1_relative_change(design))
    true_values = maximum_bound(EndEffectorForceBound(load_puma("true"), D_MAX)).values
    metrics = BoundMetrics(
        constant_bound_joint_rad_per_s2=tuple(float(v) for v in values),
        constant_bound_true_model_joint_rad_per_s2=tuple(float(v) for v in true_values),
        report_bound_joint_rad_per_s2=REPORT_BOUND,
        argmax_joint_q2_deg=tuple(float(np.degrees(q[1])) for q in maximisers),
        argmax_joint_q3_deg=tuple(float(np.degrees(q[2])) for q in maximisers),
        q1_relative_change_max_ratio=change,
        figure_grid_points_count=21.0 if quick else 61.0,
    )
    return StudyRun({}, metrics, wall + change_wall)


def figures(results: Results, metrics: BoundMetrics) -> dict[str, object]:
    """Report Fig. 9: the surfaces F_j(q2, q3).

    Args:
        results: None (the study simulates nothing).
        metrics: Its metrics (the grid size).
    """
    design = EndEffectorForceBound(load_puma("planar"), D_MAX)
    grid = bound_on_grid(design, (1, 2), points=int(metrics.figure_grid_points_count))
    title = "Disturbance bound F_j(q2, q3), 200 N per end-effector axis"
    return {"fig09_disturbance_bound_surfaces": bound_surface_figure(grid.axis_a, grid.axis_b, grid.values, title)}


def notes(metrics: BoundMetrics) -> list[str]:
    """Notes of ``robust-bound``.

    Args:
        metrics: Its metrics.
    """
    ratios = np.array(metrics.report_bound_joint_rad_per_s2) / np.array(metrics.constant_bound_joint_rad_per_s2)
    values = {
        "bound": joined(metrics.constant_bound_joint_rad_per_s2, ".1f"),
        "report": joined(metrics.report_bound_joint_rad_per_s2, "g"),
        "ratio_low": f"{ratios.min():.1f}",
        "ratio_high": f"{ratios.max():.1f}",
        "change": f"{metrics.q1_relative_change_max_ratio:.1e}",
    }
    return render_notes("robust", values, sections=["bound"])


def check_constant_bound(m: Metrics) -> Verdict:
    """C08: F3 is the largest component; the factor to the report's F and the order of F1, F2
    are shown whatever the verdict.

    Args:
        m: This run's metrics.
    """
    run = m.get("robust-bound", BoundMetrics)
    ours, report = run.constant_bound_joint_rad_per_s2, run.report_bound_joint_rad_per_s2
    ratios = [r / o for r, o in zip(report, ours, strict=True)]
    deviations = []
    if max(ratios) > DEVIATION_FACTOR or min(ratios) < 1.0 / DEVIATION_FACTOR:
        deviations.append(
            f"deviation: the report's F is {min(ratios):.1f}-{max(ratios):.1f}x ours (more than {DEVIATION_FACTOR:g}x): "
            "F scales with H^-1 J^T, and the report's Simscape arm had less effective inertia than Corke's table"
        )
    if (ours[0] > ours[1]) != (report[0] > report[1]):
        order = "F1 > F2" if ours[0] > ours[1] else "F1 = F2" if ours[0] == ours[1] else "F2 > F1"
        deviations.append(f"ours has {order}, the report the opposite")
    return Verdict(
        f"F = [{joined(ours, '.4g')}] rad/s^2",
        "F3 is the largest component, as in the report",
        ours[2] > max(ours[:2]),
        note="; ".join(deviations),
    )


def check_q1(m: Metrics) -> Verdict:
    """C09: turning q1 leaves F unchanged.

    Args:
        m: This run's metrics.
    """
    change = m.get("robust-bound", BoundMetrics).q1_relative_change_max_ratio
    return Verdict(f"largest relative change over q1: {change:.1e}", "< 1e-9", change < 1e-9)


CLAIMS = (
    Claim(
        "C08",
        "Fig. 9",
        "Constant disturbance bound F for 200 N per end-effector axis (max over q2, q3 within limits)",
        "F = [254, 341, 1826]",
        check_constant_bound,
        deviation="F scales with H^-1 J^T; our arm (Corke's consensus table) has more effective inertia than the "
        "report's Simscape model",
    ),
    Claim(
        "C09",
        "Fig. 9",
        "F depends on q2 and q3 only: q1 does not change it (end-effector-frame forces)",
        "F is a function of q2, q3",
        check_q1,
        guaranteed=True,
    ),
)

register(
    Study(
        "robust-bound",
        "disturbance bound F(q2, q3) = |H^-1 J_ee^T| d_max for 200 N and the constant F (report Fig. 9)",
        "3-DOF PUMA 560, planar-COM model (the controller's) and true-COM model; 200 N per end-effector axis; the "
        "maximum over the ranges of q2 and q3",
        simulate,
        BoundMetrics,
        figures,
        notes,
        CLAIMS,
        order=700,
    )
)
