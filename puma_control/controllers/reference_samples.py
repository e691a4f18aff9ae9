"""A controller's reference at the control instants of a run, computed in one vectorised pass.

The simulator calls a controller's optional ``prepare(times)`` with the instants at which it
will call ``update`` (see :mod:`puma_control.controllers.base`). The controllers of this
package then sample their reference there once (``reference.sample(times)``) and look each
update's time up instead of evaluating the trajectory: a lookup costs a fraction of one
evaluation. Any other time (a caller that does not prepare, or a time off the prepared
instants) evaluates the trajectory as before.
"""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.trajectories import Trajectory, TrajectoryPoint


class ReferenceSamples:
    """A trajectory's values at given instants, looked up by time.

    Args:
        reference: The trajectory.
        times: The instants, in [s], shape (m,), increasing and evenly spaced (those of a
            run: ``t0 + k * control_period``); an uneven grid only makes lookups miss.
    """

    def __init__(self, reference: Trajectory, times: np.ndarray) -> None:
        self.reference = reference
        times = np.asarray(times, dtype=np.float64).reshape(-1)
        point = reference.sample(times)
        self._position, self._velocity, self._acceleration = point.position, point.velocity, point.acceleration
        self._times = times.tolist()
        self._count = len(self._times)
        self._t0 = self._times[0] if self._count else 0.0
        span = self._times[-1] - self._t0 if self._count > 1 else 0.0
        self._period = span / (self._count - 1) if span > 0.0 else 1.0
        self._next = 0  # the index after the last one looked up: a run asks for them in turn

    def table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions, velocities and accelerations at the instants, each C-contiguous of shape
        (m, n) (shared, not copies: read them only)."""
        return tuple(np.ascontiguousarray(a) for a in (self._position, self._velocity, self._acceleration))  # type: ignore[return-value]

    def at(self, t: float) -> TrajectoryPoint:
        """The reference at ``t`` [s]: the stored sample if ``t`` is one of the instants, else
        ``reference.evaluate(t)``.

        Args:
            t: Time, in [s].
        """
        index = self._next
        if not (index < self._count and self._times[index] == t):
            offset = (t - self._t0) / self._period + 0.5  # NaN fails both comparisons
            if not 0.0 <= offset < self._count:
                return self.reference.evaluate(t)
            index = int(offset)
            if self._times[index] != t:
                return self.reference.evaluate(t)
        self._next = index + 1
        return TrajectoryPoint(self._position[index], self._velocity[index], self._acceleration[index])


def reference_samples(reference: Trajectory, times: object) -> ReferenceSamples:
    """:class:`ReferenceSamples` of ``reference`` at ``times``, for a controller's ``prepare``.

    Args:
        reference: The controller's trajectory.
        times: The control instants of the coming run, in [s], shape (m,).

    Raises:
        InvalidInputError: ``times`` is not a finite vector of increasing times.
    """
    values = np.asarray(times, dtype=np.float64)
    if values.ndim != 1 or not np.isfinite(values).all() or (np.diff(values) <= 0).any():
        raise InvalidInputError(
            f"prepare(times) takes the control instants as increasing finite times in [s], got {times!r}; "
            "pass t0 + period * arange(m)"
        )
    return ReferenceSamples(reference, values)
