"""Generate the PUMA 560 URDF files from the parameter table.

Run ``python -m puma_control.robots.puma_urdf [OUT_DIR]`` (or ``puma-control urdf``) to write
``puma560.urdf`` (true COM) and ``puma560_planar.urdf`` (planar COM). The committed files in
``urdf/`` are exactly what this module writes; a test keeps it so.

Mapping of standard DH into URDF: the URDF frame of ``link{i}`` is the frame of joint ``i``,
that is DH frame ``i-1`` turned by ``Rz(q_i)``; its z axis is joint ``i``'s axis. Joint
``i+1``'s origin is then the constant DH transform ``Tz(d_i) Tx(a_i) Rx(alpha_i)`` from that
frame to DH frame ``i``, and link ``i``'s COM and inertia, given in DH frame ``i``, are carried
through the same transform. Fixed frames: ``ee`` is DH frame 6 (tool flange) and
``wrist_center`` is the intersection of the wrist axes, attached to link 3 with DH frame 3's
axes, so that it stays put when the wrist turns.

The inertials are :func:`~puma_control.robots.puma560_parameters.portable_inertials`: the
published table with link 1 given a mass and 0.01 kg m^2 moved from its vertical moment onto
link 3's moments perpendicular to joint 3, so that every link is physically valid (MuJoCo and
Drake load the files as they are) and the joint-space dynamics are those of the table.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from puma_control.robots.puma560_parameters import DH_TABLE, VARIANTS, DHRow, portable_inertials

UNLIMITED = 1e6
"""Effort [N m] and velocity [rad/s] limit written to the URDF. The parameter table gives
neither, and URDF parsers reject "inf", so this large value stands for "not modelled";
torque limits are a plant option of the simulator."""

URDF_FILENAMES = {"true": "puma560.urdf", "planar": "puma560_planar.urdf"}
"""File name of each variant's URDF."""

