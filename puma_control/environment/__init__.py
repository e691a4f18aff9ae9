"""Environment: contact and disturbance models that push on the end-effector."""

from puma_control.environment.base import EndEffectorState, Environment, EnvironmentElement

__all__ = ["EndEffectorState", "Environment", "EnvironmentElement"]
