"""URDF input and output with yourdfpy: validation before Pinocchio parses a file, and writing
a model with changed inertial parameters back out as URDF."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from puma_control.errors import UnsupportedOperationError, URDFError, URDFFileNotFoundError

if TYPE_CHECKING:
    from puma_control.model.pinocchio_model import PinocchioModel


def check_urdf_file(path: str | Path) -> Path:
    """Check that ``path`` is an existing, well-formed and valid URDF file.

    yourdfpy parses the XML and checks the URDF structure (required attributes, joint types,
    references between links and joints) so that a bad file fails here with a readable
    message instead of deep inside Pinocchio.

    Raises:
        URDFFileNotFoundError: The file does not exist.
        URDFError: The XML is malformed or the URDF is invalid.
    """
    file = Path(path)
    if not file.is_file():
        raise URDFFileNotFoundError(
            f"URDF file not found: {file} (check the path; relative paths start at {Path.cwd()})"
        )
    import yourdfpy

    try:
        urdf = yourdfpy.URDF.load(str(file), build_scene_graph=False, load_meshes=False)
    except Exception as exc:  # lxml and yourdfpy raise many types; all mean "bad file"
        raise URDFError(f"cannot parse URDF file {file}: {exc}") from exc
    problems: list[str] = []

    def collect(errors: list) -> bool:
        problems.extend(str(error) for error in errors)
        return not errors

    if not urdf.validate(validation_fn=collect):
        raise URDFError(f"invalid URDF file {file}: " + "; ".join(problems))
    return file


def write_model_urdf(model: PinocchioModel, path: str | Path) -> Path:
    """Write ``model`` as URDF: its source file with every body's inertial replaced by the
    model's current inertial parameters.

    Pinocchio lumps links attached by fixed joints into the moving body they hang on; this
    writes the lumped inertia on the moving joint's child link and removes the inertials of
    the lumped links, which gives back the same dynamics when the file is loaded again.

    Args:
        model: A model built from a URDF file without locked joints.
        path: Output file path.

    Raises:
        UnsupportedOperationError: The model has locked joints or no source URDF.
    """
    import yourdfpy

    source = model.metadata.get("urdf")
    if not source:
        raise UnsupportedOperationError("this model was not built from a URDF file, so there is no file to rewrite")
    if model.metadata.get("locked_joints"):
        raise UnsupportedOperationError(
            "a model with locked joints cannot be written as URDF: write the full model "
            "(for example load_puma(wrist='free').with_payload(...)) and lock the joints when loading it"
        )
    urdf = yourdfpy.URDF.load(str(source), build_scene_graph=False, load_meshes=False)
    links = {link.name: link for link in urdf.robot.links}
    pin_model = model.pinocchio_model
    body_links: dict[int, list[str]] = {}
    for frame in pin_model.frames:
        if str(frame.type) == "BODY" and frame.parentJoint > 0 and frame.name in links:
            body_links.setdefault(frame.parentJoint, []).append(frame.name)
    child_of_joint = {joint.name: joint.child for joint in urdf.robot.joints}
    for joint_id in range(1, pin_model.njoints):
        child = child_of_joint[pin_model.names[joint_id]]
        inertia = pin_model.inertias[joint_id]
        origin = np.eye(4)
        origin[:3, 3] = inertia.lever
        links[child].inertial = yourdfpy.Inertial(
            origin=origin, mass=float(inertia.mass), inertia=np.array(inertia.inertia)
        )
        for lumped in body_links.get(joint_id, []):
            if lumped != child:
                links[lumped].inertial = None
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    urdf.write_xml_file(str(out))
    return out