# Simple visual geometry, sized from the link dimensions: (link, kind, size, xyz, rpy).
# Sizes in [m]; positions in the link's URDF frame (joint frame, z on the joint axis).
_d1, _a2, _d3, _a3, _d4 = DH_TABLE[0].d, DH_TABLE[1].a, DH_TABLE[2].d, DH_TABLE[2].a, DH_TABLE[3].d
_VISUALS: tuple[tuple[str, str, tuple[float, ...], tuple[float, ...], tuple[float, ...]], ...] = (
    ("base_link", "box", (0.4, 0.4, 0.04), (0.0, 0.0, 0.02), (0.0, 0.0, 0.0)),
    ("base_link", "cylinder", (0.09, _d1 - 0.16), (0.0, 0.0, 0.04 + (_d1 - 0.16) / 2), (0.0, 0.0, 0.0)),
    ("link1", "cylinder", (0.1, 0.12), (0.0, 0.0, _d1 - 0.06), (0.0, 0.0, 0.0)),
    ("link1", "cylinder", (0.1, 0.16), (0.0, 0.0, _d1), (np.pi / 2, 0.0, 0.0)),
    ("link2", "box", (_a2 + 0.12, 0.1, 0.12), (_a2 / 2, 0.0, 0.07), (0.0, 0.0, 0.0)),
    ("link3", "cylinder", (0.07, _d3 + 0.06), (0.0, 0.0, _d3 / 2), (0.0, 0.0, 0.0)),
    ("link3", "box", (0.08, _d4 - 0.06, 0.08), (_a3, (_d4 - 0.06) / 2, _d3), (0.0, 0.0, 0.0)),
    ("link4", "cylinder", (0.04, 0.08), (0.0, 0.0, _d4 - 0.08), (0.0, 0.0, 0.0)),
    ("link5", "sphere", (0.045,), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    ("link6", "cylinder", (0.03, 0.02), (0.0, 0.0, 0.01), (0.0, 0.0, 0.0)),
)
_COLOURS = {
    "base_link": (0.25, 0.25, 0.28, 1.0),
    "link1": (0.85, 0.85, 0.82, 1.0),
    "link2": (0.85, 0.85, 0.82, 1.0),
    "link3": (0.85, 0.85, 0.82, 1.0),
    "link4": (0.35, 0.35, 0.38, 1.0),
    "link5": (0.35, 0.35, 0.38, 1.0),
    "link6": (0.75, 0.2, 0.15, 1.0),
}


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _dh_constant_transform(row: DHRow) -> np.ndarray:
    """Homogeneous transform ``Tz(d) Tx(a) Rx(alpha)`` (4, 4)."""
    transform = np.eye(4)
    transform[:3, :3] = _rot_x(row.alpha)
    transform[:3, 3] = (row.a, 0.0, row.d)
    return transform


def _origin(xyz: tuple[float, ...], rpy: tuple[float, ...]) -> np.ndarray:
    from yourdfpy.urdf import tra  # yourdfpy's own transformations module

    return tra.compose_matrix(translate=np.array(xyz), angles=np.array(rpy))


def build_puma_urdf(variant: str):  # -> yourdfpy.URDF
    """Build the 6-DOF PUMA 560 of the named variant as a ``yourdfpy.URDF`` object.

    Args:
        variant: ``"true"`` (real COM positions) or ``"planar"`` (COMs in one plane).
    """
    import yourdfpy as y

    inertials = portable_inertials(variant)
    materials = [
        y.Material(name=f"{name}_colour", color=y.Color(rgba=np.array(rgba))) for name, rgba in _COLOURS.items()
    ]
    links = {name: y.Link(name=name) for name in ("base_link", *(f"link{i}" for i in range(1, 7)))}

    for link_name, kind, size, xyz, rpy in _VISUALS:
        if kind == "box":
            geometry = y.Geometry(box=y.Box(size=np.array(size)))
        elif kind == "cylinder":
            geometry = y.Geometry(cylinder=y.Cylinder(radius=size[0], length=size[1]))
        else:
            geometry = y.Geometry(sphere=y.Sphere(radius=size[0]))
        links[link_name].visuals.append(
            y.Visual(
                name=f"{link_name}_{kind}_{len(links[link_name].visuals)}",
                origin=_origin(xyz, rpy),
                geometry=geometry,
                material=y.Material(name=f"{link_name}_colour"),
            )
        )

    joints = []
    for i, (row, inertial) in enumerate(zip(DH_TABLE, inertials, strict=False), start=1):
        dh_frame = _dh_constant_transform(row)  # link{i} URDF frame -> DH frame i
        rotation = dh_frame[:3, :3]
        # Rounded to 1e-12 m so that round-off of the rotation (1e-18) does not show in the file.
        com_in_link = np.round(dh_frame[:3, 3] + rotation @ np.array(inertial.com), 12) + 0.0
        links[f"link{i}"].inertial = y.Inertial(
            origin=_origin(tuple(com_in_link), (row.alpha, 0.0, 0.0)),
            mass=inertial.mass,
            inertia=np.diag(inertial.inertia_diagonal),
        )
        parent_origin = np.eye(4) if i == 1 else _dh_constant_transform(DH_TABLE[i - 2])
        joints.append(
            y.Joint(
                name=f"joint{i}",
                type="revolute",
                parent="base_link" if i == 1 else f"link{i - 1}",
                child=f"link{i}",
                origin=parent_origin,
                axis=np.array([0.0, 0.0, 1.0]),
                limit=y.Limit(effort=UNLIMITED, velocity=UNLIMITED, lower=row.lower, upper=row.upper),
            )
        )

    links["ee"] = y.Link(name="ee")
    joints.append(
        y.Joint(name="ee_joint", type="fixed", parent="link6", child="ee", origin=_dh_constant_transform(DH_TABLE[5]))
    )
    wrist = _dh_constant_transform(DH_TABLE[2])  # DH frame 3 in link3's URDF frame
    wrist[:3, 3] = np.round(wrist[:3, 3] + wrist[:3, :3] @ np.array([0.0, 0.0, DH_TABLE[3].d]), 12) + 0.0
    links["wrist_center"] = y.Link(name="wrist_center")
    joints.append(y.Joint(name="wrist_center_joint", type="fixed", parent="link3", child="wrist_center", origin=wrist))

    robot = y.Robot(
        name=f"puma560_{variant}_com",
        links=list(links.values()),
        joints=joints,
        materials=materials,
    )
    return y.URDF(robot=robot, build_scene_graph=False, load_meshes=False)


def puma_urdf_string(variant: str) -> str:
    """The URDF text of the named variant, exactly as written to ``urdf/``.

    Args:
        variant: ``"true"`` or ``"planar"``.
    """
    from lxml import etree  # yourdfpy's XML backend

    # yourdfpy's write_xml_string drops its keyword arguments, so pretty-print here.
    body = etree.tostring(build_puma_urdf(variant).write_xml(), pretty_print=True, encoding="unicode")
    return (
        '<?xml version="1.0"?>\n'
        f"<!-- PUMA 560, {variant} COM. Generated by puma_control.robots.puma_urdf from "
        "puma_control.robots.puma560_parameters; do not edit by hand.\n"
        f"     Effort and velocity limits of {UNLIMITED:g} mean: not modelled. -->\n" + body
    )


def write_puma_urdfs(out_dir: str | Path) -> list[Path]:
    """Write both variants' URDF files into ``out_dir`` and return their paths.

    Args:
        out_dir: Folder to write into (created if missing).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for variant in VARIANTS:
        path = out / URDF_FILENAMES[variant]
        path.write_text(puma_urdf_string(variant))
        paths.append(path)
    return paths


if __name__ == "__main__":  # pragma: no cover - thin command-line wrapper
    for written in write_puma_urdfs(sys.argv[1] if len(sys.argv) > 1 else "urdf"):
        print(written)
