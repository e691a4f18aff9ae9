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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.validation import as_finite_scalar

__all__ = [
    "StepResponseMetrics",
    "TrackingErrors",
    "max_abs",
    "rms",
    "steady_state_error",
    "step_response",
    "tracking_errors",
]

#: Default fraction of the analysed time span used as the steady-state window.
DEFAULT_STEADY_STATE_FRACTION = 0.1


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


@dataclass(frozen=True)
class StepResponseMetrics:
    """Characteristics of the response ``y(t)`` to a step of the reference from
    ``y_initial`` to ``y_final`` at ``t_step``.

    All times are measured from the step instant ``t_step``. With the step size
    ``S = y_final - y_initial`` and the normalised response
    ``z(t) = (y(t) - y_initial) / S`` (which rises from 0 to 1 for steps up and down alike),
    the figures are those of ``z`` on the samples at and after ``t_step``. The unit [u] is the
    signal's unit.
    """

    overshoot: float
    """Percent overshoot :math:`100 \\max(0, \\max_t z(t) - 1)`, in [%] of the step size
    ``|S|``; it measures the excursion beyond ``y_final`` in the direction of the step, so a
    step down that dips below ``y_final`` overshoots. 0 if ``y`` never passes ``y_final``."""
    rise_time: float
    """Time ``z`` takes from first reaching ``rise_band[0]`` to first reaching
    ``rise_band[1]``, in [s]; crossing instants are interpolated linearly between samples.
    NaN if ``z`` never reaches ``rise_band[1]`` within the data."""
    settling_time: float
    """Time after ``t_step`` from which ``|z(t) - 1| <= settling_band`` holds until the end
    of the data, in [s]; the entry instant is interpolated linearly between samples. 0 if the
    signal is inside the band from ``t_step`` on; NaN if the last sample is outside the band
    (the signal has not settled within the data)."""
    steady_state_error: float
    """Time mean of ``y_final - y(t)`` over the steady-state window (the last part of the
    data), in [u]; positive when the signal stays short of a step up."""
    peak_time: float
    """Time after ``t_step`` of the sample where ``z`` is largest, in [s]."""
    peak_value: float
    """Value of ``y`` at ``peak_time``, in [u]."""
    t_step: float
    """Instant of the reference step, in [s]."""
    y_initial: float
    """Value before the step, in [u] (given, or the signal's value at ``t_step``)."""
    y_final: float
    """Reference value after the step, in [u]."""
    settling_band: float
    """Half-width of the settling band as a fraction of ``|S|``, in [-]."""
    rise_band: tuple[float, float]
    """Lower and upper rise-time levels as fractions of the step, in [-]."""
    steady_state_window: float
    """Length of the window at the end of the data used for the steady-state error, in [s]."""

    @property
    def step_size(self) -> float:
        """Signed step size ``S = y_final - y_initial``, in [u]."""
        return self.y_final - self.y_initial

    @property
    def settled(self) -> bool:
        """Whether the signal ends inside the settling band (``settling_time`` is not NaN)."""
        return not np.isnan(self.settling_time)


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
    times = _as_time(t)
    signal = _as_signal(x, times.size, "x")
    value = np.sqrt(_time_mean(times, signal**2))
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
    array = _as_array(x, "x")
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
    times = _as_time(t)
    measured = _as_signal(actual, times.size, "actual")
    reference = _as_signal(desired, times.size, "desired")
    if measured.shape != reference.shape:
        raise InvalidInputError(
            f"actual has shape {measured.shape} but desired has shape {reference.shape}; "
            "pass both with the same columns"
        )
    error = (measured - reference).reshape(times.size, -1)
    mean_square = _time_mean(times, error**2)  # (n,)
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
    times = _as_time(t)
    signal = _as_signal(y, times.size, "y")
    target = _as_array(reference, "reference", max_ndim=signal.ndim)
    try:
        error = np.broadcast_to(target, signal.shape) - signal
    except ValueError:
        raise InvalidInputError(
            f"reference of shape {target.shape} does not fit y of shape {signal.shape}; pass a "
            "scalar, one value per column, or an array of the same shape as y"
        ) from None
    span = float(times[-1] - times[0])
    length = _window_length(window, span, DEFAULT_STEADY_STATE_FRACTION * span, "t[-1] - t[0]")
    value = _tail_mean(times, error, times[-1] - length)
    return float(value) if signal.ndim == 1 else value


