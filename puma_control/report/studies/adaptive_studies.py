"""The sliding adaptive studies (``adaptive-p1000``, ``adaptive-p1``, ``adaptive-payload``):
their runs, figures, notes and claims; the setup is in
:mod:`~puma_control.report.studies.adaptive`."""

from __future__ import annotations

from puma_control.analysis.figures import joint_error_figure, joint_tracking_figure
from puma_control.analysis.sliding_figures import lyapunov_figure, parameter_estimate_figure
from puma_control.report.prose import render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import joint_tracking
from puma_control.report.studies.adaptive import (
    P_HIGH,
    P_LOW,
    PAYLOAD_MASS,
    AdaptiveComparisonMetrics,
    AdaptiveMetrics,
    adaptive_run_metrics,
    run_adaptive,
)
from puma_control.report.studies.adaptive_claims import C04, C07, CLAIMS_P1000
from puma_control.report.studies.computed_torque import run_computed_torque

SETUP = (
    "3-DOF PUMA 560, true-COM plant; Slotine-Li sliding adaptive control with the planar-COM model as the initial "
    "estimate, K = 10 I, Lambda = 10 I, all 30 standard parameters adapted; the shared 10 s joint trajectory; "
    "1 ms RK4 steps, 1 kHz control; computed torque (Kp = 100, Kd = 20) on the same plant for comparison"
)


def _simulate(gain: float, payload: float, quick: bool) -> tuple[AdaptiveMetrics, Results, float]:
    result, plant, controller, wall = run_adaptive(gain, payload=payload, quick=quick)
    run = adaptive_run_metrics(result, plant, controller)
    ct, _, ct_wall = run_computed_torque("true", payload=payload, quick=quick)
    metrics = AdaptiveMetrics(**{**run.__dict__, "ct": joint_tracking(ct, plant)})
    return metrics, {"main": result, "computed_torque": ct}, wall + ct_wall


def simulate_p1000(quick: bool) -> StudyRun:
    """``adaptive-p1000``: P = 1000 I, against computed torque and against P = I.

    Args:
        quick: Shortened runs.
    """
    metrics, results, wall = _simulate(P_HIGH, 0.0, quick)
    other, plant, controller, other_wall = run_adaptive(P_LOW, quick=quick)
    results[f"adaptive_p{P_LOW:g}"] = other
    p1 = adaptive_run_metrics(other, plant, controller)
    return StudyRun(results, AdaptiveComparisonMetrics(**{**metrics.__dict__, "p1": p1}), wall + other_wall)


def simulate_p1(quick: bool) -> StudyRun:
    """``adaptive-p1``: P = I.

    Args:
        quick: Shortened runs.
    """
    metrics, results, wall = _simulate(P_LOW, 0.0, quick)
    return StudyRun(results, metrics, wall)


def simulate_payload(quick: bool) -> StudyRun:
    """``adaptive-payload``: P = 1000 I with an unknown 2 kg payload at the flange.

    Args:
        quick: Shortened runs.
    """
    metrics, results, wall = _simulate(P_HIGH, PAYLOAD_MASS, quick)
    return StudyRun(results, metrics, wall)


def adaptive_figures(results: Results, stem: str, title: str, label: str) -> dict[str, object]:
    """Joints, errors (against the comparison runs), parameter estimates and V of a study.

    Args:
        results: The study's results; ``"main"`` is the adaptive run.
        stem: File stem prefix.
        title: Figure title prefix.
        label: Legend label of the main run.
    """
    main = results["main"]
    errors = {label: main, **{key: value for key, value in results.items() if key != "main"}}
    lyapunov = {label: main.telemetry["lyapunov_J"]}
    lyapunov.update({key: r.telemetry["lyapunov_J"] for key, r in results.items() if "lyapunov_J" in r.telemetry})
    lyapunov.pop("main", None)
    return {
        f"{stem}_joints": joint_tracking_figure(main, f"{title}: measured and desired joint positions"),
        f"{stem}_errors": joint_error_figure(errors, f"{title}: joint errors"),
        f"{stem}_parameters": parameter_estimate_figure(
            main.t,
            main.telemetry["parameter_estimate"],
            f"{title}: parameter estimates",
            true_values=main.metadata["true_parameters"],
        ),
        f"{stem}_lyapunov": lyapunov_figure(main.t, lyapunov, f"{title}: Lyapunov function"),
    }


