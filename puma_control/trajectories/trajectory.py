"""The ``Trajectory`` protocol and the ``TrajectoryPoint`` it returns.

A trajectory is a vector signal of time with two derivatives: position, velocity and
acceleration of ``dim`` components. Joint-space and task-space references are the same classes;
only the meaning of the components differs:

- joint space: positions in [rad] (or [m] for a prismatic joint), velocities in [rad/s],
  accelerations in [rad/s^2], in the order of the model's ``q``;
- task space: positions in [m], velocities in [m/s], accelerations in [m/s^2], of a frame's
  origin expressed in world axes.

Time ``t`` is the absolute (simulation) time in [s]. Every trajectory is defined on the whole
real line: on ``[t_start, t_end]`` it follows its law, before ``t_start`` it holds its start
position and after ``t_end`` its end position, with zero velocity and acceleration.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike


class TrajectoryPoint(NamedTuple):
    """Position, velocity and acceleration of a trajectory at one time or at many times.

    From :meth:`Trajectory.evaluate` each field has shape ``(n,)``; from
    :meth:`Trajectory.sample` each has shape ``(len(t), n)``, one row per time. The arrays are
    fresh on every call (they may be views of one fresh buffer): changing them never changes the
    trajectory or a later result.
    """

    position: np.ndarray
    """Position, in [rad] (joint space) or [m] (task space, world axes)."""
    velocity: np.ndarray
    """Time derivative of the position, in [rad/s] or [m/s]."""
    acceleration: np.ndarray
    """Second time derivative of the position, in [rad/s^2] or [m/s^2]."""


@runtime_checkable
class Trajectory(Protocol):
    """A reference signal ``t -> (p(t), dp/dt(t), d^2p/dt^2(t))`` of ``dim`` components.

    Any object with these members can be used as a reference by the controllers.
    """

    @property
    def dim(self) -> int:
        """Number of components ``n`` of the signal."""
        ...

    @property
    def t_start(self) -> float:
        """Time in [s] at which the motion starts; before it the start position is held."""
        ...

    @property
    def t_end(self) -> float:
        """Time in [s] at which the motion ends (``inf`` if it never does); after it the end
        position is held."""
        ...

    @property
    def duration(self) -> float:
        """``t_end - t_start``, in [s]."""
        ...

    def evaluate(self, t: float) -> TrajectoryPoint:
        """Reference at one time.

        Args:
            t: Time in [s], a finite scalar.

        Returns:
            Position, velocity and acceleration, each of shape ``(n,)``.
        """
        ...

    def sample(self, t: ArrayLike) -> TrajectoryPoint:
        """Reference at many times at once (for plots and logs).

        Args:
            t: Times in [s], a finite 1-D array of any order.

        Returns:
            Position, velocity and acceleration, each of shape ``(len(t), n)``.
        """
        ...


def held_outside(
    times: np.ndarray,
    law: TrajectoryPoint,
    t_start: float,
    t_end: float,
    hold_start: np.ndarray,
    hold_end: np.ndarray,
) -> TrajectoryPoint:
    """Samples of a law on ``[t_start, t_end]`` with the holds of the module docstring outside
    it: rows before ``t_start`` become ``hold_start``, rows after ``t_end`` ``hold_end``
    (in place).

    Args:
        times: Sample times, in [s], shape (N,).
        law: The law's position, velocity and acceleration at ``times``, each (N, n).
        t_start: Start of the law, in [s].
        t_end: End of the law, in [s].
        hold_start: Position, velocity and acceleration held before ``t_start``, (3, n).
        hold_end: Those held after ``t_end``, (3, n).
    """
    before, after = times < t_start, times > t_end
    for row, field in enumerate(law):
        field[before] = hold_start[row]
        field[after] = hold_end[row]
    return law
