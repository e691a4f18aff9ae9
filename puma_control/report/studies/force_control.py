"""The force-control studies' shared setup (the parallel study, report Figs. 29-32, is in
:mod:`puma_control.report.studies.parallel_force`; the hybrid one in
:mod:`puma_control.report.studies.hybrid_force`):

- start :data:`FORCE_START_CONFIGURATION` ``[0, 65, -155] deg``: arm in the x-z plane facing
  +x, forearm horizontal, flange at ``(0.614, -0.150, 1.043)`` m, ``Hp_xx = 10.5`` kg, well
  away from the stretched-arm singularity along the whole motion (smallest singular value of
  J above 0.15 m/rad);
- a :class:`~puma_control.environment.SpringWall` (1 kg wall body on a 1000 N/m, 10 N s/m
  spring-damper to ground, contact stiffness 1e4 N/m, the environment package's defaults)
  whose surface rests 50 mm in front of the flange, normal ``-x``, sliding along x;
- a minimum-jerk position reference along ``+x`` over 1.5 s to 30 mm beyond the wall's rest
  surface: the flange hits the wall at about 0.85 s; the tool pushes along ``+x``.

The controller uses the planar-COM model; the plant is the true-COM PUMA, and the planar
plant is run too.

``parallel-force``: :class:`~puma_control.controllers.parallel_force.ParallelForceMotion`
with the report's ``Hm = 20 I`` [kg], ``D = 50 I`` [N s/m], ``K = 500 I`` [N/m],
``K_V = 95 I`` [N s/m], ``K_A = 20 I`` [N s^2/m]; desired contact force 0 N, then 25 N from
2 s, 15 N from 6 s and 0 N from 10 s (14 s in all).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from puma_control.environment import SpringWall
from puma_control.model.kinematics import joint_path
from puma_control.report.defaults import DT as DEFAULT_DT
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.trajectories import MinimumJerk

FORCE_START_CONFIGURATION = np.radians([0.0, 65.0, -155.0])
"""Start of the force-control studies, in [rad]."""
WALL_GAP = 0.05
"""Distance from the flange's start to the wall's rest surface along +x, in [m]."""
REFERENCE_TRAVEL = 0.08
"""Length of the reference motion along +x, in [m]: it ends 30 mm inside the wall's rest surface."""
APPROACH_DURATION = 1.5
"""Duration of the reference motion, in [s]."""
PUSH_DIRECTION = np.array([1.0, 0.0, 0.0])
"""Direction the tool pushes into the wall (minus the wall's outward normal)."""
DT = DEFAULT_DT
"""Integration step and control period, in [s] (:data:`puma_control.report.defaults.DT`)."""

PARALLEL_GAINS = {"inertia": 20.0, "damping": 50.0, "stiffness": 500.0, "filter_inertia": 20.0, "filter_damping": 95.0}
"""The report's Hm [kg], D [N s/m], K [N/m], K_A [N s^2/m], K_V [N s/m] (times I)."""
FORCE_LEVELS = (25.0, 15.0, 0.0)
"""Desired contact force from each step time on, in [N] (0 N before the first)."""
STEP_TIMES = (2.0, 6.0, 10.0)
"""Times of the desired-force steps, in [s]."""
PARALLEL_DURATION = 14.0
"""Length of the parallel run, in [s]."""
QUICK_STEP_TIMES = (1.5, 4.5, 7.5)
"""Step times of a quick parallel run, in [s]."""
QUICK_PARALLEL_DURATION = 10.5
"""Length of a quick parallel run, in [s]."""

REPORT_SETTLING_S = 2.0
"""The report: "the settling time for force tracking is just over 2 seconds for all transients"."""


@dataclass(frozen=True)
class ForceStudySetup:
    """The geometry of the force-control studies.

    Attributes:
        q0: Start joint positions, in [rad], (3,).
        p0: Start flange position, world, in [m], (3,).
        wall_point: A point of the wall's rest surface, world, in [m], (3,).
        reference: The position reference ``p_d(t)`` along +x.
    """

    q0: np.ndarray
    p0: np.ndarray
    wall_point: np.ndarray
    reference: MinimumJerk

    @property
    def wall_normal(self) -> np.ndarray:
        """The wall's outward normal (toward the robot), world axes."""
        return -PUSH_DIRECTION

    def wall(self, *, undamped_ground: bool = False) -> SpringWall:
        """A fresh wall body (its state lives in the simulator): the environment package's
        default spring wall, or the same wall without its ground damper.

        Args:
            undamped_ground: Leave out the ground damper (a lightly damped environment).
        """
        if undamped_ground:
            return SpringWall(self.wall_point, self.wall_normal, ground_damping=0.0)
        return SpringWall(self.wall_point, self.wall_normal)


def force_study_setup() -> ForceStudySetup:
    """The shared start, wall and reference of the force-control studies."""
    model = load_puma("planar")
    q0 = FORCE_START_CONFIGURATION.copy()
    p0 = model.frame_position(q0)
    reference = MinimumJerk(p0, p0 + REFERENCE_TRAVEL * PUSH_DIRECTION, APPROACH_DURATION)
    return ForceStudySetup(q0, p0, p0 + WALL_GAP * PUSH_DIRECTION, reference)


def desired_joint_path(result: SimulationResult, q0: np.ndarray) -> np.ndarray:
    """Inverse kinematics of the controller's position reference ``p_desired`` (telemetry),
    warm-started from ``q0``, in [rad], shape (N, 3): the "desired joint positions" of a
    task-space reference.

    Args:
        result: A run whose telemetry holds ``p_desired``.
        q0: Warm start, in [rad], (3,).
    """
    path, start = (
        np.ascontiguousarray(result.telemetry["p_desired"], dtype=np.float64),
        np.asarray(q0, dtype=np.float64),
    )
    return _joint_path_of(path.tobytes(), path.shape, start.tobytes()).copy()


@lru_cache(maxsize=4)
def _joint_path_of(path: bytes, shape: tuple[int, ...], q0: bytes) -> np.ndarray:
    """:func:`joint_path` on the planar model, kept by the bytes of its inputs: the true and
    planar runs share their reference, so the second run and the figures reuse it."""
    positions = np.frombuffer(path, dtype=np.float64).reshape(shape)
    return joint_path(load_puma("planar"), positions, np.frombuffer(q0, dtype=np.float64))
