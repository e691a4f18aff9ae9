"""The generic signal measures behind claims, each against a synthetic signal whose answer is
known in closed form."""

from __future__ import annotations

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
