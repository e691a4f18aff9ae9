"""Penalty contact with a plane: the contact law every wall uses (the fixed wall is
:class:`~puma_control.environment.fixed_wall.PenaltyWall`, the moving ones are in
:mod:`puma_control.environment.wall_bodies`).

Geometry and sign convention, shared by every wall:

- a plane through a point :math:`p_w` with unit normal :math:`n` that points *out of* the
  wall, toward the free side where the robot is;
- the penetration depth of the end-effector origin :math:`p` is
  :math:`\\delta = (p_w - p) \\cdot n`, positive when the end-effector is inside the wall;
- its rate is :math:`\\dot\\delta = -(\\dot p - \\dot p_w) \\cdot n`, where the plane may move
  along its normal (a wall body) at speed :math:`\\dot s = \\dot p_w \\cdot n`;
- the force the wall applies to the end-effector is, in world axes,

  .. math::  f_{ext} = n \\, \\max(0, k \\delta + c \\dot\\delta) \\quad (\\delta > 0),
             \\qquad f_{ext} = 0 \\quad (\\delta \\le 0).

The contact is unilateral: it pushes along :math:`+n`, never pulls. The ``max(0, ...)`` also
keeps the damper from pulling when the end-effector leaves the wall faster than
:math:`k \\delta / c`. A force sensor at the tool reads :math:`f_{contact} = -f_{ext}`, whose
component along :math:`-n` is the normal force magnitude logged as ``force``. The contact acts
at the end-effector origin, so it applies no torque.

Default gains: a contact stiffness ``DEFAULT_CONTACT_STIFFNESS = 1e4`` [N/m] (1 mm of
penetration per 10 N, stiff enough to read as a wall next to task-space gains of 100-1000
[N/m], soft enough for 1 ms steps) and a damping that makes the contact critically damped for
the mass that bounces on it, :func:`critical_damping`. For the fixed wall that mass is the
end-effector's apparent mass along the normal, which depends on the arm and its pose, so the
wall takes it as ``ee_mass`` (or an explicit ``damping``): for example
:func:`puma_control.controllers.gains.apparent_mass` of the controller's model at the start
pose. For the PUMA 560 at the report's impedance start, 13.42 [kg], ``c = 2 sqrt(k m) ~ 733``
[N s/m]; the contact mode then has :math:`\\omega = \\sqrt{k/m} \\approx 27` [rad/s],
:math:`\\omega\\,dt \\approx 0.03` at ``dt = 1 ms``: RK4 resolves it with a wide margin (its
stability limit is :math:`|\\lambda| dt \\lesssim 2.8`). A lighter end-effector (1-4 kg for a
Panda or a 6-DOF PUMA), or a stiffer contact, raises :math:`\\omega` and :math:`c/m`; keep
both times ``dt`` well below 2.8.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from puma_control.environment.base import EndEffectorState
from puma_control.errors import InvalidInputError
from puma_control.validation import as_positive_scalar, as_vector

__all__ = [
    "DEFAULT_CONTACT_STIFFNESS",
    "ContactState",
    "PenaltyContact",
    "SurfaceProperties",
    "critical_damping",
    "penalty_force",
]

#: Default contact stiffness of every wall, in [N/m].
DEFAULT_CONTACT_STIFFNESS = 1.0e4


def critical_damping(stiffness: float, mass: float) -> float:
    """Damping that makes a mass on a spring critically damped, :math:`c = 2 \\sqrt{k m}`.

    Args:
        stiffness: Spring stiffness :math:`k`, in [N/m].
        mass: The moving mass :math:`m`, in [kg].

    Returns:
        The damping :math:`c`, in [N s/m].
    """
    k = as_positive_scalar(stiffness, "stiffness", allow_zero=True)
    m = as_positive_scalar(mass, "mass")
    return 2.0 * math.sqrt(k * m)


def penalty_force(depth: float, depth_rate: float, stiffness: float, damping: float) -> float:
    """Magnitude of the unilateral penalty force, :math:`\\max(0, k \\delta + c \\dot\\delta)`
    if :math:`\\delta > 0`, else 0.

    Args:
        depth: Penetration depth :math:`\\delta`, in [m] (positive inside the wall).
        depth_rate: Its rate :math:`\\dot\\delta`, in [m/s] (positive going deeper).
        stiffness: Contact stiffness :math:`k`, in [N/m].
        damping: Contact damping :math:`c`, in [N s/m].

    Returns:
        The normal force in [N], never negative; it pushes the end-effector along :math:`+n`.
    """
    if depth <= 0.0:
        return 0.0
    return max(0.0, stiffness * depth + damping * depth_rate)


class ContactState(NamedTuple):
    """The contact between the end-effector and a plane at one instant."""

    depth: float
    """Penetration depth :math:`\\delta`, in [m]: positive inside the wall, negative on the
    free side (the distance to the plane)."""
    depth_rate: float
    """:math:`\\dot\\delta`, in [m/s], positive when going deeper."""
    force: float
    """Normal force magnitude :math:`\\ge 0` that the wall applies along :math:`+n`, in [N]."""
    in_contact: bool
    """``depth > 0``. Inside the wall the force can still be zero when leaving it fast."""


class PenaltyContact:
    """A plane with a unilateral spring-damper contact law (the helper every wall uses).

    The plane passes through ``point + offset * normal``: ``offset`` :math:`s` (in [m]) and
    its rate are how a wall body moves it along its normal.

    Args:
        point: A point :math:`p_w` of the plane at ``offset = 0``, world axes, in [m], (3,).
        normal: Normal :math:`n` pointing out of the wall toward the robot, world axes, (3,);
            any non-zero length, normalised here.
        stiffness: Contact stiffness :math:`k > 0`, in [N/m].
        damping: Contact damping :math:`c \\ge 0`, in [N s/m].

    Raises:
        InvalidInputError: Wrong shapes, non-finite values, a zero normal, ``stiffness <= 0``
            or ``damping < 0``.
    """

    def __init__(self, point: object, normal: object, stiffness: float, damping: float) -> None:
        self.point = as_vector(point, 3, "point").copy()
        self.normal = unit_normal(normal)
        self.stiffness = as_positive_scalar(stiffness, "stiffness")
        self.damping = as_positive_scalar(damping, "damping", allow_zero=True)
        self.point.flags.writeable = False
        self._height = float(self.point @ self.normal)  # p_w . n

    @property
    def height(self) -> float:
        """``point . normal``, in [m]: the plane's distance from the origin along the normal."""
        return self._height

    def evaluate(self, ee: EndEffectorState, offset: float = 0.0, offset_rate: float = 0.0) -> ContactState:
        """Depth, depth rate and normal force for the end-effector against the plane.

        Args:
            ee: End-effector state (position and linear velocity are used).
            offset: Displacement :math:`s` of the plane along :math:`n`, in [m].
            offset_rate: Its rate :math:`\\dot s`, in [m/s].
        """
        n = self.normal
        depth = self._height + offset - float(ee.position @ n)
        depth_rate = offset_rate - float(ee.velocity @ n)
        force = penalty_force(depth, depth_rate, self.stiffness, self.damping)
        return ContactState(depth, depth_rate, force, depth > 0.0)

    def wrench(self, force: float) -> np.ndarray:
        """``f_ext = [force * n; 0]`` for a normal force magnitude in [N], world axes, (6,).

        Args:
            force: Normal force magnitude, in [N].
        """
        out = np.zeros(6)
        if force:
            out[:3] = force * self.normal
        return out


