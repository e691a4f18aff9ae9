"""``impedance-map`` (beyond the report): the impedance controller's apparent mass ``Hp_xx``
and 20 N step overshoot over the workspace.

Each flange position is one :func:`~puma_control.report.studies.impedance_map.impedance_point`
(its module docs give the setup; a position out of reach is left out); the study runs them in
this process. Claims: B09, ``Hp_xx`` changes over the workspace by more than
:data:`MASS_RANGE_FACTOR`; B10, somewhere the scalar prediction from ``Hp_xx`` at the start
misses the simulated overshoot by more than :data:`PREDICTION_MISS_POINTS` (``Hp_xx`` changes
along the 0.2 m the step moves the flange).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.impedance_map import DEFAULTS, impedance_point
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.sweeps import Grid, run_sweep

X_M, Z_M = (0.45, 0.55, 0.65, 0.75), (0.75, 0.9, 1.05, 1.2)
"""Flange positions of the full map (world x and z), in [m]."""
QUICK_X_M, QUICK_Z_M = (0.45, 0.75), (0.75, 1.05)
"""The quick map: the corners of x 0.45-0.75 m by z 0.75-1.05 m (the full map's lightest and heaviest reachable points), in [m]."""
MASS_RANGE_FACTOR = 2.0
"""B09: smallest ratio of the largest to the smallest Hp_xx over the map."""
PREDICTION_MISS_POINTS = 1.0
"""B10: smallest largest miss of the scalar prediction, in [percentage points]."""


@dataclass(frozen=True, kw_only=True)
class ImpedanceMapMetrics(StudyMetrics):
    """The reachable flange positions (one probe each).

    Attributes:
        x_probe_m: Flange x, world, in [m].
        z_probe_m: Flange z, world, in [m].
        hp_xx_probe_kg: ``Hp_xx`` there (planar model), in [kg].
        overshoot_predicted_probe_percent: Scalar second-order prediction, in [%].
        overshoot_simulated_probe_percent: Simulated 20 N step overshoot, true plant, in [%].
        hp_xx_range_ratio: Largest over smallest ``Hp_xx``.
        prediction_miss_largest_percent: Largest ``|predicted - simulated|``, in [percentage points].
        unreachable_count: Grid positions out of reach.
    """

    x_probe_m: tuple[float, ...]
    z_probe_m: tuple[float, ...]
    hp_xx_probe_kg: tuple[float, ...]
    overshoot_predicted_probe_percent: tuple[float, ...]
    overshoot_simulated_probe_percent: tuple[float, ...]
    hp_xx_range_ratio: float
    prediction_miss_largest_percent: float
    unreachable_count: float


def simulate(quick: bool) -> StudyRun:
    """``impedance-map`` (the study's shortened step runs: step at 0.5 s, 3.5 s in all).

    Args:
        quick: The four corners of the map only.
    """
    axes: dict[str, list[Any]] = {
        "x": list(QUICK_X_M if quick else X_M),
        "z": list(QUICK_Z_M if quick else Z_M),
        "quick": [True],
    }
    table, wall = timed(lambda: run_sweep(impedance_point, Grid(axes), progress=False))
    rows = [row for row in table.rows if row.status == "ok"]

    def column(key: str) -> tuple[float, ...]:
        return tuple(float(row.metrics[key]) for row in rows)

    mass = column("hp_xx_kg")
    predicted, simulated = column("overshoot_predicted_percent"), column("overshoot_simulated_percent")
    metrics = ImpedanceMapMetrics(
        x_probe_m=tuple(float(row.point.values["x"]) for row in rows),
        z_probe_m=tuple(float(row.point.values["z"]) for row in rows),
        hp_xx_probe_kg=mass,
        overshoot_predicted_probe_percent=predicted,
        overshoot_simulated_probe_percent=simulated,
        hp_xx_range_ratio=max(mass) / min(mass) if mass else float("nan"),
        prediction_miss_largest_percent=max(
            (abs(p - s) for p, s in zip(predicted, simulated, strict=True)), default=0.0
        ),
        unreachable_count=float(len(table.rows) - len(rows)),
    )
    return StudyRun({}, metrics, wall)


def figures(results: Results, metrics: ImpedanceMapMetrics) -> dict[str, Figure]:
    """``impedance_workspace_map``: ``Hp_xx``, predicted and simulated overshoot over (x, z).

    Args:
        results: Unused (the map has no single run to show).
        metrics: Its metrics.
    """
    figure = Figure(figsize=(13.0, 4.2), layout="constrained")
    panels = (
        (metrics.hp_xx_probe_kg, "Hp_xx [kg]"),
        (metrics.overshoot_predicted_probe_percent, "predicted overshoot [%]"),
        (metrics.overshoot_simulated_probe_percent, "simulated overshoot, true plant [%]"),
    )
    for index, (values, label) in enumerate(panels, start=1):
        axes = figure.add_subplot(1, 3, index)
        cloud = axes.scatter(metrics.x_probe_m, metrics.z_probe_m, c=np.array(values), s=90, marker="s", cmap="viridis")
        figure.colorbar(cloud, ax=axes, label=label)
        axes.plot(DEFAULTS["x"], DEFAULTS["z"], "*", color="tab:red", ms=12, label="study start")
        axes.set_xlabel("flange x [m]")
        axes.set_ylabel("flange z [m]")
        axes.set_aspect("equal")
        axes.legend(loc="lower left", fontsize=8)
    figure.suptitle("Impedance control over the workspace (q1 = 0): apparent mass and 20 N step overshoot")
    return {"impedance_workspace_map": figure}


def notes(metrics: ImpedanceMapMetrics) -> list[str]:
    """The map's numbers in words.

    Args:
        metrics: Its metrics.
    """
    m = metrics
    return [
        f"Over {len(m.x_probe_m)} reachable positions ({m.unreachable_count:.0f} out of reach) Hp_xx ranges from "
        f"{min(m.hp_xx_probe_kg):.1f} to {max(m.hp_xx_probe_kg):.1f} kg; the scalar prediction's overshoot from "
        f"{min(m.overshoot_predicted_probe_percent):.1f} to {max(m.overshoot_predicted_probe_percent):.1f} %, the "
        f"simulated one from {min(m.overshoot_simulated_probe_percent):.1f} to "
        f"{max(m.overshoot_simulated_probe_percent):.1f} %.",
    ]


def check_mass_range(m: Metrics) -> Verdict:
    """B09: ``Hp_xx`` changes over the workspace by more than the stated factor.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-map", ImpedanceMapMetrics)
    return Verdict(
        f"Hp_xx max / min = {run.hp_xx_range_ratio:.2f}",
        f"> {MASS_RANGE_FACTOR:g}",
        run.hp_xx_range_ratio > MASS_RANGE_FACTOR,
    )


def check_prediction_misses(m: Metrics) -> Verdict:
    """B10: the scalar prediction from the start's ``Hp_xx`` misses somewhere.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-map", ImpedanceMapMetrics)
    miss = run.prediction_miss_largest_percent
    return Verdict(
        f"largest miss {miss:.1f} points", f"> {PREDICTION_MISS_POINTS:g} point", miss > PREDICTION_MISS_POINTS
    )


CLAIMS = (
    Claim("B09", "(beyond)", "The impedance's apparent mass Hp_xx changes over the workspace", "-", check_mass_range),
    Claim(
        "B10",
        "(beyond)",
        "The scalar overshoot prediction from Hp_xx at the start does not hold everywhere",
        "-",
        check_prediction_misses,
    ),
)

register(
    Study(
        "impedance-map",
        "task-space impedance over the workspace: Hp_xx and the 20 N step overshoot, predicted and simulated",
        "3-DOF PUMA 560, true-COM plant, the impedance study's controller (planar model, K = diag(100, 1000, 1000) "
        "N/m, D = 50 I N s/m); flange positions x = 0.45-0.75 m by z = 0.75-1.2 m in the arm's plane (the corners of z "
        "0.75-1.05 m quick); the 20 N step along -x at 0.5 s, 3.5 s runs",
        simulate,
        ImpedanceMapMetrics,
        figures,
        notes,
        CLAIMS,
        order=100_500,
        beyond_report=True,
    )
)
