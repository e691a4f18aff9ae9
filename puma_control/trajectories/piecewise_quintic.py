"""Piecewise quintic polynomials through knots with given position, velocity and acceleration.

This is the one evaluation engine behind :class:`~puma_control.trajectories.Quintic` (one
segment), :class:`~puma_control.trajectories.MinimumJerk` (one segment, rest to rest) and
:class:`~puma_control.trajectories.QuinticViaPoints` (several segments).

On segment ``k``, between knots ``t_k < t_{k+1}``, with ``tau = t - t_k`` and
``T = t_{k+1} - t_k``, the position is

    p(tau) = c0 + c1 tau + c2 tau^2 + c3 tau^3 + c4 tau^4 + c5 tau^5,

the unique quintic that matches position, velocity and acceleration at both knots
(:func:`quintic_coefficients`). Neighbouring segments share their knot values, so the whole
signal is continuous in position, velocity and acceleration (C2) for any knot derivatives.
"""

from __future__ import annotations

import math
from bisect import bisect_right

import numpy as np
from numpy.typing import ArrayLike

from puma_control.trajectories._common import TrajectoryBase, as_time, as_time_array
from puma_control.trajectories.trajectory import TrajectoryPoint


def quintic_coefficients(
    duration: np.ndarray,
    p0: np.ndarray,
    v0: np.ndarray,
    a0: np.ndarray,
    p1: np.ndarray,
    v1: np.ndarray,
    a1: np.ndarray,
) -> np.ndarray:
    """Coefficients of the quintics that match boundary positions, velocities, accelerations.

    With ``T`` the duration and the residuals left after the quadratic start terms,

        P = p1 - p0 - v0 T - a0 T^2 / 2,    V = (v1 - v0 - a0 T) T,    A = (a1 - a0) T^2,

    the coefficients are ``c0 = p0``, ``c1 = v0``, ``c2 = a0 / 2`` and

        c3 T^3 = 10 P - 4 V + A / 2,
        c4 T^4 = -15 P + 7 V - A,
        c5 T^5 = 6 P - 3 V + A / 2.

    With zero boundary velocities and accelerations this is the minimum-jerk profile
    ``p0 + (p1 - p0) (10 s^3 - 15 s^4 + 6 s^5)``, ``s = tau / T``.

    Args:
        duration: Segment durations ``T`` in [s], shape ``(K,)``, all > 0.
        p0: Start positions, shape ``(K, n)``.
        v0: Start velocities, shape ``(K, n)``, per [s].
        a0: Start accelerations, shape ``(K, n)``, per [s^2].
        p1: End positions, shape ``(K, n)``.
        v1: End velocities, shape ``(K, n)``.
        a1: End accelerations, shape ``(K, n)``.

    Returns:
        Coefficients ``c0 .. c5`` of each segment, shape ``(K, 6, n)``, for ``tau`` in [s].
    """
    T = duration[:, None]
    P = p1 - p0 - v0 * T - 0.5 * a0 * T**2
    V = (v1 - v0 - a0 * T) * T
    A = (a1 - a0) * T**2
    coefficients = np.empty((len(duration), 6, p0.shape[1]))
    coefficients[:, 0] = p0
    coefficients[:, 1] = v0
    coefficients[:, 2] = 0.5 * a0
    coefficients[:, 3] = (10.0 * P - 4.0 * V + 0.5 * A) / T**3
    coefficients[:, 4] = (-15.0 * P + 7.0 * V - A) / T**4
    coefficients[:, 5] = (6.0 * P - 3.0 * V + 0.5 * A) / T**5
    return coefficients


def _derivative_table(coefficients: np.ndarray) -> np.ndarray:
    """Stack position, velocity and acceleration coefficients for one product per call.

    Returns ``M`` of shape ``(K, 6, 3 n)`` such that, with ``w = [1, tau, ..., tau^5]``,
    ``w @ M[k]`` is ``[p(tau), dp/dt(tau), d^2p/dt^2(tau)]`` concatenated.
    """
    K, _, n = coefficients.shape
    table = np.zeros((K, 6, 3 * n))
    table[:, :, :n] = coefficients
    table[:, :5, n : 2 * n] = coefficients[:, 1:] * np.arange(1.0, 6.0)[:, None]
    table[:, :4, 2 * n :] = coefficients[:, 2:] * np.array([2.0, 6.0, 12.0, 20.0])[:, None]
    return table


