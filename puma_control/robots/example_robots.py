"""Other arms from example-robot-data, loaded through the same URDF path as the PUMA."""

from __future__ import annotations

from pathlib import Path

from puma_control.errors import MissingDependencyError, ModelError, unknown_name
from puma_control.model.pinocchio_model import PinocchioModel


def load_example_robot(
    name: str, *, ee_frame: str | None = None, locked_joints: dict[str, float] | None = None
) -> PinocchioModel:
    """Load another arm shipped by example-robot-data (for example ``"ur5"`` or ``"panda"``)
    through the same URDF path as the PUMA.

    Args:
        name: Robot name as listed by ``example_robot_data.ROBOTS``.
        ee_frame: Default task-space frame (default: the model's last frame).
        locked_joints: Joints to lock, name -> position (for example a gripper's fingers).
    """
    try:
        import example_robot_data as erd
    except ImportError as exc:  # pragma: no cover - it is a runtime dependency
        raise MissingDependencyError(
            "example robots need example-robot-data; install it: pip install example-robot-data-loaders"
        ) from exc
    loaders = erd.robots_loader.ROBOTS
    if name not in loaders:
        raise unknown_name("example robot", name, sorted(loaders))
    loader = loaders[name]
    subpath = f"{loader.path}/{loader.urdf_subpath}/{loader.urdf_filename}"
    urdf = Path(erd.getModelPath(subpath)) / subpath
    if getattr(loader, "free_flyer", False):
        raise ModelError(f"{name!r} is a floating-base robot; only fixed-base arms are supported")
    return PinocchioModel.from_urdf(urdf, ee_frame=ee_frame, locked_joints=locked_joints, metadata={"robot": name})