def figures_p1000(results: Results, metrics: AdaptiveComparisonMetrics) -> dict[str, object]:
    """Figures of ``adaptive-p1000`` (report Fig. 7).

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    return adaptive_figures(results, "fig07_adaptive_p1000", "Sliding adaptive, P = 1000", "adaptive P = 1000")


def figures_p1(results: Results, metrics: AdaptiveMetrics) -> dict[str, object]:
    """Figures of ``adaptive-p1`` (report Fig. 8).

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    return adaptive_figures(results, "fig08_adaptive_p1", "Sliding adaptive, P = 1", "adaptive P = 1")


def figures_payload(results: Results, metrics: AdaptiveMetrics) -> dict[str, object]:
    """Figures of ``adaptive-payload``.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    return adaptive_figures(results, "adaptive_payload", "Sliding adaptive, unknown 2 kg payload", "adaptive P = 1000")


def _ratio(mine: float, other: float) -> tuple[str, str]:
    """``(factor, "better"/"worse")`` of an RMS ``mine`` against ``other``."""
    return (f"{other / mine:.1f}", "better") if mine < other else (f"{mine / other:.1f}", "worse")


def adaptive_notes(metrics: AdaptiveMetrics, label: str) -> list[str]:
    """The notes of a sliding adaptive study, from ``notes/adaptive.md``.

    Args:
        metrics: The study's metrics.
        label: How the notes name the run (``adaptive P = 1000``).
    """
    rms = metrics.tracking.rms_error_joints_rad
    drop = metrics.lyapunov_initial_J - metrics.lyapunov_final_J
    values: dict[str, object] = {
        "label": label,
        "rms": f"{rms:.3g}",
        "ct_rms": f"{metrics.ct.rms_error_joints_rad:.3g}",
        "drop": f"{drop:.3g}",
        "rise": f"{metrics.lyapunov_max_rise_J:.2g}",
        "rise_percent": f"{100.0 * metrics.lyapunov_max_rise_J / drop:.2g}",
        "error_initial": f"{metrics.base_parameter_error_initial_percent:.1f}",
        "error_final": f"{metrics.base_parameter_error_final_percent:.1f}",
    }
    values["ct_factor"], values["ct_word"] = _ratio(rms, metrics.ct.rms_error_joints_rad)
    sections = ["against computed torque", "Lyapunov and parameters"]
    if isinstance(metrics, AdaptiveComparisonMetrics):
        values["p1_rms"] = f"{metrics.p1.tracking.rms_error_joints_rad:.3g}"
        values["p1_factor"], values["p1_word"] = _ratio(rms, metrics.p1.tracking.rms_error_joints_rad)
        sections.insert(1, "against P = I")
    return render_notes("adaptive", values, sections=sections)


def notes_p1000(metrics: AdaptiveComparisonMetrics) -> list[str]:
    """Notes of ``adaptive-p1000``.

    Args:
        metrics: Its metrics.
    """
    return adaptive_notes(metrics, "adaptive P = 1000")


def notes_p1(metrics: AdaptiveMetrics) -> list[str]:
    """Notes of ``adaptive-p1``.

    Args:
        metrics: Its metrics.
    """
    return adaptive_notes(metrics, "adaptive P = 1")


def notes_payload(metrics: AdaptiveMetrics) -> list[str]:
    """Notes of ``adaptive-payload``.

    Args:
        metrics: Its metrics.
    """
    return adaptive_notes(metrics, "adaptive P = 1000")


register(
    Study(
        "adaptive-p1000",
        "sliding adaptive, P = 1000 I, true plant / planar model, vs computed torque and P = I (report Fig. 7)",
        SETUP + "; P = 1000 I, and P = I for comparison",
        simulate_p1000,
        AdaptiveComparisonMetrics,
        figures_p1000,
        notes_p1000,
        CLAIMS_P1000,
        order=400,
    )
)
register(
    Study(
        "adaptive-p1",
        "sliding adaptive, P = I, true plant / planar model: slow adaptation (report Fig. 8)",
        SETUP + "; P = I",
        simulate_p1,
        AdaptiveMetrics,
        figures_p1,
        notes_p1,
        (C04,),
        order=500,
    )
)
register(
    Study(
        "adaptive-payload",
        "sliding adaptive, P = 1000 I, with an unknown 2 kg payload at the flange, vs computed torque",
        SETUP + "; P = 1000 I; a 2 kg point mass at the flange of the plant",
        simulate_payload,
        AdaptiveMetrics,
        figures_payload,
        notes_payload,
        (C07,),
        order=600,
    )
)
