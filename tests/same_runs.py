"""What "the same run" means when a run with the compiled step or law is compared with the
run of ``Simulator(native=False)``: every column equal to round-off, and the metadata equal
with its floats (a joint-limit violation's value, say) equal to round-off too, since the
compiled dot products sum in another order than NumPy's."""

from __future__ import annotations

from typing import Any

import numpy as np

SAME_NUMBERS = 1e-12
"""Relative (and absolute, near zero) tolerance of "the same numbers": round-off only."""
METADATA_KEYS = ("status", "joint_limits", "effects")
"""The metadata entries both runs must share (the others name the step or the law used)."""


def assert_close(actual: Any, expected: Any, what: str, tolerance: float = SAME_NUMBERS, scaled: bool = True) -> None:
    """``actual`` equals ``expected`` to ``tolerance``, relative and absolute; with ``scaled``
    the absolute tolerance is relative to the largest entry of ``expected`` (at least 1): an
    entry near zero of a column of large ones keeps the round-off of the large ones (a
    difference of summation order, which depends on the CPU's vector width in NumPy's BLAS)."""
    expected = np.asarray(expected)
    scale = max(1.0, float(np.nanmax(np.abs(expected)))) if scaled and expected.size else 1.0
    np.testing.assert_allclose(actual, expected, rtol=tolerance, atol=tolerance * scale, err_msg=what)


def assert_same_metadata(actual: Any, expected: Any, what: str, tolerance: float = SAME_NUMBERS) -> None:
    """The same nested dicts and lists, floats to ``tolerance`` and everything else exactly."""
    if isinstance(expected, dict):
        assert isinstance(actual, dict) and sorted(actual) == sorted(expected), what
        for key, value in expected.items():
            assert_same_metadata(actual[key], value, f"{what}[{key!r}]", tolerance)
    elif isinstance(expected, (list, tuple)):
        assert isinstance(actual, (list, tuple)) and len(actual) == len(expected), what
        for i, (a, e) in enumerate(zip(actual, expected, strict=True)):
            assert_same_metadata(a, e, f"{what}[{i}]", tolerance)
    elif isinstance(expected, float) and not isinstance(actual, bool):
        assert isinstance(actual, (int, float)), what
        assert_close(actual, expected, what, tolerance)
    else:
        assert actual == expected, what


def assert_same_runs(
    python_result: Any,
    native_result: Any,
    what: str,
    tolerance: float = SAME_NUMBERS,
    metadata_keys: tuple[str, ...] = METADATA_KEYS,
    scaled: bool = True,
) -> None:
    """Every column (and telemetry or interaction column) of the two results' dicts equal to
    ``tolerance`` (see :func:`assert_close`), and their ``metadata_keys`` the same."""
    expected, actual = python_result.to_dict(), native_result.to_dict()
    assert sorted(actual) == sorted(expected), what
    for key, value in expected.items():
        if key == "metadata":
            continue
        if isinstance(value, dict):
            assert sorted(actual[key]) == sorted(value), f"{what}: {key}"
            for name, column in value.items():
                assert_close(actual[key][name], column, f"{what}: {key}[{name}]", tolerance, scaled)
        else:
            assert_close(actual[key], value, f"{what}: {key}", tolerance, scaled)
    for key in metadata_keys:
        assert_same_metadata(native_result.metadata[key], python_result.metadata[key], f"{what}: metadata {key}")
