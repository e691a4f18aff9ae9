"""Boundary-layer statistics against hand-derived cases: reaching time, share of the samples
inside the layer after it, RMS of s (whole periods of a sine) and the largest |s|/phi."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.analysis.boundary_layer import boundary_layer_statistics
from puma_control.errors import InvalidInputError


def test_statistics_count_only_from_the_first_sample_inside():
    t = np.array([0.0, 0.1, 0.2, 0.3, 0.4])  # [s]
    # joint 1: far outside first (ratio 4), then inside, out (ratio 2), in, in
    # joint 2: exactly on the layer's edge at the start (|s| = phi counts as inside)
    s = np.array([[4.0, -1.0], [0.5, 0.2], [-2.0, 0.0], [0.5, 0.0], [0.25, 0.0]])
    stats = boundary_layer_statistics(t, s, np.array([1.0, 1.0]))
    np.testing.assert_allclose(stats.reach_time, [0.1, 0.0])
    np.testing.assert_allclose(stats.in_layer_fraction, [3 / 4, 1.0])  # not 3/5: from reach on
    np.testing.assert_allclose(stats.max_ratio, [2.0, 1.0])  # the 4 before reaching is not counted
    assert stats.stayed_inside.tolist() == [False, True]


def test_a_joint_that_never_reaches_has_nan_times_and_zero_share():
    t = np.linspace(0.0, 1.0, 6)
    s = np.column_stack([np.full(6, 3.0), np.full(6, -0.5)])
    stats = boundary_layer_statistics(t, s, np.array([1.0, 1.0]))
    assert np.isnan(stats.reach_time[0]) and np.isnan(stats.max_ratio[0])
    assert stats.in_layer_fraction[0] == 0.0
    assert stats.reach_time[1] == 0.0 and stats.max_ratio[1] == pytest.approx(0.5)
    assert stats.stayed_inside.tolist() == [False, True]


def test_a_time_varying_layer_is_compared_sample_by_sample():
    t = np.linspace(0.0, 1.0, 5)
    s = np.ones((5, 1))  # [rad/s]
    phi = np.array([0.25, 0.5, 1.0, 2.0, 4.0])[:, None]  # the layer widens over s = 1 at t = 0.5
    stats = boundary_layer_statistics(t, s, phi)
    assert stats.reach_time[0] == pytest.approx(0.5)
    assert stats.in_layer_fraction[0] == 1.0
    assert stats.max_ratio[0] == pytest.approx(1.0)  # |s|/phi at reach, then 0.5 and 0.25


def test_rms_of_s_over_whole_periods_is_amplitude_over_sqrt2():
    t = np.linspace(0.0, 2.0, 4001)
    amplitude = np.array([0.3, 2.0])
    s = np.sin(2 * np.pi * t)[:, None] * amplitude
    stats = boundary_layer_statistics(t, s, np.array([1.0, 1.0]))
    np.testing.assert_allclose(stats.rms_s, amplitude / np.sqrt(2), rtol=1e-5)


@pytest.mark.parametrize(
    ("t", "s", "phi", "message"),
    [
        (np.linspace(0, 1, 4), np.zeros(4), np.ones(1), "shape"),  # s is 1-D
        (np.linspace(0, 1, 5), np.zeros((4, 2)), np.ones(2), r"got \(4, 2\) and t of shape \(5,\)"),
        (np.linspace(0, 1, 4), np.zeros((4, 2)), np.array([1.0, 0.0]), "^phi must be > 0$"),
        (np.linspace(0, 1, 4), np.zeros((4, 2)), np.array([1.0, -1.0]), "^phi must be > 0$"),
    ],
)
def test_bad_shapes_and_a_non_positive_layer_are_refused(t, s, phi, message):
    with pytest.raises(InvalidInputError, match=message):
        boundary_layer_statistics(t, s, phi)


def test_integer_samples_do_not_wrap_around():
    # |-128| in int8 arithmetic is -128, which would count as inside the layer
    s = np.array([[-128], [-128]], dtype=np.int8)
    stats = boundary_layer_statistics(np.array([0.0, 1.0]), s, np.array([1.0]))
    assert np.isnan(stats.reach_time[0]) and stats.in_layer_fraction[0] == 0.0
