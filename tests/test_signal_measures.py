"""The generic signal measures behind claims, each against a synthetic signal whose answer is
known in closed form."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from puma_control.analysis.signal_measures import (
    decay_rate,
    largest_rise,
    longest_interval,
    oscillation,
    phase_deg,
    time_fraction_above,
)

DT = 1e-3  # [s]


def test_largest_rise_is_over_the_running_minimum_not_the_start():
    # Falls 10 -> 2, rises to 5 (a rise of 3 above the running minimum), falls to 0.
    x = np.array([10.0, 6.0, 2.0, 3.5, 5.0, 1.0, 0.0])
    assert largest_rise(x) == pytest.approx(3.0)
    assert largest_rise(np.linspace(5.0, 0.0, 50)) == 0.0
    # A maximum.accumulate-based rise (the mutant of issue 15) would give 0 here.
    assert largest_rise(np.array([1.0, 0.0, 0.5])) == pytest.approx(0.5)


def test_oscillation_of_a_sine_is_its_rms_step_change():
    t = np.arange(0.0, 2.0 + DT / 2, DT)
    amplitude, omega = 2.0, 2 * np.pi * 10.0
    x = amplitude * np.sin(omega * t) + 0.3 * t  # a slow drift adds almost nothing
    expected = amplitude * omega * DT / np.sqrt(2.0)  # RMS of the derivative times DT
    assert oscillation(t, x, 2.0, 1.0) == pytest.approx(expected, rel=1e-3)
    assert oscillation(t, 0.3 * t, 2.0, 1.0) == pytest.approx(0.3 * DT, rel=1e-6)


def test_decay_rate_of_a_damped_cosine():
    t = np.arange(0.0, 3.0, DT)
    rate = 1.7  # [1/s]
    x = np.exp(-rate * t) * np.cos(2 * np.pi * 5.0 * t)
    assert decay_rate(t, x, 0.2, 2.5) == pytest.approx(rate, rel=0.02)
    assert np.isnan(decay_rate(t, np.exp(-t), 0.0, 2.0))  # no extrema: undefined


@pytest.mark.parametrize("shift_deg", [-150.0, -99.0, 0.0, 45.0, 179.0])
def test_phase_of_a_shifted_sine(shift_deg):
    t = np.arange(0.0, 2.0, DT)  # 10 periods of 5 Hz: the peak is on an FFT bin
    omega = 2 * np.pi * 5.0
    reference = np.sin(omega * t) + 0.5
    signal = 0.3 * np.sin(omega * t + np.radians(shift_deg))
    assert phase_deg(reference, signal) == pytest.approx(shift_deg, abs=0.5)
    assert phase_deg(reference, -signal) == pytest.approx(((shift_deg + 360.0) % 360.0) - 180.0, abs=0.5)


def test_time_fraction_and_longest_interval():
    t = np.arange(0.0, 1.0 + DT / 2, DT)
    mask = ((t >= 0.1) & (t < 0.2)) | ((t >= 0.5) & (t < 0.8))
    assert time_fraction_above(t, mask) == pytest.approx(0.4, abs=2 * DT)
    assert longest_interval(t, mask) == pytest.approx(0.3, abs=2 * DT)
    assert longest_interval(t, np.zeros_like(mask)) == 0.0
    # Five isolated samples (one zero crossing) are a tiny share of the time.
    sparse = np.zeros_like(mask)
    sparse[500:505] = True
    assert time_fraction_above(t, sparse) == pytest.approx(0.005, abs=1e-4)


def test_largest_rise_of_integer_samples_does_not_wrap_around():
    # int8 arithmetic would wrap 100 - (-100) = 200 to -56
    assert largest_rise(np.array([-100, 100], dtype=np.int8)) == 200.0


def test_oscillation_uses_exactly_the_steps_that_end_in_the_window():
    t = np.arange(11.0)  # [s]
    steps = np.array([9.0, 9.0, 9.0, 9.0, 2.0, 2.0, 2.0, 6.0, 9.0, 9.0])  # the step ending at t[k + 1]
    x = np.concatenate([[0.0], np.cumsum(steps)])
    # window (4, 8]: the steps ending at t = 5, 6, 7, 8
    assert oscillation(t, x, 8.0, 4.0) == pytest.approx(np.sqrt((3 * 2.0**2 + 6.0**2) / 4))


def zigzag(extrema: list[int], values: list[float], dt: float) -> tuple[np.ndarray, np.ndarray]:
    """A piecewise-linear signal through ``values`` at the samples ``extrema`` (alternating
    signs), on a grid of step ``dt`` (times are sample numbers times dt, so exact)."""
    t = np.arange(extrema[-1] + 1) * dt
    return t, np.interp(t, t[extrema], values)


def test_decay_rate_is_the_least_squares_slope_over_the_extrema_inside_the_window():
    dt = 0.01  # [s]
    # extrema at samples 20 ... 159, amplitudes not on one exponential; 0.002 is exactly 1e-3 of
    # the largest (2.0) and is left out; the end samples 0 and 180 are not extrema
    extrema = [0, 20, 41, 60, 80, 100, 120, 140, 159, 180]
    values = [0.0, 2.0, -1.5, 0.7, -0.6, 0.2, -0.002, 0.05, -0.04, 0.0]
    t, x = zigzag(extrema, values, dt)
    kept = [1, 2, 3, 4, 5, 7, 8]
    t_kept = t[np.array(extrema)[kept]]
    slope = np.polyfit(t_kept, np.log(np.abs(np.array(values)[kept])), 1)[0]
    assert decay_rate(t, x, 0.0, t[-1]) == pytest.approx(-slope, rel=1e-9)
    # the window [t_19, t_160]: an extremum one sample inside each end (20 and 159) still counts
    assert decay_rate(t, x, t[19], t[160]) == pytest.approx(-slope, rel=1e-9)
    # outside the window, a wild signal changes nothing
    wild = x + np.where(t > t[160], 5.0 * np.sin(40 * t), 0.0)
    assert decay_rate(t, wild, t[19], t[160]) == pytest.approx(-slope, rel=1e-9)


def test_decay_rate_needs_three_extrema():
    t, x = zigzag([0, 20, 40, 60, 80], [0.0, 1.0, -0.5, 0.25, 0.0], 0.01)
    assert decay_rate(t, x, 0.0, t[-1]) == pytest.approx(np.log(2.0) / 0.2, rel=1e-9)  # three: a fit
    assert np.isnan(decay_rate(t, x, 0.0, t[50]))  # two
    assert np.isnan(decay_rate(t, x, 5.0, 6.0))  # an empty window


def test_phase_of_eight_samples_is_defined_and_of_seven_is_not():
    k = np.arange(8)
    reference = np.cos(2 * np.pi * k / 8)
    assert phase_deg(reference, np.cos(2 * np.pi * k / 8 + np.pi / 4)) == pytest.approx(45.0, abs=1e-9)
    assert np.isnan(phase_deg(reference[:7], reference[:7]))


def test_time_fraction_on_two_samples_and_on_a_time_span_that_is_not_positive():
    assert time_fraction_above(np.array([0.0, 2.0]), np.array([True, False])) == 1.0
    assert time_fraction_above(np.array([0.0, 1.0, 3.0]), np.array([False, True, True])) == pytest.approx(2 / 3)
    assert np.isnan(time_fraction_above(np.array([0.0]), np.array([True])))
    assert np.isnan(time_fraction_above(np.array([1.0, 0.0]), np.array([True, True])))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a zero time span is NaN, not a division by zero
        assert np.isnan(time_fraction_above(np.array([1.0, 1.0]), np.array([True, True])))


def test_longest_interval_ends_at_the_first_sample_outside_or_at_the_last_sample():
    t = np.array([0.0, 1.0, 2.0, 4.0, 5.0, 6.0, 7.0])  # [s]
    # from its first sample (1 s) to the first sample outside (4 s)
    assert longest_interval(t, np.array([0, 1, 1, 0, 0, 0, 0], dtype=bool)) == 3.0
    # a run to the end: from 5 s to the last sample, 7 s
    assert longest_interval(t, np.array([0, 0, 0, 0, 1, 1, 1], dtype=bool)) == 2.0
    # a lone last sample lasts 0 s; the first run 0 s to 1 s
    assert longest_interval(t, np.array([1, 0, 0, 0, 0, 0, 1], dtype=bool)) == 1.0
