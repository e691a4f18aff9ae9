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

from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.environment import AppliedWrench, PrescribedForceWall, Ramp, Step
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import RobotModel
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.defaults import DT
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
    sqrt(1 - zeta^2))`` for ``zeta < 1``, else 0.

    Args:
        zeta: Damping ratio, dimensionless.
    """
    if zeta >= 1.0:
        return 0.0
    return 100.0 * math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def damping_ratio(damping: float, stiffness: float, mass: float) -> float:
    """``zeta = d / (2 sqrt(k m))``.

    Args:
        damping: d, in [N s/m].
        stiffness: k, in [N/m].
        mass: m, in [kg].
    """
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
    is the same in both variants there (they differ only in lateral COM offsets).

    Args:
        variant: The PUMA variant whose ``Hp_xx`` is matched.
    """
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
    """The report's impedance controller holding the flange where it starts."""
    return TaskSpaceImpedance(model, Constant(model.frame_position(q0)), np.diag(STIFFNESS), DAMPING)


def impedance_plant(variant: str | PinocchioModel, payload: float, payload_com: np.ndarray | None = None) -> RobotModel:
    """The PUMA ``variant`` with an unknown payload.

    Args:
        variant: ``"true"`` or ``"planar"``, or a plant model (the claims Monte Carlo's drawn plants).
        payload: Payload mass at the flange, in [kg] (0: none).
        payload_com: Its centre of mass in the flange frame, in [m], (3,) (default: the origin).
    """
    plant = load_puma(variant) if isinstance(variant, str) else variant
    if not payload:
        return plant
    return plant.with_payload(payload, com=np.zeros(3) if payload_com is None else payload_com)


def run_impedance_wall(
    plant_variant: str | PinocchioModel,
    *,
    payload: float = 0.0,
    payload_com: np.ndarray | None = None,
    quick: bool = False,
) -> tuple[SimulationResult, float]:
    """The moving-wall run: the wall's force ramps 0 -> 20 N over 2-6 s (0.5-2.5 s quick),
    10 s (6 s quick) in all.

    Args:
        plant_variant: ``"true"`` or ``"planar"`` plant, or a plant model; the controller uses
            the planar model.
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
    plant = impedance_plant(plant_variant, payload, payload_com)
    simulator = Simulator(plant, _controller(model, q0), dt=DT, environment=[wall])
    result, wall_time = timed(lambda: simulator.run(duration, q0=q0))
    return result, wall_time


def run_impedance_step(
    plant_variant: str | PinocchioModel, force: float, *, configuration: np.ndarray | None = None, quick: bool = False
) -> tuple[SimulationResult, float]:
    """A force step of ``force`` [N] along ``-x`` on the flange at 1 s (0.5 s quick), 6 s in
    all (3.5 s quick), from ``configuration`` (default: the report's start).

    Args:
        plant_variant: ``"true"`` or ``"planar"`` plant, or a plant model; the controller uses
            the planar model.
        force: The step's size, in [N].
        configuration: Start joint positions, in [rad], (3,).
        quick: Shortened run.

    Returns:
        ``(result, wall_time [s])``.
    """
    t_step, duration = (0.5, 3.5) if quick else (1.0, 6.0)
    q0 = report_start_configuration() if configuration is None else np.asarray(configuration, dtype=np.float64)
    disturbance = AppliedWrench(Step(t_step, np.zeros(3), force * PUSH_DIRECTION), name="step_force")
    simulator = Simulator(
        impedance_plant(plant_variant, 0.0), _controller(load_puma("planar"), q0), dt=DT, environment=[disturbance]
    )
    result, wall_time = timed(lambda: simulator.run(duration, q0=q0))
    result.metadata["t_step"] = t_step
    return result, wall_time


def final_displacement(result: SimulationResult, window: float = 0.5) -> np.ndarray:
    """Mean flange displacement from the start over the last ``window`` seconds, [m], (3,).

    Args:
        result: The run.
        window: Averaging window at the end, in [s].
    """
    tail = result.t >= result.t[-1] - window
    return result.ee_position[tail].mean(axis=0) - result.ee_position[0]
