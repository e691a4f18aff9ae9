"""The source report's task-space impedance study (Figs. 24-27) on the 3-DOF PUMA.

Task: the tool flange's position (frame ``"ee"``), world axes. The controller
(:class:`~puma_control.controllers.impedance.TaskSpaceImpedance`) holds a constant reference
with the report's ``K = diag(100, 1000, 1000)`` [N/m] and ``D = 50 I`` [N s/m] and uses the
planar-COM model; the plant is the true-COM PUMA, and every run is repeated with the planar
plant to separate the model's error from the method's.

Start configuration (:func:`report_start_configuration`): the report gives only
``Hp_xx(q0) = 13.42`` kg (and ``zeta = 0.6829``). ``Hp`` varies strongly over the workspace,
so we take the pose the report's figures suggest, arm in the x-z plane facing +x (``q1 = 0``)
with the forearm horizontal (``q2 + q3 = -90 deg``), and solve for the shoulder angle that
gives ``Hp_xx = 13.42`` kg in the controller's model: ``q0 = [0, 50.08, -140.08] deg``, the
flange at ``(0.709, -0.150, 0.983)`` m. The wall pushes toward the base (``-x``); pushing
0.2 m along ``+x`` would take the flange past its 0.806 m reach at that height.

- ``impedance-wall`` (Figs. 24-26): a wall (a 1 kg body sliding along x) is pushed against
  the flange with a force ramped from 0 to 20 N over 2-6 s; the flange gives way by
  ``F / K_xx = 200 mm``. Also run with an unknown 2 kg payload: a point mass at the flange,
  and a tool whose centre of mass lies 0.1 m beyond the flange along its axis.
- ``impedance-step`` (Fig. 27): a 20 N force step along ``-x``; its percent overshoot against
  the scalar second-order prediction from ``Hp_xx(q0)`` and against the coupled linear model
  ``Hp(q0) p'' + D p' + K p = f``, and a 2 N step that checks the promised closed loop.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq

from puma_control.analysis.force_figures import arm_poses_figure, displacement_figure, step_comparison_figure
from puma_control.analysis.metrics import step_response
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.environment import AppliedWrench, PrescribedForceWall, Ramp, Step
from puma_control.model.protocol import RobotModel
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.registry import ScenarioRun, scenario
from puma_control.report.setups import timed
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant

STIFFNESS = (100.0, 1000.0, 1000.0)
"""K of the report, diagonal, world axes, in [N/m]."""
DAMPING = 50.0
"""D of the report, ``50 I``, in [N s/m]."""
REPORT_HP_XX = 13.42
"""The report's ``Hp_xx`` at the start configuration, in [kg]."""
PUSH_DIRECTION = np.array([-1.0, 0.0, 0.0])
"""Direction of the wall's and the step's force on the flange (toward the robot's base)."""
WALL_FORCE = 20.0
"""Final force of the wall ramp and of the step, in [N]."""
SMALL_FORCE = 2.0
"""The small step that checks the promised closed loop, in [N]."""
PAYLOAD_MASS = 2.0
"""Unknown payload mass in the payload runs, in [kg]."""
TOOL_COM = np.array([0.0, 0.0, 0.1])
"""Centre of mass of the unknown tool, in the flange frame, in [m] (0.1 m along its axis)."""
DT = 1e-3
"""Integration step and control period, in [s]."""
LINEAR_CHECK_CONFIGURATION = np.radians([0.0, 85.0, -175.0])
"""A pose (forearm horizontal, flange at (0.469, -0.150, 1.082) m) where ``Hp_xx`` is
stationary along x (9.36 kg, changing by 0.1 % over 20 mm), found by a grid search of the
workspace: there the coupled linear model must hold for a small step. At the report's start
``Hp_xx`` falls by 10 % within 20 mm along ``-x`` (anywhere with ``Hp_xx = 13.42`` kg it
changes by at least 9 % within 20 mm), which alone moves a 2 N step's overshoot by ~1.3 points."""

