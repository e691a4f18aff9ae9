"""Metrics against closed-form values: RMS and maxima of sines, second-order and first-order
step responses, steady-state offsets, and the validation of bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from puma_control.analysis import (
    StepResponseMetrics,
    TrackingErrors,
    max_abs,
    rms,
    steady_state_error,
    step_response,
    tracking_errors,
)
from puma_control.errors import InvalidInputError

# The trapezoidal rule is exact (up to round-off) for a trigonometric polynomial sampled
# uniformly over whole periods, so the RMS of a sine matches A/sqrt(2) to round-off.
ROUND_OFF_TOL = 1e-12
# Trapezoidal rule on a non-uniform grid with largest step ~2e-4 [s]: error ~h^2 ~ 1e-8.
NONUNIFORM_RMS_TOL = 1e-6
# The requirement for the overshoot of a finely sampled (1 ms) response, in
# percentage points; the sampled peak is off by ~|y''| dt^2 / 8 ~ 1e-7, far inside.
OVERSHOOT_TOL = 0.01
# Crossing instants are interpolated linearly between samples 1 ms apart: the error is about
# |y''| dt^2 / (8 |y'|) ~ 1e-8 [s] for these responses; 1e-6 [s] leaves a wide margin and is
# still 1000 times smaller than the sampling step (picking the nearest sample would fail).
CROSSING_TOL = 1e-6
# Identities that hold by symmetry, up to round-off of O(1) quantities.
SYMMETRY_TOL = 1e-9

DT = 1e-3  # sampling step of the "measured" responses, in [s]


def second_order_step(t, zeta, wn):
    """Unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1, t >= 0."""
    wd = wn * np.sqrt(1.0 - zeta**2)
    return 1.0 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1.0 - zeta**2) * np.sin(wd * t))


def exact_settling_time(response, band, t_end, grid_step=1e-5):
    """Last instant at which |response(t) - 1| == band on [0, t_end], found without the module
    under test: scan a fine grid for the last sample outside the band, then bisect the
    analytic function between that sample and the next one to round-off."""
    grid = np.arange(0.0, t_end, grid_step)
    outside = np.flatnonzero(np.abs(response(grid) - 1.0) > band)
    low, high = grid[outside[-1]], grid[outside[-1] + 1]
    for _ in range(60):
        middle = 0.5 * (low + high)
        if abs(response(middle) - 1.0) > band:
            low = middle
        else:
            high = middle
    return 0.5 * (low + high)


# ----------------------------------------------------------------------------------------
# RMS and maxima
# ----------------------------------------------------------------------------------------


def test_rms_of_sine_over_whole_periods_is_amplitude_over_sqrt2():
    amplitude, period = 0.7, 0.8
    t = np.linspace(0.0, 3 * period, 3001)
    assert rms(t, amplitude * np.sin(2 * np.pi * t / period)) == pytest.approx(
        amplitude / np.sqrt(2.0), abs=ROUND_OFF_TOL
    )


def test_rms_is_weighted_by_time_on_a_nonuniform_grid():
    # Samples crowd near the zeros of the sine (dt/du = 0.2) and thin out at its peaks
    # (dt/du = 1.8): a plain mean over samples is biased low, the time average is not.
    amplitude, period = 1.3, 2.0
    omega = 2 * np.pi / period
    u = np.linspace(0.0, 2 * period, 20001)
    t = u - 0.8 * np.sin(2 * omega * u) / (2 * omega)
    x = amplitude * np.sin(omega * t)
    expected = amplitude / np.sqrt(2.0)
    assert abs(np.sqrt(np.mean(x**2)) - expected) > 100 * NONUNIFORM_RMS_TOL  # the premise
    assert rms(t, x) == pytest.approx(expected, abs=NONUNIFORM_RMS_TOL)


def test_rms_and_max_abs_per_column():
    t = np.linspace(0.0, 1.0, 1001)
    x = np.column_stack([2.0 * np.sin(2 * np.pi * t), np.full_like(t, -0.3), 0.5 * t])
    np.testing.assert_allclose(
        rms(t, x), [2.0 / np.sqrt(2.0), 0.3, 0.5 / np.sqrt(3.0)], atol=1e-6
    )  # the ramp's mean square 0.25/3 has trapezoidal error dt^2/6 * 0.25 ~ 4e-8
    np.testing.assert_allclose(max_abs(x), [2.0, 0.3, 0.5], atol=ROUND_OFF_TOL)


def test_max_abs_finds_a_negative_extreme():
    x = np.array([0.1, -3.0, 2.5, 0.0])
    assert max_abs(x) == 3.0
    assert isinstance(max_abs(x), float)


def test_tracking_errors_of_a_circle_around_an_offset():
    # e(t) = (A sin wt, A cos wt, C): each column's RMS is known, and ||e|| is constant.
    amplitude, offset = 0.02, -0.01  # [m]
    t = np.linspace(0.0, 2.0, 2001)  # two periods of 1 s; the grid hits the sine's peaks
    desired = np.column_stack([np.cos(t), np.sin(t), 0.5 + 0.1 * t])
    phase = 2 * np.pi * t
    error = np.column_stack([amplitude * np.sin(phase), amplitude * np.cos(phase), np.full_like(t, offset)])
    result = tracking_errors(t, desired + error, desired)
    assert isinstance(result, TrackingErrors)
    root_half = amplitude / np.sqrt(2.0)
    np.testing.assert_allclose(result.rms, [root_half, root_half, abs(offset)], atol=ROUND_OFF_TOL)
    np.testing.assert_allclose(result.max_abs, [amplitude, amplitude, abs(offset)], atol=ROUND_OFF_TOL)
    radius = np.hypot(amplitude, offset)
    assert result.rms_overall == pytest.approx(radius / np.sqrt(3.0), abs=ROUND_OFF_TOL)
    assert result.max_abs_overall == pytest.approx(amplitude, abs=ROUND_OFF_TOL)
    assert result.rms_norm == pytest.approx(radius, abs=ROUND_OFF_TOL)
    assert result.max_norm == pytest.approx(radius, abs=ROUND_OFF_TOL)


def test_tracking_errors_of_a_single_joint_and_immutability():
    t = np.linspace(0.0, 1.0, 11)
    desired = np.zeros(11)
    actual = np.where(t < 0.5, 0.0, -0.2)  # [rad]
    result = tracking_errors(t, actual, desired)
    assert result.rms.shape == (1,) and result.max_abs.shape == (1,)
    assert result.max_abs[0] == pytest.approx(0.2, abs=ROUND_OFF_TOL)
    assert result.max_norm == pytest.approx(0.2, abs=ROUND_OFF_TOL)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.rms_overall = 0.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        result.rms[0] = 0.0


# ----------------------------------------------------------------------------------------
# Step responses
# ----------------------------------------------------------------------------------------

ZETA, WN = 0.3, 2.0  # damping ratio [-], natural frequency [rad/s]
T_END = 15.0  # [s]; the 2 % settling time is ~5.6 s


@pytest.mark.parametrize(
    ("y_initial", "y_final", "t_step"),
    [(0.0, 1.0, 0.0), (0.5, -1.5, 0.30037), (-0.2, 0.3, 1.0)],
    ids=["unit-step", "step-down-between-samples", "delayed-step-up"],
)
def test_second_order_overshoot_peak_and_settling(y_initial, y_final, t_step):
    t = np.arange(0.0, t_step + T_END, DT)
    step = y_final - y_initial
    tau = np.clip(t - t_step, 0.0, None)
    y = y_initial + step * second_order_step(tau, ZETA, WN)
    m = step_response(t, y, t_step=t_step, y_initial=y_initial, y_final=y_final)
    assert isinstance(m, StepResponseMetrics)

    root = np.sqrt(1.0 - ZETA**2)
    assert m.overshoot == pytest.approx(100.0 * np.exp(-np.pi * ZETA / root), abs=OVERSHOOT_TOL)
    assert m.peak_time == pytest.approx(np.pi / (WN * root), abs=DT)
    assert m.peak_value == pytest.approx(
        y_final + step * np.exp(-np.pi * ZETA / root), abs=OVERSHOOT_TOL / 100 * abs(step)
    )

    exact = exact_settling_time(lambda s: second_order_step(s, ZETA, WN), 0.02, T_END)
    assert m.settled
    assert m.settling_time == pytest.approx(exact, abs=CROSSING_TOL)


def test_settling_band_is_configurable():
    t = np.arange(0.0, T_END, DT)
    y = second_order_step(t, ZETA, WN)
    m = step_response(t, y, t_step=0.0, y_final=1.0, settling_band=0.05)
    exact = exact_settling_time(lambda s: second_order_step(s, ZETA, WN), 0.05, T_END)
    assert m.settling_time == pytest.approx(exact, abs=CROSSING_TOL)
    assert m.settling_band == 0.05


@pytest.mark.parametrize(
    ("rise_band", "expected_over_T"),
    [((0.1, 0.9), np.log(9.0)), ((0.05, 0.95), np.log(19.0)), ((0.0, 0.5), np.log(2.0))],
)
def test_first_order_rise_and_settling_time(rise_band, expected_over_T):
    # y = 1 - exp(-t/T) reaches the level a at t = -T ln(1 - a).
    time_constant = 0.4
    t = np.arange(0.0, 12 * time_constant, DT)
    m = step_response(t, 1.0 - np.exp(-t / time_constant), t_step=0.0, y_final=1.0, rise_band=rise_band)
    assert m.rise_time == pytest.approx(time_constant * expected_over_T, abs=CROSSING_TOL)
    assert m.settling_time == pytest.approx(time_constant * np.log(50.0), abs=CROSSING_TOL)
    assert m.overshoot == 0.0


def test_step_down_mirrors_step_up():
    # Up from 1 to 3, and its mirror image about 2: down from 3 to 1.
    t = np.arange(0.0, T_END, DT)
    y_up = 1.0 + 2.0 * 0.99 * second_order_step(t, ZETA, WN)  # settles 1 % short
    up = step_response(t, y_up, t_step=0.0, y_initial=1.0, y_final=3.0)
    down = step_response(t, 4.0 - y_up, t_step=0.0, y_initial=3.0, y_final=1.0)
    assert up.overshoot > 10.0  # the premise: there is an overshoot to mirror
    assert down.overshoot == pytest.approx(up.overshoot, abs=SYMMETRY_TOL)
    assert down.rise_time == pytest.approx(up.rise_time, abs=SYMMETRY_TOL)
    assert down.settling_time == pytest.approx(up.settling_time, abs=SYMMETRY_TOL)
    assert down.peak_time == pytest.approx(up.peak_time, abs=SYMMETRY_TOL)
    assert down.peak_value == pytest.approx(4.0 - up.peak_value, abs=SYMMETRY_TOL)
    # reference - signal: short of a step up is positive, short of a step down negative.
    assert up.settled
    assert up.steady_state_error == pytest.approx(0.02, abs=1e-4)  # the oscillation has
    # decayed to exp(-zeta wn 13.5 s) ~ 3e-4 of the step; its mean over 1.5 s is far smaller
    assert down.steady_state_error == pytest.approx(-up.steady_state_error, abs=SYMMETRY_TOL)


def test_steady_state_error_of_a_signal_settling_at_095():
    t = np.arange(0.0, 10.0, DT)
    y = 0.95 * (1.0 - np.exp(-t / 0.1))  # exp(-t/0.1) < 1e-39 over the last 10 %
    m = step_response(t, y, t_step=0.0, y_final=1.0)
    assert m.steady_state_error == pytest.approx(0.05, abs=ROUND_OFF_TOL)
    assert m.steady_state_window == pytest.approx(0.1 * t[-1], abs=ROUND_OFF_TOL)
    m = step_response(t, y, t_step=0.0, y_final=1.0, steady_state_window=2.5)
    assert m.steady_state_error == pytest.approx(0.05, abs=ROUND_OFF_TOL)
    assert m.settling_time == pytest.approx(float("nan"), nan_ok=True)  # 5 % off: outside 2 %
    assert steady_state_error(t, y, 1.0) == pytest.approx(0.05, abs=ROUND_OFF_TOL)


def test_steady_state_error_uses_only_the_window():
    # Samples 0.1 s apart: 0 up to t = 7.9 s, 0.2 from t = 8 s on; the linear interpolant
    # ramps in between. For a reference of 0.2 the error is 0.2, then a ramp down, then 0.
    t = np.linspace(0.0, 10.0, 101)
    y = np.where(t < 8.0 - 1e-9, 0.0, 0.2)
    assert steady_state_error(t, y, 0.2, window=2.0) == pytest.approx(0.0, abs=ROUND_OFF_TOL)
    assert steady_state_error(t, y, 0.2, window=1.0) == pytest.approx(0.0, abs=ROUND_OFF_TOL)
    # Window start mid-ramp (t = 7.95 s, error 0.1): a triangle of area 0.05 * 0.1 / 2.
    assert steady_state_error(t, y, 0.2, window=2.05) == pytest.approx(0.0025 / 2.05, abs=ROUND_OFF_TOL)
    # Over the last 4 s: 1.9 s with error 0.2, the 0.1 s ramp (mean 0.1), 2 s with error 0.
    assert steady_state_error(t, y, 0.2, window=4.0) == pytest.approx((1.9 * 0.2 + 0.1 * 0.1) / 4.0, abs=ROUND_OFF_TOL)


def test_steady_state_error_per_column_with_a_reference_per_column():
    t = np.linspace(0.0, 1.0, 101)
    y = np.column_stack([np.full_like(t, 0.9), np.full_like(t, -0.4)])
    np.testing.assert_allclose(steady_state_error(t, y, [1.0, -0.5]), [0.1, -0.1], atol=ROUND_OFF_TOL)
    np.testing.assert_allclose(steady_state_error(t, y, y + 0.01), [0.01, 0.01], atol=ROUND_OFF_TOL)


def test_initial_value_defaults_to_the_signal_at_t_step():
    t = np.linspace(0.0, 10.0, 101)  # 0.1 s apart
    y = np.clip(t, 0.0, 2.0)  # ramp up to 2 at t = 2 s, then flat
    m = step_response(t, y, t_step=0.25, y_final=2.0)
    assert m.y_initial == pytest.approx(0.25, abs=ROUND_OFF_TOL)  # interpolated
    # z = (t - 0.25) / 1.75 reaches 10 % and 90 % 0.8 * 1.75 s apart.
    assert m.rise_time == pytest.approx(0.8 * 1.75, abs=ROUND_OFF_TOL)
    assert m.settling_time == pytest.approx(0.98 * 1.75, abs=ROUND_OFF_TOL)
    assert m.steady_state_error == pytest.approx(0.0, abs=ROUND_OFF_TOL)


def test_a_sustained_oscillation_never_settles():
    t = np.arange(0.0, 20.0, DT)
    m = step_response(t, 1.0 - np.cos(t), t_step=0.0, y_final=1.0)
    assert np.isnan(m.settling_time) and not m.settled
    assert m.overshoot == pytest.approx(100.0, abs=OVERSHOOT_TOL)
    # 1 - cos t reaches 0.1 and 0.9 at t = arccos(0.9) and arccos(0.1).
    assert m.rise_time == pytest.approx(np.arccos(0.1) - np.arccos(0.9), abs=CROSSING_TOL)


def test_a_signal_that_never_reaches_the_upper_rise_level_has_no_rise_time():
    t = np.arange(0.0, 5.0, DT)
    m = step_response(t, 0.8 * (1.0 - np.exp(-t)), t_step=0.0, y_final=1.0)
    assert np.isnan(m.rise_time)
    assert np.isnan(m.settling_time)


def test_a_signal_inside_the_band_from_the_start_settles_at_once():
    t = np.linspace(0.0, 1.0, 11)
    m = step_response(t, np.full_like(t, 1.01), t_step=0.0, y_initial=0.0, y_final=1.0)
    assert m.settling_time == 0.0
    assert m.rise_time == 0.0
    assert m.overshoot == pytest.approx(1.0, abs=SYMMETRY_TOL)


# ----------------------------------------------------------------------------------------
# Validation
# ----------------------------------------------------------------------------------------

T_OK = np.linspace(0.0, 1.0, 11)
Y_OK = np.linspace(0.0, 1.0, 11)
NAN_AFTER = lambda x, t0: np.where(T_OK > t0, np.nan, x)  # noqa: E731


def _step(y=Y_OK, **overrides):
    """step_response on valid data, with some arguments replaced."""
    return step_response(T_OK, y, **{"t_step": 0.0, "y_final": 1.0, **overrides})


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: rms(T_OK, Y_OK[:-1]), r"x has 10 samples .* but t has 11"),
        (lambda: rms(T_OK[::-1], Y_OK), r"strictly increasing"),
        (lambda: rms([0.0, 0.1, 0.1, 0.2], np.zeros(4)), r"strictly increasing.*t\[2\]"),
        (lambda: rms(NAN_AFTER(T_OK, 0.5), Y_OK), r"t contains NaN or inf at index \[6"),
        (lambda: rms(T_OK, NAN_AFTER(Y_OK, 0.75)), r"x contains NaN or inf at index \[8"),
        (lambda: rms(T_OK[:1], Y_OK[:1]), r"at least 2 samples"),
        (lambda: rms(T_OK, np.zeros((11, 2, 2))), r"shape \(N,\) or \(N, n\)"),
        (lambda: rms(T_OK.reshape(1, -1), Y_OK), r"t must have shape \(N,\)"),
        (lambda: max_abs([1.0, np.inf]), r"x contains NaN or inf"),
        (lambda: tracking_errors(T_OK, np.zeros((11, 3)), np.zeros((11, 2))), r"pass both with the same columns"),
        (lambda: tracking_errors(T_OK, NAN_AFTER(Y_OK, 0.5), Y_OK), r"actual contains NaN"),
        (lambda: max_abs([]), r"N >= 1, got shape \(0,\)"),
        (lambda: tracking_errors(T_OK, np.zeros(11), np.zeros(12)), r"desired has 12 samples"),
        (lambda: tracking_errors(T_OK, np.zeros(11), "abc"), r"desired must be a numeric"),
        (lambda: _step(y_initial=1.0), r"step size .* is zero"),
        (lambda: _step(y=np.ones(11)), r"step size .* is zero.*signal's value at t_step"),
        (lambda: _step(t_step=1.0), r"t_step = 1.0 lies outside the data"),
        (lambda: _step(t_step=-0.1), r"outside the data"),
        (lambda: _step(t_step=np.nan), r"t_step must be finite"),
        (lambda: _step(y_final=np.inf), r"y_final must be finite"),
        (lambda: _step(y=NAN_AFTER(Y_OK, 0.95)), r"y contains NaN or inf at index \[10\]"),
        (lambda: _step(y=np.zeros((11, 2))), r"once per column"),
        (lambda: _step(settling_band=0.0), r"settling_band must satisfy 0 <"),
        (lambda: _step(rise_band=(0.9, 0.1)), r"low < high"),
        (lambda: _step(rise_band=0.1), r"pair \(low, high\)"),
        (
            lambda: _step(t_step=0.5, steady_state_window=0.6),
            r"steady_state_window <= t\[-1\] - t_step",
        ),
        (lambda: steady_state_error(T_OK, Y_OK, 1.0, window=-1.0), r"0 < window"),
        (
            lambda: steady_state_error(T_OK, np.zeros((11, 2)), [1.0, 2.0, 3.0]),
            r"does not fit y .* pass a scalar, one value per column, or an array of the same shape as y",
        ),
        (lambda: steady_state_error(T_OK, NAN_AFTER(Y_OK, 0.5), 1.0), r"^y contains NaN"),
        (lambda: steady_state_error(T_OK, Y_OK, np.full(11, np.nan)), r"^reference contains NaN"),
        (lambda: steady_state_error(T_OK, Y_OK, np.zeros((11, 1))), r"^reference must have shape at most 1 dim"),
        (lambda: steady_state_error(T_OK, Y_OK, 1.0, window=2.0), r"window <= t\[-1\] - t\[0\] = 1.0"),
    ],
)
def test_invalid_input_raises_with_a_message_that_says_what_is_wrong(call, message):
    with pytest.raises(InvalidInputError, match=message):
        call()


def test_one_sample_maximum_and_float_results_for_one_dimensional_signals():
    assert max_abs([-3.0]) == 3.0
    t = np.linspace(0.0, 1.0, 11)
    assert type(rms(t, np.ones(11))) is float
    assert type(max_abs(np.ones(11))) is float
    assert type(steady_state_error(t, np.ones(11), 2.0)) is float


def test_default_steady_state_window_is_a_tenth_of_a_span_that_does_not_start_at_zero():
    t = np.linspace(10.0, 20.0, 11)  # [s]: span 10 s, default window the last 1 s
    # reference 0, y = t: the mean of -y over [19, 20] s is -19.5 (trapezoids exact for a line)
    assert steady_state_error(t, t, 0.0) == pytest.approx(-19.5, abs=1e-12)


def test_both_tracking_error_arrays_are_read_only():
    t = np.linspace(0.0, 1.0, 11)
    errors = tracking_errors(t, np.ones((11, 2)), np.zeros((11, 2)))
    for array in (errors.rms, errors.max_abs):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 0.0
