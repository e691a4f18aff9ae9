"""Controllers (one module per family) and the task-space dynamics they build on."""

from puma_control.controllers.base import Controller, Measurement, gain_matrix
from puma_control.controllers.base_parameters import BaseParameters, base_parameters
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.hybrid_force import HybridForceMotion, selection_projectors
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.controllers.disturbance_bound import BoundGrid, BoundMaximum, EndEffectorForceBound, bound_on_grid, maximum_bound
from puma_control.controllers.sliding_adaptive import SlidingAdaptive, slotine_li_regressor
from puma_control.controllers.sliding_robust import BoundaryLayerStatistics, SlidingRobust, boundary_layer_statistics
from puma_control.controllers.task_space import TaskSpaceDynamics, task_space_dynamics
from puma_control.controllers.task_space_control import TaskSpaceBase, force_reference, joint_path, position_inverse_kinematics

__all__ = [
    "BaseParameters",
    "BoundGrid",
    "BoundMaximum",
    "BoundaryLayerStatistics",
    "ComputedTorque",
    "Controller",
    "EndEffectorForceBound",
    "HybridForceMotion",
    "Measurement",
    "ParallelForceMotion",
    "SlidingAdaptive",
    "SlidingRobust",
    "TaskSpaceBase",
    "TaskSpaceDynamics",
    "TaskSpaceImpedance",
    "base_parameters",
    "bound_on_grid",
    "boundary_layer_statistics",
    "force_reference",
    "gain_matrix",
    "joint_path",
    "maximum_bound",
    "position_inverse_kinematics",
    "selection_projectors",
    "slotine_li_regressor",
    "task_space_dynamics",
]
