"""The sampled-series helpers behind every metric, on cases with a known answer: linear
interpolation that returns the samples themselves at sample instants, tails that keep the
time axis strictly increasing, trapezoidal means of linear signals (exact), the steady-state
window's range, and the messages of the checks (what was wrong, where, and how much of it)."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.analysis import tracking_errors
from puma_control.analysis.time_series import (
    as_finite_array,
    as_signal,
    as_time_array,
    interpolate_rows,
    tail,
    tail_mean,
    window_length,
)
from puma_control.errors import InvalidInputError

SEED = 15
T = np.arange(9) * 0.25  # [s] dyadic instants: differences and midpoints are exact
ROUND_OFF = 1e-12  # [-] relative


def test_interpolation_at_a_sample_instant_returns_that_sample_exactly():
    # x[k-1] + 1 * (x[k] - x[k-1]) is x[k] only up to round-off, so the sample at the instant
    # must be the left end of the interval used
    x = np.random.default_rng(SEED).normal(size=(T.size, 3))
    for k, instant in enumerate(T):
        np.testing.assert_array_equal(interpolate_rows(T, x, float(instant)), x[k])


def test_interpolation_in_the_last_interval_uses_its_two_samples():
    x = T**2  # not linear across samples, so a neighbouring interval gives another value
    instant = 1.875  # midway between the last two samples
    assert interpolate_rows(T, x, instant) == pytest.approx((x[-2] + x[-1]) / 2, rel=ROUND_OFF)


def test_the_tail_from_a_sample_instant_has_no_repeated_instant():
    x = T**2
    t_tail, x_tail = tail(T, x, 0.5)
    np.testing.assert_array_equal(t_tail, T[2:])
    np.testing.assert_array_equal(x_tail, x[2:])
    # and between samples it starts with the interpolated value
    t_tail, x_tail = tail(T, x, 0.625)
    np.testing.assert_array_equal(t_tail, np.concatenate(([0.625], T[3:])))
    assert x_tail[0] == pytest.approx((x[2] + x[3]) / 2, rel=ROUND_OFF)


def test_the_tail_mean_of_a_linear_signal_is_its_value_midway():
    x = 3.0 - 2.0 * T  # [u]
    assert tail_mean(T, x, 0.0) == pytest.approx(3.0 - 2.0 * 1.0, rel=ROUND_OFF)  # whole data
    assert tail_mean(T, x, -5.0) == pytest.approx(1.0, rel=ROUND_OFF)  # clipped to t[0]
    assert tail_mean(T, x, 1.5) == pytest.approx(3.0 - 2.0 * 1.75, rel=ROUND_OFF)


def test_a_window_of_the_whole_span_up_to_round_off_is_accepted_and_clipped_to_it():
    span = 1.5  # [s]
    assert window_length(span, span, 0.1, "t[-1] - t[0]") == span
    assert window_length(span * (1.0 + 1e-12), span, 0.1, "t[-1] - t[0]") == span
    with pytest.raises(InvalidInputError, match=r"window must satisfy 0 < window <= t\[-1\] - t\[0\] = 1.5"):
        window_length(span * (1.0 + 3e-12), span, 0.1, "t[-1] - t[0]")
    assert window_length(None, span, 0.1, "t[-1] - t[0]") == 0.1


def test_a_window_of_zero_length_is_rejected():
    with pytest.raises(InvalidInputError, match=r"steady_state_window must satisfy 0 < steady_state_window"):
        window_length(0.0, 1.5, 0.1, "t[-1] - t_step", "steady_state_window")


def test_a_window_that_is_not_a_number_is_named_in_the_error():
    with pytest.raises(InvalidInputError, match=r"^steady_state_window must be finite, got nan; pass a finite"):
        window_length(float("nan"), 1.5, 0.1, "t[-1] - t_step", "steady_state_window")


def test_times_are_float64_whatever_their_input_type():
    times = as_time_array([0, 1, 2])
    assert times.dtype == np.float64
    np.testing.assert_array_equal(times, [0.0, 1.0, 2.0])


def test_times_that_are_not_numbers_are_refused_with_the_expected_shape():
    with pytest.raises(InvalidInputError, match=r"^t must be a numeric array of shape \(N,\): "):
        as_time_array(["0 s", "1 s"])


def test_non_finite_times_are_listed_up_to_ten():
    times = np.arange(14.0)
    times[1:13] = np.nan  # 12 bad instants
    with pytest.raises(
        InvalidInputError, match=r"^t contains NaN or inf at index \[1, 2, 3, 4, 5, 6, 7, 8, 9, 10\]; clean"
    ):
        as_time_array(times)


def test_times_out_of_order_name_the_first_pair_and_their_values():
    message = r"^t must be strictly increasing, but t\[3\] = 2.0 <= t\[2\] = 3.0; sort the samples by time"
    with pytest.raises(InvalidInputError, match=message):
        as_time_array([0.0, 1.0, 3.0, 2.0, 5.0, 7.0])


def test_a_signal_with_no_columns_is_refused():
    with pytest.raises(InvalidInputError, match=r"^y has shape \(5, 0\): no columns; pass at least one column$"):
        as_signal(np.zeros((5, 0)), 5, "y")


def test_a_scalar_signal_is_refused():
    with pytest.raises(
        InvalidInputError, match=r"^y must have shape \(N,\) or \(N, n\), got a scalar; pass one value per"
    ):
        as_signal(1.0, 5, "y")


def test_a_signal_of_the_wrong_length_says_to_pass_a_row_per_sample():
    with pytest.raises(InvalidInputError, match=r"^y has 4 samples \(shape \(4,\)\) but t has 5; pass one row per"):
        as_signal(np.zeros(4), 5, "y")


def test_a_non_finite_scalar_is_named_with_its_value():
    with pytest.raises(InvalidInputError, match=r"^x must be finite, got inf; pass a finite number$"):
        as_finite_array(np.inf, "x")


def test_non_finite_entries_of_a_matrix_are_located_by_row_and_column():
    x = np.zeros((4, 3))
    x[1, 2] = np.nan
    x[3, 0] = -np.inf
    message = r"^x contains NaN or inf at index \[\(1, 2\), \(3, 0\)\]; clean or trim the data first$"
    with pytest.raises(InvalidInputError, match=message):
        as_finite_array(x, "x")


@pytest.mark.parametrize(
    ("bad", "more"), [(1, ""), (10, ""), (11, " (first 10 of 11 shown)"), (12, " (first 10 of 12 shown)")]
)
def test_non_finite_entries_are_listed_up_to_ten_and_counted_beyond(bad, more):
    x = np.zeros(20)
    x[:bad] = np.nan
    where = ", ".join(str(i) for i in range(min(bad, 10)))
    expected = f"x contains NaN or inf at index [{where}]{more}; clean or trim the data first"
    with pytest.raises(InvalidInputError) as raised:
        as_finite_array(x, "x")
    assert str(raised.value) == expected


@pytest.mark.parametrize(
    "check",
    [
        lambda: as_time_array(np.zeros((2, 2))),
        lambda: as_time_array([0.0]),
        lambda: as_time_array([0.0, np.nan]),
        lambda: as_time_array([0.0, 0.0]),
        lambda: as_finite_array(np.zeros((2, 2, 2)), "x"),
        lambda: as_finite_array(np.nan, "x"),
        lambda: as_finite_array([np.nan], "x"),
        lambda: as_signal(np.zeros((2, 0)), 2, "y"),
        lambda: as_signal(0.0, 2, "y"),
        lambda: as_signal(np.zeros(3), 2, "y"),
        lambda: window_length(-1.0, 1.0, 0.1, "t[-1] - t[0]"),
    ],
)
def test_every_check_says_what_was_wrong_and_what_to_do(check):
    with pytest.raises(InvalidInputError) as raised:
        check()
    assert raised.value.problem and raised.value.remedy
    assert raised.value.remedy.split(" ", 1)[0] in {"pass", "clean", "sort"}


def test_tracking_errors_of_different_columns_say_to_pass_the_same_columns():
    with pytest.raises(InvalidInputError, match=r"; pass both with the same columns$"):
        tracking_errors(T, np.zeros((T.size, 2)), np.zeros((T.size, 3)))
