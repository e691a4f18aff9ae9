"""Robots of the core: the PUMA 560 (parameters, URDF generator, loader) and the arms of
example-robot-data."""

from puma_control.robots.example_robots import load_example_robot
from puma_control.robots.puma560 import (
    load_puma,
    puma_armature,
    puma_configuration,
    puma_friction,
    puma_urdf_path,
    urdf_directory,
)

__all__ = [
    "load_example_robot",
    "load_puma",
    "puma_armature",
    "puma_configuration",
    "puma_friction",
    "puma_urdf_path",
    "urdf_directory",
]
