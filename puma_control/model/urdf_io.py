"""URDF input and output: validation before Pinocchio parses a file, and writing a model with
changed inertial parameters back out as URDF (with yourdfpy)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from puma_control.errors import UnsupportedOperationError


def check_urdf_file(path: str | Path, *, strict_inertia: bool = True) -> Path:
    """Check that ``path`` is an existing, well-formed, valid and physical URDF file.

    The file is read within size limits by a strict XML parser (no recovery, no DTD or
    entities), then its structure (one tree of uniquely named links and joints), every number
    Pinocchio reads (finite origins, axes, limits, masses, inertias) and the physics of each
    link's inertial are checked, so a bad file fails here with the reason and the name of the
    link or joint instead of deep inside Pinocchio. See :mod:`puma_control.model.urdf_checks`
    and :mod:`puma_control.model.urdf_inertia`; the catalogue is ``docs/bad_input.md``.

    Args:
        path: The URDF file.
        strict_inertia: Refuse inertias that break the triangle inequality and rotational
            inertia on a massless link (default); with False they give a
            :class:`~puma_control.errors.PhysicalConsistencyWarning` instead.

    Returns:
        The path, as a ``Path``.

    Raises:
        URDFFileNotFoundError: The file does not exist.
        URDFError: The file is too large, not UTF-8, malformed XML, an invalid URDF, or has a
            physically impossible link.
    """
    from puma_control.model.urdf_checks import check_urdf_structure, read_urdf_root
    from puma_control.model.urdf_inertia import check_link_inertials

    file, root = read_urdf_root(path)
    summary = check_urdf_structure(file, root)
    check_link_inertials(file, summary.inertials, strict_inertia=strict_inertia)
    return file


def write_model_urdf(pin_model: pin.Model, metadata: Mapping[str, Any], path: str | Path) -> Path:
    """Write a model as URDF: its source file with every body's inertial replaced by the
    model's current inertial parameters.

    Pinocchio lumps links attached by fixed joints into the moving body they hang on; this
    writes the lumped inertia on the moving joint's child link and removes the inertials of
    the lumped links, which gives back the same dynamics when the file is loaded again.

    Args:
        pin_model: The ``pinocchio.Model`` of a model built from a URDF file without locked
            joints (:meth:`PinocchioModel.write_urdf` passes its own).
        metadata: That model's metadata: ``"urdf"`` (the source file) and ``"locked_joints"``.
        path: Output file path.

    Raises:
        UnsupportedOperationError: The model has locked joints or no source URDF.
    """
    import yourdfpy

    source = metadata.get("urdf")
    if not source:
        raise UnsupportedOperationError(
            "this model was not built from a URDF file, so there is no file to rewrite; load it with PinocchioModel.from_urdf"
        )
    if metadata.get("locked_joints"):
        raise UnsupportedOperationError(
            "a model with locked joints cannot be written as URDF; write the full model "
            "(for example load_puma(wrist='free').with_payload(...)) and lock the joints when loading it"
        )
    urdf = yourdfpy.URDF.load(str(source), build_scene_graph=False, load_meshes=False)
    links = {link.name: link for link in urdf.robot.links}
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
