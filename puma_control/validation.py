"""Small argument checks shared by the whole package.

They turn array-like input into float64 arrays and raise :class:`InvalidInputError` with a
message that names the argument, the expected shape and what was received. They are cheap
(a few microseconds) because models and controllers call them on every step.
"""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError


def as_vector(value: object, size: int, name: str) -> np.ndarray:
    """Return ``value`` as a finite float64 vector of shape ``(size,)``.

    Args:
        value: Array-like input.
        size: Required length.
        name: Argument name used in the error message.

    Raises:
        InvalidInputError: Wrong shape, not numeric, or containing NaN or inf.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a numeric array of shape ({size},): {exc}") from None
    if array.shape != (size,):
        raise InvalidInputError(
            f"{name} must have shape ({size},), got shape {array.shape}; pass one value per degree of freedom"
        )
    if not np.isfinite(array).all():
        bad = np.flatnonzero(~np.isfinite(array)).tolist()
        raise InvalidInputError(f"{name} contains NaN or inf at index {bad}: {array}")
    return array


def as_matrix(value: object, shape: tuple[int, int], name: str) -> np.ndarray:
    """Return ``value`` as a finite float64 matrix of the given shape."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a numeric array of shape {shape}: {exc}") from None
    if array.shape != shape:
        raise InvalidInputError(f"{name} must have shape {shape}, got shape {array.shape}")
    if not np.isfinite(array).all():
        raise InvalidInputError(f"{name} contains NaN or inf")
    return array


def as_finite_scalar(value: object, name: str) -> float:
    """Return ``value`` as a finite float (any sign)."""
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(number):
        raise InvalidInputError(f"{name} must be finite, got {number}")
    return number


def as_positive_scalar(value: object, name: str, *, allow_zero: bool = False) -> float:
    """Return ``value`` as a finite float that is > 0 (or >= 0 with ``allow_zero``)."""
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise InvalidInputError(f"{name} must be finite and {bound}, got {number}")
    return number
