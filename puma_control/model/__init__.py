"""Robot models: the ``RobotModel`` protocol, its Pinocchio implementation, and loaders."""

from puma_control.model.loaders import load_example_robot, load_puma, puma_configuration, puma_urdf_path, urdf_directory
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import RobotModel

__all__ = [
    "PinocchioModel",
    "RobotModel",
    "load_example_robot",
    "load_puma",
    "puma_configuration",
    "puma_urdf_path",
    "urdf_directory",
]
