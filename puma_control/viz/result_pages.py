"""A result's 3-D scene as a page or a notebook cell, built from the result alone."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from puma_control.simulation.result import SimulationResult
from puma_control.viz.meshcat_viewer import MeshcatViewer
from puma_control.viz.result_scene import result_model, show_result


def save_result_html(
    result: SimulationResult, path: str | Path, *, fps: float = 30.0, package_dirs: Sequence[str | Path] = ()
) -> Path:
    """Write one HTML page that animates ``result`` in 3-D (no server, no network needed).

    Args:
        result: The simulation (its robot is rebuilt from its metadata).
        path: The page to write.
        fps: Frames per second of the animation.
        package_dirs: Folders that contain the robot's ``package://`` mesh packages.
    """
    viewer = MeshcatViewer(result_model(result), package_dirs=package_dirs)
    show_result(viewer, result, fps=fps)
    return viewer.save_html(path)


def result_view(
    result: SimulationResult, *, height: int = 480, fps: float = 30.0, package_dirs: Sequence[str | Path] = ()
):
    """The animated 3-D scene of ``result`` for a notebook cell (no server needed).

    Args:
        result: The simulation.
        height: Height of the view, in [px].
        fps: Frames per second of the animation.
        package_dirs: Folders that contain the robot's ``package://`` mesh packages.
    """
    viewer = MeshcatViewer(result_model(result), package_dirs=package_dirs)
    show_result(viewer, result, fps=fps)
    return viewer.notebook_view(height)
