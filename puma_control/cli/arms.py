"""``puma-control arms``: the any-arm studies on catalogue arms or URDF files, and the
README's robot x controller table."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def _cmd_arms(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from puma_control.report.arm_table import STUDIES, arm_table, check_arm_for_study, markdown_table
    from puma_control.robots.catalogue import ARMS, load_arm

    robots = args.robot or list(ARMS)
    studies = args.study or list(STUDIES)
    for robot in robots:  # bad names, files and arms fail here, before any run
        model = load_arm(robot)
        for study in studies:
            check_arm_for_study(model, study)
    bar = tqdm(total=len(robots) * len(studies), disable=args.quiet, unit="run")

    def progress(robot: str, study: str) -> None:
        bar.set_description(f"{robot} {study}")
        bar.update(1)

    table = arm_table(robots, studies, quick=args.quick, progress=progress)
    bar.close()
    text = markdown_table(table)
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(table, indent=1))
    if args.markdown:
        Path(args.markdown).write_text(text + "\n")
    return 0


class _ArmStudies:
    """The names of the any-arm studies, for ``--study``'s choices: imported from the report
    layer only when argparse checks or lists them, so that building the parser (every
    command's first step) does not import the report layer and scipy (seconds on a busy
    machine)."""

    @staticmethod
    def _names() -> tuple[str, ...]:
        from puma_control.report.arm_table import STUDIES

        return STUDIES

    def __contains__(self, name: object) -> bool:
        return name in self._names()

    def __iter__(self):
        return iter(self._names())


def register(sub) -> None:
    """Add the ``arms`` command to the sub-parsers ``sub``.

    Args:
        sub: The ``add_subparsers`` object of the main parser.
    """
    arms = sub.add_parser(
        "arms",
        help="run the any-arm studies (transferred gains) on catalogue arms or URDF files; print the table",
    )
    arms.add_argument(
        "--robot",
        action="append",
        metavar="NAME|FILE.urdf",
        help="a catalogue arm (puma560_3dof, puma560_6dof, panda, ur5, ur10, kinova, z1, xarm7) or a URDF file; "
        "repeat for several (default: the whole catalogue)",
    )
    arms.add_argument(
        "--study",
        action="append",
        choices=_ArmStudies(),
        metavar="STUDY",  # argparse lists the choices of a metavar-less option when the option is added
        help="a study of the robot x controller table; repeat for several (default: all; a wrong name lists them)",
    )
    arms.add_argument("--quick", action="store_true", help="shorter runs (1-2 s)")
    arms.add_argument("--json", metavar="FILE", help="also write the metrics as JSON")
    arms.add_argument("--markdown", metavar="FILE", help="also write the table as Markdown")
    arms.add_argument("--quiet", action="store_true", help="no progress bar")
    arms.set_defaults(handler=_cmd_arms)
