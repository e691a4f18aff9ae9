"""``impedance-wall``: a wall pushes the flange with a force ramped to 20 N; the impedance
controller gives way by F / K_xx (report Figs. 24-26), with an unknown payload and tool;
claims C18-C20."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.force_figures import arm_poses_figure, displacement_figure
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.studies.impedance import (
    PAYLOAD_MASS,
    PUSH_DIRECTION,
    REPORT_VALUES,
    STIFFNESS,
    TOOL_COM,
    WALL_FORCE,
    final_displacement,
    impedance_plant,
    report_start_configuration,
    run_impedance_wall,
)
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult

GRAVITY = 9.81
"""Gravitational acceleration, in [m/s^2] (the sag's prediction)."""
DISPLACEMENT_TOLERANCE_MM = 1.0
"""C18, C19: how close to F/K counts as F/K, in [mm]."""
SAG_TOLERANCE_MM = 0.5
"""C20: how close to m g / K_zz the sag must be, in [mm]."""


@dataclass(frozen=True, kw_only=True)
class WallMetrics(StudyMetrics):
    """Static displacements of the four wall runs (mean over the last 0.5 s).

    Attributes:
        hp_xx_start_kg: ``Hp_xx`` at the start, planar model, in [kg].
        displacement_expected_mm: ``F / K_xx``, in [mm].
        displacement_along_push_true_mm: Along the push, true plant, in [mm].
        z_displacement_true_mm: Along z, true plant, in [mm].
        wall_force_final_true_N: Wall force at the end, true plant, in [N].
        displacement_along_push_planar_mm: The same, planar plant.
        z_displacement_planar_mm: The same, planar plant.
        wall_force_final_planar_N: The same, planar plant.
        displacement_along_push_payload_mm: The same, planar plant with a 2 kg point payload.
        z_displacement_payload_mm: The same.
        wall_force_final_payload_N: The same.
        displacement_along_push_payload_tool_mm: The same, 2 kg tool with its COM 0.1 m out.
        z_displacement_payload_tool_mm: The same.
        wall_force_final_payload_tool_N: The same.
        z_sag_expected_payload_mm: ``-m g / K_zz``, in [mm].
        displacement_along_push_payload_tool_predicted_mm: Static prediction of the tool run,
            ``(F + f_tool . push) / K_xx`` with ``f_tool = -J^-T (g_plant - g_model)``, in [mm].
    """

    hp_xx_start_kg: float
    displacement_expected_mm: float
    displacement_along_push_true_mm: float
    z_displacement_true_mm: float
    wall_force_final_true_N: float
    displacement_along_push_planar_mm: float
    z_displacement_planar_mm: float
    wall_force_final_planar_N: float
    displacement_along_push_payload_mm: float
    z_displacement_payload_mm: float
    wall_force_final_payload_N: float
    displacement_along_push_payload_tool_mm: float
    z_displacement_payload_tool_mm: float
    wall_force_final_payload_tool_N: float
    z_sag_expected_payload_mm: float
    displacement_along_push_payload_tool_predicted_mm: float


def tool_displacement_prediction(q_end: np.ndarray) -> float:
    """Static displacement along the push of the tool run at ``q_end``, in [mm]: the tool's
    unmodelled gravity torque as a task force, ``f = -J^-T (g_plant - g_model)``, added to the wall's.

    Args:
        q_end: The final joint positions, in [rad], (3,).
    """
    model = load_puma("planar")
    extra_torque = impedance_plant("planar", PAYLOAD_MASS, TOOL_COM).gravity(q_end) - model.gravity(q_end)
    tool_force = -np.linalg.solve(model.frame_jacobian(q_end)[:3].T, extra_torque)
    return float(1e3 * (WALL_FORCE + tool_force @ PUSH_DIRECTION) / STIFFNESS[0])


DISPLACEMENT_EXPECTED_MM = 1e3 * WALL_FORCE / STIFFNESS[0]
"""``F / K_xx``: the static displacement the impedance promises, in [mm]."""


def wall_run_values(label: str, result: SimulationResult) -> dict[str, float]:
    """One wall run's fields of :class:`WallMetrics` (mean over the last 0.5 s).

    Args:
        label: The run's label in the field names (``"true"``, ``"planar"``, ``"payload"``).
        result: The run.

    Returns:
        ``displacement_along_push_<label>_mm``, ``z_displacement_<label>_mm`` and
        ``wall_force_final_<label>_N``.
    """
    final = final_displacement(result)
    return {
        f"displacement_along_push_{label}_mm": float(1e3 * final @ PUSH_DIRECTION),
        f"z_displacement_{label}_mm": float(1e3 * final[2]),
        f"wall_force_final_{label}_N": float(result.contact_force[-1] @ -PUSH_DIRECTION),
    }


def simulate(quick: bool) -> StudyRun:
    """``impedance-wall``.

    Args:
        quick: Shortened runs (ramp over 0.5-2.5 s, 6 s in all).
    """
    runs = {
        "true": run_impedance_wall("true", quick=quick),
        "planar": run_impedance_wall("planar", quick=quick),
        "payload": run_impedance_wall("planar", payload=PAYLOAD_MASS, quick=quick),
        "payload_tool": run_impedance_wall("planar", payload=PAYLOAD_MASS, payload_com=TOOL_COM, quick=quick),
    }
    results = {label: result for label, (result, _) in runs.items()}
    values: dict[str, float] = {}
    for label, result in results.items():
        values.update(wall_run_values(label, result))
    q0 = report_start_configuration()
    metrics = WallMetrics(
        hp_xx_start_kg=float(task_space_dynamics(load_puma("planar"), q0, np.zeros(3)).inertia[0, 0]),
        displacement_expected_mm=DISPLACEMENT_EXPECTED_MM,
        z_sag_expected_payload_mm=-1e3 * PAYLOAD_MASS * GRAVITY / STIFFNESS[2],
        displacement_along_push_payload_tool_predicted_mm=tool_displacement_prediction(results["payload_tool"].q[-1]),
        **values,
    )
    return StudyRun(results, metrics, sum(w for _, w in runs.values()))


def figures(results: Results, metrics: WallMetrics) -> dict[str, object]:
    """Report Figs. 24-26 and the payload's sag.

    Args:
        results: The study's results.
        metrics: Its metrics (the expected displacements).
    """
    true, planar = results["true"], results["planar"]
    expected = -metrics.displacement_expected_mm
    return {
        "fig24_impedance_poses": arm_poses_figure(
            load_puma("true"),
            {"start": true.q[0], "end (wall pushed 20 N)": true.q[-1]},
            "Impedance control: flange pushed back by the moving wall (true plant)",
            walls={"wall at start": float(true.ee_position[0, 0]), "wall at end": float(true.ee_position[-1, 0])},
        ),
        "fig25_impedance_true_x_displacement": displacement_figure(
            true, "Impedance control, true-COM plant: x displacement", expected=expected
        ),
        "fig26_impedance_planar_x_displacement": displacement_figure(
            planar, "Impedance control, planar-COM plant: x displacement", expected=expected
        ),
        "impedance_payload_z_displacement": displacement_figure(
            results["payload"],
            "Impedance control, unknown 2 kg payload: z displacement (sag)",
            axis="z",
            expected=metrics.z_sag_expected_payload_mm,
        ),
    }


def notes(metrics: WallMetrics) -> list[str]:
    """Notes of ``impedance-wall``.

    Args:
        metrics: Its metrics.
    """
    values = {
        "report_true": f"{REPORT_VALUES['displacement_true_mm']:g}",
        "report_planar": f"{REPORT_VALUES['displacement_planar_mm']:g}",
        "true": f"{metrics.displacement_along_push_true_mm:.2f}",
        "planar": f"{metrics.displacement_along_push_planar_mm:.2f}",
        "expected": f"{metrics.displacement_expected_mm:.0f}",
        "payload": f"{PAYLOAD_MASS:g}",
        "payload_x": f"{metrics.displacement_along_push_payload_mm:.2f}",
        "payload_z": f"{metrics.z_displacement_payload_mm:.2f}",
        "sag": f"{metrics.z_sag_expected_payload_mm:.2f}",
        "tool_offset": f"{TOOL_COM[2]:g}",
        "tool_x": f"{metrics.displacement_along_push_payload_tool_mm:.2f}",
        "tool_predicted": f"{metrics.displacement_along_push_payload_tool_predicted_mm:.2f}",
        "tool_z": f"{metrics.z_displacement_payload_tool_mm:.2f}",
        "hp": f"{metrics.hp_xx_start_kg:.2f}",
        "q0": joined(np.degrees(report_start_configuration()), ".2f"),
    }
    return render_notes("impedance", values, sections=["wall"])


def check_planar(m: Metrics) -> Verdict:
    """C18: the planar plant gives way by F/K.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-wall", WallMetrics)
    d, expected = run.displacement_along_push_planar_mm, run.displacement_expected_mm
    return Verdict(
        f"{d:.2f} mm", f"|d - F/K| < 1 mm, F/K = {expected:.0f} mm", abs(d - expected) < DISPLACEMENT_TOLERANCE_MM
    )


def check_true(m: Metrics) -> Verdict:
    """C19: the true plant falls short of F/K by more than 1 mm.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-wall", WallMetrics)
    d, expected = run.displacement_along_push_true_mm, run.displacement_expected_mm
    return Verdict(
        f"{d:.2f} mm",
        f"short of {expected:.0f} mm by more than 1 mm (report: 3.5 mm)",
        expected - d > DISPLACEMENT_TOLERANCE_MM,
    )


def check_sag(m: Metrics) -> Verdict:
    """C20: the payload sags the flange by m g / K_zz.

    Args:
        m: This run's metrics.
    """
    run = m.get("impedance-wall", WallMetrics)
    sag, expected = run.z_displacement_payload_mm, run.z_sag_expected_payload_mm
    return Verdict(
        f"x {run.displacement_along_push_payload_mm:.2f} mm, z {sag:.2f} mm (m g / K_zz = {expected:.2f} mm)",
        "|z - m g/K_zz| < 0.5 mm",
        abs(sag - expected) < SAG_TOLERANCE_MM,
    )


CLAIMS = (
    Claim(
        "C18",
        "Fig. 26",
        "Impedance control, planar plant: the 20 N wall displaces the flange by F/K = 200 mm",
        "200 mm",
        check_planar,
        guaranteed=True,
    ),
    Claim(
        "C19",
        "Fig. 25",
        "Impedance control, true plant: the displacement falls short of 200 mm",
        "196.5 mm",
        check_true,
        deviation="at rest only static terms act, and the planar and true PUMA have identical gravity torques: "
        "exactly F/K",
    ),
    Claim("C20", "(added)", "An unknown 2 kg payload at the flange sags the flange by m g / K_zz", "-", check_sag),
)

register(
    Study(
        "impedance-wall",
        "task-space impedance, a wall pushes the flange 20 N: 200 mm displacement (report Figs. 24-26)",
        "3-DOF PUMA 560, true-COM and planar-COM plants; task-space impedance with the planar-COM model, K = diag(100, "
        "1000, 1000) N/m, D = 50 I N s/m, holding the start; a wall pushes the flange along -x with a force ramped "
        "0 -> 20 N over 2-6 s (10 s in all); also an unknown 2 kg payload, and a 2 kg tool with its COM 0.1 m out",
        simulate,
        WallMetrics,
        figures,
        notes,
        CLAIMS,
        order=1400,
    )
)
