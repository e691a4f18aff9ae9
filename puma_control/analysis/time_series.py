"""Sampled time series as the metrics take them: checked time arrays and signals, and
trapezoidal time means over the data or its last part.

The conventions (shapes ``(N,)`` or ``(N, n)``, strictly increasing times in [s], averages
weighted by time) are those of :mod:`puma_control.analysis.metrics`. The checks raise
:class:`~puma_control.errors.InvalidInputError` saying what was wrong; the time means take
arrays that have been checked.
"""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.validation import as_finite_scalar

DEFAULT_STEADY_STATE_FRACTION = 0.1
"""Default fraction of the analysed time span used as the steady-state window."""


# ---------------------------------------------------------------------------------- checks


def as_finite_array(value: object, name: str, *, max_ndim: int = 2) -> np.ndarray:
    """``value`` as a finite float64 array with at most ``max_ndim`` dimensions.

    Args:
        value: Array-like data, in its own unit.
        name: The argument's name, for error messages.
        max_ndim: Largest number of dimensions allowed.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a numeric array: {exc}") from None
    if array.ndim > max_ndim:
        expected = "(N,) or (N, n)" if max_ndim == 2 else f"at most {max_ndim} dimension(s)"
        raise InvalidInputError(
            f"{name} must have shape {expected}, got shape {array.shape}; pass one row per time sample"
        )
    if array.ndim == 2 and array.shape[1] == 0:
        raise InvalidInputError(f"{name} has shape {array.shape}: no columns; pass at least one column")
    finite = np.isfinite(array)
    if not finite.all():
        if array.ndim == 0:
            raise InvalidInputError(f"{name} must be finite, got {float(array)}; pass a finite number")
        bad = np.argwhere(~finite)
        where = [int(row[0]) if row.size == 1 else tuple(int(i) for i in row) for row in bad[:10]]
        more = f" (first 10 of {len(bad)} shown)" if len(bad) > 10 else ""
        raise InvalidInputError(f"{name} contains NaN or inf at index {where}{more}; clean or trim the data first")
    return array


def as_time_array(value: object) -> np.ndarray:
    """``value`` as a finite, strictly increasing float64 time array of shape ``(N,)``,
    ``N >= 2``.

    Args:
        value: Sample times, in [s].
    """
    try:
        times = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"t must be a numeric array of shape (N,): {exc}") from None
    if times.ndim != 1:
        raise InvalidInputError(f"t must have shape (N,), got shape {times.shape}; pass one instant per sample")
    if times.size < 2:
        raise InvalidInputError(
            f"t must hold at least 2 samples to span a time interval, got {times.size}; pass more samples"
        )
    finite = np.isfinite(times)
    if not finite.all():
        bad = np.flatnonzero(~finite)[:10].tolist()
        raise InvalidInputError(f"t contains NaN or inf at index {bad}; clean or trim the data first")
    steps = np.diff(times)
    if not (steps > 0).all():
        k = int(np.flatnonzero(steps <= 0)[0])
        raise InvalidInputError(
            f"t must be strictly increasing, but t[{k + 1}] = {times[k + 1]} <= t[{k}] = "
            f"{times[k]}; sort the samples by time and drop duplicate instants"
        )
    return times


def as_signal(value: object, n_samples: int, name: str) -> np.ndarray:
    """``value`` as a finite signal of shape ``(n_samples,)`` or ``(n_samples, n)``.

    Args:
        value: Samples, in the signal's unit [u], one row per time sample.
        n_samples: Number of time samples ``N``.
        name: The argument's name, for error messages.
    """
    array = as_finite_array(value, name)
    if array.ndim == 0:
        raise InvalidInputError(f"{name} must have shape (N,) or (N, n), got a scalar; pass one value per time sample")
    if array.shape[0] != n_samples:
        raise InvalidInputError(
            f"{name} has {array.shape[0]} samples (shape {array.shape}) but t has {n_samples}; "
            "pass one row per time sample"
        )
    return array


def window_length(window: object, span: float, default: float, span_name: str, name: str = "window") -> float:
    """The steady-state window length in [s], checked to satisfy ``0 < window <= span``.

    Args:
        window: The requested length, in [s], or ``None`` for ``default``.
        span: Length of the data the window lies in, in [s].
        default: Length used when ``window`` is ``None``, in [s].
        span_name: How the span is written in error messages (``"t[-1] - t[0]"``).
        name: The argument's name, for error messages.
    """
    if window is None:
        return default
    length = as_finite_scalar(window, name)
    if not 0.0 < length <= span * (1.0 + 1e-12):
        raise InvalidInputError(
            f"{name} must satisfy 0 < {name} <= {span_name} = {span} [s], "
            f"got {length}; pass a shorter window or more data"
        )
    return min(length, span)


# ---------------------------------------------------------------------------------- time means (inputs checked)


def time_mean(times: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Trapezoidal time mean of ``x`` (shape ``(N,)`` or ``(N, n)``) over ``[t[0], t[-1]]``.

    Args:
        times: Checked sample times, in [s], shape ``(N,)``.
        x: Checked samples, in [u], shape ``(N,)`` or ``(N, n)``.
    """
    steps = np.diff(times).reshape((-1,) + (1,) * (x.ndim - 1))
    integral = np.sum(0.5 * (x[1:] + x[:-1]) * steps, axis=0)
    return integral / (times[-1] - times[0])


def interpolate_rows(times: np.ndarray, x: np.ndarray, instant: float) -> np.ndarray:
    """Row of ``x`` linearly interpolated at ``instant`` (``t[0] <= instant <= t[-1]``).

    Args:
        times: Checked sample times, in [s], shape ``(N,)``.
        x: Checked samples, in [u], shape ``(N,)`` or ``(N, n)``.
        instant: Time, in [s], ``t[0] <= instant <= t[-1]``.
    """
    k = min(int(np.searchsorted(times, instant, side="right")) - 1, times.size - 2)
    k = max(k, 0)
    alpha = (instant - times[k]) / (times[k + 1] - times[k])
    return x[k] + alpha * (x[k + 1] - x[k])


def tail(times: np.ndarray, x: np.ndarray, start: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples on ``[start, t[-1]]``, with the (interpolated) value at ``start`` first.

    Args:
        times: Checked sample times, in [s], shape ``(N,)``.
        x: Checked samples, in [u], shape ``(N,)`` or ``(N, n)``.
        start: First instant kept, in [s], within the data.
    """
    later = times > start
    head = interpolate_rows(times, x, start)
    return np.concatenate(([start], times[later])), np.concatenate((head[None], x[later]))


def tail_mean(times: np.ndarray, x: np.ndarray, start: float) -> np.ndarray:
    """Trapezoidal time mean of ``x`` over ``[start, t[-1]]`` (``start < t[-1]``).

    Args:
        times: Checked sample times, in [s], shape ``(N,)``.
        x: Checked samples, in [u], shape ``(N,)`` or ``(N, n)``.
        start: Start of the window, in [s] (clipped to ``t[0]``).
    """
    t_tail, x_tail = tail(times, x, max(start, float(times[0])))
    return time_mean(t_tail, x_tail)