REPORT_VALUES = {
    "displacement_true_mm": 196.5,
    "displacement_planar_mm": 200.0,
    "damping_ratio": 0.6829,
    "overshoot_predicted_percent": 5.13,
    "overshoot_planar_percent": 4.98,
    "overshoot_true_percent": 9.48,
}
"""The source report's numbers for this study."""


def second_order_overshoot(zeta: float) -> float:
    """Percent overshoot of ``m x'' + d x' + k x = F`` (step): ``100 exp(-pi zeta /
    sqrt(1 - zeta^2))`` for ``zeta < 1``, else 0."""
    if zeta >= 1.0:
        return 0.0
    return 100.0 * math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def damping_ratio(damping: float, stiffness: float, mass: float) -> float:
    """``zeta = d / (2 sqrt(k m))`` with d [N s/m], k [N/m], m [kg]."""
    return damping / (2.0 * math.sqrt(stiffness * mass))


@lru_cache(maxsize=4)
def _report_start(variant: str) -> tuple[float, ...]:
    model = load_puma(variant)

    def pose(q2: float) -> np.ndarray:
        return np.array([0.0, q2, -0.5 * math.pi - q2])

    def mismatch(q2: float) -> float:
        return task_space_dynamics(model, pose(q2), np.zeros(3)).inertia[0, 0] - REPORT_HP_XX

    q2 = brentq(mismatch, math.radians(40.0), math.radians(52.0), xtol=1e-12)
    return tuple(pose(q2))


def report_start_configuration(variant: str = "planar") -> np.ndarray:
    """The impedance study's start: ``q1 = 0`` (facing +x), forearm horizontal
    (``q3 = -90 deg - q2``), ``q2`` such that ``Hp_xx = 13.42`` kg in the ``variant`` model
    (the controller's), in [rad], shape (3,). About ``[0, 50.08, -140.08]`` deg; ``Hp_xx``
    is the same in both variants there (they differ only in lateral COM offsets)."""
    return np.array(_report_start(variant))


def linear_impedance_step(
    inertia: np.ndarray, damping: np.ndarray, stiffness: np.ndarray, force: np.ndarray, t: np.ndarray
) -> np.ndarray:
    """Response from rest of ``Hp p'' + D p' + K p = f`` to a force step at ``t = 0``.

    Exact discretisation (matrix exponential) on a uniform time grid.

    Args:
        inertia: Constant ``Hp``, in [kg], (3, 3).
        damping: D, in [N s/m], (3, 3).
        stiffness: K, in [N/m], (3, 3).
        force: The step's force f, in [N], (3,).
        t: Uniform times from 0, in [s], (N,).

    Returns:
        Displacements p, in [m], shape (N, 3).
    """
    n = 3
    inverse = np.linalg.inv(inertia)
    block = np.zeros((2 * n + 1, 2 * n + 1))
    block[:n, n : 2 * n] = np.eye(n)
    block[n : 2 * n, :n] = -inverse @ stiffness
    block[n : 2 * n, n : 2 * n] = -inverse @ damping
    block[n : 2 * n, 2 * n] = inverse @ force
    step = expm(block * float(t[1] - t[0]))
    phi, gamma = step[: 2 * n, : 2 * n], step[: 2 * n, 2 * n]
    out = np.zeros((t.size, n))
    state = np.zeros(2 * n)
    for k in range(1, t.size):
        state = phi @ state + gamma
        out[k] = state[:n]
    return out


def _controller(model: RobotModel, q0: np.ndarray) -> TaskSpaceImpedance:
    return TaskSpaceImpedance(model, Constant(model.frame_position(q0)), np.diag(STIFFNESS), DAMPING)


def _plant(variant: str, payload: float, payload_com: np.ndarray | None = None) -> RobotModel:
    plant = load_puma(variant)
    if not payload:
        return plant
    return plant.with_payload(payload, com=np.zeros(3) if payload_com is None else payload_com)


