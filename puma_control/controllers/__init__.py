"""Controllers (one module per family) and the task-space dynamics they build on."""

from puma_control.controllers.base import Controller, Measurement, gain_matrix
from puma_control.controllers.base_parameters import BaseParameters, base_parameters
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.disturbance_bound import BoundGrid, BoundMaximum, EndEffectorForceBound, bound_on_grid, maximum_bound
from puma_control.controllers.sliding_adaptive import SlidingAdaptive, slotine_li_regressor
from puma_control.controllers.sliding_robust import BoundaryLayerStatistics, SlidingRobust, boundary_layer_statistics
from puma_control.controllers.task_space import TaskSpaceDynamics, task_space_dynamics

__all__ = [
    "BaseParameters",
    "BoundGrid",
    "BoundMaximum",
    "BoundaryLayerStatistics",
    "ComputedTorque",
    "Controller",
    "EndEffectorForceBound",
    "Measurement",
    "SlidingAdaptive",
    "SlidingRobust",
    "TaskSpaceDynamics",
    "base_parameters",
    "bound_on_grid",
    "boundary_layer_statistics",
    "gain_matrix",
    "maximum_bound",
    "slotine_li_regressor",
    "task_space_dynamics",
]
