"""Every controller family with the source report's settings, as zero-argument makers: the
one place where ``benchmarks/bench_controllers.py`` and ``tests/golden_runs.py`` (and anyone
who wants "the report's controller") build them.

Joint space: computed torque (Kp = 100, Kd = 20), sliding adaptive (K = 10, lambda = 10,
P = 1000; all 30 parameters or the base parameters), sliding robust (lambda = 50, eta = 1;
constant F = [80, 75, 350] rad/s^2 or the state-varying bound of 200 N per end-effector axis).
Task space, along ``push`` (the direction the tool pushes into the environment): impedance
(K = diag(100, 1000, 1000) N/m, D = 50 N s/m), parallel force/motion (25 N; Hm = 20 kg,
D = 50 N s/m, K = 500 N/m; filter K_A = 20 kg, K_V = 95 N s/m) and hybrid force/motion (25 N,
Kp = 500 1/s^2, Kd = 50 1/s, force gains as given).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from puma_control.controllers.base import Controller
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.hybrid_force import HybridForceMotion
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.controllers.sliding_robust import SlidingRobust
from puma_control.model.disturbance_bound import EndEffectorForceBound
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory

CONSTANT_BOUND = (80.0, 75.0, 350.0)
"""The robust controller's constant disturbance bound F, in [rad/s^2] (about the 3-DOF PUMA's
bound for 200 N per end-effector axis, ``puma-control run robust-bound``)."""
FORCE_BOUND_N = 200.0
"""The state-varying bound's force per end-effector axis, in [N]."""
DESIRED_FORCE_N = 25.0
"""The force controllers' desired contact force, in [N]."""
HYBRID_ROTATION = ((0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
"""The hybrid controller's constraint frame in world axes (its z along -x of the world)."""

Makers = dict[str, Callable[[], Controller]]


def joint_space_controllers(model: RobotModel, reference: Trajectory) -> Makers:
    """The joint-space families, name -> maker.

    Args:
        model: The controller's model (3-DOF for the robust controllers' constant bound).
        reference: Joint trajectory, in [rad].
    """
    return {
        "computed_torque": lambda: ComputedTorque(model, reference, kp=100.0, kd=20.0),
        "sliding_adaptive (30 parameters)": lambda: SlidingAdaptive(
            model, reference, k=10.0, lam=10.0, adaptation_gain=1000.0
        ),
        "sliding_adaptive (base parameters)": lambda: SlidingAdaptive(
            model, reference, k=10.0, lam=10.0, adaptation_gain=1000.0, base_parameters=True
        ),
        "sliding_robust (constant F)": lambda: SlidingRobust(
            model, reference, np.array(CONSTANT_BOUND), lam=50.0, eta=1.0
        ),
        "sliding_robust (state-varying F)": lambda: SlidingRobust(
            model, reference, EndEffectorForceBound(model, FORCE_BOUND_N), lam=50.0, eta=1.0
        ),
    }


def task_space_controllers(
    model: RobotModel, reference: Trajectory, push: object, *, kf: float = 30.0, kdf: float = 100.0, ki: float = 0.0
) -> Makers:
    """The task-space families, name -> maker.

    Args:
        model: The controller's model.
        reference: Flange position trajectory, world axes, in [m].
        push: Direction of the desired contact force (unit vector, world axes), shape (3,).
        kf: Hybrid force gain, dimensionless.
        kdf: Hybrid force-loop damping, in [N s/m].
        ki: Hybrid integral force gain, in [1/s].
    """
    direction = np.asarray(push, dtype=np.float64)
    return {
        "impedance": lambda: TaskSpaceImpedance(model, reference, stiffness=[100.0, 1000.0, 1000.0], damping=50.0),
        "parallel_force": lambda: ParallelForceMotion(
            model,
            reference,
            DESIRED_FORCE_N,
            inertia=20.0,
            damping=50.0,
            stiffness=500.0,
            filter_inertia=20.0,
            filter_damping=95.0,
            force_direction=direction,
        ),
        "hybrid_force": lambda: HybridForceMotion(
            model,
            reference,
            DESIRED_FORCE_N,
            position_selection=[1, 1, 0],
            force_selection=[0, 0, 1],
            rotation=HYBRID_ROTATION,
            kp=500.0,
            kd=50.0,
            kf=kf,
            kdf=kdf,
            ki=ki,
            force_direction=direction,
        ),
    }