def step_response(
    t: object,
    y: object,
    *,
    t_step: float,
    y_initial: float | None = None,
    y_final: float,
    settling_band: float = 0.02,
    rise_band: tuple[float, float] = (0.1, 0.9),
    steady_state_window: float | None = None,
) -> StepResponseMetrics:
    """Overshoot, rise time, settling time and steady-state error of a step response.

    The reference steps from ``y_initial`` to ``y_final`` at ``t_step``. With the step size
    ``S = y_final - y_initial`` the response is normalised to

    .. math::  z(t) = \\frac{y(t) - y_\\mathrm{initial}}{S},

    which goes from 0 towards 1 for steps up and down alike, so every figure is sign-aware.
    Only the part of the data at and after ``t_step`` is analysed; when ``t_step`` falls
    between samples, the signal's value at ``t_step`` is interpolated linearly.

    - overshoot [%]: :math:`100 \\max(0, \\max z - 1)`;
    - rise time [s]: first time ``z >= rise_band[1]`` minus first time ``z >= rise_band[0]``;
    - settling time [s]: the time after ``t_step`` at which ``|z - 1| <= settling_band`` starts
      to hold until the end of the data; **NaN** if the last sample is outside the band;
    - steady-state error [u]: time mean of ``y_final - y`` over the last
      ``steady_state_window`` seconds.

    Crossing instants are interpolated linearly between samples; the peak is the largest
    sample (its accuracy is limited by the sampling).

    Args:
        t: Sample times in [s], shape ``(N,)``, strictly increasing.
        y: Response in [u], shape ``(N,)``. For several channels call once per column,
            e.g. ``step_response(t, q[:, j], ...)``.
        t_step: Instant of the reference step in [s], ``t[0] <= t_step < t[-1]``.
        y_initial: Value before the step in [u]. Default: the signal's value at ``t_step``.
        y_final: Reference value after the step in [u]; must differ from ``y_initial``.
        settling_band: Half-width of the settling band as a fraction of ``|S|``, in [-],
            ``0 < settling_band < 1`` (default 2 %).
        rise_band: Lower and upper rise levels as fractions of the step, in [-],
            ``0 <= low < high <= 1`` (default 10 %-90 %).
        steady_state_window: Length of the steady-state window in [s],
            ``0 < window <= t[-1] - t_step``. Default: the last 10 % of the data after the
            step, ``0.1 (t[-1] - t_step)``.

    Returns:
        The figures, see :class:`StepResponseMetrics`.

    Raises:
        InvalidInputError: Bad time array, shape mismatch, NaN or inf, ``t_step`` outside
            the data, zero step size, or a band or window out of range.
    """
    times = _as_time(t)
    signal = _as_signal(y, times.size, "y")
    if signal.ndim != 1:
        raise InvalidInputError(
            f"y must have shape ({times.size},) for step_response, got shape {signal.shape}; "
            "call step_response once per column, e.g. y[:, j]"
        )
    step_time = as_finite_scalar(t_step, "t_step")
    if not times[0] <= step_time < times[-1]:
        raise InvalidInputError(
            f"t_step = {step_time} lies outside the data; it must satisfy "
            f"t[0] = {times[0]} <= t_step < t[-1] = {times[-1]}"
        )
    final = as_finite_scalar(y_final, "y_final")
    if y_initial is None:
        initial = float(_interpolate_rows(times, signal, step_time))
    else:
        initial = as_finite_scalar(y_initial, "y_initial")
    step = final - initial
    if abs(step) <= 8 * np.finfo(float).eps * max(abs(initial), abs(final)):
        origin = "given" if y_initial is not None else f"the signal's value at t_step = {step_time}"
        raise InvalidInputError(
            f"step size y_final - y_initial is zero (y_final = {final}, y_initial = {initial}, "
            f"{origin}); the metrics are relative to the step size, so pass a y_initial that "
            "differs from y_final"
        )
    band = as_finite_scalar(settling_band, "settling_band")
    if not 0.0 < band < 1.0:
        raise InvalidInputError(
            f"settling_band must satisfy 0 < settling_band < 1 (a fraction of the step size, "
            f"e.g. 0.02 for 2 %), got {band}"
        )
    low, high = _rise_levels(rise_band)
    window = _window_length(
        steady_state_window,
        float(times[-1] - step_time),
        DEFAULT_STEADY_STATE_FRACTION * float(times[-1] - step_time),
        "t[-1] - t_step",
        "steady_state_window",
    )

    t_after, y_after = _tail(times, signal, step_time)
    z = (y_after - initial) / step

    peak = int(np.argmax(z))
    rise = _first_crossing(t_after, z, high) - _first_crossing(t_after, z, low)
    return StepResponseMetrics(
        overshoot=float(100.0 * max(0.0, z[peak] - 1.0)),
        rise_time=float(rise),
        settling_time=float(_settling_instant(t_after, z, band) - step_time),
        steady_state_error=float(_tail_mean(times, final - signal, times[-1] - window)),
        peak_time=float(t_after[peak] - step_time),
        peak_value=float(y_after[peak]),
        t_step=step_time,
        y_initial=initial,
        y_final=final,
        settling_band=band,
        rise_band=(low, high),
        steady_state_window=window,
    )


