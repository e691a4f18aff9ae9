"""The sum of trajectories (for example a motion plus an offset or a superposed sinusoid)."""

from __future__ import annotations

from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError
from puma_control.trajectories._common import TrajectoryBase, as_time, as_time_array
from puma_control.trajectories.trajectory import Trajectory, TrajectoryPoint


class Sum(TrajectoryBase):
    """Component-wise sum of trajectories of the same dimension.

    ``p(t) = sum_i p_i(t)``, and likewise for velocity and acceleration (differentiation is
    linear). Each term holds outside its own time window, so the sum moves on the union of the
    windows: ``t_start = min_i t_start_i``, ``t_end = max_i t_end_i`` over the terms that move
    (``duration > 0``; a :class:`~puma_control.trajectories.Constant` does not widen the
    window). An offset is ``Sum(trajectory, Constant(offset))``.
    """

    def __init__(self, *terms: Trajectory) -> None:
        """Build the sum.

        Args:
            terms: One or more trajectories, all with the same ``dim``.

        Raises:
            InvalidInputError: No terms, a term that is not a trajectory, or different
                dimensions.
        """
        if not terms:
            raise InvalidInputError("Sum needs at least one trajectory, got none; pass one or more")
        for index, term in enumerate(terms):
            if not isinstance(term, Trajectory):
                raise InvalidInputError(
                    f"term {index} of Sum is a {type(term).__name__}, not a Trajectory; "
                    f"wrap a fixed vector as Constant(vector)"
                )
        dims = [term.dim for term in terms]
        if len(set(dims)) != 1:
            raise InvalidInputError(
                f"all terms of Sum must have the same dim, got dims {dims}; pass terms of one dimension"
            )
        self._terms = tuple(terms)
        self._dim = dims[0]
        moving = [term for term in terms if term.duration > 0.0] or list(terms)
        self._t_start = min(term.t_start for term in moving)
        self._t_end = max(term.t_end for term in moving)

    @property
    def terms(self) -> tuple[Trajectory, ...]:
        """The summed trajectories."""
        return self._terms

    def evaluate(self, t: float) -> TrajectoryPoint:
        """Reference at time ``t`` in [s]; fields of shape ``(n,)``."""
        t = as_time(t)
        first, *rest = self._terms
        position, velocity, acceleration = first.evaluate(t)
        position, velocity, acceleration = position.copy(), velocity.copy(), acceleration.copy()
        for term in rest:
            point = term.evaluate(t)
            position += point.position
            velocity += point.velocity
            acceleration += point.acceleration
        return TrajectoryPoint(position, velocity, acceleration)

    def sample(self, t: ArrayLike) -> TrajectoryPoint:
        """Reference at the times ``t`` in [s], shape ``(m,)``; fields of shape ``(m, n)``."""
        times = as_time_array(t)
        first, *rest = self._terms
        position, velocity, acceleration = (field.copy() for field in first.sample(times))
        for term in rest:
            point = term.sample(times)
            position += point.position
            velocity += point.velocity
            acceleration += point.acceleration
        return TrajectoryPoint(position, velocity, acceleration)

    def __repr__(self) -> str:
        return f"Sum({', '.join(repr(term) for term in self._terms)})"
