"""Sinusoidal references, one frequency, amplitude and phase per component."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError
from puma_control.trajectories._common import (
    TrajectoryBase,
    as_duration,
    as_signal_vector,
    as_sized_vector,
    as_time,
    as_time_array,
)
from puma_control.trajectories.trajectory import TrajectoryPoint, held_outside
from puma_control.validation import as_finite_scalar


class Sinusoid(TrajectoryBase):
    """Per-component sinusoid ``offset + amplitude sin(2 pi f tau + phase)``.

    With ``tau = t - t_start`` and ``w = 2 pi f`` (element-wise, per component):

        p(t)         = offset + amplitude sin(w tau + phase),
        dp/dt        = amplitude w cos(w tau + phase),
        d^2p/dt^2    = -amplitude w^2 sin(w tau + phase).

    Before ``t_start`` it holds ``p(t_start)`` and after ``t_end = t_start + duration`` (by
    default never) it holds ``p(t_end)``, both with zero velocity and acceleration. Unless the
    phase puts the start at a crest (``phase = +-pi/2``), the velocity jumps at ``t_start``:
    start the controller at ``t_start`` or choose the phase accordingly.

    Units: offset and amplitude in [rad] for joint space or [m] (world axes) for task space,
    frequency in [Hz], phase in [rad].
    """

    def __init__(
        self,
        offset: object,
        amplitude: object,
        frequency: object,
        phase: object = 0.0,
        *,
        t_start: float = 0.0,
        duration: float = math.inf,
    ) -> None:
        """Build the sinusoid.

        Args:
            offset: Centre value, shape ``(n,)``, in [rad] or [m]; sets ``dim``.
            amplitude: Amplitude, shape ``(n,)`` or scalar, in [rad] or [m].
            frequency: Frequency ``f``, shape ``(n,)`` or scalar, in [Hz], >= 0.
            phase: Phase at ``t_start``, shape ``(n,)`` or scalar, in [rad].
            t_start: Time at which the oscillation starts, in [s].
            duration: How long it lasts, in [s], > 0 or ``inf`` (the default) for no end.

        Raises:
            InvalidInputError: Wrong shapes, NaN or inf, a negative frequency, or a duration
                that is not > 0.
        """
        self._offset = as_signal_vector(offset, "offset")
        n = self._offset.size
        self._amplitude = as_sized_vector(amplitude, n, "amplitude", allow_scalar=True)
        self._frequency = as_sized_vector(frequency, n, "frequency", allow_scalar=True)
        if (self._frequency < 0.0).any():
            raise InvalidInputError(
                f"frequency must be >= 0 in [Hz], got {self._frequency.tolist()}; "
                f"for a reversed wave use a negative amplitude or a phase shift of pi"
            )
        self._phase = as_sized_vector(phase, n, "phase", allow_scalar=True)
        self._dim = n
        self._t_start = as_finite_scalar(t_start, "t_start")
        self._t_end = self._t_start + as_duration(duration, allow_inf=True)
        self._omega = 2.0 * math.pi * self._frequency
        self._amplitude_omega = self._amplitude * self._omega
        self._amplitude_omega2 = -self._amplitude_omega * self._omega
        self._hold_start = np.zeros((3, n))
        self._hold_start[0] = self._offset + self._amplitude * np.sin(self._phase)
        self._hold_end = np.zeros((3, n))
        if math.isfinite(self._t_end):
            self._hold_end[0] = self._offset + self._amplitude * np.sin(
                self._omega * (self._t_end - self._t_start) + self._phase
            )

    @property
    def offset(self) -> np.ndarray:
        """Centre value, shape ``(n,)`` (a copy)."""
        return self._offset.copy()

    @property
    def amplitude(self) -> np.ndarray:
        """Amplitude, shape ``(n,)`` (a copy)."""
        return self._amplitude.copy()

    @property
    def frequency(self) -> np.ndarray:
        """Frequency in [Hz], shape ``(n,)`` (a copy)."""
        return self._frequency.copy()

    @property
    def phase(self) -> np.ndarray:
        """Phase at ``t_start`` in [rad], shape ``(n,)`` (a copy)."""
        return self._phase.copy()

    def evaluate(self, t: float) -> TrajectoryPoint:
        """Reference at time ``t`` in [s]; fields of shape ``(n,)``."""
        t = as_time(t)
        if t < self._t_start:
            return TrajectoryPoint(*self._hold_start.copy())
        if t > self._t_end:
            return TrajectoryPoint(*self._hold_end.copy())
        angle = self._omega * (t - self._t_start) + self._phase
        sine = np.sin(angle)
        return TrajectoryPoint(
            self._offset + self._amplitude * sine,
            self._amplitude_omega * np.cos(angle),
            self._amplitude_omega2 * sine,
        )

    def sample(self, t: ArrayLike) -> TrajectoryPoint:
        """Reference at the times ``t`` in [s], shape ``(m,)``; fields of shape ``(m, n)``."""
        times = as_time_array(t)
        angle = np.multiply.outer(times - self._t_start, self._omega) + self._phase
        sine = np.sin(angle)
        position = self._offset + self._amplitude * sine
        velocity = self._amplitude_omega * np.cos(angle)
        acceleration = self._amplitude_omega2 * sine
        law = TrajectoryPoint(position, velocity, acceleration)
        return held_outside(times, law, self._t_start, self._t_end, self._hold_start, self._hold_end)

    def __repr__(self) -> str:
        return (
            f"Sinusoid(offset={self._offset.tolist()}, amplitude={self._amplitude.tolist()}, "
            f"frequency={self._frequency.tolist()}, phase={self._phase.tolist()}, "
            f"t_start={self._t_start}, duration={self.duration})"
        )
