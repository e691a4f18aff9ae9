"""The shared argument checks: the one scalar-broadcasting validator and the vector check's
fast path for float64 arrays."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.errors import GainError, InvalidInputError
from puma_control.validation import as_broadcast_vector, as_vector


def test_a_scalar_stands_for_every_component_and_vectors_are_copied():
    np.testing.assert_array_equal(as_broadcast_vector(2.5, 3, "eta"), [2.5, 2.5, 2.5])
    given = np.array([1.0, 2.0, 3.0])
    out = as_broadcast_vector(given, 3, "eta")
    np.testing.assert_array_equal(out, given)
    out[0] = 9.0
    assert given[0] == 1.0


@pytest.mark.parametrize(
    "value, kwargs, message",
    [
        ([1.0, 2.0], {}, "a scalar or a vector of 3, got shape"),
        ([1.0, 2.0], {"other_forms": ("a 3x3 matrix",)}, "a scalar, a vector of 3 or a 3x3 matrix"),
        ("abc", {}, "numeric"),
        ([1.0, np.inf, 0.0], {}, "NaN or inf"),
        (-1.0, {"minimum": 0.0}, ">= 0"),
        (0.0, {"minimum": 0.0, "strict": True}, "> 0"),
    ],
)
def test_bad_values_name_what_is_wrong(value, kwargs, message):
    with pytest.raises(InvalidInputError, match=message):
        as_broadcast_vector(value, 3, "eta", **kwargs)


def test_the_caller_chooses_the_error_class():
    with pytest.raises(GainError):
        as_broadcast_vector(-1.0, 3, "lam", minimum=0.0, error=GainError)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_the_float64_fast_path_still_finds_every_non_finite_entry(bad):
    for index in range(3):
        value = np.zeros(3)
        value[index] = bad
        with pytest.raises(InvalidInputError, match=f"index \\[{index}\\]"):
            as_vector(value, 3, "q")


def test_huge_finite_entries_pass_although_their_square_overflows():
    value = np.array([1e200, -1e300, 0.0])
    assert as_vector(value, 3, "q") is value


def test_other_inputs_are_converted_and_checked():
    np.testing.assert_array_equal(as_vector([1, 2, 3], 3, "q"), [1.0, 2.0, 3.0])
    assert as_vector(np.arange(3, dtype=np.float32), 3, "q").dtype == np.float64
    with pytest.raises(InvalidInputError, match="shape \\(3,\\)"):
        as_vector(np.zeros(4), 3, "q")
