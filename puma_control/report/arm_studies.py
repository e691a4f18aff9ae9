"""The any-arm studies: the same settings, stated as bandwidths and damping ratios
(:mod:`puma_control.controllers.gains`), run on every arm of the catalogue.

Studies (each on the arm's start pose, 1 kHz control and integration):

- ``computed_torque``: a 0.3 rad quintic move of every joint in 2 s, plant with masses and
  inertias perturbed by up to 20 %; ``Kp = w^2``, ``Kd = 2 w`` (w = 10 rad/s). Metric: joint
  tracking RMS [rad].
- ``adaptive``: the same move with the sliding adaptive law at its stable defaults
  (:func:`~puma_control.controllers.gains.sliding_adaptive_gains`), plant carrying an unknown
  payload of 10 % of the arm's mass at the flange. Metric: tracking RMS [rad].
- ``robust``: the same move with the sliding robust law (Λ = 10 /s, bound F = 20 rad/s^2,
  η = 1 rad/s^2) on the perturbed plant. Metric: tracking RMS [rad].
- ``impedance_hold``: impedance (``K = w^2 Hp(q0)``, w = 10 rad/s, critically damped) holding
  the flange where it starts for 10 s against gravity, with the null-space posture task.
  Metrics: largest flange error [m], largest joint drift [rad].
- ``impedance_wall``: the reference moves 30 mm along the horizontal push direction, into a
  fixed wall 10 mm ahead (``PenaltyWall``, critically damped for the arm's apparent mass).
  Metric: the contact force's error from ``n^T K (p_d - p)`` at the end, in [%].
- ``hybrid_force``: hybrid motion/force control pushing 10 N into a spring wall 10 mm ahead,
  ``kp = w^2``, ``kd = 2 w``, ``kf = 1`` and a force-loop damping ``kdf`` that critically damps
  the contact mode of the arm's apparent mass ``m``: ``kdf = 2 sqrt((1 + kf) k_e m)``.
  Metric: mean force error over the last 0.5 s [N].
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from puma_control.controllers import gains
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.hybrid_force import HybridForceMotion
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.controllers.posture import WithPosture
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.controllers.sliding_robust import SlidingRobust
from puma_control.environment import PenaltyWall, SpringWall
from puma_control.model.configuration import angles_of
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.defaults import DT as DEFAULT_DT
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant, MinimumJerk, Quintic

DT = DEFAULT_DT  # [s]
BANDWIDTH = 10.0  # [rad/s], every motion loop
MOVE = 0.3  # [rad], every joint
MOVE_DURATION = 2.0  # [s]
PERTURBATION = 0.2
PAYLOAD_FRACTION = 0.1
HOLD_DURATION = 10.0  # [s]
WALL_GAP = 0.01  # [m]
WALL_TRAVEL = 0.03  # [m]
DESIRED_FORCE = 10.0  # [N]
FORCE_GAIN = 1.0
SPRING_WALL_STIFFNESS = 1.0e4  # [N/m], the environment's default contact stiffness

STUDIES = ("computed_torque", "adaptive", "robust", "impedance_hold", "impedance_wall", "hybrid_force")
"""The any-arm studies, in table order."""


def _start(model: PinocchioModel) -> np.ndarray:
    return model.named_configurations["start"]


def _joint_move(model: PinocchioModel, quick: bool) -> tuple[Quintic, float]:
    theta0 = angles_of(model, _start(model))
    return Quintic(theta0, theta0 + MOVE, MOVE_DURATION), (1.0 if quick else MOVE_DURATION + 1.0)


def _tracking(plant: PinocchioModel, controller, model: PinocchioModel, duration: float) -> dict[str, float]:
    """The joint tracking RMS [rad] of ``controller`` on ``plant`` from the arm's start."""
    result = Simulator(plant, controller, dt=DT).run(duration, q0=_start(model))
    return {"tracking_rms_rad": float(np.sqrt(np.mean(result.telemetry["q_error"] ** 2)))}


def computed_torque(model: PinocchioModel, quick: bool = False) -> dict[str, float]:
    """Joint tracking with computed torque on a 20 % perturbed plant.

    Args:
        model: The arm (controller model); the plant is its perturbed copy.
        quick: Run 1 s instead of 3 s.
    """
    reference, duration = _joint_move(model, quick)
    k = gains.computed_torque_gains(BANDWIDTH, 1.0, model.nv)
    controller = ComputedTorque(model, reference, k.stiffness, k.damping)
    return _tracking(model.perturbed(PERTURBATION, seed=1), controller, model, duration)


def adaptive(model: PinocchioModel, quick: bool = False) -> dict[str, float]:
    """Joint tracking with sliding adaptive control and an unknown payload.

    Args:
        model: The arm (controller model).
        quick: Run 1 s instead of 3 s.
    """
    reference, duration = _joint_move(model, quick)
    chosen = gains.sliding_adaptive_gains(model, reference, DT)
    plant = model.with_payload(PAYLOAD_FRACTION * float(model.body_masses.sum()))
    return _tracking(plant, SlidingAdaptive(model, reference, **chosen), model, duration)


