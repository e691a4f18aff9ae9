"""Finite Fourier series references (the exciting trajectories of identification).

Per component ``i``, with base angular frequency ``w_f = 2 pi f`` and ``tau = t - t_start``
(Swevers, Ganseman, Tukel, De Schutter, Van Brussel, IEEE Trans. Robot. Autom. 13(5), 1997):

    q_i(t)   = offset_i + sum_l [ a_il / (w_f l) sin(w_f l tau) - b_il / (w_f l) cos(w_f l tau) ]
    q_i'(t)  = sum_l [ a_il cos(w_f l tau) + b_il sin(w_f l tau) ]
    q_i''(t) = sum_l w_f l [ -a_il sin(w_f l tau) + b_il cos(w_f l tau) ]

for ``l = 1 .. L``. The signal is periodic with period ``1 / f``, so averaging over whole
periods removes the noise's bias in identification, and its bandwidth is bounded by ``L f``.
Before ``t_start`` it holds ``q(t_start)`` and after ``t_end`` it holds ``q(t_end)``, both at
rest (the velocity jumps there unless the coefficients make it zero: start the simulation
with ``v0 = q'(t_start)``).

Units: offset in [rad] (or [m]), ``a`` and ``b`` in [rad/s] (or [m/s]), ``f`` in [Hz].
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError
from puma_control.trajectories._common import TrajectoryBase, as_duration, as_signal_vector, as_time, as_time_array
from puma_control.trajectories.trajectory import TrajectoryPoint, held_outside
from puma_control.validation import as_finite_scalar, as_positive_scalar


class FourierSeries(TrajectoryBase):
    """A finite Fourier series per component (see the module docstring for the law).

    Args:
        offset: Centre position, shape (n,), in [rad] or [m]; sets ``dim``.
        sine: Coefficients ``a``, shape (n, L), in [rad/s] or [m/s].
        cosine: Coefficients ``b``, shape (n, L), in [rad/s] or [m/s].
        frequency: Base frequency ``f``, in [Hz], > 0.
        t_start: Time at which the series starts, in [s].
        duration: How long it lasts, in [s], > 0 or ``inf`` (the default).

    Raises:
        InvalidInputError: Wrong shapes, NaN or inf, a frequency that is not > 0.
    """

    def __init__(
        self,
        offset: ArrayLike,
        sine: ArrayLike,
        cosine: ArrayLike,
        frequency: float,
        *,
        t_start: float = 0.0,
        duration: float = math.inf,
    ) -> None:
        self._offset = as_signal_vector(offset, "offset")
        n = self._offset.size
        self._sine = _coefficients(sine, n, "sine")
        self._cosine = _coefficients(cosine, n, "cosine")
        if self._sine.shape != self._cosine.shape:
            raise InvalidInputError(
                f"sine and cosine coefficients must have the same shape, got {self._sine.shape} and {self._cosine.shape}; "
                "pad the shorter with zeros"
            )
        self._frequency = as_positive_scalar(frequency, "frequency")
        self._dim = n
        self._t_start = as_finite_scalar(t_start, "t_start")
        self._t_end = self._t_start + as_duration(duration, allow_inf=True)
        harmonics = self._sine.shape[1]
        self._omega = 2.0 * math.pi * self._frequency * np.arange(1, harmonics + 1)  # (L,) [rad/s]
        self._hold_start = np.zeros((3, n))
        self._hold_start[0] = self._law(np.array([0.0]))[0][0]
        self._hold_end = np.zeros((3, n))
        if math.isfinite(self._t_end):
            self._hold_end[0] = self._law(np.array([self._t_end - self._t_start]))[0][0]

    @property
    def harmonics(self) -> int:
        """Number of harmonics L."""
        return int(self._sine.shape[1])

    @property
    def frequency(self) -> float:
        """Base frequency ``f``, in [Hz]."""
        return self._frequency

    @property
    def period(self) -> float:
        """Period ``1 / f``, in [s]."""
        return 1.0 / self._frequency

    def _law(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at times ``tau`` after the start, each (m, n)."""
        angle = np.multiply.outer(tau, self._omega)  # (m, L)
        sin, cos = np.sin(angle), np.cos(angle)
        position = self._offset + (sin / self._omega) @ self._sine.T - (cos / self._omega) @ self._cosine.T
        velocity = cos @ self._sine.T + sin @ self._cosine.T
        acceleration = (-sin * self._omega) @ self._sine.T + (cos * self._omega) @ self._cosine.T
        return position, velocity, acceleration

    def evaluate(self, t: float) -> TrajectoryPoint:
        """Reference at time ``t``; fields of shape ``(n,)``.

        Args:
            t: Time, in [s].
        """
        t = as_time(t)
        if t < self._t_start:
            return TrajectoryPoint(*self._hold_start.copy())
        if t > self._t_end:
            return TrajectoryPoint(*self._hold_end.copy())
        position, velocity, acceleration = self._law(np.array([t - self._t_start]))
        return TrajectoryPoint(position[0], velocity[0], acceleration[0])

    def sample(self, t: ArrayLike) -> TrajectoryPoint:
        """Reference at the times ``t``, shape ``(m,)``; fields of shape ``(m, n)``.

        Args:
            t: Times, in [s].
        """
        times = as_time_array(t)
        law = TrajectoryPoint(*self._law(times - self._t_start))
        return held_outside(times, law, self._t_start, self._t_end, self._hold_start, self._hold_end)

    def __repr__(self) -> str:
        return (
            f"FourierSeries(dim={self._dim}, harmonics={self.harmonics}, frequency={self._frequency}, "
            f"t_start={self._t_start}, duration={self.duration})"
        )


def _coefficients(value: ArrayLike, rows: int, name: str) -> np.ndarray:
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} coefficients must be numeric: {exc}; pass numbers") from None
    if array.ndim != 2 or array.shape[0] != rows or array.shape[1] < 1:
        raise InvalidInputError(
            f"{name} coefficients must have shape ({rows}, L) with L >= 1, got {array.shape}; pass one row per joint"
        )
    if not np.isfinite(array).all():
        raise InvalidInputError(f"{name} coefficients contain NaN or inf; pass finite coefficients")
    return array
