"""Step-response figures of a sampled signal: overshoot, rise time, settling time,
steady-state error and peak (conventions: :mod:`puma_control.analysis.metrics`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np

from puma_control.analysis.time_series import (
    DEFAULT_STEADY_STATE_FRACTION,
    as_signal,
    as_time_array,
    interpolate_rows,
    tail,
    tail_mean,
    window_length,
)
from puma_control.errors import InvalidInputError
from puma_control.validation import as_finite_scalar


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
    times = as_time_array(t)
    signal = as_signal(y, times.size, "y")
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
        initial = float(interpolate_rows(times, signal, step_time))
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
    window = window_length(
        steady_state_window,
        float(times[-1] - step_time),
        DEFAULT_STEADY_STATE_FRACTION * float(times[-1] - step_time),
        "t[-1] - t_step",
        "steady_state_window",
    )

    t_after, y_after = tail(times, signal, step_time)
    z = (y_after - initial) / step

    peak = int(np.argmax(z))
    rise = _first_crossing(t_after, z, high) - _first_crossing(t_after, z, low)
    return StepResponseMetrics(
        overshoot=float(100.0 * max(0.0, z[peak] - 1.0)),
        rise_time=float(rise),
        settling_time=float(_settling_instant(t_after, z, band) - step_time),
        steady_state_error=float(tail_mean(times, final - signal, times[-1] - window)),
        peak_time=float(t_after[peak] - step_time),
        peak_value=float(y_after[peak]),
        t_step=step_time,
        y_initial=initial,
        y_final=final,
        settling_band=band,
        rise_band=(low, high),
        steady_state_window=window,
    )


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
