"""Sliding robust control with the constant bound F: 250 N (above the 200 N design, report
Figs. 14-15), 150 N (inside it, Figs. 16-17), and 150 N with matched models (the theory's
guarantee); with the worst-case runs at 250 N and 150 N (the bound's edge)."""

from __future__ import annotations

from dataclasses import dataclass

from puma_control.analysis.figures import joint_tracking_figure
from puma_control.analysis.sliding_figures import sliding_surface_figure
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.studies.robust import SETUP, RobustRunMetrics, WorstCaseMetrics, robust_run, worst_case_runs
from puma_control.report.typed_metrics import inline


@dataclass(frozen=True, kw_only=True)
class RobustConstantMetrics(RobustRunMetrics):
    """A constant-F run and the worst-case runs at the same force.

    Attributes:
        worst: The worst-case runs (keys ``worst_case_*``).
    """

    worst: WorstCaseMetrics = inline()


def _with_worst_case(force: float, quick: bool) -> StudyRun:
    result, metrics, wall = robust_run(force, "constant", quick)
    results, worst, worst_wall = worst_case_runs(force)
    combined = RobustConstantMetrics(**metrics.__dict__, worst=worst)
    return StudyRun({"main": result, **results}, combined, wall + worst_wall)


def simulate_250(quick: bool) -> StudyRun:
    """``robust-constant-250``.

    Args:
        quick: Shortened trajectory run (the worst-case runs keep their length).
    """
    return _with_worst_case(250.0, quick)


def simulate_150(quick: bool) -> StudyRun:
    """``robust-constant-150``.

    Args:
        quick: Shortened trajectory run.
    """
    return _with_worst_case(150.0, quick)


def simulate_matched(quick: bool) -> StudyRun:
    """``robust-matched-150``: planar plant = model.

    Args:
        quick: Shortened run.
    """
    result, metrics, wall = robust_run(150.0, "constant", quick, plant_variant="planar")
    return StudyRun({"main": result}, metrics, wall)


def robust_figures(results: Results, stems: tuple[str, str], title: str) -> dict[str, object]:
    """Joint positions and s with its layer of a robust run.

    Args:
        results: The study's results (``"main"``).
        stems: File stems of the joints and the sliding figures.
        title: Figure title prefix.
    """
    main = results["main"]
    return {
        stems[0]: joint_tracking_figure(main, f"{title}: measured and desired joint positions"),
        stems[1]: sliding_surface_figure(
            main.t, main.telemetry["s"], main.telemetry["phi"], f"{title}: s and the boundary layer"
        ),
    }


def figures_250(results: Results, metrics: RobustConstantMetrics) -> dict[str, object]:
    """Figures of ``robust-constant-250`` (report Figs. 14-15) and joint 2's worst case.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    stems = ("fig14_robust_constant_250_joints", "fig15_robust_constant_250_sliding")
    out = robust_figures(results, stems, "Sliding robust, constant F, 250 N")
    worst = results["worst_case_joint2"]
    out["robust_constant_250_worst_case_joint2_sliding"] = sliding_surface_figure(
        worst.t,
        worst.telemetry["s"],
        worst.telemetry["phi"],
        "Constant F, joint 2's worst case at 250 N: s and the boundary layer",
    )
    return out


def figures_150(results: Results, metrics: RobustConstantMetrics) -> dict[str, object]:
    """Figures of ``robust-constant-150`` (report Figs. 16-17).

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    stems = ("fig16_robust_constant_150_joints", "fig17_robust_constant_150_sliding")
    return robust_figures(results, stems, "Sliding robust, constant F, 150 N")