def unit_normal(normal: object) -> np.ndarray:
    """``normal`` as a read-only unit vector (3,); raises InvalidInputError for a zero vector.

    Args:
        normal: Any non-zero vector, shape (3,).
    """
    n = as_vector(normal, 3, "normal")
    length = float(np.linalg.norm(n))
    if length < 1e-12:
        raise InvalidInputError(
            f"normal must be a non-zero vector, got {n}; give the direction pointing toward the robot"
        )
    n = n / length
    n.flags.writeable = False
    return n


def check_name(name: object) -> str:
    """An element name: a non-empty string without ``.`` (it prefixes log keys as
    ``name.key``).

    Args:
        name: The candidate name.
    """
    if not isinstance(name, str) or not name or "." in name:
        raise InvalidInputError(
            f"name must be a non-empty string without '.', got {name!r}; pass a name such as 'wall'"
        )
    return name


class SurfaceProperties:
    """The read-only properties of an element whose contact is ``self.surface`` (a
    :class:`PenaltyContact`): shared by the fixed wall and the wall bodies."""

    surface: PenaltyContact

    @property
    def point(self) -> np.ndarray:
        """A point of the surface (at rest, for a moving wall), world axes, in [m], (3,)."""
        return self.surface.point

    @property
    def normal(self) -> np.ndarray:
        """Unit normal toward the robot (for a moving wall also the direction of its motion),
        world axes, (3,)."""
        return self.surface.normal

    @property
    def stiffness(self) -> float:
        """Contact stiffness, in [N/m]."""
        return self.surface.stiffness

    @property
    def damping(self) -> float:
        """Contact damping, in [N s/m]."""
        return self.surface.damping
