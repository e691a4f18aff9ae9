"""``hybrid-kdf-sweep``: the hybrid study's force damping ``K_df`` at which the loop goes
unstable, bracketed to 5 % in log K_df with simulated runs (bisection's answer, searched from
the linear model's prediction outwards: :func:`~puma_control.report.studies.hybrid_stability.
search_kdf_threshold`), beside the prediction of the linear two-mass model of the normal loop
sampled at the control period (:mod:`~puma_control.report.studies.hybrid_loop`); claim C34."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from puma_control.analysis.force_figures import stability_sweep_figure
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.studies.force_control import DT, force_study_setup
from puma_control.report.studies.hybrid_force import GAINS, REPORT_VALUES
from puma_control.report.studies.hybrid_force_claims import KDF_RANGE
from puma_control.report.studies.hybrid_loop import contact_mass, normal_loop_threshold
from puma_control.report.studies.hybrid_stability import (
    DECAY_REQUIRED,
    EARLIER_BY_S,
    OSCILLATION_FLOOR,
    OSCILLATION_WINDOW,
    SWEEP_DURATION,
    StabilityProbe,
    search_kdf_threshold,
)
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.simulation.result import SimulationResult

CASES = {"true_1ms": ("true", 1), "planar_1ms": ("planar", 1), "true_2ms": ("true", 2)}
"""Sweep label -> (plant, control period in steps of DT); quick runs sweep ``true_1ms`` only."""


@dataclass(frozen=True, kw_only=True)
class SweepProbes(StudyMetrics):
    """The probes of one sweep (none for a case a quick run leaves out).

    Attributes:
        probe_kdf_Ns_per_m: K_df of each probe, in [N s/m].
        probe_oscillation_N: Each probe's oscillation over its last 0.25 s, in [N].
        probe_stable_flag: 1 for a stable probe, 0 for an unstable one.
    """

    probe_kdf_Ns_per_m: tuple[float, ...]
    probe_oscillation_N: tuple[float, ...]
    probe_stable_flag: tuple[float, ...]


@dataclass(frozen=True, kw_only=True)
class SweepMetrics(StudyMetrics):
    """The sweeps: true plant at 1 ms, and in full runs the planar plant at 1 ms and the true
    plant at 2 ms (NaN in quick runs); thresholds in [N s/m].

    Attributes:
        contact_apparent_mass_kg: The flange's apparent mass along x, in [kg].
        bisection_ratio: Bisection stops at ``high / low`` below this.
        kdf_threshold_true_1ms_Ns_per_m: Simulated threshold (geometric mean of the last bracket).
        kdf_threshold_planar_1ms_Ns_per_m: The same, planar plant.
        kdf_threshold_true_2ms_Ns_per_m: The same, 2 ms control period.
        sweep_runs_true_1ms_count: Simulated runs of that sweep.
        sweep_runs_planar_1ms_count: The same.
        sweep_runs_true_2ms_count: The same.
        kdf_threshold_linear_model_1ms_Ns_per_m: The sampled linear model's threshold, 1 ms.
        kdf_threshold_linear_model_2ms_Ns_per_m: The same, 2 ms.
        sampled_damping_limit_2m_over_T_1ms_Ns_per_m: ``2 m_x / T`` at 1 ms.
        sampled_damping_limit_2m_over_T_2ms_Ns_per_m: The same at 2 ms.
        true_1ms: Probes of the true-plant 1 ms sweep (``true_1ms_`` keys).
        planar_1ms: Probes of the planar sweep.
        true_2ms: Probes of the 2 ms sweep.
    """

    contact_apparent_mass_kg: float
    bisection_ratio: float
    kdf_threshold_true_1ms_Ns_per_m: float
    kdf_threshold_planar_1ms_Ns_per_m: float
    kdf_threshold_true_2ms_Ns_per_m: float
    sweep_runs_true_1ms_count: float
    sweep_runs_planar_1ms_count: float
    sweep_runs_true_2ms_count: float
    kdf_threshold_linear_model_1ms_Ns_per_m: float
    kdf_threshold_linear_model_2ms_Ns_per_m: float
    sampled_damping_limit_2m_over_T_1ms_Ns_per_m: float
    sampled_damping_limit_2m_over_T_2ms_Ns_per_m: float
    true_1ms: SweepProbes
    planar_1ms: SweepProbes
    true_2ms: SweepProbes


def _probes(probes: list[StabilityProbe]) -> SweepProbes:
    return SweepProbes(
        probe_kdf_Ns_per_m=tuple(p.kdf for p in probes),
        probe_oscillation_N=tuple(p.oscillation_late for p in probes),
        probe_stable_flag=tuple(float(p.stable) for p in probes),
    )


def _bracketing(label: str, probes: list[StabilityProbe]) -> dict[str, SimulationResult]:
    """The runs that bracket a threshold."""
    out = {}
    stable = [p for p in probes if p.stable and p.result is not None]
    unstable = [p for p in probes if not p.stable and p.result is not None]
    if stable:
        out[f"{label}_last_stable"] = max(stable, key=lambda p: p.kdf).result
    if unstable:
        out[f"{label}_first_unstable"] = min(unstable, key=lambda p: p.kdf).result
    return {key: value for key, value in out.items() if value is not None}


def simulate(quick: bool) -> StudyRun:
    """``hybrid-kdf-sweep``.

    Args:
        quick: Only the true plant at 1 ms, a fixed bracket, 10 % bisection and 2.5 s runs.
    """
    mass, wall = contact_mass(), force_study_setup().wall()
    ratio, duration = (1.1, 2.5) if quick else (1.05, SWEEP_DURATION)
    values: dict[str, Any] = {"contact_apparent_mass_kg": mass, "bisection_ratio": ratio}
    for steps in (1, 2):
        period, ms = steps * DT, f"{steps}ms"
        values[f"kdf_threshold_linear_model_{ms}_Ns_per_m"] = normal_loop_threshold(mass, GAINS["kf"], wall, period)
        values[f"sampled_damping_limit_2m_over_T_{ms}_Ns_per_m"] = 2.0 * mass / period
    results, wall_time = {}, 0.0
    for label, (variant, steps) in CASES.items():
        probes: list[StabilityProbe] = []
        threshold = math.nan
        if not quick or label == "true_1ms":
            # Full runs search a factor 2 either side of the linear model's threshold, from it
            # outwards; a threshold outside shows as NaN (an end probed), not as a wrong value.
            linear = values[f"kdf_threshold_linear_model_{steps}ms_Ns_per_m"]
            low, high = (5e3, 6e4) if quick else (0.5 * linear, 2.0 * linear)
            threshold, probes = search_kdf_threshold(
                variant, low, high, ratio=ratio, control_period=steps * DT, duration=duration
            )
        values[f"kdf_threshold_{label}_Ns_per_m"] = threshold
        values[f"sweep_runs_{label}_count"] = float(len(probes))
        values[label] = _probes(probes)
        results.update(_bracketing(label, probes))
        wall_time += sum(p.wall_time for p in probes)
    return StudyRun(results, SweepMetrics(**values), wall_time)


def figures(results: Results, metrics: SweepMetrics) -> dict[str, object]:
    """Each sweep's probes: oscillation against K_df, stable or not, and the threshold.

    Args:
        results: The bracketing runs (unused).
        metrics: The sweeps' probes and thresholds.
    """
    cases = {"true_1ms": metrics.true_1ms, "planar_1ms": metrics.planar_1ms, "true_2ms": metrics.true_2ms}
    thresholds = {
        "true_1ms": metrics.kdf_threshold_true_1ms_Ns_per_m,
        "planar_1ms": metrics.kdf_threshold_planar_1ms_Ns_per_m,
        "true_2ms": metrics.kdf_threshold_true_2ms_Ns_per_m,
    }
    swept = {label: case for label, case in cases.items() if case.probe_kdf_Ns_per_m}
    data = {
        label: (
            np.array(case.probe_kdf_Ns_per_m),
            np.array(case.probe_oscillation_N),
            np.array(case.probe_stable_flag) > 0.5,
        )
        for label, case in swept.items()
    }
    title = "Hybrid control: force oscillation over the last 0.25 s against K_df"
    return {
        "hybrid_kdf_sweep_stability": stability_sweep_figure(data, title, thresholds={k: thresholds[k] for k in swept})
    }


def notes(metrics: SweepMetrics) -> list[str]:
    """Notes of ``hybrid-kdf-sweep``.

    Args:
        metrics: Its metrics.
    """
    m = metrics
    values = {
        "report": f"{REPORT_VALUES['kdf_threshold_Ns_per_m']:g}",
        "percent": f"{100 * (m.bisection_ratio - 1):.3g}",
        "found": f"{m.kdf_threshold_true_1ms_Ns_per_m:.0f}",
        "linear": f"{m.kdf_threshold_linear_model_1ms_Ns_per_m:.0f}",
        "limit": f"{m.sampled_damping_limit_2m_over_T_1ms_Ns_per_m:.0f}",
        "window": f"{OSCILLATION_WINDOW:g}",
        "floor": f"{OSCILLATION_FLOOR:g}",
        "decay": f"{DECAY_REQUIRED:g}",
        "earlier": f"{EARLIER_BY_S:g}",
        "planar": f"{m.kdf_threshold_planar_1ms_Ns_per_m:.0f}",
        "slow": f"{m.kdf_threshold_true_2ms_Ns_per_m:.0f}",
        "slow_linear": f"{m.kdf_threshold_linear_model_2ms_Ns_per_m:.0f}",
    }
    sections = ["sweep"] + ([] if math.isnan(m.kdf_threshold_planar_1ms_Ns_per_m) else ["full"])
    return render_notes("hybrid_kdf_sweep", values, sections=sections)


def check_threshold(m: Metrics) -> Verdict:
    """C34: the simulated threshold lies near the report's ~1400 N s/m.

    Args:
        m: This run's metrics.
    """
    run = m.get("hybrid-kdf-sweep", SweepMetrics)
    threshold, linear = run.kdf_threshold_true_1ms_Ns_per_m, run.kdf_threshold_linear_model_1ms_Ns_per_m
    low, high = KDF_RANGE
    return Verdict(
        f"{threshold:.0f} N s/m (linear sampled model {linear:.0f})",
        "between 1000 and 2000 N s/m",
        low <= threshold <= high,
    )


C34 = Claim(
    "C34",
    "Hybrid",
    "K_df can be raised to about 1400 before the oscillation grows unbounded",
    "~1400",
    check_threshold,
    deviation="the continuous loop is stable for any K_df; the limit is the sampled velocity feedback (about 2 m_x/T "
    "at 1 kHz)",
)

register(
    Study(
        "hybrid-kdf-sweep",
        "hybrid motion/force control: the force damping K_df at which the loop goes unstable (report: ~1400)",
        "the hybrid-force study's setup, true plant (and, in full runs, the planar plant and a 2 ms control period); "
        "bisection's bracket in log K_df between a stable and an unstable simulated run (searched from the linear "
        "model's prediction outwards), 3 s runs",
        simulate,
        SweepMetrics,
        figures,
        notes,
        (C34,),
        order=1800,
    )
)