# ----------------------------------------------------------------------------------------
# Validation
# ----------------------------------------------------------------------------------------


def _as_array(value: object, name: str, *, max_ndim: int = 2) -> np.ndarray:
    """``value`` as a finite float64 array with at most ``max_ndim`` dimensions."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a numeric array: {exc}") from None
    if array.ndim > max_ndim:
        expected = "(N,) or (N, n)" if max_ndim == 2 else f"at most {max_ndim} dimension(s)"
        raise InvalidInputError(f"{name} must have shape {expected}, got shape {array.shape}")
    if array.ndim == 2 and array.shape[1] == 0:
        raise InvalidInputError(f"{name} has shape {array.shape}: no columns")
    finite = np.isfinite(array)
    if not finite.all():
        if array.ndim == 0:
            raise InvalidInputError(f"{name} must be finite, got {float(array)}")
        bad = np.argwhere(~finite)
        where = [int(row[0]) if row.size == 1 else tuple(int(i) for i in row) for row in bad[:10]]
        more = f" (first 10 of {len(bad)} shown)" if len(bad) > 10 else ""
        raise InvalidInputError(f"{name} contains NaN or inf at index {where}{more}; clean or trim the data first")
    return array


def _as_time(value: object) -> np.ndarray:
    """``value`` as a finite, strictly increasing float64 time array of shape ``(N,)``,
    ``N >= 2``."""
    try:
        times = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"t must be a numeric array of shape (N,): {exc}") from None
    if times.ndim != 1:
        raise InvalidInputError(f"t must have shape (N,), got shape {times.shape}")
    if times.size < 2:
        raise InvalidInputError(f"t must hold at least 2 samples to span a time interval, got {times.size}")
    finite = np.isfinite(times)
    if not finite.all():
        bad = np.flatnonzero(~finite)[:10].tolist()
        raise InvalidInputError(f"t contains NaN or inf at index {bad}")
    steps = np.diff(times)
    if not (steps > 0).all():
        k = int(np.flatnonzero(steps <= 0)[0])
        raise InvalidInputError(
            f"t must be strictly increasing, but t[{k + 1}] = {times[k + 1]} <= t[{k}] = "
            f"{times[k]}; sort the samples by time and drop duplicate instants"
        )
    return times


def _as_signal(value: object, n_samples: int, name: str) -> np.ndarray:
    """``value`` as a finite signal of shape ``(n_samples,)`` or ``(n_samples, n)``."""
    array = _as_array(value, name)
    if array.ndim == 0:
        raise InvalidInputError(f"{name} must have shape (N,) or (N, n), got a scalar")
    if array.shape[0] != n_samples:
        raise InvalidInputError(
            f"{name} has {array.shape[0]} samples (shape {array.shape}) but t has {n_samples}; "
            "pass one row per time sample"
        )
    return array


def _rise_levels(rise_band: object) -> tuple[float, float]:
    """The two rise levels, checked to satisfy ``0 <= low < high <= 1``."""
    try:
        low_given, high_given = cast("tuple[object, object]", rise_band)  # unpacking checks the length
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"rise_band must be a pair (low, high) of fractions, e.g. (0.1, 0.9), got {rise_band!r}"
        ) from None
    low = as_finite_scalar(low_given, "rise_band[0]")
    high = as_finite_scalar(high_given, "rise_band[1]")
    if not 0.0 <= low < high <= 1.0:
        raise InvalidInputError(
            f"rise_band must satisfy 0 <= low < high <= 1 (fractions of the step), got ({low}, {high})"
        )
    return low, high


def _window_length(window: object, span: float, default: float, span_name: str, name: str = "window") -> float:
    """The steady-state window length in [s], checked to satisfy ``0 < window <= span``."""
    if window is None:
        return default
    length = as_finite_scalar(window, name)
    if not 0.0 < length <= span * (1.0 + 1e-12):
        raise InvalidInputError(
            f"{name} must satisfy 0 < {name} <= {span_name} = {span} [s], "
            f"got {length}; pass a shorter window or more data"
        )
    return min(length, span)


# ----------------------------------------------------------------------------------------
# Vectorised helpers (inputs already validated)
# ----------------------------------------------------------------------------------------


def _time_mean(times: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Trapezoidal time mean of ``x`` (shape ``(N,)`` or ``(N, n)``) over ``[t[0], t[-1]]``."""
    steps = np.diff(times).reshape((-1,) + (1,) * (x.ndim - 1))
    integral = np.sum(0.5 * (x[1:] + x[:-1]) * steps, axis=0)
    return integral / (times[-1] - times[0])


