"""Small argument checks shared by the whole package.

They turn array-like input into float64 arrays and raise :class:`InvalidInputError` with a
message that names the argument, the expected shape and what was received. They are cheap
(about a microsecond for a float64 vector) because models and controllers call them on every
step. :func:`as_broadcast_vector` is the one place where a scalar stands for "the same value
for every component" (gains, bounds, margins, boundary values).
"""

from __future__ import annotations

import math

import numpy as np

from puma_control.errors import InvalidInputError, PumaControlError

_FLOAT64 = np.dtype(np.float64)


_PLAIN_NUMBER = "pass a plain number in SI units (no unit text)"


def _with_remedy(problem: Exception, remedy: str) -> str:
    """``problem``'s text followed by ``; remedy`` unless it already ends with what to do (the
    package's message convention, see :class:`~puma_control.errors.PumaControlError`)."""
    text = str(problem)
    return text if "; " in text else f"{text}; {remedy}"


def _real_array(value: object, name: str, *, copy: bool = False) -> np.ndarray:
    """``value`` as a float64 array. Raises TypeError for complex input (numpy would drop the
    imaginary part with only a warning) and numpy's TypeError or ValueError for non-numbers."""
    if np.iscomplexobj(value):  # type: ignore[arg-type]
        raise TypeError(f"{name} has complex values, which are not accepted; pass the real part explicitly")
    return np.array(value, dtype=np.float64) if copy else np.asarray(value, dtype=np.float64)


def as_vector(value: object, size: int, name: str) -> np.ndarray:
    """Return ``value`` as a finite float64 vector of shape ``(size,)``.

    Args:
        value: Array-like input.
        size: Required length.
        name: Argument name used in the error message.

    Raises:
        InvalidInputError: Wrong shape, not numeric, or containing NaN or inf.
    """
    if type(value) is np.ndarray and value.dtype is _FLOAT64 and value.shape == (size,):
        # The common case in loops: ``v . v`` is finite exactly when every entry is (barring
        # an overflow of entries above 1e154, which the full check below then examines).
        if math.isfinite(value.dot(value)):
            return value
        array = value
    else:
        try:
            array = _real_array(value, name)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(
                f"{name} must be a numeric array of shape ({size},): {_with_remedy(exc, f'pass {size} numbers')}"
            ) from None
    if array.shape != (size,):
        raise InvalidInputError(
            f"{name} must have shape ({size},), got shape {array.shape}; pass one value per degree of freedom"
        )
    if not np.isfinite(array).all():
        bad = np.flatnonzero(~np.isfinite(array)).tolist()
        raise InvalidInputError(f"{name} contains NaN or inf at index {bad}: {array}; pass finite values")
    return array


def as_broadcast_vector(
    value: object,
    size: int,
    name: str,
    *,
    minimum: float | None = None,
    strict: bool = False,
    other_forms: tuple[str, ...] = (),
    error: type[PumaControlError] = InvalidInputError,
) -> np.ndarray:
    """Return ``value`` as a new finite float64 vector of shape ``(size,)``, a scalar standing
    for the same value in every component.

    Args:
        value: A number or an array-like of shape ``(size,)``.
        size: Number of components.
        name: Argument name used in the error message.
        minimum: Smallest allowed entry (None: any sign).
        strict: Entries must be strictly above ``minimum``.
        other_forms: Further forms the caller accepts (for the message only), such as
            ``"a 3x3 matrix"``.
        error: Error class to raise (:class:`InvalidInputError` or a subclass).

    Raises:
        error: Not numeric, a shape other than a scalar or ``(size,)``, NaN or inf, or an
            entry below (or at, with ``strict``) ``minimum``.
    """
    try:
        array = _real_array(value, name, copy=True)
    except (TypeError, ValueError) as exc:
        raise error(f"{name} must be numeric: {_with_remedy(exc, f'pass a number or {size} numbers')}") from None
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        forms = ("a scalar", f"a vector of {size}", *other_forms)
        accepted = ", ".join(forms[:-1]) + " or " + forms[-1]
        raise error(f"{name} must be {accepted}, got shape {array.shape}; pass {accepted}")
    if not np.isfinite(array).all():
        raise error(f"{name} contains NaN or inf: {array}; pass finite values")
    if minimum is not None and ((array <= minimum).any() if strict else (array < minimum).any()):
        bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
        raise error(f"{name} must be {bound}, got {array}; pass values {bound}")
    return array


def as_matrix(value: object, shape: tuple[int, int], name: str) -> np.ndarray:
    """Return ``value`` as a finite float64 matrix of the given shape.

    Args:
        value: Array-like input.
        shape: Required shape ``(rows, columns)``.
        name: Argument name used in the error message.

    Raises:
        InvalidInputError: Wrong shape, not numeric, or containing NaN or inf.
    """
    try:
        array = _real_array(value, name)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(
            f"{name} must be a numeric array of shape {shape}: {_with_remedy(exc, f'pass a {shape} array of numbers')}"
        ) from None
    if array.shape != shape:
        raise InvalidInputError(f"{name} must have shape {shape}, got shape {array.shape}; pass a {shape} array")
    if not np.isfinite(array).all():
        raise InvalidInputError(f"{name} contains NaN or inf; pass finite values")
    return array


def as_finite_scalar(value: object, name: str) -> float:
    """Return ``value`` as a finite float (any sign).

    Args:
        value: A number.
        name: Argument name used in the error message.

    Raises:
        InvalidInputError: Not a number, NaN or inf.
    """
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number, got {value!r}; {_PLAIN_NUMBER}") from None
    if not np.isfinite(number):
        raise InvalidInputError(f"{name} must be finite, got {number}; pass a finite number")
    return number


def as_positive_scalar(value: object, name: str, *, allow_zero: bool = False) -> float:
    """Return ``value`` as a finite float that is > 0 (or >= 0 with ``allow_zero``).

    Args:
        value: A number.
        name: Argument name used in the error message.
        allow_zero: Accept 0.

    Raises:
        InvalidInputError: Not a number, not finite, negative, or zero without ``allow_zero``.
    """
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number, got {value!r}; {_PLAIN_NUMBER}") from None
    if not np.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise InvalidInputError(f"{name} must be finite and {bound}, got {number}; pass a finite number {bound}")
    return number