def run_impedance_wall(
    plant_variant: str, *, payload: float = 0.0, payload_com: np.ndarray | None = None, quick: bool = False
) -> tuple[SimulationResult, float]:
    """The moving-wall run: the wall's force ramps 0 -> 20 N over 2-6 s (0.5-2.5 s quick),
    10 s (6 s quick) in all.

    Args:
        plant_variant: ``"true"`` or ``"planar"`` plant; the controller uses the planar model.
        payload: Mass at the flange unknown to the controller, in [kg].
        payload_com: Its centre of mass in the flange frame, in [m], (3,) (default: at the
            flange's origin, a point load at the task point).
        quick: Shortened run (tests).

    Returns:
        ``(result, wall_time [s])``.
    """
    ramp, duration = ((0.5, 2.5), 6.0) if quick else ((2.0, 6.0), 10.0)
    q0 = report_start_configuration()
    model = load_puma("planar")
    # The wall's outward normal is the direction it pushes the flange: toward the base.
    wall = PrescribedForceWall(model.frame_position(q0), PUSH_DIRECTION, Ramp(*ramp, 0.0, WALL_FORCE))
    plant = _plant(plant_variant, payload, payload_com)
    simulator = Simulator(plant, _controller(model, q0), dt=DT, environment=[wall])
    result, wall_time = timed(lambda: simulator.run(duration, q0=q0))
    return result, wall_time


def run_impedance_step(
    plant_variant: str, force: float, *, configuration: np.ndarray | None = None, quick: bool = False
) -> tuple[SimulationResult, float]:
    """A force step of ``force`` [N] along ``-x`` on the flange at 1 s (0.5 s quick), 6 s in
    all (3.5 s quick), from ``configuration`` (default: the report's start).

    Returns:
        ``(result, wall_time [s])``.
    """
    t_step, duration = (0.5, 3.5) if quick else (1.0, 6.0)
    q0 = report_start_configuration() if configuration is None else np.asarray(configuration, dtype=np.float64)
    disturbance = AppliedWrench(Step(t_step, np.zeros(3), force * PUSH_DIRECTION), name="step_force")
    simulator = Simulator(
        _plant(plant_variant, 0.0), _controller(load_puma("planar"), q0), dt=DT, environment=[disturbance]
    )
    result, wall_time = timed(lambda: simulator.run(duration, q0=q0))
    result.metadata["t_step"] = t_step
    return result, wall_time


def _final(result: SimulationResult, window: float = 0.5) -> np.ndarray:
    """Mean flange displacement from the start over the last ``window`` seconds, [m], (3,)."""
    tail = result.t >= result.t[-1] - window
    return result.ee_position[tail].mean(axis=0) - result.ee_position[0]


# ------------------------------------------------------------------------------ impedance-wall


def _wall_figures(run: ScenarioRun):
    model = load_puma("true")
    true, planar = run.results["true"], run.results["planar"]
    expected = -1e3 * WALL_FORCE / STIFFNESS[0]
    x0 = float(true.ee_position[0, 0])
    return {
        "fig24_impedance_poses": arm_poses_figure(
            model,
            {"start": true.q[0], "end (wall pushed 20 N)": true.q[-1]},
            "Impedance control: flange pushed back by the moving wall (true plant)",
            walls={"wall at start": x0, "wall at end": float(true.ee_position[-1, 0])},
        ),
        "fig25_impedance_true_x_displacement": displacement_figure(
            true, "Impedance control, true-COM plant: x displacement", expected=expected
        ),
        "fig26_impedance_planar_x_displacement": displacement_figure(
            planar, "Impedance control, planar-COM plant: x displacement", expected=expected
        ),
        "impedance_payload_z_displacement": displacement_figure(
            run.results["payload"],
            "Impedance control, unknown 2 kg payload: z displacement (sag)",
            axis="z",
            expected=-1e3 * PAYLOAD_MASS * 9.81 / STIFFNESS[2],
        ),
    }


