"""The 3-D scene of a simulation result: robot, walls, force arrow, paths and a framed camera.

Everything is read from the result itself: the robot from ``metadata["plant"]`` (its URDF and
locked joints), the walls from ``metadata["walls"]`` (their moving offsets from the
``<wall>.offset`` signals), the actual end-effector path from ``ee_position``, the reference
path from the controller's ``p_desired`` telemetry (task space) or from the forward kinematics
of ``q_desired`` (joint space), and the arrow from ``external_wrench``: the force the
environment applies to the tool (walls and applied disturbances), drawn as pushing on the
tool (its tip at the tool's position) with a length proportional to it in [N].
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.simulation.result import SimulationResult
from puma_control.viz.shapes import rotation_taking_y_to
from puma_control.viz.view_checks import animation_frames, check_result_for_view, plant_description

ACTUAL_COLOR = 0xCC2222
REFERENCE_COLOR = 0x22AA22
ARROW_COLOR = 0xFF8800
MAX_ARROW_LENGTH = 0.3
"""The longest force arrow, in [m]; the scale in [m/N] is a round number below it."""
_HEAD_LENGTH = 0.03
"""Length of the force arrow's head, in [m]."""
_HIDDEN = 1e-6  # scale of an arrow part with no force (three.js cannot scale to exactly zero)


def result_model(result: SimulationResult) -> PinocchioModel:
    """The plant of ``result``, rebuilt from its metadata (URDF, locked joints, frame).

    Args:
        result: A saved or fresh simulation result.

    Raises:
        UnsupportedOperationError: The metadata names no URDF file.
        InvalidInputError: The metadata's plant is not a description of a URDF robot.
        URDFFileNotFoundError: The URDF file is gone.
    """
    plant = plant_description(result.metadata)
    return PinocchioModel.from_urdf(
        plant["urdf"], locked_joints=plant.get("locked_joints"), ee_frame=plant.get("ee_frame"), validate=False
    )


def reference_path(result: SimulationResult, model: PinocchioModel) -> np.ndarray | None:
    """The reference end-effector path, world, in [m], shape (N, 3), or None if the
    controller reported no reference.

    Args:
        result: The simulation.
        model: Its plant (for the forward kinematics of ``q_desired``).
    """
    if "p_desired" in result.telemetry:
        return np.asarray(result.telemetry["p_desired"], dtype=np.float64)
    q_desired = result.q_desired
    if q_desired is None:
        return None
    rows = np.flatnonzero(np.isfinite(q_desired).all(axis=1))
    return np.array([model.frame_position(q_desired[k]) for k in rows]) if len(rows) else None


def force_scale(max_force: float) -> float:
    """A round arrow scale, in [m/N] (1, 2 or 5 times a power of ten), that draws
    ``max_force`` [N] at most :data:`MAX_ARROW_LENGTH` long.

    Args:
        max_force: The largest force to draw, in [N].
    """
    if not max_force > 0.0:
        return 0.01
    exact = MAX_ARROW_LENGTH / max_force
    power = 10.0 ** math.floor(math.log10(exact))
    return max(step * power for step in (1.0, 2.0, 5.0) if step * power <= exact)


def _scale_text(scale: float) -> str:
    newtons_per_10cm = 0.1 / scale
    return f"10 cm = {newtons_per_10cm:.3g} N"


def _frame_rows(result: SimulationResult, fps: float, speed: float) -> np.ndarray:
    times = np.arange(result.t[0], result.t[-1] + 1e-12, speed / fps)
    return np.minimum(np.searchsorted(result.t, times), len(result.t) - 1)


def _arrow_transforms(tip: np.ndarray, force: np.ndarray, scale: float):
    """Shaft and head placements, with the shaft's y scale, of an arrow that pushes on
    ``tip`` [m] with ``force`` [N]: it points along the force and ends at the tool."""
    length = float(np.linalg.norm(force)) * scale
    shaft, head = np.eye(4), np.eye(4)
    if length < 1e-4:
        shaft[:3, 3] = head[:3, 3] = tip
        return shaft, _HIDDEN, head, _HIDDEN
    direction = force / np.linalg.norm(force)
    shaft[:3, :3] = head[:3, :3] = rotation_taking_y_to(direction)
    shaft[:3, 3] = tip - (_HEAD_LENGTH + 0.5 * length) * direction
    head[:3, 3] = tip - 0.5 * _HEAD_LENGTH * direction
    return shaft, length, head, 1.0


