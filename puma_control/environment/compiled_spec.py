"""How an environment element describes itself to the simulator's compiled step.

Each element class of this package has ``compiled_element()``, returning a
:class:`CompiledElement` (its parameters as plain numbers and arrays, and the names and
shapes of its ``log()`` signals in order) or None where the compiled step would not give its
Python numbers: a subclass (whose methods may differ), a profile of time that is not one of
the package's (:class:`~puma_control.trajectories.profile_base.CompiledProfile`). Any other
element, such as a user's own :class:`~puma_control.environment.base.EnvironmentElement`, has
no description, and a run with it integrates in Python
(:mod:`puma_control.simulation.native_environment`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from puma_control.environment.penalty import PenaltyContact
from puma_control.trajectories.profile_base import CompiledProfile
from puma_control.trajectories.profiles import compiled_profile

WALL_LOG = (("offset", ()), ("depth", ()), ("force", ()), ("in_contact", ()))
"""The fixed wall's logged signals and their shapes, in order."""
BODY_LOG = (("offset", ()), ("velocity", ()), ("depth", ()), ("force", ()), ("in_contact", ()))
"""A wall body's logged signals (the prescribed-force wall adds ``applied_force``)."""
WRENCH_LOG = (("force", (3,)), ("torque", (3,)))
"""The applied wrench's logged signals."""


class CompiledElement(NamedTuple):
    """An element as the compiled step takes it (``native/environment.hpp``).

    Attributes:
        kind: ``"fixed"`` (PenaltyWall), ``"prescribed"`` (PrescribedForceWall), ``"spring"``
            (SpringWall) or ``"wrench"`` (AppliedWrench).
        log: ``(name, shape)`` of each signal of the element's ``log()``, in order.
        contact: Whether the force sensor sees its force.
        normal: A wall's unit normal toward the robot, world axes, (3,).
        height: A wall's ``point . normal``, in [m].
        stiffness: A wall's contact stiffness, in [N/m].
        damping: A wall's contact damping, in [N s/m].
        mass: A wall body's mass, in [kg].
        ground_stiffness: A spring wall's stiffness to ground, in [N/m].
        ground_damping: A wall body's damping to ground, in [N s/m].
        profile: The prescribed wall's force [N], or the wrench's value, as a profile of time.
        ee_axes: Whether the wrench is given in the end-effector's axes (else world axes).
    """

    kind: str
    log: tuple[tuple[str, tuple[int, ...]], ...]
    contact: bool = True
    normal: np.ndarray | None = None
    height: float = 0.0
    stiffness: float = 0.0
    damping: float = 0.0
    mass: float = 1.0
    ground_stiffness: float = 0.0
    ground_damping: float = 0.0
    profile: CompiledProfile | None = None
    ee_axes: bool = False


def wall_element(kind: str, wall: object, log: tuple[tuple[str, tuple[int, ...]], ...]) -> CompiledElement | None:
    """A wall of the package (fixed or a body) for the compiled step, or None where its
    contact is not the package's :class:`~puma_control.environment.penalty.PenaltyContact`, it
    is not a contact, or its force profile has no compiled form.

    Args:
        kind: ``"fixed"``, ``"prescribed"`` or ``"spring"``.
        wall: The wall (its ``surface`` and, for a body, ``mass``, ``ground_damping``,
            ``ground_stiffness`` or ``force_profile``).
        log: Its logged signals, ``(name, shape)`` in order.
    """
    surface = getattr(wall, "surface", None)
    if type(surface) is not PenaltyContact or getattr(wall, "contact", None) is not True:
        return None
    profile = compiled_profile(wall.force_profile) if kind == "prescribed" else None  # type: ignore[attr-defined]
    if kind == "prescribed" and (profile is None or profile.values.shape[1] != 1):
        return None
    return CompiledElement(
        kind,
        log,
        normal=np.array(surface.normal, dtype=np.float64),
        height=surface.height,
        stiffness=surface.stiffness,
        damping=surface.damping,
        mass=float(getattr(wall, "mass", 1.0)),
        ground_stiffness=float(getattr(wall, "ground_stiffness", 0.0)),
        ground_damping=float(getattr(wall, "ground_damping", 0.0)),
        profile=profile,
    )
