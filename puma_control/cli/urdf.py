"""``puma-control urdf``: write the PUMA 560 URDF files generated from the parameter table."""

from __future__ import annotations

import argparse


def _cmd_urdf(args: argparse.Namespace) -> int:
    from puma_control.cli.output_checks import check_output_folder
    from puma_control.robots.puma_urdf import write_puma_urdfs

    for path in write_puma_urdfs(check_output_folder(args.out)):
        print(path)
    return 0


def register(sub) -> None:
    """Add the ``urdf`` command.

    Args:
        sub: The sub-parsers of the ``puma-control`` parser (from ``add_subparsers``).
    """
    urdf = sub.add_parser("urdf", help="write the PUMA 560 URDF files generated from the parameter table")
    urdf.add_argument("--out", default="urdf", help="output folder (default: ./urdf)")
    urdf.set_defaults(handler=_cmd_urdf)