@scenario(
    "impedance-wall", "task-space impedance, a wall pushes the flange 20 N: 200 mm displacement (report Figs. 24-26)"
)
def impedance_wall(quick: bool = False) -> ScenarioRun:
    runs = {
        "true": run_impedance_wall("true", quick=quick),
        "planar": run_impedance_wall("planar", quick=quick),
        "payload": run_impedance_wall("planar", payload=PAYLOAD_MASS, quick=quick),
        "payload_tool": run_impedance_wall("planar", payload=PAYLOAD_MASS, payload_com=TOOL_COM, quick=quick),
    }
    results = {label: result for label, (result, _) in runs.items()}
    q0 = report_start_configuration()
    metrics: dict[str, float] = {
        "hp_xx_start_kg": float(task_space_dynamics(load_puma("planar"), q0, np.zeros(3)).inertia[0, 0]),
        "displacement_expected_mm": 1e3 * WALL_FORCE / STIFFNESS[0],
    }
    for label, result in results.items():
        final = _final(result)
        metrics[f"displacement_along_push_{label}_mm"] = float(1e3 * final @ PUSH_DIRECTION)
        metrics[f"z_displacement_{label}_mm"] = float(1e3 * final[2])
        metrics[f"wall_force_final_{label}_N"] = float(result.contact_force[-1] @ -PUSH_DIRECTION)
    metrics["z_sag_expected_payload_mm"] = -1e3 * PAYLOAD_MASS * 9.81 / STIFFNESS[2]
    # The tool's unmodelled gravity torque as a task force on the flange at the final pose,
    # F = -J^-T (g_plant - g_model); statically the flange gives way by K^-1 F.
    tool = results["payload_tool"]
    q_end, model = tool.q[-1], load_puma("planar")
    extra_torque = _plant("planar", PAYLOAD_MASS, TOOL_COM).gravity(q_end) - model.gravity(q_end)
    tool_force = -np.linalg.solve(model.frame_jacobian(q_end)[:3].T, extra_torque)
    metrics["displacement_along_push_payload_tool_predicted_mm"] = float(
        1e3 * (WALL_FORCE + tool_force @ PUSH_DIRECTION) / STIFFNESS[0]
    )
    m = metrics
    notes = [
        f"report: {REPORT_VALUES['displacement_true_mm']} mm (true COM) / {REPORT_VALUES['displacement_planar_mm']} mm "
        f"(planar); ours: {m['displacement_along_push_true_mm']:.2f} / {m['displacement_along_push_planar_mm']:.2f} mm",
        "at rest only the static terms matter: K (p - p_d) = f_ext + (Gp - Gp_model); the planar and true PUMA have "
        "the same gravity torques (their COMs differ only along the horizontal joint-2/3 axes), so both give "
        "F/K = 200 mm; the report's 3.5 mm shortfall needs a static-torque difference between its plant and model "
        "that these two variants do not have (or a run stopped before settling)",
        f"unknown 2 kg payload: x still {m['displacement_along_push_payload_mm']:.2f} mm (a point load at the task "
        "point is a pure task force along -z, and K is diagonal), but z moves by "
        f"{m['z_displacement_payload_mm']:.2f} mm (-m g / K_zz = {m['z_sag_expected_payload_mm']:.2f} mm)",
        "unknown 2 kg tool, COM 0.1 m beyond the flange: its weight's moment about the locked wrist is a task "
        "force with an x component, -J^-T (g_plant - g_model), so the flange now gives way "
        f"{m['displacement_along_push_payload_tool_mm']:.2f} mm (static prediction "
        f"{m['displacement_along_push_payload_tool_predicted_mm']:.2f} mm), and z moves by "
        f"{m['z_displacement_payload_tool_mm']:.2f} mm",
        "start: q1 = 0, forearm horizontal, q2 solved for Hp_xx = 13.42 kg (q0 = [0, 50.08, -140.08] deg)",
    ]
    wall_time = sum(w for _, w in runs.values())
    return ScenarioRun("impedance-wall", results, metrics, notes, _wall_figures, wall_time)


# ------------------------------------------------------------------------------ impedance-step