def figures_matched(results: Results, metrics: RobustRunMetrics) -> dict[str, object]:
    """Figures of ``robust-matched-150``.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    stems = ("robust_matched_150_joints", "robust_matched_150_sliding")
    return robust_figures(results, stems, "Sliding robust, matched models, 150 N")


def layer_values(metrics: RobustRunMetrics, what: str) -> dict[str, object]:
    """Placeholders of the ``layer`` note of ``notes/robust.md``.

    Args:
        metrics: A robust run's metrics (its ``layer``).
        what: What the run is (``constant F, 150 N per end-effector axis``).
    """
    inside = metrics.layer.in_layer_after_reaching_joint_percent
    left = [j for j, value in enumerate(inside, start=1) if value < 100.0]
    return {
        "what": what,
        "status": "every joint stays inside its boundary layer" if not left else f"joint(s) {left} leave the layer",
        "inside": joined(inside, ".1f", "%"),
        "ratios": joined(metrics.layer.max_s_over_phi_joint_ratio, ".2f"),
    }


def notes_250(metrics: RobustConstantMetrics) -> list[str]:
    """Notes of ``robust-constant-250``.

    Args:
        metrics: Its metrics.
    """
    inside = metrics.worst.worst_case_in_layer_joint_percent
    values = layer_values(metrics, "constant F, 250 N per end-effector axis")
    values.update(
        force="250",
        peak=f"{max(metrics.peak_disturbance_over_bound_joint_ratio):.2f}",
        left=str([j for j, value in enumerate(inside, start=1) if value < 100.0]),
        worst=joined(metrics.worst.worst_case_max_s_over_phi_joint_ratio, ".2f"),
    )
    return render_notes("robust", values, sections=["layer", "edge 250"])


def notes_150(metrics: RobustConstantMetrics) -> list[str]:
    """Notes of ``robust-constant-150``.

    Args:
        metrics: Its metrics.
    """
    values = layer_values(metrics, "constant F, 150 N per end-effector axis")
    values.update(force="150", worst=joined(metrics.worst.worst_case_max_s_over_phi_joint_ratio, ".2f"))
    return render_notes("robust", values, sections=["layer", "edge 150"])


def notes_matched(metrics: RobustRunMetrics) -> list[str]:
    """Notes of ``robust-matched-150``.

    Args:
        metrics: Its metrics.
    """
    values = layer_values(metrics, "constant F, 150 N per end-effector axis, matched models")
    return render_notes("robust", values, sections=["layer", "matched"])


def in_layer_verdict(m: Metrics, study: str) -> Verdict:
    """The check "100 % of the time inside after reaching, on every joint" of ``study``.

    Args:
        m: This run's metrics.
        study: The study whose run is checked.
    """
    inside = m.get(study, RobustRunMetrics).layer.in_layer_after_reaching_joint_percent
    return Verdict(
        f"time inside after reaching: [{joined(inside, '.4g')}] %", "100 % on every joint", min(inside) >= 100.0
    )


def check_inside_150(m: Metrics) -> Verdict:
    """C10: every joint stays inside its layer under 150 N.

    Args:
        m: This run's metrics.
    """
    return in_layer_verdict(m, "robust-constant-150")


def check_inside_matched(m: Metrics) -> Verdict:
    """C12: matched models, every joint stays inside its layer.

    Args:
        m: This run's metrics.
    """
    return in_layer_verdict(m, "robust-matched-150")


def check_leaves_250(m: Metrics) -> Verdict:
    """C11: some joint leaves the layer along the trajectory at 250 N.

    Args:
        m: This run's metrics.
    """
    run = m.get("robust-constant-250", RobustConstantMetrics)
    inside = run.layer.in_layer_after_reaching_joint_percent
    worst = run.worst.worst_case_max_s_over_phi_joint_ratio
    return Verdict(
        f"along the trajectory: [{joined(inside, '.4g')}] % inside; at each joint's worst configuration and force: "
        f"max |s|/phi = [{joined(worst, '.3g')}]",
        "some joint below 100 % along the trajectory",
        min(inside) < 100.0,
    )


C10 = Claim(
    "C10",
    "Figs. 16-17",
    "Under 150 N per axis (inside the 200 N design) every joint stays within its boundary layer",
    "all joints inside",
    check_inside_150,
)
C11 = Claim(
    "C11",
    "Figs. 14-15",
    "Under 250 N per axis (above the design) at least one joint leaves its boundary layer",
    "joint 2 leaves the layer",
    check_leaves_250,
    deviation="F is the worst case over all configurations and force directions; along this path 250 N stays under "
    "it (the worst-case runs do leave)",
)
C12 = Claim(
    "C12",
    "(theory)",
    "Matched models, disturbance inside the bound: once inside, s never leaves the boundary layer",
    "guaranteed by the sliding condition",
    check_inside_matched,
    guaranteed=True,
)

register(
    Study(
        "robust-constant-250",
        "sliding robust, constant F, 250 N per end-effector axis: above the 200 N design (report Figs. 14-15)",
        SETUP + "; constant F, 250 N; and each joint at its worst configuration and force direction for 1 s",
        simulate_250,
        RobustConstantMetrics,
        figures_250,
        notes_250,
        (C11,),
        order=900,
    )
)
register(
    Study(
        "robust-constant-150",
        "sliding robust, constant F, 150 N per end-effector axis: inside the design (report Figs. 16-17)",
        SETUP + "; constant F, 150 N; and each joint at its worst configuration and force direction for 1 s",
        simulate_150,
        RobustConstantMetrics,
        figures_150,
        notes_150,
        (C10,),
        order=800,
    )
)
register(
    Study(
        "robust-matched-150",
        "sliding robust, constant F, 150 N, planar plant = model: the boundary-layer guarantee of the theory",
        SETUP.replace("true-COM plant", "planar-COM plant (= the model)") + "; constant F, 150 N",
        simulate_matched,
        RobustRunMetrics,
        figures_matched,
        notes_matched,
        (C12,),
        order=1000,
    )
)