def show_result(viewer: Any, result: SimulationResult, *, fps: float = 30.0, speed: float = 1.0) -> None:
    """Draw ``result`` in ``viewer``: an animation of the robot, the walls (moving ones
    move), the force arrow, the reference (green) and actual (red) end-effector paths, a
    camera framed on all of it, and a legend.

    Args:
        viewer: A :class:`~puma_control.viz.meshcat_viewer.MeshcatViewer` of the result's robot.
        result: The simulation.
        fps: Frames per second of the animation.
        speed: Playback speed (1 = real time).

    Raises:
        InvalidInputError: What :func:`~puma_control.viz.view_checks.check_result_for_view`
            and :func:`~puma_control.viz.view_checks.animation_frames` refuse, before
            anything is drawn.
    """
    import meshcat.geometry as geometry

    check_result_for_view(result, viewer.model.nq)
    fps, speed = animation_frames(float(result.t[-1] - result.t[0]), fps, speed)
    rows = _frame_rows(result, fps, speed)
    actual = result.ee_position
    reference = reference_path(result, viewer.model)
    forces = result.external_wrench[:, :3]
    scale = force_scale(float(np.linalg.norm(forces, axis=1).max(initial=0.0)))
    legend = ["red: end-effector path"]
    keep_in_view = [actual, *(viewer.robot_points(result.q[k]) for k in rows[:: max(1, len(rows) // 20)])]
    if reference is not None and len(reference) >= 2:
        viewer.add_path("reference", reference, color=REFERENCE_COLOR)
        keep_in_view.append(reference)
        legend.append("green: reference")
    viewer.add_path("end_effector", actual, color=ACTUAL_COLOR)

    walls = []
    for wall in result.metadata.get("walls", []):
        normal = np.asarray(wall["normal"], dtype=np.float64)
        point = np.asarray(wall["point"], dtype=np.float64)
        # Centre the plate where the tool meets the plane: the path's mean, projected.
        centre = actual.mean(axis=0) - ((actual.mean(axis=0) - point) @ normal) * normal
        offsets = result.environment.get(f"{wall['name']}.offset", np.zeros(len(result.t)))
        viewer.add_wall(wall["name"], centre, normal, size=0.5)
        walls.append((wall["name"], centre, normal, np.nan_to_num(offsets)))
        keep_in_view.append(centre[None, :])
    if walls:
        legend.append("blue plate: wall")

    material = geometry.MeshLambertMaterial(color=ARROW_COLOR)
    viewer.viewer["forces/tool/shaft"].set_object(geometry.Cylinder(1.0, 0.006), material)
    viewer.viewer["forces/tool/head"].set_object(
        geometry.Cylinder(_HEAD_LENGTH, radiusTop=0.0, radiusBottom=0.015), material
    )
    if np.any(forces):
        legend.append(f"orange arrow: force on the tool (it pushes the tool), {_scale_text(scale)}")
        keep_in_view.append(actual - scale * forces)

    def draw(frame, index: int) -> None:
        row = rows[index]
        for name, centre, normal, offsets in walls:
            placement = np.eye(4)
            placement[:3, :3] = rotation_taking_y_to(normal)
            placement[:3, 3] = centre + (offsets[row] - 0.005) * normal
            frame[f"environment/{name}"].set_transform(placement)
        shaft, shaft_length, head, head_size = _arrow_transforms(actual[row], forces[row], scale)
        frame["forces/tool/shaft"].set_transform(shaft)
        frame["forces/tool/shaft"].set_property("scale", "vector3", [1.0, shaft_length, 1.0])
        frame["forces/tool/head"].set_transform(head)
        frame["forces/tool/head"].set_property("scale", "vector3", [head_size] * 3)

    viewer.display(result.q[0])
    shaft, shaft_length, head, head_size = _arrow_transforms(actual[0], forces[0], scale)
    viewer.viewer["forces/tool/shaft"].set_transform(shaft @ np.diag([1.0, shaft_length, 1.0, 1.0]))
    viewer.viewer["forces/tool/head"].set_transform(head @ np.diag([head_size] * 3 + [1.0]))
    viewer.animate(result.q[rows], fps=fps, draw=draw)
    viewer.frame_camera(np.vstack(keep_in_view))
    status = "" if result.completed else f" (stopped early: {result.metadata.get('status')})"
    viewer.legend = f"t = {result.t[0]:.3g} to {result.t[-1]:.3g} s{status}; " + "; ".join(legend)
