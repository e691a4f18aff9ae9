"""``hybrid-kdf-map`` (beyond the report): the hybrid controller's K_df stability boundary
against the control period, simulated (bisection) beside the sampled linear model.

Each control period is one :func:`~puma_control.report.studies.hybrid_kdf_map.kdf_boundary_point`
(its module docs give the method); the study runs them in this process. Claims: B06, where
the linear model predicts a boundary the simulated one is within :data:`MODEL_FACTOR` of it;
B07, at every period the simulated boundary lies below the pure sampled-damping limit
``2 m_x / T`` (the force loop's own sampled dynamics take part of the margin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.hybrid_kdf_map import kdf_boundary_point, kdf_map_figure
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.sweeps import Grid, run_sweep

PERIODS_S = (0.001, 0.002, 0.003, 0.004, 0.005, 0.006)
"""Control periods of the full map, in [s]."""
QUICK_PERIODS_S = (0.004,)
"""Control periods of the quick map, in [s] (where the boundary is near the report's ~1400 N s/m)."""
RATIO, QUICK_RATIO = 1.05, 1.15
"""Bisection stops when high / low <= this (full, quick)."""
MODEL_FACTOR = 1.25
"""B06: largest ratio between the simulated boundary and the linear model's."""


@dataclass(frozen=True, kw_only=True)
class KdfMapMetrics(StudyMetrics):
    """The K_df boundary at each control period (one probe per period).

    Attributes:
        control_period_probe_s: The control periods, in [s].
        kdf_boundary_probe_Ns_per_m: Simulated boundary (geometric mean of the bracket), in [N s/m].
        kdf_boundary_low_probe_Ns_per_m: Largest stable K_df probed, in [N s/m].
        kdf_boundary_high_probe_Ns_per_m: Smallest unstable K_df probed, in [N s/m].
        kdf_linear_model_probe_Ns_per_m: The sampled linear model's boundary (NaN: none stable), in [N s/m].
        sampled_damping_limit_probe_Ns_per_m: ``2 m_x / T``, in [N s/m].
        model_deviation_largest_ratio: Largest ``max(sim/model, model/sim)`` where the model
            predicts a boundary (NaN if it predicts none).
    """

    control_period_probe_s: tuple[float, ...]
    kdf_boundary_probe_Ns_per_m: tuple[float, ...]
    kdf_boundary_low_probe_Ns_per_m: tuple[float, ...]
    kdf_boundary_high_probe_Ns_per_m: tuple[float, ...]
    kdf_linear_model_probe_Ns_per_m: tuple[float, ...]
    sampled_damping_limit_probe_Ns_per_m: tuple[float, ...]
    model_deviation_largest_ratio: float


def simulate(quick: bool) -> StudyRun:
    """``hybrid-kdf-map``.

    Args:
        quick: One control period (4 ms) and a coarser bisection.
    """
    axes = {"control_period": list(QUICK_PERIODS_S if quick else PERIODS_S), "ratio": [QUICK_RATIO if quick else RATIO]}
    table, wall = timed(lambda: run_sweep(kdf_boundary_point, Grid(axes), progress=False))
    rows = [row for row in table.rows if row.status == "ok"]

    def column(key: str) -> tuple[float, ...]:
        return tuple(float(row.metrics[key]) for row in rows)

    simulated, model = column("kdf_boundary_Ns_per_m"), column("kdf_boundary_linear_model_Ns_per_m")
    deviations = [max(s / m, m / s) for s, m in zip(simulated, model, strict=True) if math.isfinite(m) and s > 0]
    metrics = KdfMapMetrics(
        control_period_probe_s=tuple(float(row.point.values["control_period"]) for row in rows),
        kdf_boundary_probe_Ns_per_m=simulated,
        kdf_boundary_low_probe_Ns_per_m=column("kdf_boundary_low_Ns_per_m"),
        kdf_boundary_high_probe_Ns_per_m=column("kdf_boundary_high_Ns_per_m"),
        kdf_linear_model_probe_Ns_per_m=model,
        sampled_damping_limit_probe_Ns_per_m=column("sampled_damping_limit_Ns_per_m"),
        model_deviation_largest_ratio=max(deviations) if deviations else float("nan"),
    )
    return StudyRun({}, metrics, wall)


def figures(results: Results, metrics: KdfMapMetrics) -> dict[str, Figure]:
    """``hybrid_kdf_boundary_map``: simulated boundary, linear model and ``2 m_x / T``.

    Args:
        results: Unused (the map has no single run to show).
        metrics: Its metrics.
    """
    values = [np.array(v) for v in (metrics.control_period_probe_s, metrics.kdf_boundary_probe_Ns_per_m)]
    low, high = np.array(metrics.kdf_boundary_low_probe_Ns_per_m), np.array(metrics.kdf_boundary_high_probe_Ns_per_m)
    return {"hybrid_kdf_boundary_map": kdf_map_figure(values[0], values[1], low, high)}


def notes(metrics: KdfMapMetrics) -> list[str]:
    """The map's numbers in words.

    Args:
        metrics: Its metrics.
    """
    periods = joined([1e3 * t for t in metrics.control_period_probe_s], "g")
    return [
        f"At control periods [{periods}] ms the simulated K_df boundary is [{joined(metrics.kdf_boundary_probe_Ns_per_m, '.0f')}]"
        f" N s/m; the sampled linear model gives [{joined(metrics.kdf_linear_model_probe_Ns_per_m, '.0f')}] (nan: no "
        f"K_df is stable in the model), and 2 m_x / T is [{joined(metrics.sampled_damping_limit_probe_Ns_per_m, '.0f')}].",
    ]


def check_model(m: Metrics) -> Verdict:
    """B06: the simulated boundary is within the stated factor of the linear model's.

    Args:
        m: This run's metrics.
    """
    run = m.get("hybrid-kdf-map", KdfMapMetrics)
    deviation = run.model_deviation_largest_ratio
    return Verdict(
        f"largest ratio {deviation:.3f}",
        f"within a factor {MODEL_FACTOR:g} wherever the model predicts a boundary",
        math.isfinite(deviation) and deviation <= MODEL_FACTOR,
    )


def check_below_damping_limit(m: Metrics) -> Verdict:
    """B07: the boundary lies below ``2 m_x / T`` at every period.

    Args:
        m: This run's metrics.
    """
    run = m.get("hybrid-kdf-map", KdfMapMetrics)
    pairs = list(zip(run.kdf_boundary_probe_Ns_per_m, run.sampled_damping_limit_probe_Ns_per_m, strict=True))
    return Verdict(
        "simulated / (2 m_x / T): [" + joined([s / limit for s, limit in pairs], ".2f") + "]",
        "< 1 at every control period",
        bool(pairs) and all(s < limit for s, limit in pairs),
    )


CLAIMS = (
    Claim("B06", "(beyond)", "The sampled linear model predicts the hybrid K_df stability boundary", "-", check_model),
    Claim(
        "B07",
        "(beyond)",
        "The K_df boundary lies below the sampled-damping limit 2 m_x / T",
        "-",
        check_below_damping_limit,
    ),
)

register(
    Study(
        "hybrid-kdf-map",
        "hybrid control: K_df stability boundary against the control period, simulated and linear model",
        "3-DOF PUMA 560, true-COM plant, the hybrid study's controller, wall and gains; at each control period 1-6 ms "
        "(4 ms quick) a bisection in log K_df with 3 s runs to 5 % (15 % quick) between half and twice the sampled "
        "linear two-mass model's boundary",
        simulate,
        KdfMapMetrics,
        figures,
        notes,
        CLAIMS,
        order=100_300,
        beyond_report=True,
    )
)
