"""Point-to-point quintic trajectories, and minimum jerk as their rest-to-rest case."""

from __future__ import annotations

import numpy as np

from puma_control.trajectories._common import (
    as_duration,
    as_signal_vector,
    as_sized_vector,
)
from puma_control.trajectories.piecewise_quintic import PiecewiseQuintic
from puma_control.validation import as_finite_scalar


class Quintic(PiecewiseQuintic):
    """Quintic polynomial from ``start`` to ``goal`` in ``duration``.

    With ``tau = t - t_start`` in ``[0, T]``, ``T = duration``, the position is the unique
    quintic ``p(tau) = sum_k c_k tau^k`` that satisfies the six boundary conditions

        p(0) = start,  dp/dt(0) = v0,  d^2p/dt^2(0) = a0,
        p(T) = goal,   dp/dt(T) = v1,  d^2p/dt^2(T) = a1

    (coefficients in :func:`~puma_control.trajectories.piecewise_quintic.quintic_coefficients`).
    Boundary velocities and accelerations default to zero (rest to rest, which is
    :class:`MinimumJerk`). Before ``t_start`` the trajectory holds ``start`` and after
    ``t_start + duration`` it holds ``goal``, with zero velocity and acceleration.

    Units: positions in [rad] for joint space or [m] (world axes) for task space; velocities
    per [s], accelerations per [s^2].
    """

    def __init__(
        self,
        start: object,
        goal: object,
        duration: float,
        *,
        t_start: float = 0.0,
        start_velocity: object = None,
        goal_velocity: object = None,
        start_acceleration: object = None,
        goal_acceleration: object = None,
    ) -> None:
        """Build the quintic.

        Args:
            start: Start position, shape ``(n,)``, in [rad] or [m].
            goal: Goal position, shape ``(n,)``, in [rad] or [m].
            duration: Time to go from start to goal, in [s], > 0.
            t_start: Time at which the motion starts, in [s].
            start_velocity: Velocity at ``t_start``, shape ``(n,)`` or scalar, in [rad/s] or
                [m/s]; default zero.
            goal_velocity: Velocity at the end, shape ``(n,)`` or scalar; default zero.
            start_acceleration: Acceleration at ``t_start``, shape ``(n,)`` or scalar, in
                [rad/s^2] or [m/s^2]; default zero.
            goal_acceleration: Acceleration at the end, shape ``(n,)`` or scalar; default zero.

        Raises:
            InvalidInputError: A vector of the wrong shape or with NaN or inf, or a duration
                that is not finite and > 0.
        """
        p0 = as_signal_vector(start, "start")
        n = p0.size
        p1 = as_sized_vector(goal, n, "goal")
        T = as_duration(duration)
        t0 = as_finite_scalar(t_start, "t_start")

        def boundary(value: object, name: str) -> np.ndarray:
            if value is None:
                return np.zeros(n)
            return as_sized_vector(value, n, name, allow_scalar=True)

        v0 = boundary(start_velocity, "start_velocity")
        v1 = boundary(goal_velocity, "goal_velocity")
        a0 = boundary(start_acceleration, "start_acceleration")
        a1 = boundary(goal_acceleration, "goal_acceleration")
        super().__init__(np.array([t0, t0 + T]), np.stack([p0, p1]), np.stack([v0, v1]), np.stack([a0, a1]))

    @property
    def start(self) -> np.ndarray:
        """Start position, shape ``(n,)`` (a copy)."""
        return self._knots[0, 0].copy()

    @property
    def goal(self) -> np.ndarray:
        """Goal position, shape ``(n,)`` (a copy)."""
        return self._knots[0, -1].copy()

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(start={self.start.tolist()}, goal={self.goal.tolist()}, "
            f"duration={self.duration}, t_start={self.t_start})"
        )


class MinimumJerk(Quintic):
    """Minimum-jerk motion from ``start`` to ``goal`` in ``duration``, at rest at both ends.

    Among all motions with zero velocity and acceleration at both ends, the one that minimises
    the integral of the squared jerk ``int_0^T |d^3p/dt^3|^2 dt`` is (Flash & Hogan, 1985)

        p(t) = start + (goal - start) (10 s^3 - 15 s^4 + 6 s^5),    s = (t - t_start) / T,

    which is exactly the :class:`Quintic` with zero boundary velocities and accelerations; this
    class is that quintic (same code), with a signature that cannot set them.
    """

    def __init__(self, start: object, goal: object, duration: float, *, t_start: float = 0.0) -> None:
        """Build the minimum-jerk motion.

        Args:
            start: Start position, shape ``(n,)``, in [rad] or [m].
            goal: Goal position, shape ``(n,)``, in [rad] or [m].
            duration: Time to go from start to goal, in [s], > 0.
            t_start: Time at which the motion starts, in [s].

        Raises:
            InvalidInputError: A vector of the wrong shape or with NaN or inf, or a duration
                that is not finite and > 0.
        """
        super().__init__(start, goal, duration, t_start=t_start)
