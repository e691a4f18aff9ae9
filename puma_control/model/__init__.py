"""Robot models: the ``RobotModel`` protocol, its Pinocchio implementation, and what is
computed from a model: task-space dynamics, inverse kinematics, base (identifiable)
parameters and disturbance bounds.

Robots to load (the PUMA 560, example-robot-data arms) live in :mod:`puma_control.robots`.
"""

from puma_control.model.base_parameters import BaseParameters, base_parameters
from puma_control.model.disturbance_bound import (
    BoundGrid,
    BoundMaximum,
    EndEffectorForceBound,
    bound_on_grid,
    maximum_bound,
)
from puma_control.model.kinematics import joint_path, position_inverse_kinematics
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import RobotModel
from puma_control.model.task_space import TaskSpaceDynamics, task_space_dynamics

__all__ = [
    "BaseParameters",
    "BoundGrid",
    "BoundMaximum",
    "EndEffectorForceBound",
    "PinocchioModel",
    "RobotModel",
    "TaskSpaceDynamics",
    "base_parameters",
    "bound_on_grid",
    "joint_path",
    "maximum_bound",
    "position_inverse_kinematics",
    "task_space_dynamics",
]
