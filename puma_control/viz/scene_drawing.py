"""Drawing into a viewer's scene: walls, tubes along paths, the floor grid and a framed camera
(the part of :class:`~puma_control.viz.meshcat_viewer.MeshcatViewer` that adds things beside
the robot)."""

from __future__ import annotations

from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.validation import as_positive_scalar, as_vector
from puma_control.viz.camera import DEFAULT_DIRECTION, frame_points, to_camera_axes
from puma_control.viz.shapes import grid_segments, rotation_taking_y_to, tube_mesh

SCENE_ROOTS = ("/meshcat", "/Axes")
"""Nodes moved together by :meth:`SceneDrawing.frame_camera` so that the camera's target is
the origin."""


class SceneDrawing:
    """What :class:`~puma_control.viz.meshcat_viewer.MeshcatViewer` draws beside the robot.

    It uses the viewer's ``viewer`` (the meshcat ``Visualizer``), ``_geometry``
    (``meshcat.geometry``), ``_visualizer`` (Pinocchio's) and ``model``.
    """

    viewer: Any
    model: Any
    _geometry: Any
    _visualizer: Any

    def robot_points(self, q: np.ndarray) -> np.ndarray:
        """World positions of the base and every joint at configuration ``q``, in [m], shape
        (njoints, 3): what the camera keeps in view.

        Args:
            q: Joint positions, shape (nq,).
        """
        import pinocchio as pin

        model, data = self._visualizer.model, self._visualizer.data
        pin.forwardKinematics(model, data, as_vector(q, self.model.nq, "q"))
        return np.array([placement.translation for placement in data.oMi])

    def add_wall(
        self,
        name: str,
        point: np.ndarray,
        normal: np.ndarray,
        *,
        size: float = 0.5,
        thickness: float = 0.01,
        color: int = 0x8888CC,
    ) -> None:
        """Draw a wall: a square plate in a plane, its body behind the plane.

        Args:
            name: Node name, under ``environment/``.
            point: Centre of the plate's face, world, in [m], shape (3,).
            normal: Normal of the plane pointing out of the wall, world, shape (3,) (any length).
            size: Side of the plate, in [m].
            thickness: Thickness of the plate, in [m].
            color: RGB colour, as 0xRRGGBB.
        """
        normal = as_vector(normal, 3, "normal")
        if not normal.any():
            raise InvalidInputError("the wall's normal is zero; give the direction out of the wall")
        normal = normal / np.linalg.norm(normal)
        transform = np.eye(4)
        transform[:3, :3] = rotation_taking_y_to(normal)
        transform[:3, 3] = as_vector(point, 3, "point") - 0.5 * thickness * normal
        node = self.viewer[f"environment/{name}"]
        node.set_object(
            self._geometry.Box([size, thickness, size]),
            self._geometry.MeshLambertMaterial(color=color, opacity=0.55, transparent=True),
        )
        node.set_transform(transform)

    def add_path(self, name: str, points: np.ndarray, *, color: int = 0x22AA22, radius: float = 0.004) -> None:
        """Draw a tube of ``radius`` [m] through ``points`` [m], shape (N, 3), world (for
        example the end-effector path).

        Args:
            name: Node name, under ``paths/``.
            points: The path, world, in [m], shape (N >= 2, 3).
            color: RGB colour, as 0xRRGGBB.
            radius: Tube radius, in [m].
        """
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) < 2:
            raise InvalidInputError(f"points must have shape (N >= 2, 3), got {points.shape}; pass two points or more")
        vertices, faces = tube_mesh(points, as_positive_scalar(radius, "radius"))
        self.viewer[f"paths/{name}"].set_object(
            self._geometry.TriangularMeshGeometry(vertices, faces), self._geometry.MeshLambertMaterial(color=color)
        )

    def _add_floor(self, half_size: float = 1.0, spacing: float = 0.1) -> None:
        """Replace meshcat's grid by one in the robot's base plane that moves with the scene."""
        self.viewer["/Grid"].set_property("visible", False)
        ends = grid_segments(np.zeros(3), half_size, spacing)
        self.viewer["floor"].set_object(
            self._geometry.LineSegments(
                self._geometry.PointsGeometry(ends.T), self._geometry.LineBasicMaterial(color=0x9999AA)
            )
        )

    def frame_camera(self, points: np.ndarray, *, direction: np.ndarray = DEFAULT_DIRECTION, fill: float = 0.9) -> None:
        """Aim the camera at the centre of ``points`` from ``direction`` so that they span
        ``fill`` of the view's height.

        The scene (robot, environment, paths, floor, axes) is shifted so that this centre is at
        the origin, where meshcat's orbit controls turn the camera.

        Args:
            points: Points to keep in view, world, in [m], shape (N, 3).
            direction: From the centre toward the camera, world.
            fill: Share of the view's height the points' bounding sphere spans, in (0, 1].
        """
        target, position = frame_points(points, direction=direction, fill=fill)
        shift = np.eye(4)
        shift[:3, 3] = -target
        for node in SCENE_ROOTS:
            self.viewer[node].set_transform(shift)
        self.viewer["/Cameras/default/rotated/<object>"].set_property("position", to_camera_axes(position - target))
