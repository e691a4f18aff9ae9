"""``puma-control replay RESULT.npz``: the 3-D animation of a saved result.

The robot, its walls and its paths come from the result file alone (its metadata names the
URDF, the locked joints and the walls). It writes one HTML page that opens from the file
(no server), or with ``--live`` serves the scene on 127.0.0.1 until Ctrl-C.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from puma_control.errors import InvalidInputError


def _default_page(result_file: Path) -> Path:
    return result_file.with_name(result_file.stem + "_3d.html")


def _cmd_replay(args: argparse.Namespace) -> int:
    from puma_control.simulation.result import SimulationResult
    from puma_control.viz.result_pages import save_result_html
    from puma_control.viz.result_scene import result_model, show_result
    from puma_control.viz.view_checks import meshcat_available, package_folders, writable_page

    source = Path(args.result)
    if not source.is_file():
        raise InvalidInputError(f"{source}: no such result file; write one with `puma-control run NAME`")
    if not args.fps > 0:  # also NaN
        raise InvalidInputError(f"--fps is {args.fps}; pass a number of frames per second > 0")
    page = None if args.live else writable_page(Path(args.html) if args.html else _default_page(source))
    meshcat_available()
    package_folders(args.package_dir)
    result = SimulationResult.load(source)
    if args.live:
        import time

        from puma_control.viz import MeshcatViewer

        viewer = MeshcatViewer(result_model(result), live=True, package_dirs=args.package_dir)
        try:
            show_result(viewer, result, fps=args.fps)
            print("Serving the animation; Ctrl-C stops the server.")
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            return 0
        finally:
            viewer.close()
    assert page is not None
    save_result_html(result, page, fps=args.fps, package_dirs=args.package_dir)
    status = "completed" if result.completed else f"stopped early ({result.metadata.get('status')})"
    print(f"{source}: {len(result)} rows, t = {result.t[0]:.6g} to {result.t[-1]:.6g} s, {status}")
    print(f"wrote {page} (open it in a browser; it needs no server)")
    return 0


def register(sub) -> None:
    """Add the ``replay`` command to the sub-parsers ``sub``.

    Args:
        sub: The ``add_subparsers`` object of the ``puma-control`` parser.
    """
    replay = sub.add_parser("replay", help="3-D animation of a saved result (self-contained HTML, or --live)")
    replay.add_argument("result", metavar="RESULT.npz", help="a result saved by `puma-control run` or `reproduce`")
    replay.add_argument("--html", metavar="FILE", help="page to write (default: RESULT_3d.html beside the result)")
    replay.add_argument("--live", action="store_true", help="serve the scene on 127.0.0.1 until Ctrl-C instead")
    replay.add_argument(
        "--package-dir",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder that contains the robot's package:// mesh packages (repeatable)",
    )
    replay.add_argument("--fps", type=float, default=30.0, help="frames per second of the animation (default 30)")
    replay.set_defaults(handler=_cmd_replay)
