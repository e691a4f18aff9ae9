"""Map: the impedance controller's apparent mass ``Hp_xx`` and 20 N step overshoot over the
workspace.

At a flange position ``(x, z)`` in the arm's vertical plane facing +x (``q1 = 0``, so the
flange's ``y`` is the shoulder offset, -0.150 m), :func:`impedance_point` solves the position
inverse kinematics from the impedance study's start (the elbow-up branch), reads ``Hp_xx``
of the controller's (planar) model there, the scalar second-order prediction
``zeta = D / (2 sqrt(K_xx Hp_xx))`` and its overshoot, and simulates the impedance study's
20 N step along -x on the true plant from that pose. The simulated overshoot departs from the
prediction where ``Hp_xx`` changes along the 0.2 m the flange moves. A position out of reach
is an ``error`` row of the sweep (the inverse kinematics does not converge).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from puma_control.analysis.metrics import step_response
from puma_control.errors import InvalidInputError
from puma_control.model.kinematics import position_inverse_kinematics
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.studies.impedance import (
    DAMPING,
    PUSH_DIRECTION,
    STIFFNESS,
    WALL_FORCE,
    damping_ratio,
    report_start_configuration,
    run_impedance_step,
    second_order_overshoot,
)
from puma_control.robots.puma560 import load_puma

DEFAULTS: dict[str, Any] = {"x": 0.709, "z": 0.983, "plant": "true", "force": WALL_FORCE, "quick": False}
"""Parameters of :func:`impedance_point`: flange position x and z, world, in [m] (the
default is near the impedance study's start), plant variant, step force [N], and ``quick``
(the study's shortened step run: step at 0.5 s, 3.5 s in all, instead of 1 s and 6 s)."""


def impedance_point(values: Mapping[str, Any], seed: int) -> dict[str, float]:
    """``Hp_xx``, the predicted and the simulated step overshoot at one flange position.

    Args:
        values: Any of :data:`DEFAULTS`' names -> value.
        seed: Unused (the run is deterministic); part of the sweep's signature.

    Returns:
        ``hp_xx_kg``, ``damping_ratio_scalar``, ``overshoot_predicted_percent``,
        ``overshoot_simulated_percent``, ``hp_xx_at_peak_kg``, ``q2_rad``, ``q3_rad``.

    Raises:
        ModelError: The position is out of reach.
        SimulationDivergedError: The step run diverged.
    """
    unknown = sorted(set(values) - set(DEFAULTS))
    if unknown:
        raise InvalidInputError(f"unknown parameters {unknown}; the impedance map takes {sorted(DEFAULTS)}")
    p = {**DEFAULTS, **values}
    model = load_puma("planar")
    start = report_start_configuration()
    target = np.array([float(p["x"]), float(model.frame_position(start)[1]), float(p["z"])])
    q = position_inverse_kinematics(model, target, start)
    mass = float(task_space_dynamics(model, q, np.zeros(3)).inertia[0, 0])
    zeta = damping_ratio(DAMPING, STIFFNESS[0], mass)
    force = float(p["force"])
    result, _ = run_impedance_step(p["plant"], force, configuration=q, quick=bool(p["quick"]))
    t_step = result.metadata["t_step"]
    x = (result.ee_position - result.ee_position[0]) @ PUSH_DIRECTION
    response = step_response(result.t, x, t_step=t_step, y_initial=0.0, y_final=force / STIFFNESS[0])
    peak = int(np.searchsorted(result.t, t_step + response.peak_time))
    return {
        "hp_xx_kg": mass,
        "damping_ratio_scalar": zeta,
        "overshoot_predicted_percent": second_order_overshoot(zeta),
        "overshoot_simulated_percent": float(response.overshoot),
        "hp_xx_at_peak_kg": float(result.telemetry["task_inertia"][peak, 0, 0]),
        "q2_rad": float(q[1]),
        "q3_rad": float(q[2]),
    }


def map_figures(table) -> dict[str, Figure]:
    """``{"impedance_workspace_map": ...}``: ``Hp_xx``, the predicted and the simulated
    overshoot over the flange positions (x, z) that were reachable.

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable` of :func:`impedance_point`.
    """
    rows = [row for row in table.rows if row.status == "ok"]
    x = np.array([float(row.point.values.get("x", DEFAULTS["x"])) for row in rows])
    z = np.array([float(row.point.values.get("z", DEFAULTS["z"])) for row in rows])
    figure = Figure(figsize=(13.0, 4.2), layout="constrained")
    panels = (
        ("hp_xx_kg", "Hp_xx [kg]"),
        ("overshoot_predicted_percent", "predicted overshoot [%]"),
        ("overshoot_simulated_percent", "simulated overshoot, true plant [%]"),
    )
    for index, (key, label) in enumerate(panels, start=1):
        axes = figure.add_subplot(1, 3, index)
        cloud = axes.scatter(x, z, c=[row.metrics[key] for row in rows], s=90, marker="s", cmap="viridis")
        figure.colorbar(cloud, ax=axes, label=label)
        start = (DEFAULTS["x"], DEFAULTS["z"])
        axes.plot(*start, "*", color="tab:red", ms=12, label="study start")
        axes.set_xlabel("flange x [m]")
        axes.set_ylabel("flange z [m]")
        axes.set_aspect("equal")
        axes.legend(loc="lower left", fontsize=8)
    figure.suptitle("Impedance control over the workspace (q1 = 0): apparent mass and 20 N step overshoot")
    return {"impedance_workspace_map": figure}
