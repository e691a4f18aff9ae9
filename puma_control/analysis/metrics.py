"""Performance metrics of sampled time series: tracking errors and step-response figures.

Conventions shared by every function in this module:

- ``t`` is the time array, shape ``(N,)``, in [s], finite, strictly increasing, ``N >= 2``.
- A signal has shape ``(N,)`` (one channel) or ``(N, n)`` (one column per channel: joints,
  or Cartesian axes). Row ``k`` is the sample at ``t[k]``. Units are the signal's own: [rad]
  for joint angles, [m] for Cartesian positions, and so on.
- A tracking error is ``e = actual - desired`` (the sign of ``e = q - q_d`` in the
  controllers).
- Time averages are weighted by time, not by sample count, so that non-uniform sampling gives
  the continuous-time value. Over ``[t_a, t_b]`` the mean of a signal ``x`` is

  .. math::  \\bar x = \\frac{1}{t_b - t_a} \\int_{t_a}^{t_b} x(t)\\,dt,

  with the integral evaluated by the trapezoidal rule on the samples (for uniform sampling
  over whole periods of a periodic signal the rule is exact up to round-off).
- Every function validates its input and raises
  :class:`~puma_control.errors.InvalidInputError` with a message that says what was wrong.
- Everything is vectorised with NumPy; nothing loops over samples in Python.

The step-response figures are in :mod:`puma_control.analysis.step_metrics` (re-exported
here), the input checks and time means in :mod:`puma_control.analysis.time_series`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.step_metrics import StepResponseMetrics, step_response
from puma_control.analysis.time_series import (
    DEFAULT_STEADY_STATE_FRACTION,
    as_finite_array,
    as_signal,
    as_time_array,
    tail_mean,
    time_mean,
    window_length,
)
from puma_control.errors import InvalidInputError

__all__ = [
    "StepResponseMetrics",
    "TrackingErrors",
    "max_abs",
    "rms",
    "steady_state_error",
    "step_response",
    "tracking_errors",
]


# ----------------------------------------------------------------------------------------
# Results
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class TrackingErrors:
    """Size of a tracking error ``e(t) = actual(t) - desired(t)``, per column and overall.

    The arrays are read-only. For a one-dimensional signal they have shape ``(1,)``. The unit
    [u] is the signal's unit: [rad] for joint errors, [m] for Cartesian position errors.
    With ``n`` columns and the time mean :math:`\\bar{(\\cdot)}` of the module docstring:

    .. math::

        \\mathrm{rms}_j = \\sqrt{\\overline{e_j^2}}, \\quad
        \\mathrm{rms} = \\sqrt{\\tfrac{1}{n} \\textstyle\\sum_j \\overline{e_j^2}}, \\quad
        \\mathrm{rms}_{\\|e\\|} = \\sqrt{\\overline{\\|e\\|^2}}
        = \\sqrt{\\textstyle\\sum_j \\mathrm{rms}_j^2}.
    """

    rms: np.ndarray
    """RMS of each column of the error, shape ``(n,)``, in [u]."""
    max_abs: np.ndarray
    """Largest absolute value of each column of the error, shape ``(n,)``, in [u]."""
    rms_overall: float
    """RMS over all columns and samples (time-weighted), in [u]."""
    max_abs_overall: float
    """Largest absolute value of any error component, in [u]."""
    rms_norm: float
    """RMS of the Euclidean norm ``||e(t)||`` of the error vector, in [u]: for a Cartesian
    position error the RMS distance between actual and desired point."""
    max_norm: float
    """Largest Euclidean norm ``||e(t)||`` of the error vector, in [u]: for a Cartesian
    position error the largest distance between actual and desired point."""


# ----------------------------------------------------------------------------------------
# Public functions
# ----------------------------------------------------------------------------------------


def rms(t: object, x: object) -> float | np.ndarray:
    """Time-weighted root mean square of a sampled signal.

    .. math::  \\mathrm{rms}(x) = \\sqrt{\\frac{1}{t_{N-1} - t_0} \\int_{t_0}^{t_{N-1}}
               x(t)^2\\,dt}

    Args:
        t: Sample times in [s], shape ``(N,)``, strictly increasing.
        x: Signal in [u], shape ``(N,)`` or ``(N, n)``.

    Returns:
        The RMS in [u]: a float for a signal of shape ``(N,)``, an array of shape ``(n,)``
        (one value per column) for a signal of shape ``(N, n)``.

    Raises:
        InvalidInputError: Bad time array, shape mismatch, NaN or inf.
    """
    times = as_time_array(t)
    signal = as_signal(x, times.size, "x")
    value = np.sqrt(time_mean(times, signal**2))
    return float(value) if signal.ndim == 1 else value


def max_abs(x: object) -> float | np.ndarray:
    """Largest absolute value of a sampled signal, :math:`\\max_k |x(t_k)|`.

    Args:
        x: Signal in [u], shape ``(N,)`` or ``(N, n)``.

    Returns:
        The maximum in [u]: a float for shape ``(N,)``, an array of shape ``(n,)`` (one
        value per column) for shape ``(N, n)``.

    Raises:
        InvalidInputError: Empty input, wrong number of dimensions, NaN or inf.
    """
    array = as_finite_array(x, "x")
    if array.ndim == 0 or array.shape[0] == 0:
        raise InvalidInputError(f"x must have shape (N,) or (N, n) with N >= 1, got shape {array.shape}")
    value = np.max(np.abs(array), axis=0)
    return float(value) if array.ndim == 1 else value


def tracking_errors(t: object, actual: object, desired: object) -> TrackingErrors:
    """RMS and maximum of the tracking error ``e = actual - desired``.

    Args:
        t: Sample times in [s], shape ``(N,)``, strictly increasing.
        actual: Measured signal in [u] ([rad] for joints, [m] for Cartesian positions),
            shape ``(N,)`` or ``(N, n)``.
        desired: Reference signal in [u], same shape as ``actual``.

    Returns:
        The per-column and overall figures, see :class:`TrackingErrors`.

    Raises:
        InvalidInputError: Bad time array, shape mismatch, NaN or inf.
    """
    times = as_time_array(t)
    measured = as_signal(actual, times.size, "actual")
    reference = as_signal(desired, times.size, "desired")
    if measured.shape != reference.shape:
        raise InvalidInputError(
            f"actual has shape {measured.shape} but desired has shape {reference.shape}; "
            "pass both with the same columns"
        )
    error = (measured - reference).reshape(times.size, -1)
    mean_square = time_mean(times, error**2)  # (n,)
    rms_columns = np.sqrt(mean_square)
    max_columns = np.max(np.abs(error), axis=0)
    norms = np.sqrt(np.sum(error**2, axis=1))
    rms_columns.setflags(write=False)
    max_columns.setflags(write=False)
    return TrackingErrors(
        rms=rms_columns,
        max_abs=max_columns,
        rms_overall=float(np.sqrt(np.mean(mean_square))),
        max_abs_overall=float(np.max(max_columns)),
        rms_norm=float(np.sqrt(np.sum(mean_square))),
        max_norm=float(np.max(norms)),
    )


def steady_state_error(t: object, y: object, reference: object, *, window: float | None = None) -> float | np.ndarray:
    """Time mean of ``reference - y`` over the last ``window`` seconds of the data.

    .. math::  e_{ss} = \\frac{1}{w} \\int_{t_{N-1} - w}^{t_{N-1}} (r(t) - y(t))\\,dt

    The window's start is interpolated linearly between samples, so it need not fall on one.

    Args:
        t: Sample times in [s], shape ``(N,)``, strictly increasing.
        y: Signal in [u], shape ``(N,)`` or ``(N, n)``.
        reference: Reference in [u]: a scalar, a per-column vector of shape ``(n,)``, or an
            array of the same shape as ``y``.
        window: Length ``w`` of the window in [s], ``0 < w <= t[-1] - t[0]``. Default: the
            last 10 % of the data, ``0.1 (t[-1] - t[0])``.

    Returns:
        The steady-state error in [u]: a float for ``y`` of shape ``(N,)``, an array of
        shape ``(n,)`` for ``y`` of shape ``(N, n)``.

    Raises:
        InvalidInputError: Bad time array, shape mismatch, NaN or inf, window out of range.
    """
    times = as_time_array(t)
    signal = as_signal(y, times.size, "y")
    target = as_finite_array(reference, "reference", max_ndim=signal.ndim)
    try:
        error = np.broadcast_to(target, signal.shape) - signal
    except ValueError:
        raise InvalidInputError(
            f"reference of shape {target.shape} does not fit y of shape {signal.shape}; pass a "
            "scalar, one value per column, or an array of the same shape as y"
        ) from None
    span = float(times[-1] - times[0])
    length = window_length(window, span, DEFAULT_STEADY_STATE_FRACTION * span, "t[-1] - t[0]")
    value = tail_mean(times, error, times[-1] - length)
    return float(value) if signal.ndim == 1 else value
