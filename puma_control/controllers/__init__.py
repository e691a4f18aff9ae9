"""Controllers (one module per family) and the task-space dynamics they build on."""

from puma_control.controllers.base import Controller, Measurement, gain_matrix
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.task_space import TaskSpaceDynamics, task_space_dynamics

__all__ = ["ComputedTorque", "Controller", "Measurement", "TaskSpaceDynamics", "gain_matrix", "task_space_dynamics"]
