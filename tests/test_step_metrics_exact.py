"""step_response on hand-derived cases whose figures follow from the definitions exactly
(samples on dyadic values, so every level, band edge and mean is exact in floating point),
at the edges its rules draw (a sample on a level or a band edge, the last sample, the ends
of the allowed ranges), and the messages of its argument checks."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from puma_control.analysis import step_response
from puma_control.errors import InvalidInputError

EPS = float(np.finfo(float).eps)
T = np.arange(9) * 0.25  # [s] 0 to 2 s, dyadic steps, so each instant and difference is exact
ROUND_OFF = 1e-12  # [-] relative, for figures that go through one interpolation


def test_a_plateau_exactly_on_a_rise_level_is_reached_at_its_first_sample():
    # z reaches 0.25 at t = 0.25 s and stays there a sample before rising on
    y = np.array([0.0, 0.25, 0.25, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0])
    m = step_response(T, y, t_step=0.0, y_initial=0.0, y_final=1.0, rise_band=(0.25, 0.75))
    assert m.rise_time == 1.0 - 0.25  # first sample on 0.75 minus first sample on 0.25


def test_a_touch_of_a_rise_level_counts_even_if_the_response_falls_back():
    # z touches 0.5 at t = 0.25 s, falls to 0.25, then passes 0.5 again between 0.5 and 0.75 s
    y = np.array([0.0, 0.5, 0.25, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0])
    m = step_response(T, y, t_step=0.0, y_initial=0.0, y_final=1.0, rise_band=(0.0, 0.5))
    assert m.rise_time == 0.25


def test_the_upper_rise_level_may_be_the_final_value_itself():
    y = np.array([0.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    m = step_response(T, y, t_step=0.0, y_initial=0.0, y_final=1.0, rise_band=(0.0, 1.0))
    assert m.rise_time == 0.5
    assert m.rise_band == (0.0, 1.0)


@pytest.mark.parametrize("rise_band", [(0.5, 0.5), (0.1, 1.5), (0.9, 0.1), (-0.25, 0.5)])
def test_rise_bands_outside_zero_to_one_or_not_increasing_are_rejected(rise_band):
    with pytest.raises(InvalidInputError, match=r"rise_band must satisfy 0 <= low < high <= 1"):
        step_response(T, T, t_step=0.0, y_final=2.0, rise_band=rise_band)


@pytest.mark.parametrize("index", [0, 1])
def test_a_rise_level_that_is_not_a_number_is_named_in_the_error(index):
    band = [0.1, 0.9]
    band[index] = float("nan")
    with pytest.raises(InvalidInputError, match=rf"^rise_band\[{index}\] must be finite, got nan; pass a finite"):
        step_response(T, T, t_step=0.0, y_final=2.0, rise_band=tuple(band))


def test_a_last_sample_exactly_on_the_band_edge_is_settled():
    # band 0.25: the last sample, z = 0.75, is on the edge and so inside; the last one outside
    # is z = 0.5 at 1.5 s, and from there to z = 1 at 1.75 s the edge is passed halfway
    y = np.array([0.0, 0.25, 0.5, 0.5, 0.5, 0.5, 0.5, 1.0, 0.75])
    m = step_response(T, y, t_step=0.0, y_initial=0.0, y_final=1.0, settling_band=0.25)
    assert m.settled
    assert m.settling_time == 1.625


def test_a_sample_on_the_band_edge_after_entering_does_not_restart_the_settling_clock():
    # enters the 0.25 band between 0.25 s (z = 0.5) and 0.5 s (z = 1.0), then touches its
    # edge at 0.75 s (z = 0.75, inside) and stays inside
    y = np.array([0.0, 0.5, 1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0])
    m = step_response(T, y, t_step=0.0, y_initial=0.0, y_final=1.0, settling_band=0.25)
    assert m.settling_time == 0.375


def test_settling_on_the_last_sample_and_leaving_on_it():
    # inside only at the last sample: the entry is interpolated in the last interval
    settles_last = np.array([0.0, 0.25, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 1.0])
    m = step_response(T, settles_last, t_step=0.0, y_initial=0.0, y_final=1.0, settling_band=0.25)
    assert m.settling_time == 1.75 + 0.125
    # inside until the last sample, which is outside: not settled
    leaves_last = np.array([0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5])
    m = step_response(T, leaves_last, t_step=0.0, y_initial=0.0, y_final=1.0, settling_band=0.25)
    assert np.isnan(m.settling_time) and not m.settled


@pytest.mark.parametrize("band", [1.0, 1.5, 0.0, -0.1])
def test_settling_bands_outside_zero_to_one_are_rejected(band):
    with pytest.raises(InvalidInputError, match=r"settling_band must satisfy 0 < settling_band < 1"):
        step_response(T, T, t_step=0.0, y_final=2.0, settling_band=band)


def test_a_settling_band_that_is_not_a_number_is_named_in_the_error():
    with pytest.raises(InvalidInputError, match=r"^settling_band must be finite, got nan; pass a finite number$"):
        step_response(T, T, t_step=0.0, y_final=2.0, settling_band=float("nan"))


def test_the_steady_state_window_defaults_to_a_tenth_of_the_data_after_the_step():
    # step at 1 s, data to 2 s: the default window is the last 0.1 s; in the tail
    # y = 1 + slope (t - 2), so the mean of y_final - y over [2 - w, 2] is slope w / 2 (exact
    # for the trapezoidal rule on a linear signal)
    t = np.arange(201) * 0.01
    slope = 0.5  # [u/s]
    y = np.where(t < 1.0, 0.0, 1.0 + slope * (t - 2.0))
    m = step_response(t, y, t_step=1.0, y_initial=0.0, y_final=1.0)
    assert m.steady_state_window == pytest.approx(0.1, rel=ROUND_OFF)
    assert m.steady_state_error == pytest.approx(slope * 0.1 / 2, rel=1e-9)
    assert (m.t_step, m.y_initial, m.y_final, m.settling_band, m.rise_band) == (1.0, 0.0, 1.0, 0.02, (0.1, 0.9))


def test_a_steady_state_window_of_all_the_data_after_the_step_is_accepted():
    t = np.arange(201) * 0.01
    y = np.where(t < 1.0, 0.0, 1.0 + 0.5 * (t - 2.0))
    m = step_response(t, y, t_step=1.0, y_initial=0.0, y_final=1.0, steady_state_window=1.0)
    assert m.steady_state_window == 1.0
    assert m.steady_state_error == pytest.approx(0.5 * 1.0 / 2, rel=1e-9)


def test_a_step_between_the_last_two_samples_is_analysed():
    m = step_response(T, np.append(np.zeros(8), 1.0), t_step=1.75, y_initial=0.0, y_final=1.0)
    assert m.t_step == 1.75
    assert m.peak_time == 0.25 and m.peak_value == 1.0


def test_a_step_instant_outside_the_data_states_the_range():
    message = r"t_step = 2.0 lies outside the data; it must satisfy t\[0\] = 0.0 <= t_step < t\[-1\] = 2.0$"
    with pytest.raises(InvalidInputError, match=message):
        step_response(T, T, t_step=2.0, y_final=2.0)


def test_a_two_column_signal_is_refused_with_the_way_to_pass_it():
    with pytest.raises(InvalidInputError, match=r"; call step_response once per column, e.g. y\[:, j\]$"):
        step_response(T, np.column_stack([T, T]), t_step=0.0, y_final=2.0)


def test_a_y_initial_that_is_not_a_number_is_named_in_the_error():
    with pytest.raises(InvalidInputError, match=r"^y_initial must be finite, got inf; pass a finite number$"):
        step_response(T, T, t_step=0.0, y_initial=float("inf"), y_final=2.0)


def test_a_zero_step_says_where_y_initial_came_from_and_what_to_pass():
    given = (
        r"^step size y_final - y_initial is zero \(y_final = 1.0, y_initial = 1.0, given\); the metrics are "
        r"relative to the step size, so pass a y_initial that differs from y_final$"
    )
    with pytest.raises(InvalidInputError, match=given):
        step_response(T, T, t_step=0.0, y_initial=1.0, y_final=1.0)
    from_signal = r"y_initial = 0.5, the signal's value at t_step = 0.5\); the metrics"
    with pytest.raises(InvalidInputError, match=from_signal):
        step_response(T, T, t_step=0.5, y_final=0.5)


def test_a_step_from_zero_to_zero_is_rejected():
    with pytest.raises(InvalidInputError, match="step size y_final - y_initial is zero"):
        step_response(T, T, t_step=0.0, y_initial=0.0, y_final=0.0)


def test_the_zero_step_threshold_is_eight_ulps_of_the_larger_value():
    # relative: at 1000 a step of 8 eps * 1000 (about 1.8e-12) is still zero, whatever 8 eps is
    with pytest.raises(InvalidInputError, match="step size y_final - y_initial is zero"):
        step_response(T, np.full(T.size, 1000.0), t_step=0.0, y_initial=1000.0, y_final=1000.0 + 1e-12)
    # at 1: 8 ulps is zero, 9 ulps is a step
    with pytest.raises(InvalidInputError, match="step size y_final - y_initial is zero"):
        step_response(T, np.ones(T.size), t_step=0.0, y_initial=1.0, y_final=1.0 + 8 * EPS)
    m = step_response(T, np.ones(T.size), t_step=0.0, y_initial=1.0, y_final=1.0 + 9 * EPS)
    assert m.step_size == 9 * EPS


def test_valid_input_raises_no_warning():
    # a deprecation today is an error in a later numpy
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = step_response(T, np.minimum(T, 1.0), t_step=0.0, y_final=1.0)
    assert m.rise_time == pytest.approx(0.8, rel=ROUND_OFF)