def _step_metrics(result: SimulationResult, force: float) -> tuple[float, float, float]:
    """``(overshoot [%], peak time [s], Hp_xx at the peak [kg])`` of the x displacement."""
    t_step = result.metadata["t_step"]
    x = (result.ee_position - result.ee_position[0]) @ PUSH_DIRECTION  # along the push, [m]
    response = step_response(result.t, x, t_step=t_step, y_initial=0.0, y_final=force / STIFFNESS[0])
    peak = int(np.searchsorted(result.t, t_step + response.peak_time))
    return response.overshoot, response.peak_time, float(result.telemetry["task_inertia"][peak, 0, 0])


def _linear_overshoot(configuration: np.ndarray, duration: float) -> tuple[float, np.ndarray, np.ndarray]:
    inertia = task_space_dynamics(load_puma("planar"), configuration, np.zeros(3)).inertia
    t = np.arange(0.0, duration + 0.5 * DT, DT)
    response = linear_impedance_step(inertia, DAMPING * np.eye(3), np.diag(STIFFNESS), SMALL_FORCE * PUSH_DIRECTION, t)
    x = response @ PUSH_DIRECTION
    overshoot = step_response(t, x, t_step=0.0, y_initial=0.0, y_final=SMALL_FORCE / STIFFNESS[0]).overshoot
    return overshoot, t, x / SMALL_FORCE  # displacement per newton


def _step_figures(run: ScenarioRun):
    responses = {}
    for label in ("planar_20N", "true_20N"):
        result = run.results[label]
        t_step = result.metadata["t_step"]
        after = result.t >= t_step
        responses[f"{label.replace('_20N', '')} plant, 20 N"] = (
            result.t[after] - t_step,
            1e3 * (result.ee_position[after] - result.ee_position[0]) @ PUSH_DIRECTION,
        )
    q0 = report_start_configuration()
    duration = float(responses["planar plant, 20 N"][0][-1])
    _, t, per_newton = _linear_overshoot(q0, duration)
    responses["linear model Hp(q0), 20 N"] = (t, 1e3 * WALL_FORCE * per_newton)
    mass = run.metrics["hp_xx_start_kg"]
    omega = math.sqrt(STIFFNESS[0] / mass)
    zeta = damping_ratio(DAMPING, STIFFNESS[0], mass)
    omega_d = omega * math.sqrt(1 - zeta * zeta)
    scalar = 1.0 - np.exp(-zeta * omega * t) * (
        np.cos(omega_d * t) + zeta / math.sqrt(1 - zeta * zeta) * np.sin(omega_d * t)
    )
    responses["scalar 2nd order, Hp_xx(q0)"] = (t, 1e3 * WALL_FORCE / STIFFNESS[0] * scalar)
    return {
        "fig27_impedance_step_overshoot": step_comparison_figure(
            responses,
            "Impedance control: 20 N step along -x, displacement along the push",
            final=1e3 * WALL_FORCE / STIFFNESS[0],
            ylabel="displacement [mm]",
        )
    }


