"""The PUMA 560 as a robot of the core: the URDF variants shipped with the package, their
loader, named configurations and drive-train effects (friction, armature)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from puma_control.errors import ModelError, unknown_name
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.robots.puma560_parameters import DRIVE_TRAIN, NAMED_CONFIGURATIONS, VARIANTS
from puma_control.robots.puma_urdf import URDF_FILENAMES
from puma_control.simulation.plant_effects import JointFriction
from puma_control.validation import as_positive_scalar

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
    raise ModelError(
        f"the PUMA 560 URDF files are missing from {package_dir}; reinstall with `pip install puma-control`"
    )


def puma_urdf_path(variant: str = "true") -> Path:
    """Path of the 6-DOF URDF file of a PUMA 560 variant (``"true"`` or ``"planar"``).

    Args:
        variant: ``"true"`` (real COM positions) or ``"planar"`` (COMs in one plane).
    """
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
    """A named PUMA configuration (qz, qr, qs, qn) in [rad], for the 3- or 6-DOF arm.

    Args:
        name: Configuration name: ``"qz"``, ``"qr"``, ``"qs"`` or ``"qn"``.
        dof: 3 (wrist locked: the first three angles) or 6.
    """
    if name not in NAMED_CONFIGURATIONS:
        raise unknown_name("configuration", name, list(NAMED_CONFIGURATIONS))
    if dof not in (3, 6):
        raise ModelError(f"dof must be 3 (wrist locked) or 6, got {dof}; pass 3 or 6")
    return np.array(NAMED_CONFIGURATIONS[name][:dof])


def puma_friction(nv: int = 3, smoothing: float = 1e-3) -> JointFriction:
    """Link-side friction of the PUMA 560's first ``nv`` joints from the drive-train table:
    viscous ``G^2 B``, Coulomb ``|G| Tc``.

    Args:
        nv: Number of joints, from joint 1 (3 or 6).
        smoothing: Velocity scale of the smoothed Coulomb sign, in [rad/s], > 0.
    """
    rows = DRIVE_TRAIN[:nv]
    return JointFriction(
        viscous=np.array([r.link_viscous for r in rows]),
        coulomb_positive=np.array([r.link_coulomb[0] for r in rows]),
        coulomb_negative=np.array([r.link_coulomb[1] for r in rows]),
        smoothing=as_positive_scalar(smoothing, "smoothing"),
    )


def puma_armature(nv: int = 3) -> np.ndarray:
    """Reflected rotor inertia ``G^2 Jm`` of the PUMA 560's first ``nv`` joints, in [kg m^2].

    Args:
        nv: Number of joints, from joint 1 (3 or 6).
    """
    return np.array([row.armature for row in DRIVE_TRAIN[:nv]])
