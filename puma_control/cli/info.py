"""``puma-control info``: the PUMA 560 models (sizes, joints and limits, masses and COMs,
frames, H(qn))."""

from __future__ import annotations

import argparse

import numpy as np


def _format_model(model) -> str:
    lines = [f"== {model.name}: nq = {model.nq}, end-effector frame {model.ee_frame!r}"]
    lines.append("   joints and position limits [deg]:")
    for name, low, high in zip(model.joint_names, model.lower_position_limit, model.upper_position_limit, strict=False):
        lines.append(f"     {name:8s} {np.degrees(low):8.1f} .. {np.degrees(high):7.1f}")
    lines.append("   bodies (lumped links included): mass [kg], COM in the joint frame [m]:")
    for name, mass, com in zip(model.joint_names, model.body_masses, model.body_coms, strict=False):
        lines.append(f"     {name:8s} {mass:7.3f}   [{com[0]:+.5f} {com[1]:+.5f} {com[2]:+.5f}]")
    named = [name for name in model.frame_names if name in ("ee", "wrist_center")]
    lines.append(f"   named frames: {', '.join(named)}; all frames: {len(model.frame_names)}")
    qn = model.named_configurations["qn"]
    position = model.frame_position(qn)
    lines.append(f"   ee position at qn [m]: [{position[0]:+.5f} {position[1]:+.5f} {position[2]:+.5f}]")
    lines.append("   mass matrix H(qn) [kg m^2]:")
    with np.printoptions(precision=5, suppress=True, linewidth=120):
        lines.extend("     " + row for row in str(model.mass_matrix(qn)).splitlines())
    return "\n".join(lines)


def _cmd_info(args: argparse.Namespace) -> int:
    from puma_control import __version__
    from puma_control.robots import load_puma, urdf_directory
    from puma_control.simulation.native import native_status

    print(f"puma-control {__version__}; URDF files in {urdf_directory()}")
    print(native_status())
    for variant in ("true", "planar"):
        for wrist in ("locked", "free"):
            print(_format_model(load_puma(variant, wrist)))
    return 0


def register(sub) -> None:
    """Add the ``info`` command.

    Args:
        sub: The sub-parsers of the ``puma-control`` parser (from ``add_subparsers``).
    """
    info = sub.add_parser("info", help="print the PUMA 560 models (both variants, 3 and 6 DOF)")
    info.set_defaults(handler=_cmd_info)
