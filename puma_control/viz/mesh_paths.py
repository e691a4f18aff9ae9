"""Find the mesh files a URDF names, and build the visual geometry that the viewer draws.

A URDF names its meshes in three ways, all handled here:

- ``package://NAME/rest``: ``rest`` inside the ROS package ``NAME``. The package is looked
  for as a folder ``NAME`` inside each of the ``package_dirs`` given, then inside every
  folder above the URDF file (which finds example-robot-data's robots and a package laid out
  as ``NAME/urdf/robot.urdf`` + ``NAME/meshes/...``).
- ``file:///abs/path`` and absolute paths: as they are.
- relative paths: relative to the URDF file's folder (the URDF convention).
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from collections.abc import Sequence
from pathlib import Path

from puma_control.errors import URDFError, unknown_name

_PACKAGE = "package://"
_FILE = "file://"


def search_folders(urdf: Path, package_dirs: Sequence[str | Path] = ()) -> list[Path]:
    """The folders searched for ``package://`` packages, in order.

    Args:
        urdf: The URDF file.
        package_dirs: Folders given by the user, searched first.
    """
    folders = [Path(folder).expanduser().resolve() for folder in package_dirs]
    folders += list(urdf.resolve().parents)
    return list(dict.fromkeys(folders))


def resolve_mesh(filename: str, urdf: Path, folders: Sequence[Path]) -> Path:
    """The file a URDF ``<mesh filename=...>`` names.

    Args:
        filename: The attribute's value.
        urdf: The URDF file (relative names are relative to its folder).
        folders: Where packages are looked for (see :func:`search_folders`).

    Raises:
        URDFError: No such file; the message lists where it was looked for and what to pass.
    """
    if filename.startswith(_PACKAGE):
        package, _, rest = filename[len(_PACKAGE) :].partition("/")
        candidates = [folder / package / rest for folder in folders]
    elif filename.startswith(_FILE):
        candidates = [Path(filename[len(_FILE) :])]
    else:
        candidates = [urdf.resolve().parent / filename]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    where = ", ".join(str(c) for c in candidates[:6]) + (" ..." if len(candidates) > 6 else "")
    hint = (
        f"; pass package_dirs=[the folder that contains the package folder {filename[len(_PACKAGE) :].split('/')[0]!r}]"
        if filename.startswith(_PACKAGE)
        else "; put the mesh there or correct the filename in the URDF"
    )
    raise URDFError(f"{urdf}: mesh {filename!r} not found (looked for {where}){hint}")


def urdf_with_absolute_meshes(urdf: Path, package_dirs: Sequence[str | Path] = ()) -> str:
    """The URDF's text with every mesh file name replaced by its absolute path.

    Args:
        urdf: The URDF file.
        package_dirs: Extra folders that contain ``package://`` packages.

    Raises:
        URDFError: The file is not XML, or a mesh file is missing.
    """
    try:
        tree = ElementTree.parse(urdf)
    except (ElementTree.ParseError, OSError) as exc:
        raise URDFError(f"{urdf}: cannot read it as XML ({exc}); pass a URDF file (check the path)") from exc
    folders = search_folders(urdf, package_dirs)
    for mesh in tree.getroot().iter("mesh"):
        filename = mesh.get("filename")
        if filename:
            mesh.set("filename", str(resolve_mesh(filename, urdf, folders)))
    return ElementTree.tostring(tree.getroot(), encoding="unicode")


def visual_models(urdf: str | Path, locked_joints: dict[str, float] | None = None, package_dirs=()):
    """Pinocchio's kinematic model and visual geometry of a URDF, with joints locked.

    Args:
        urdf: The URDF file.
        locked_joints: Joints locked at a position, name -> [rad] or [m] (as the dynamic model).
        package_dirs: Extra folders that contain ``package://`` packages.

    Returns:
        ``(pinocchio.Model, pinocchio.GeometryModel)``.

    Raises:
        URDFError: The file or one of its meshes cannot be read.
    """
    import pinocchio as pin

    path = Path(urdf)
    text = urdf_with_absolute_meshes(path, package_dirs)
    try:
        full = pin.buildModelFromXML(text)
        visual = pin.buildGeomFromUrdfString(full, text, pin.GeometryType.VISUAL)
    except (ValueError, RuntimeError) as exc:
        raise URDFError(
            f"Pinocchio cannot build the visual model of {path}: {exc}; correct its <visual> elements"
        ) from exc
    if locked_joints:
        reference = pin.neutral(full)
        ids = []
        for name, value in locked_joints.items():
            if not full.existJointName(name):
                raise unknown_name("joint", name, [str(n) for n in full.names[1:]])
            joint_id = full.getJointId(name)
            reference[full.joints[joint_id].idx_q] = value
            ids.append(joint_id)
        full, visual = pin.buildReducedModel(full, visual, ids, reference)
    return full, visual
