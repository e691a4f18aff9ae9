"""Controllers: the discrete-time controller contract and one module per family.

Model computations the controllers build on (task-space dynamics, disturbance bounds, base
parameters, inverse kinematics) live in :mod:`puma_control.model`; post-run statistics in
:mod:`puma_control.analysis`.
"""

from puma_control.controllers.base import Controller, Measurement, gain_matrix
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.hybrid_force import HybridForceMotion, selection_projectors
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.controllers.sliding_adaptive import SlidingAdaptive, slotine_li_regressor
from puma_control.controllers.sliding_robust import SlidingRobust
from puma_control.controllers.task_space_base import TaskSpaceBase, force_reference

__all__ = [
    "ComputedTorque",
    "Controller",
    "HybridForceMotion",
    "Measurement",
    "ParallelForceMotion",
    "SlidingAdaptive",
    "SlidingRobust",
    "TaskSpaceBase",
    "TaskSpaceImpedance",
    "force_reference",
    "gain_matrix",
    "selection_projectors",
    "slotine_li_regressor",
]
