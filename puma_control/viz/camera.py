"""A camera framed on what a scene shows (the robot's reach, the paths, the walls).

Meshcat's camera sits at ``/Cameras/default/rotated/<object>``; the ``rotated`` node turns
three.js's y-up axes into the world's z-up ones, and the orbit controls turn the camera about
the origin of ``/Cameras/default``. So the target is that node's position (world) and the
camera's ``position`` property is the offset from it in the rotated axes: world
``(x, y, z)`` is ``(x, z, -y)`` there.
"""

from __future__ import annotations

import math

import numpy as np

from puma_control.errors import InvalidInputError

FIELD_OF_VIEW = 75.0
"""Meshcat's default vertical field of view, in [deg]."""

DEFAULT_DIRECTION = np.array([1.0, -1.6, 0.7])
"""From the target toward the camera, world: in front, to the side and a little above."""


def frame_points(
    points: np.ndarray,
    *,
    direction: np.ndarray = DEFAULT_DIRECTION,
    fill: float = 0.9,
    margin: float = 0.1,
    fov_deg: float = FIELD_OF_VIEW,
) -> tuple[np.ndarray, np.ndarray]:
    """Camera target and position that frame every point.

    The points' bounding sphere (centre of the bounding box, radius to the farthest point
    plus ``margin``) spans ``fill`` of the view's height (exactly, for the sphere's
    silhouette).

    Args:
        points: Points to keep in view, world, in [m], shape (N, 3).
        direction: From the target toward the camera, world (any length).
        fill: Share of the view's height the bounding sphere spans, in (0, 1].
        fov_deg: Vertical field of view, in [deg].
        margin: Added to the radius, in [m]: what the points do not mark, such as the links'
            thickness around the joint origins (also gives a single point a view).

    Returns:
        ``(target, position)``, world, in [m], each shape (3,).
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(points) == 0 or not np.isfinite(points).all():
        raise InvalidInputError("frame_points needs at least one finite point of shape (3,); pass finite points")
    if not 0.0 < fill <= 1.0:
        raise InvalidInputError(f"fill must be in (0, 1], got {fill}; pass a share of the view such as 0.9")
    if not margin > 0.0:
        raise InvalidInputError(f"margin must be positive, got {margin} m; pass a margin > 0 in [m]")
    direction = np.asarray(direction, dtype=np.float64)
    direction = direction / np.linalg.norm(direction)
    target = 0.5 * (points.min(axis=0) + points.max(axis=0))
    radius = float(np.linalg.norm(points - target, axis=1).max()) + margin
    half_angle = math.radians(fov_deg) / 2.0
    # The sphere seen under the half angle a fills tan(a) / tan(half_angle) of the view's height.
    distance = radius / math.sin(math.atan(fill * math.tan(half_angle)))
    return target, target + distance * direction


def to_camera_axes(offset: np.ndarray) -> list[float]:
    """A world offset expressed in the camera node's rotated (y-up) axes.

    Args:
        offset: Vector, world, shape (3,).
    """
    x, y, z = (float(value) for value in offset)
    return [x, z, -y]
