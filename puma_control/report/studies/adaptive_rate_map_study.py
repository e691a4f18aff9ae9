"""``adaptive-rate-map`` (beyond the report): the sliding adaptive controller's stability over
adaptation gain P and control period T, against the prediction ``omega T < 2``.

Each grid point is one :func:`~puma_control.report.studies.adaptive_rate_map.adaptive_point`
(its module docs derive the prediction ``omega = sqrt(P) omega_1``); the study runs them in
this process. A diverged run is an unstable point. Claim B08: every point lies on the
predicted side, stable exactly where ``omega T < 2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.adaptive_rate_map import (
    adaptive_point,
    rate_map_figures,
    unit_gain_frequency,
)
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.sweeps import Grid, run_sweep

GAINS = (100.0, 300.0, 1000.0, 3000.0, 10000.0)
"""Adaptation gains P (times I) of the full map."""
PERIODS_S = (0.001, 0.002, 0.003, 0.004, 0.006, 0.008)
"""Control periods of the full map, in [s]."""
QUICK_GAINS, QUICK_PERIODS_S = (1000.0,), (0.002, 0.006)
"""The quick map: P = 1000 at 2 ms (omega T about 1.1) and 6 ms (about 3.3)."""
DURATION_S, QUICK_DURATION_S = 3.0, 2.0
"""Run length of each point, in [s] (full, quick)."""
STABILITY_LIMIT = 2.0
"""The symplectic-Euler step of the s-a~ oscillator is stable for omega T below this."""


@dataclass(frozen=True, kw_only=True)
class AdaptiveRateMetrics(StudyMetrics):
    """The grid's points (one probe each) and how many fall on the predicted side.

    Attributes:
        adaptation_gain_probe_ratio: P of each point (times I).
        control_period_probe_s: T of each point, in [s].
        omega_T_probe_ratio: Predicted ``omega T``.
        stable_probe_count: 1 if the run finished without diverging, else 0.
        unit_gain_frequency_rad_per_s: ``omega_1`` along the trajectory, in [rad/s].
        points_count: Points of the grid.
        predicted_side_count: Points stable exactly when ``omega T < 2``.
    """

    adaptation_gain_probe_ratio: tuple[float, ...]
    control_period_probe_s: tuple[float, ...]
    omega_T_probe_ratio: tuple[float, ...]
    stable_probe_count: tuple[float, ...]
    unit_gain_frequency_rad_per_s: float
    points_count: float
    predicted_side_count: float


def simulate(quick: bool) -> StudyRun:
    """``adaptive-rate-map``.

    Args:
        quick: Two points (P = 1000 at 2 and 6 ms), 2 s runs.
    """
    axes = {
        "adaptation_gain": list(QUICK_GAINS if quick else GAINS),
        "control_period": list(QUICK_PERIODS_S if quick else PERIODS_S),
        "duration": [QUICK_DURATION_S if quick else DURATION_S],
    }
    table, wall = timed(lambda: run_sweep(adaptive_point, Grid(axes), progress=False))
    omega_1 = unit_gain_frequency()
    gains = tuple(float(row.point.values["adaptation_gain"]) for row in table.rows)
    periods = tuple(float(row.point.values["control_period"]) for row in table.rows)
    omega_t = tuple(float(np.sqrt(p) * omega_1 * t) for p, t in zip(gains, periods, strict=True))
    stable = tuple(1.0 if row.status == "ok" else 0.0 for row in table.rows)
    agree = sum((s == 1.0) == (w < STABILITY_LIMIT) for s, w in zip(stable, omega_t, strict=True))
    metrics = AdaptiveRateMetrics(
        adaptation_gain_probe_ratio=gains,
        control_period_probe_s=periods,
        omega_T_probe_ratio=omega_t,
        stable_probe_count=stable,
        unit_gain_frequency_rad_per_s=omega_1,
        points_count=float(len(table.rows)),
        predicted_side_count=float(agree),
    )
    return StudyRun({}, metrics, wall)


def figures(results: Results, metrics: AdaptiveRateMetrics) -> dict[str, Figure]:
    """``adaptive_rate_map``: stable and diverged points over (P, T) with ``T_max(P)``.

    Args:
        results: Unused (the map has no single run to show).
        metrics: Its metrics.
    """
    gains, periods = np.array(metrics.adaptation_gain_probe_ratio), np.array(metrics.control_period_probe_s)
    ok = np.array(metrics.stable_probe_count) == 1.0
    return rate_map_figures(gains, periods, ok)


def notes(metrics: AdaptiveRateMetrics) -> list[str]:
    """The map's result in words.

    Args:
        metrics: Its metrics.
    """
    stable = int(sum(metrics.stable_probe_count))
    return [
        f"omega_1 = {metrics.unit_gain_frequency_rad_per_s:.1f} rad/s along the trajectory; of {metrics.points_count:.0f} "
        f"runs {stable} track and {metrics.points_count - stable:.0f} diverge; {metrics.predicted_side_count:.0f} fall "
        "on the side that omega T < 2 predicts.",
    ]


def check_prediction(m: Metrics) -> Verdict:
    """B08: stable exactly where ``omega T < 2``.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-rate-map", AdaptiveRateMetrics)
    return Verdict(
        f"{run.predicted_side_count:.0f} of {run.points_count:.0f} points on the predicted side",
        "every point: stable if and only if omega T < 2",
        run.points_count > 0 and run.predicted_side_count == run.points_count,
    )


CLAIMS = (
    Claim(
        "B08",
        "(beyond)",
        "The sampled adaptation is stable exactly where omega T < 2, omega = sqrt(P) omega_1",
        "-",
        check_prediction,
    ),
)

register(
    Study(
        "adaptive-rate-map",
        "sliding adaptive control: stability over adaptation gain and control period against omega T < 2",
        "3-DOF PUMA 560, true-COM plant, the adaptive study's controller (planar model, K = 10, Lambda = 10, all 30 "
        "standard parameters adapted); P = 100-10 000 I by T = 1-8 ms, 3 s runs (P = 1000 at 2 and 6 ms, 2 s quick)",
        simulate,
        AdaptiveRateMetrics,
        figures,
        notes,
        CLAIMS,
        order=100_400,
        beyond_report=True,
    )
)
