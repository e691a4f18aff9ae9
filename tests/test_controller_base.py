"""The controller contract's helpers: gains and elapsed time."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.controllers.base import elapsed, gain_matrix
from puma_control.errors import GainError, InvalidInputError


def test_scalars_and_vectors_broadcast_to_diagonal_matrices():
    np.testing.assert_array_equal(gain_matrix(5.0, 3, "kp"), 5.0 * np.eye(3))
    np.testing.assert_array_equal(gain_matrix([1.0, 2.0, 3.0], 3, "kp"), np.diag([1.0, 2.0, 3.0]))


@pytest.mark.parametrize(
    "value, message",
    [
        ([1.0, 2.0], "scalar, a vector of 3"),
        ([[1, 2, 0], [0, 1, 0], [0, 0, 1]], "symmetric"),
        (-1.0, "positive definite"),
        (np.nan, "NaN"),
    ],
)
def test_bad_gains_are_rejected_with_the_reason(value, message):
    with pytest.raises(GainError, match=message):
        gain_matrix(value, 3, "kp")


def test_zero_gain_only_when_allowed():
    with pytest.raises(GainError):
        gain_matrix(0.0, 3, "kdf")
    np.testing.assert_array_equal(gain_matrix(0.0, 3, "kdf", allow_zero=True), np.zeros((3, 3)))


def test_elapsed_time_between_updates():
    assert elapsed(1.0, 1.004) == pytest.approx(0.004)
    assert elapsed(2.0, 2.0) == 0.0
    with pytest.raises(InvalidInputError, match="before the previous one"):
        elapsed(2.0, 1.0)
    with pytest.raises(InvalidInputError, match="not reset"):
        elapsed(None, 1.0)


def test_joint_controllers_reject_a_reference_of_the_wrong_size():
    from puma_control import load_puma
    from puma_control.controllers import ComputedTorque, SlidingAdaptive
    from puma_control.trajectories import Constant

    model = load_puma()
    for make in (lambda r: ComputedTorque(model, r), lambda r: SlidingAdaptive(model, r)):
        with pytest.raises(InvalidInputError, match="2 components but the model has nv = 3 joints"):
            make(Constant([0.0, 0.0]))
        with pytest.raises(InvalidInputError, match="evaluate"):
            make(np.zeros(3))
