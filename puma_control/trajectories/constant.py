"""A constant reference (a set point)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from puma_control.trajectories._common import (
    TrajectoryBase,
    as_signal_vector,
    as_time,
    as_time_array,
)
from puma_control.trajectories.trajectory import TrajectoryPoint


class Constant(TrajectoryBase):
    """Constant position with zero velocity and acceleration, at every time.

    ``p(t) = position``, ``dp/dt = d^2p/dt^2 = 0``. It has no motion, so
    ``t_start = t_end = 0`` and ``duration = 0``: it is already at its end value.

    Units: the position in [rad] for joint space or [m] (world axes) for task space.
    """

    def __init__(self, position: object) -> None:
        """Build the set point.

        Args:
            position: The position to hold, shape ``(n,)``, in [rad] or [m].

        Raises:
            InvalidInputError: Not a non-empty 1-D array, or containing NaN or inf.
        """
        self._position = as_signal_vector(position, "position")
        self._dim = self._position.size
        self._t_start = 0.0
        self._t_end = 0.0
        self._point = np.zeros((3, self._dim))
        self._point[0] = self._position

    @property
    def position(self) -> np.ndarray:
        """The held position, shape ``(n,)`` (a copy)."""
        return self._position.copy()

    def evaluate(self, t: float) -> TrajectoryPoint:
        """Reference at time ``t`` in [s]; fields of shape ``(n,)``."""
        as_time(t)
        return TrajectoryPoint(*self._point.copy())

    def sample(self, t: ArrayLike) -> TrajectoryPoint:
        """Reference at the times ``t`` in [s], shape ``(m,)``; fields of shape ``(m, n)``."""
        times = as_time_array(t)
        out = np.zeros((3, len(times), self._dim))
        out[0] = self._position
        return TrajectoryPoint(out[0], out[1], out[2])

    def __repr__(self) -> str:
        return f"Constant(position={self._position.tolist()})"
