"""Piecewise quintic trajectories through via points."""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.trajectories.piecewise_quintic import PiecewiseQuintic
from puma_control.validation import as_matrix


def via_point_derivatives(times: np.ndarray, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Heuristic velocities and accelerations at the via points (rest at both ends).

    With segment durations ``h_k = t_{k+1} - t_k`` and slopes ``s_k = (p_{k+1} - p_k) / h_k``,
    at each interior point ``i`` and for each component:

    - velocity: the three-point finite difference on the non-uniform grid,

          v_i = (h_i s_{i-1} + h_{i-1} s_i) / (h_{i-1} + h_i),

      exact for quadratics, but set to zero where the slopes change sign or one is zero
      (the point is a local extremum: stopping there avoids overshooting it; Siciliano et al.,
      *Robotics*, 2009, sec. 4.2.1);
    - acceleration: the three-point second difference ``a_i = 2 (s_i - s_{i-1}) / (h_{i-1} +
      h_i)``, also exact for quadratics.

    Velocities and accelerations are zero at the first and last points.

    Args:
        times: Strictly increasing times in [s], shape ``(m,)``, ``m >= 2``.
        positions: Positions at those times, shape ``(m, n)``.

    Returns:
        Velocities (per [s]) and accelerations (per [s^2]), each of shape ``(m, n)``.
    """
    h = np.diff(times)[:, None]
    slopes = np.diff(positions, axis=0) / h
    velocities = np.zeros_like(positions)
    accelerations = np.zeros_like(positions)
    left, right = slopes[:-1], slopes[1:]
    h_left, h_right = h[:-1], h[1:]
    average = (h_right * left + h_left * right) / (h_left + h_right)
    velocities[1:-1] = np.where(left * right > 0.0, average, 0.0)
    accelerations[1:-1] = 2.0 * (right - left) / (h_left + h_right)
    return velocities, accelerations


class QuinticViaPoints(PiecewiseQuintic):
    """Piecewise quintic through via points, continuous in position, velocity, acceleration.

    Between consecutive points ``(t_k, p_k)`` and ``(t_{k+1}, p_{k+1})`` the position is the
    quintic that matches position, velocity and acceleration at both points; since neighbouring
    segments share the values at their common point, the trajectory is C2 and passes exactly
    through every via point.

    The velocities and accelerations at the points are given, or by default chosen by
    :func:`via_point_derivatives`: finite differences of the points (a local, cheap heuristic,
    chosen over a global C2 spline so that moving one point changes only the neighbouring
    segments), zero velocity where the motion reverses, and rest at the first and last points.

    Before ``times[0]`` the trajectory holds the first point and after ``times[-1]`` the last,
    with zero velocity and acceleration.

    Units: positions in [rad] for joint space or [m] (world axes) for task space; velocities
    per [s], accelerations per [s^2]; times in [s].
    """

    def __init__(
        self,
        times: object,
        positions: object,
        *,
        velocities: object = None,
        accelerations: object = None,
    ) -> None:
        """Build the trajectory.

        Args:
            times: Times of the points in [s], shape ``(m,)``, ``m >= 2``, strictly increasing.
            positions: The points, shape ``(m, n)``, one row per time, in [rad] or [m].
            velocities: Velocities at the points, shape ``(m, n)``, in [rad/s] or [m/s];
                default: the heuristic of :func:`via_point_derivatives`.
            accelerations: Accelerations at the points, shape ``(m, n)``, in [rad/s^2] or
                [m/s^2]; default: the heuristic of :func:`via_point_derivatives`.

        Raises:
            InvalidInputError: Wrong shapes, NaN or inf, fewer than two points, or times that
                are not strictly increasing.
        """
        try:
            times_array = np.asarray(times, dtype=np.float64)
            positions_array = np.asarray(positions, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"times and positions must be numeric arrays: {exc}; pass numbers") from None
        if times_array.ndim != 1 or times_array.size < 2:
            raise InvalidInputError(
                f"times must be a 1-D array of at least 2 times in [s], got shape {times_array.shape}; pass two or more"
            )
        m = times_array.size
        shape = positions_array.shape
        if len(shape) != 2 or shape[0] != m or shape[1] == 0:
            raise InvalidInputError(
                f"positions must have shape ({m}, n), one row per time, got shape {shape}; give one row per time"
            )
        times_array = as_matrix(times_array[None, :], (1, m), "times")[0].copy()
        positions_array = as_matrix(positions_array, shape, "positions").copy()
        steps = np.diff(times_array)
        if not (steps > 0.0).all():
            bad = np.flatnonzero(steps <= 0.0).tolist()
            raise InvalidInputError(
                f"times must be strictly increasing, but times[i + 1] <= times[i] for i in {bad}; "
                f"sort the points by time and remove duplicates"
            )
        heuristic = via_point_derivatives(times_array, positions_array)
        default_velocities, default_accelerations = heuristic
        if velocities is None:
            velocities_array = default_velocities
        else:
            velocities_array = as_matrix(velocities, shape, "velocities").copy()
        if accelerations is None:
            accelerations_array = default_accelerations
        else:
            accelerations_array = as_matrix(accelerations, shape, "accelerations").copy()
        super().__init__(times_array, positions_array, velocities_array, accelerations_array)

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(points={len(self._times)}, dim={self.dim}, "
            f"t_start={self.t_start}, t_end={self.t_end})"
        )
