"""Geometry for the 3-D view: a tube along a path, a floor grid and the rotation that points a
meshcat cylinder (lines in WebGL are one pixel wide whatever their width, so paths are drawn
as tubes)."""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError

MAX_TUBE_POINTS = 400
"""Paths are resampled to at most this many points."""


def tube_mesh(points: np.ndarray, radius: float, sides: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of a tube of ``radius`` [m] along a polyline.

    Args:
        points: The polyline, world, in [m], shape (N >= 2, 3); repeated points are dropped
            and long paths resampled to :data:`MAX_TUBE_POINTS`.
        radius: Tube radius, in [m].
        sides: Number of sides of the tube's cross-section (>= 3).

    Returns:
        ``(vertices, faces)``: shape (M, 3) in [m], and (K, 3) vertex indices.
    """
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3 or not np.isfinite(points).all():
        raise InvalidInputError(
            f"points must be finite with shape (N, 3), got shape {points.shape}; pass finite points in [m]"
        )
    if len(points) > MAX_TUBE_POINTS:
        points = points[np.linspace(0, len(points) - 1, MAX_TUBE_POINTS).round().astype(int)]
    keep = np.concatenate(([True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-9))
    points = points[keep]
    if len(points) < 2:  # a path that does not move: a short stub marks it
        points = np.vstack([points[0], points[0] + [0.0, 0.0, 1e-3]])
    tangents = np.gradient(points, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    helper = np.where(np.abs(tangents[:, [2]]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    first = np.cross(tangents, helper)
    first /= np.linalg.norm(first, axis=1, keepdims=True)
    second = np.cross(tangents, first)
    angles = np.linspace(0.0, 2.0 * np.pi, sides, endpoint=False)
    ring = np.cos(angles)[None, :, None] * first[:, None, :] + np.sin(angles)[None, :, None] * second[:, None, :]
    vertices = (points[:, None, :] + radius * ring).reshape(-1, 3)
    faces = []
    for i in range(len(points) - 1):
        for j in range(sides):
            a, b = i * sides + j, i * sides + (j + 1) % sides
            faces += [(a, b, a + sides), (b, b + sides, a + sides)]
    return vertices, np.array(faces, dtype=np.int64)


def grid_segments(centre: np.ndarray, half_size: float, spacing: float) -> np.ndarray:
    """End points of a square grid of lines in the horizontal plane through ``centre``.

    Args:
        centre: Centre of the grid, world, in [m], shape (3,).
        half_size: Half the side of the grid, in [m].
        spacing: Distance between lines, in [m].

    Returns:
        Shape (2 L, 3): the two ends of each of the L lines, in [m].
    """
    ticks = np.arange(-half_size, half_size + 1e-9, spacing)
    ends = []
    for tick in ticks:
        ends += [(tick, -half_size), (tick, half_size), (-half_size, tick), (half_size, tick)]
    xy = np.array(ends)
    return np.column_stack([xy, np.zeros(len(xy))]) + np.asarray(centre, dtype=np.float64)


def rotation_taking_y_to(direction: np.ndarray) -> np.ndarray:
    """A rotation matrix that maps the y axis onto the unit vector along ``direction``.

    Args:
        direction: Non-zero vector, shape (3,).
    """
    y_axis = np.asarray(direction, dtype=np.float64) / np.linalg.norm(direction)
    helper = np.array([1.0, 0.0, 0.0]) if abs(y_axis[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    x_axis = np.cross(y_axis, helper)
    x_axis /= np.linalg.norm(x_axis)
    return np.column_stack([x_axis, y_axis, np.cross(x_axis, y_axis)])
