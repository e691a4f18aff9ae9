"""A result's 3-D scene as a page or a notebook cell, built from the result alone.

Everything is checked before the robot is loaded or a scene built (the page's path, meshcat,
the result's robot, rows and walls, the frame rate; see :mod:`puma_control.viz.view_checks`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.simulation.result import SimulationResult
from puma_control.viz.meshcat_viewer import MeshcatViewer
from puma_control.viz.result_scene import result_model, show_result
from puma_control.viz.view_checks import (
    animation_frames,
    check_result_for_view,
    meshcat_available,
    package_folders,
    writable_page,
)


def _checked_model(result: SimulationResult, fps: float, package_dirs: Sequence[str | Path]) -> PinocchioModel:
    """The result's robot, once the result, the frame rate and the folders are checked."""
    if not isinstance(result, SimulationResult):
        raise InvalidInputError(
            f"result is a {type(result).__name__}; pass a SimulationResult (Simulator.run or SimulationResult.load)"
        )
    meshcat_available()
    package_folders(package_dirs)
    animation_frames(float(result.t[-1] - result.t[0]) if len(result) else 0.0, fps, 1.0)
    model = result_model(result)
    check_result_for_view(result, model.nq)
    return model


def save_result_html(
    result: SimulationResult, path: str | Path, *, fps: float = 30.0, package_dirs: Sequence[str | Path] = ()
) -> Path:
    """Write one HTML page that animates ``result`` in 3-D (no server, no network needed).

    Args:
        result: The simulation (its robot is rebuilt from its metadata).
        path: The page to write.
        fps: Frames per second of the animation.
        package_dirs: Folders that contain the robot's ``package://`` mesh packages.

    Raises:
        InvalidInputError: A path that cannot be written, a result that cannot be drawn or
            a bad ``fps`` (checked before anything is built).
        UnsupportedOperationError: The result names no URDF file.
        URDFFileNotFoundError: The result's URDF file is gone.
        URDFError: The URDF or a mesh cannot be read.
    """
    page = writable_page(path)
    viewer = MeshcatViewer(_checked_model(result, fps, package_dirs), package_dirs=package_dirs)
    show_result(viewer, result, fps=fps)
    return viewer.save_html(page)


def result_view(
    result: SimulationResult, *, height: int = 480, fps: float = 30.0, package_dirs: Sequence[str | Path] = ()
):
    """The animated 3-D scene of ``result`` for a notebook cell (no server needed).

    Args:
        result: The simulation.
        height: Height of the view, in [px].
        fps: Frames per second of the animation.
        package_dirs: Folders that contain the robot's ``package://`` mesh packages.

    Raises:
        InvalidInputError: A result that cannot be drawn, a bad ``fps`` or ``height``.
        UnsupportedOperationError: The result names no URDF file.
    """
    viewer = MeshcatViewer(_checked_model(result, fps, package_dirs), package_dirs=package_dirs)
    show_result(viewer, result, fps=fps)
    return viewer.notebook_view(height)
