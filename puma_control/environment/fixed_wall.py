"""``PenaltyWall``: a fixed wall, a plane with the unilateral penalty contact of
:mod:`puma_control.environment.penalty` (geometry, signs and default gains are there)."""

from __future__ import annotations

import numpy as np

from puma_control.environment.base import EndEffectorState
from puma_control.environment.compiled_spec import WALL_LOG, CompiledElement, wall_element
from puma_control.environment.penalty import (
    DEFAULT_CONTACT_STIFFNESS,
    ContactState,
    PenaltyContact,
    SurfaceProperties,
    check_name,
    critical_damping,
)
from puma_control.errors import InvalidInputError
from puma_control.validation import as_positive_scalar

__all__ = ["PenaltyWall"]


class PenaltyWall(SurfaceProperties):
    """A fixed wall: a plane with unilateral penalty contact (no state).

    Force on the end-effector, world axes: ``f_ext = n max(0, k delta + c delta_dot)`` while
    ``delta = (point - p) . n > 0``, else 0; no torque (see :mod:`puma_control.environment.penalty`). It is a
    contact: the tool's force sensor reads ``-f_ext``.

    Args:
        point: A point of the wall's surface, world axes, in [m], (3,).
        normal: Surface normal pointing out of the wall toward the robot, (3,) (normalised).
        stiffness: Contact stiffness, in [N/m].
        damping: Contact damping, in [N s/m]; ``None`` gives
            ``critical_damping(stiffness, ee_mass)``: no bounce for that end-effector.
        name: Prefix of its logged signals.
        ee_mass: Apparent mass of the end-effector along the normal, in [kg], > 0, used when
            ``damping`` is None (for example ``gains.apparent_mass(model, q0, normal)``).

    Raises:
        InvalidInputError: Neither ``damping`` nor ``ee_mass`` given, or a bad value.

    Logged signals: ``offset`` (always 0, [m], for uniformity with the moving walls),
    ``depth`` [m], ``force`` (normal force magnitude, [N]), ``in_contact`` (0.0 or 1.0).
    """

    contact = True

    def __init__(
        self,
        point: object,
        normal: object,
        stiffness: float = DEFAULT_CONTACT_STIFFNESS,
        damping: float | None = None,
        name: str = "wall",
        *,
        ee_mass: float | None = None,
    ) -> None:
        self.name = check_name(name)
        k = as_positive_scalar(stiffness, "stiffness")
        if damping is None and ee_mass is None:
            raise InvalidInputError(
                "PenaltyWall needs its damping [N s/m] or the end-effector's apparent mass along the normal, "
                "ee_mass [kg], for a critically damped contact; pass ee_mass="
                "puma_control.controllers.gains.apparent_mass(model, q0, normal), or damping=..."
            )
        c = critical_damping(k, as_positive_scalar(ee_mass, "ee_mass")) if damping is None else damping
        self.surface = PenaltyContact(point, normal, k, c)

    @property
    def state_size(self) -> int:
        """0: the wall does not move."""
        return 0

    def initial_state(self) -> np.ndarray:
        """Empty state, shape (0,)."""
        return np.zeros(0)

    def contact_state(self, ee: EndEffectorState) -> ContactState:
        """Depth, depth rate and normal force at this instant.

        Args:
            ee: End-effector state (position and linear velocity are used).
        """
        return self.surface.evaluate(ee)

    def evaluate(self, t: float, ee: EndEffectorState, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``f_ext`` in world axes, (6,), and an empty derivative, (0,).

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).
        """
        return self.surface.wrench(self.surface.evaluate(ee).force), np.zeros(0)

    def log(self, t: float, ee: EndEffectorState, state: np.ndarray) -> dict[str, float | np.ndarray]:
        """``offset``, ``depth``, ``force``, ``in_contact``.

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).
        """
        contact = self.surface.evaluate(ee)
        return {
            "offset": 0.0,
            "depth": contact.depth,
            "force": contact.force,
            "in_contact": float(contact.in_contact),
        }

    def compiled_element(self) -> CompiledElement | None:
        """This wall for the compiled step (:mod:`puma_control.environment.compiled_spec`);
        None for a subclass."""
        return wall_element("fixed", self, WALL_LOG) if type(self) is PenaltyWall else None

    def __repr__(self) -> str:
        return (
            f"PenaltyWall(point={self.point.tolist()}, normal={self.normal.tolist()}, "
            f"stiffness={self.stiffness}, damping={self.damping}, name={self.name!r})"
        )