@scenario(
    "impedance-step", "task-space impedance, 20 N force step: overshoot vs the second-order prediction (report Fig. 27)"
)
def impedance_step(quick: bool = False) -> ScenarioRun:
    runs = {
        "planar_20N": run_impedance_step("planar", WALL_FORCE, quick=quick),
        "true_20N": run_impedance_step("true", WALL_FORCE, quick=quick),
        "planar_2N": run_impedance_step("planar", SMALL_FORCE, quick=quick),
        "true_2N": run_impedance_step("true", SMALL_FORCE, quick=quick),
        "linear_check_pose_planar_2N": run_impedance_step(
            "planar", SMALL_FORCE, configuration=LINEAR_CHECK_CONFIGURATION, quick=quick
        ),
    }
    results = {label: result for label, (result, _) in runs.items()}
    q0 = report_start_configuration()
    model = load_puma("planar")
    mass = float(task_space_dynamics(model, q0, np.zeros(3)).inertia[0, 0])
    zeta = damping_ratio(DAMPING, STIFFNESS[0], mass)
    duration = 5.0
    linear_report_pose, _, _ = _linear_overshoot(q0, duration)
    linear_check_pose, _, _ = _linear_overshoot(LINEAR_CHECK_CONFIGURATION, duration)
    metrics: dict[str, float] = {
        "hp_xx_start_kg": mass,
        "damping_ratio_scalar": zeta,
        "overshoot_scalar_prediction_percent": second_order_overshoot(zeta),
        "overshoot_linear_coupled_percent": linear_report_pose,
    }
    for label, result in results.items():
        force = WALL_FORCE if label.endswith("20N") else SMALL_FORCE
        overshoot, peak_time, hp_peak = _step_metrics(result, force)
        metrics[f"overshoot_{label}_percent"] = overshoot
        metrics[f"peak_time_{label}_s"] = peak_time
        metrics[f"hp_xx_at_peak_{label}_kg"] = hp_peak
    metrics["overshoot_linear_coupled_check_pose_percent"] = linear_check_pose
    metrics["hp_xx_check_pose_kg"] = float(
        task_space_dynamics(model, LINEAR_CHECK_CONFIGURATION, np.zeros(3)).inertia[0, 0]
    )
    metrics["static_displacement_planar_20N_mm"] = float(1e3 * _final(results["planar_20N"]) @ PUSH_DIRECTION)
    metrics["static_displacement_true_20N_mm"] = float(1e3 * _final(results["true_20N"]) @ PUSH_DIRECTION)
    m = metrics
    report = REPORT_VALUES
    zeta_peak = damping_ratio(DAMPING, STIFFNESS[0], m["hp_xx_at_peak_planar_20N_kg"])
    notes = [
        f"report: zeta {report['damping_ratio']}, overshoot {report['overshoot_predicted_percent']} % predicted, "
        f"{report['overshoot_planar_percent']} % planar, {report['overshoot_true_percent']} % true; ours: zeta "
        f"{zeta:.4f}, {m['overshoot_scalar_prediction_percent']:.2f} % predicted (the report's own zeta gives "
        f"5.30 %, not 5.13 %), {m['overshoot_planar_20N_percent']:.2f} % planar, "
        f"{m['overshoot_true_20N_percent']:.2f} % true",
        f"the coupled linear model Hp(q0) gives {linear_report_pose:.2f} %: Hp's off-diagonal terms barely matter "
        f"along x here; Hp's change along the path does: Hp_xx falls from {mass:.2f} kg to "
        f"{m['hp_xx_at_peak_planar_20N_kg']:.2f} kg at the 20 N peak (the elbow folds as the flange moves 0.2 m "
        f"toward the base), the local damping ratio rises to {zeta_peak:.2f}, and the falling Hp dissipates too "
        "(d/dt of p'^T Hp p' / 2 gains p'^T Hp' p' / 2 < 0): less overshoot",
        f"2 N step at the report's pose: {m['overshoot_planar_2N_percent']:.2f} % against the linear "
        f"{linear_report_pose:.2f} % (Hp_xx still falls to {m['hp_xx_at_peak_planar_2N_kg']:.2f} kg within 20 mm; "
        "the gap shrinks in proportion to the step); at a pose where Hp_xx is stationary along x (Hp_xx "
        f"{m['hp_xx_check_pose_kg']:.2f} kg): {m['overshoot_linear_check_pose_planar_2N_percent']:.3f} % simulated "
        f"vs {linear_check_pose:.3f} % linear: the closed loop the controller promises",
        "true vs planar plant: their inertias differ in the joint-1 terms (lateral COM offsets), i.e. for motion "
        "along y; a step along x at q1 = 0 barely moves joint 1, so the two plants overshoot alike; the report's "
        "9.48 % needs an in-plane inertia error that these variants do not have",
    ]
    wall_time = sum(w for _, w in runs.values())
    return ScenarioRun("impedance-step", results, metrics, notes, _step_figures, wall_time)
