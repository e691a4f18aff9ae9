"""puma-control: model-based control of robot arms on Pinocchio, starting with the PUMA 560.

Quick start::

    from puma_control import load_puma
    plant = load_puma(variant="true")    # 3-DOF PUMA 560, wrist locked, real COM positions
    model = load_puma(variant="planar")  # what a controller believes
    H = model.mass_matrix(model.named_configurations["qn"])
"""

from importlib.metadata import PackageNotFoundError, version

from puma_control.errors import PumaControlError
from puma_control.model import PinocchioModel, RobotModel
from puma_control.robots import load_example_robot, load_puma, puma_configuration
from puma_control.simulation.native import native_available, native_status

try:
    __version__ = version("puma-control")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = [
    "PinocchioModel",
    "PumaControlError",
    "RobotModel",
    "__version__",
    "load_example_robot",
    "native_available",
    "native_status",
    "load_puma",
    "puma_configuration",
]