class PiecewiseQuintic(TrajectoryBase):
    """C2 piecewise quintic through knots with prescribed position, velocity, acceleration.

    Outside ``[times[0], times[-1]]`` it holds the first or last knot position with zero
    velocity and acceleration (so a non-zero end velocity jumps to zero there).

    The shared engine of the public classes, which validate their arguments before building
    it; it does not validate its own (build a :class:`QuinticViaPoints` with ``velocities``
    and ``accelerations`` for checked input).
    """

    def __init__(
        self,
        times: np.ndarray,
        positions: np.ndarray,
        velocities: np.ndarray,
        accelerations: np.ndarray,
    ) -> None:
        """Build from validated knots.

        Args:
            times: Knot times in [s], shape ``(K + 1,)``, strictly increasing.
            positions: Knot positions, shape ``(K + 1, n)``.
            velocities: Knot velocities, shape ``(K + 1, n)``, per [s].
            accelerations: Knot accelerations, shape ``(K + 1, n)``, per [s^2].
        """
        self._times = np.array(times, dtype=np.float64)
        self._times_list = self._times.tolist()
        self._knots = np.stack([positions, velocities, accelerations]).astype(np.float64)
        self._knots.flags.writeable = False
        self._dim = positions.shape[1]
        self._t_start = float(self._times[0])
        self._t_end = float(self._times[-1])
        self._segments = len(self._times) - 1
        coefficients = quintic_coefficients(
            np.diff(self._times),
            positions[:-1],
            velocities[:-1],
            accelerations[:-1],
            positions[1:],
            velocities[1:],
            accelerations[1:],
        )
        self._table = _derivative_table(coefficients)
        self._table.flags.writeable = False
        self._segment_tables = list(self._table)  # one (6, 3 n) block per segment, indexed once
        self._hold_start = np.zeros((3, self._dim))
        self._hold_start[0] = positions[0]
        self._hold_end = np.zeros((3, self._dim))
        self._hold_end[0] = positions[-1]

    @property
    def knot_times(self) -> np.ndarray:
        """Knot times in [s], shape ``(K + 1,)`` (a copy)."""
        return self._times.copy()

    @property
    def knot_positions(self) -> np.ndarray:
        """Positions at the knots, shape ``(K + 1, n)`` (a copy)."""
        return self._knots[0].copy()

    @property
    def knot_velocities(self) -> np.ndarray:
        """Velocities at the knots, shape ``(K + 1, n)`` (a copy)."""
        return self._knots[1].copy()

    @property
    def knot_accelerations(self) -> np.ndarray:
        """Accelerations at the knots, shape ``(K + 1, n)`` (a copy)."""
        return self._knots[2].copy()

    def evaluate(self, t: float) -> TrajectoryPoint:
        """Reference at time ``t`` in [s]; fields of shape ``(n,)``."""
        if type(t) is not float or not math.isfinite(t):
            t = as_time(t)
        if t < self._t_start:
            return TrajectoryPoint(*self._hold_start.copy())
        if t > self._t_end:
            return TrajectoryPoint(*self._hold_end.copy())
        k = bisect_right(self._times_list, t) - 1
        if k >= self._segments:
            k = self._segments - 1
        tau = t - self._times_list[k]
        tau2 = tau * tau
        tau4 = tau2 * tau2
        # ndarray.dot: the same product as @ (as sample() computes it), with less overhead.
        out = np.array((1.0, tau, tau2, tau2 * tau, tau4, tau4 * tau)).dot(self._segment_tables[k])
        n = self._dim
        return TrajectoryPoint(out[:n], out[n : 2 * n], out[2 * n :])

    def sample(self, t: ArrayLike) -> TrajectoryPoint:
        """Reference at the times ``t`` in [s], shape ``(m,)``; fields of shape ``(m, n)``."""
        t = as_time_array(t)
        clamped = np.clip(t, self._t_start, self._t_end)
        segment = np.searchsorted(self._times, clamped, side="right") - 1
        np.clip(segment, 0, self._segments - 1, out=segment)
        tau = clamped - self._times[segment]
        powers = np.empty((len(t), 6))
        powers[:, 0] = 1.0
        powers[:, 1] = tau
        powers[:, 2] = tau * tau
        powers[:, 3] = powers[:, 2] * tau
        powers[:, 4] = powers[:, 2] * powers[:, 2]
        powers[:, 5] = powers[:, 4] * tau
        if self._segments == 1:
            out = powers @ self._table[0]
        else:
            # One product per segment (a loop over segments, never over samples or dimensions).
            out = np.empty((len(t), 3 * self._dim))
            order = np.argsort(segment, kind="stable")
            bounds = np.searchsorted(segment[order], np.arange(self._segments + 1))
            for k in range(self._segments):
                if bounds[k] < bounds[k + 1]:
                    rows = order[bounds[k] : bounds[k + 1]]
                    out[rows] = powers[rows] @ self._table[k]
        out = out.reshape(len(t), 3, self._dim)
        out[t < self._t_start] = self._hold_start
        out[t > self._t_end] = self._hold_end
        return TrajectoryPoint(out[:, 0], out[:, 1], out[:, 2])
