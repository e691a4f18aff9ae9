"""Loaders: the PUMA 560 variants shipped with the package, and other arms from
example-robot-data."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from puma_control.errors import MissingDependencyError, ModelError, unknown_name
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.puma560_parameters import NAMED_CONFIGURATIONS, VARIANTS
from puma_control.model.puma_urdf import URDF_FILENAMES

WRIST_MODES = ("locked", "free")
"""``"locked"``: 3-DOF arm, joints 4-6 fixed at zero (the source report's arm);
``"free"``: the full 6-DOF arm."""

WRIST_JOINTS = ("joint4", "joint5", "joint6")


def urdf_directory() -> Path:
    """Folder that holds the PUMA 560 URDF files.

    In an installed wheel the files live in ``puma_control/urdf``; in a source checkout
    (editable install) they are the repository's top-level ``urdf/`` folder.
    """
    package_dir = Path(__file__).resolve().parent.parent
    for candidate in (package_dir / "urdf", package_dir.parent / "urdf"):
        if (candidate / URDF_FILENAMES["true"]).is_file():
            return candidate
    raise ModelError(f"the PUMA 560 URDF files are missing from {package_dir}; reinstall with `pip install puma-control`")


def puma_urdf_path(variant: str = "true") -> Path:
    """Path of the 6-DOF URDF file of a PUMA 560 variant (``"true"`` or ``"planar"``)."""
    if variant not in VARIANTS:
        raise unknown_name("variant", variant, VARIANTS)
    return urdf_directory() / URDF_FILENAMES[variant]


def load_puma(variant: str = "true", wrist: str = "locked") -> PinocchioModel:
    """Load the PUMA 560.

    Args:
        variant: ``"true"``: the real centre-of-mass positions; ``"planar"``: every COM moved
            into the plane of the forearm (the source report's controller model).
        wrist: ``"locked"``: 3-DOF arm with joints 4-6 locked at zero, their mass kept on
            link 3 (the source report's arm); ``"free"``: the 6-DOF arm.

    Returns:
        A model whose ``ee_frame`` is ``"ee"`` (the tool flange, DH frame 6) and whose
        ``named_configurations`` hold qz, qr, qs and qn (first three joints for 3-DOF).
    """
    path = puma_urdf_path(variant)
    if wrist not in WRIST_MODES:
        raise unknown_name("wrist mode", wrist, WRIST_MODES)
    locked = {joint: 0.0 for joint in WRIST_JOINTS} if wrist == "locked" else None
    dof = 3 if wrist == "locked" else 6
    # The bundled files are validated by the test suite; skip yourdfpy's parse at run time.
    model = PinocchioModel.from_urdf(
        path,
        locked_joints=locked,
        ee_frame="ee",
        name=f"puma560_{variant}_{dof}dof",
        validate=False,
        metadata={"robot": "puma560", "variant": variant, "wrist": wrist},
    )
    model.named_configurations = {key: np.array(value[:dof]) for key, value in NAMED_CONFIGURATIONS.items()}
    return model


def puma_configuration(name: str, dof: int = 3) -> np.ndarray:
    """A named PUMA configuration (qz, qr, qs, qn) in [rad], for the 3- or 6-DOF arm."""
    if name not in NAMED_CONFIGURATIONS:
        raise unknown_name("configuration", name, list(NAMED_CONFIGURATIONS))
    if dof not in (3, 6):
        raise ModelError(f"dof must be 3 (wrist locked) or 6, got {dof}")
    return np.array(NAMED_CONFIGURATIONS[name][:dof])


def load_example_robot(name: str, *, ee_frame: str | None = None, locked_joints: dict[str, float] | None = None) -> PinocchioModel:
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
        raise MissingDependencyError("example robots need `pip install example-robot-data-loaders`") from exc
    loaders = erd.robots_loader.ROBOTS
    if name not in loaders:
        raise unknown_name("example robot", name, sorted(loaders))
    loader = loaders[name]
    subpath = f"{loader.path}/{loader.urdf_subpath}/{loader.urdf_filename}"
    urdf = Path(erd.getModelPath(subpath)) / subpath
    if getattr(loader, "free_flyer", False):
        raise ModelError(f"{name!r} is a floating-base robot; only fixed-base arms are supported")
    return PinocchioModel.from_urdf(urdf, ee_frame=ee_frame, locked_joints=locked_joints, metadata={"robot": name})