def robust(model: PinocchioModel, quick: bool = False) -> dict[str, float]:
    """Joint tracking with sliding robust control on a 20 % perturbed plant.

    Args:
        model: The arm (controller model).
        quick: Run 1 s instead of 3 s.
    """
    reference, duration = _joint_move(model, quick)
    controller = SlidingRobust(model, reference, 20.0, lam=BANDWIDTH, eta=1.0)
    return _tracking(model.perturbed(PERTURBATION, seed=1), controller, model, duration)


def _impedance(model: PinocchioModel, reference) -> tuple[WithPosture, np.ndarray]:
    """Impedance with transferred gains and the posture task, and its stiffness K [N/m]."""
    k = gains.task_gains(model, _start(model), BANDWIDTH, 1.0)
    return WithPosture(TaskSpaceImpedance(model, reference, k.stiffness, k.damping)), k.stiffness


def impedance_hold(model: PinocchioModel, quick: bool = False) -> dict[str, float]:
    """Impedance holding the flange against gravity, with the posture task.

    Args:
        model: The arm (controller model and plant).
        quick: Run 1 s instead of 10 s.
    """
    q0 = _start(model)
    p0 = model.frame_position(q0)
    controller, _ = _impedance(model, Constant(p0))
    result = Simulator(model, controller, dt=DT).run(1.0 if quick else HOLD_DURATION, q0=q0)
    drift = np.array([np.abs(model.difference(q0, q)).max() for q in result.q]).max()
    return {
        "flange_error_m": float(np.linalg.norm(result.ee_position - p0, axis=1).max()),
        "joint_drift_rad": float(drift),
    }


def push_direction(model: PinocchioModel) -> np.ndarray:
    """Horizontal unit vector from the base toward the flange at the start pose (the direction
    the wall studies push), world axes, (3,).

    Args:
        model: The arm.
    """
    p0 = model.frame_position(_start(model))
    horizontal = np.array([p0[0], p0[1], 0.0])
    length = float(np.linalg.norm(horizontal))
    return horizontal / length if length > 1e-3 else np.array([1.0, 0.0, 0.0])


def impedance_wall(model: PinocchioModel, quick: bool = False) -> dict[str, float]:
    """Impedance pressing into a fixed wall; the force should settle at ``n^T K (p_d - p)``.

    Args:
        model: The arm (controller model and plant).
        quick: Run 2 s instead of 4 s.
    """
    q0, n = _start(model), push_direction(model)
    p0 = model.frame_position(q0)
    wall = PenaltyWall(p0 + WALL_GAP * n, -n, ee_mass=gains.apparent_mass(model, q0, n))
    controller, stiffness = _impedance(model, MinimumJerk(p0, p0 + WALL_TRAVEL * n, 1.0))
    result = Simulator(model, controller, dt=DT, environment=[wall]).run(2.0 if quick else 4.0, q0=q0)
    expected = float(n @ stiffness @ (p0 + WALL_TRAVEL * n - result.ee_position[-1]))
    measured = float(result.contact_force[-1] @ n)
    return {"wall_force_N": measured, "wall_force_error_percent": 100.0 * abs(measured - expected) / expected}


def _constraint_rotation(n: np.ndarray) -> np.ndarray:
    """A rotation whose third column (the force-controlled axis) is ``n``."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, n)
    x /= np.linalg.norm(x)
    return np.column_stack((x, np.cross(n, x), n))


def hybrid_force(model: PinocchioModel, quick: bool = False) -> dict[str, float]:
    """Hybrid motion/force control pushing into a spring wall.

    Args:
        model: The arm (controller model and plant).
        quick: Run 2 s instead of 4 s.
    """
    q0, n = _start(model), push_direction(model)
    p0 = model.frame_position(q0)
    mass = gains.apparent_mass(model, q0, n)
    kdf = 2.0 * np.sqrt((1.0 + FORCE_GAIN) * SPRING_WALL_STIFFNESS * mass)
    wall = SpringWall(p0 + WALL_GAP * n, -n, stiffness=SPRING_WALL_STIFFNESS)
    inner = HybridForceMotion(
        model,
        MinimumJerk(p0, p0 + 2 * WALL_GAP * n, 1.0),
        DESIRED_FORCE,
        position_selection=(1.0, 1.0, 0.0),
        force_selection=(0.0, 0.0, 1.0),
        rotation=_constraint_rotation(n),
        kp=BANDWIDTH**2,
        kd=2.0 * BANDWIDTH,
        kf=FORCE_GAIN,
        kdf=kdf,
        force_direction=n,
    )
    duration = 2.0 if quick else 4.0
    result = Simulator(model, WithPosture(inner), dt=DT, environment=[wall]).run(duration, q0=q0)
    last = result.t >= duration - 0.5
    return {"force_error_N": float(np.mean(DESIRED_FORCE - result.contact_force[last] @ n))}


RUNNERS: dict[str, Callable[..., dict[str, float]]] = {
    "computed_torque": computed_torque,
    "adaptive": adaptive,
    "robust": robust,
    "impedance_hold": impedance_hold,
    "impedance_wall": impedance_wall,
    "hybrid_force": hybrid_force,
}