def _interpolate_rows(times: np.ndarray, x: np.ndarray, instant: float) -> np.ndarray:
    """Row of ``x`` linearly interpolated at ``instant`` (``t[0] <= instant <= t[-1]``)."""
    k = min(int(np.searchsorted(times, instant, side="right")) - 1, times.size - 2)
    k = max(k, 0)
    alpha = (instant - times[k]) / (times[k + 1] - times[k])
    return x[k] + alpha * (x[k + 1] - x[k])


def _tail(times: np.ndarray, x: np.ndarray, start: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples on ``[start, t[-1]]``, with the (interpolated) value at ``start`` first."""
    later = times > start
    head = _interpolate_rows(times, x, start)
    return np.concatenate(([start], times[later])), np.concatenate((head[None], x[later]))


def _tail_mean(times: np.ndarray, x: np.ndarray, start: float) -> np.ndarray:
    """Trapezoidal time mean of ``x`` over ``[start, t[-1]]`` (``start < t[-1]``)."""
    t_tail, x_tail = _tail(times, x, max(start, float(times[0])))
    return _time_mean(t_tail, x_tail)


def _first_crossing(times: np.ndarray, z: np.ndarray, level: float) -> float:
    """First instant at which ``z`` reaches ``level``, interpolated; NaN if it never does."""
    reached = z >= level
    if not reached.any():
        return float("nan")
    k = int(np.argmax(reached))
    if k == 0:
        return float(times[0])
    return float(times[k - 1] + (times[k] - times[k - 1]) * (level - z[k - 1]) / (z[k] - z[k - 1]))


def _settling_instant(times: np.ndarray, z: np.ndarray, band: float) -> float:
    """Instant from which ``|z - 1| <= band`` holds to the end; NaN if the last sample is out."""
    outside = np.abs(z - 1.0) > band
    if not outside.any():
        return float(times[0])
    if outside[-1]:
        return float("nan")
    k = z.size - 1 - int(np.argmax(outside[::-1]))  # last sample outside the band
    level = 1.0 + band if z[k] > 1.0 else 1.0 - band
    return float(times[k] + (times[k + 1] - times[k]) * (z[k] - level) / (z[k] - z[k + 1]))
