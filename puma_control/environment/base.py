"""The environment contract: elements that push on the end-effector, and their composition.

Force convention (the package's one convention): an element returns the wrench
``[force; torque]`` that the environment applies to the end-effector at the end-effector
frame's origin, in world axes, ``f_ext``. The robot's dynamics are
``H q'' + C q' + g = tau + J^T f_ext``. A force sensor at the tool measures the force the tool
applies to the environment, ``f_contact = -f_ext``, summed over the elements that are
contacts (``contact = True``); an applied disturbance is not a contact and is not sensed.

An element may have a continuous state (a wall body's position and velocity) that the
simulator integrates together with the robot's ``(q, v)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from puma_control.errors import InvalidInputError


class EndEffectorState(NamedTuple):
    """Kinematic state of the end-effector frame, world axes (a NamedTuple: built several
    times per integration step, so it must be cheap).

    Attributes:
        position: Origin of the frame, in [m], shape (3,).
        velocity: Linear velocity of the origin, in [m/s], shape (3,).
        rotation: Rotation frame -> world, shape (3, 3).
        angular_velocity: Angular velocity, in [rad/s], shape (3,).
    """

    position: np.ndarray
    velocity: np.ndarray
    rotation: np.ndarray
    angular_velocity: np.ndarray


@runtime_checkable
class EnvironmentElement(Protocol):
    """One thing that pushes on the end-effector: a wall, a wall body, an applied wrench."""

    name: str
    """Short name, used as the prefix of its logged signals."""
    contact: bool
    """True if its force is a contact force that the tool's force sensor measures."""

    @property
    def state_size(self) -> int:
        """Size of the element's continuous state (0 if it has none)."""
        ...

    def initial_state(self) -> np.ndarray:
        """The state at the start of a simulation, shape (state_size,)."""
        ...

    def evaluate(self, t: float, ee: EndEffectorState, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Wrench on the end-effector and the state's time derivative.

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).

        Returns:
            ``(wrench, state_derivative)``: ``f_ext`` as ``[force; torque]`` in [N], [N m],
            world axes, shape (6,); and d(state)/dt, shape (state_size,).
        """
        ...

    def log(self, t: float, ee: EndEffectorState, state: np.ndarray) -> dict[str, float | np.ndarray]:
        """Signals to record at this instant (state, penetration, force magnitude, ...);
        the same keys and shapes every call.

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).
        """
        ...


class Environment:
    """A set of elements acting together; the simulator's view of the world.

    Args:
        elements: The elements; their states are stacked in this order.
    """

    def __init__(self, elements: Sequence[EnvironmentElement] = ()) -> None:
        self.elements = tuple(elements)
        names = [element.name for element in self.elements]
        if len(set(names)) != len(names):
            raise InvalidInputError(f"environment element names must be unique, got {names}; rename one (name=...)")
        sizes = [int(element.state_size) for element in self.elements]
        bounds = np.cumsum([0, *sizes])
        self._slices = [slice(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:], strict=False)]
        self.state_size = int(bounds[-1])

    def __bool__(self) -> bool:
        return bool(self.elements)

    def initial_state(self) -> np.ndarray:
        """Stacked initial states, shape (state_size,)."""
        if not self.elements:
            return np.zeros(0)
        return np.concatenate([np.asarray(e.initial_state(), dtype=np.float64).reshape(-1) for e in self.elements])

    def evaluate(self, t: float, ee: EndEffectorState, state: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Total wrench ``f_ext`` (6,), the contact part of it (6,) and the stacked state
        derivative (state_size,).

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The stacked states of the elements, shape (state_size,).
        """
        total = np.zeros(6)
        contact = np.zeros(6)
        derivative = np.empty(self.state_size)
        for element, part in zip(self.elements, self._slices, strict=False):
            wrench, element_derivative = element.evaluate(t, ee, state[part])
            total += wrench
            if element.contact:
                contact += wrench
            derivative[part] = element_derivative
        return total, contact, derivative

    def log(self, t: float, ee: EndEffectorState, state: np.ndarray) -> dict[str, float | np.ndarray]:
        """Every element's signals, keys prefixed by the element's name (``"wall.force"``).

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The stacked states of the elements, shape (state_size,).
        """
        out: dict[str, float | np.ndarray] = {}
        for element, part in zip(self.elements, self._slices, strict=False):
            for key, value in element.log(t, ee, state[part]).items():
                out[f"{element.name}.{key}"] = value
        return out
