"""Controllers and the task-space dynamics they build on."""

from puma_control.controllers.task_space import TaskSpaceDynamics, task_space_dynamics

__all__ = ["TaskSpaceDynamics", "task_space_dynamics"]
