"""A wrench applied at the end-effector: a disturbance, not a contact.

Used for the robust study's disturbance, 150 N along each axis of the end-effector frame:

    >>> from puma_control.environment.wrench import AppliedWrench
    >>> disturbance = AppliedWrench([150.0, 150.0, 150.0], frame="ee")
"""

from __future__ import annotations

import numpy as np

from puma_control.environment.base import EndEffectorState
from puma_control.environment.compiled_spec import WRENCH_LOG, CompiledElement
from puma_control.environment.penalty import check_name
from puma_control.errors import InvalidInputError
from puma_control.trajectories.profiles import ProfileLike, as_profile, compiled_profile

__all__ = ["FRAMES", "AppliedWrench"]

#: The frames a wrench can be given in.
FRAMES = ("world", "ee")


class AppliedWrench:
    """A force or wrench applied at the end-effector origin, constant or a function of time.

    The value :math:`w(t)` is a force :math:`f` (3,) in [N] (no torque) or a wrench
    :math:`[f; \\tau]` (6,) in [N], [N m], given in

    - ``frame="world"``: world axes, ``f_ext = [f; tau]``;
    - ``frame="ee"``: the end-effector frame's axes, rotated to world axes with the frame's
      rotation :math:`R` (frame -> world) at each instant, ``f_ext = [R f; R tau]``; the
      force follows the end-effector as it turns.

    ``f_ext`` is the wrench on the end-effector, entering the robot's dynamics as
    :math:`J^T f_{ext}`. It is not a contact (``contact = False`` by default): the tool's
    force sensor does not see it. It has no state.

    Args:
        profile_or_constant: A (3,) or (6,) array, or a vector profile
            (:mod:`~puma_control.trajectories.profiles`, e.g. ``Step(1.0, 0.0, [0, 0, 50])``),
            or any callable of ``t`` in [s] returning a (3,) or (6,) array.
        frame: ``"world"`` or ``"ee"``.
        name: Prefix of its logged signals.
        contact: Set True for a force the force sensor does measure (a push on the tool).

    Logged signals: ``force`` (3,) [N] and ``torque`` (3,) [N m], world axes.

    Raises:
        InvalidInputError: An unknown frame, or a value that is not (3,) or (6,) (at
            construction for constants and profiles, at evaluation for other callables).
    """

    def __init__(
        self,
        profile_or_constant: ProfileLike,
        frame: str = "world",
        name: str = "disturbance",
        *,
        contact: bool = False,
    ) -> None:
        if frame not in FRAMES:
            raise InvalidInputError(f"frame is {frame!r}; use one of {FRAMES}")
        self.frame = frame
        self.name = check_name(name)
        self.contact = bool(contact)
        self.profile = as_profile(profile_or_constant, "profile_or_constant", shapes=((3,), (6,)))

    @property
    def state_size(self) -> int:
        """0: no state."""
        return 0

    def initial_state(self) -> np.ndarray:
        """Empty state, shape (0,)."""
        return np.zeros(0)

    def wrench(self, t: float, ee: EndEffectorState) -> np.ndarray:
        """``f_ext = [force; torque]`` in world axes at time ``t`` in [s], (6,).

        Args:
            t: Time, in [s].
            ee: End-effector state (its rotation is used for end-effector axes).
        """
        value = np.asarray(self.profile(t), dtype=np.float64)
        out = np.zeros(6)
        if value.shape == (3,):
            out[:3] = value
        elif value.shape == (6,):
            out[:] = value
        else:
            raise InvalidInputError(
                f"{self.name}: the wrench profile must return a force (3,) or a wrench (6,), "
                f"got shape {value.shape} at t={t}; return 3 or 6 numbers"
            )
        if self.frame == "ee":
            rotation = ee.rotation
            out[:3] = rotation @ out[:3]
            out[3:] = rotation @ out[3:]
        return out

    def evaluate(self, t: float, ee: EndEffectorState, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``f_ext`` in world axes, (6,), and an empty derivative, (0,).

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).
        """
        return self.wrench(t, ee), np.zeros(0)

    def log(self, t: float, ee: EndEffectorState, state: np.ndarray) -> dict[str, float | np.ndarray]:
        """``force`` (3,) [N] and ``torque`` (3,) [N m], world axes.

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).
        """
        out = self.wrench(t, ee)
        return {"force": out[:3].copy(), "torque": out[3:].copy()}

    def compiled_element(self) -> CompiledElement | None:
        """This wrench for the compiled step (:mod:`puma_control.environment.compiled_spec`);
        None for a subclass or a profile without a compiled form."""
        profile = compiled_profile(self.profile) if type(self) is AppliedWrench else None
        if profile is None or profile.values.shape[1] not in (3, 6) or self.frame not in FRAMES:
            return None
        return CompiledElement(
            "wrench", WRENCH_LOG, contact=bool(self.contact), profile=profile, ee_axes=self.frame == "ee"
        )

    def __repr__(self) -> str:
        return f"AppliedWrench({self.profile!r}, frame={self.frame!r}, name={self.name!r}, contact={self.contact})"
