"""The base of the force profiles: :class:`Profile` and the checks of profile values
(numbers, forces (3,) or wrenches (6,); see :mod:`puma_control.trajectories.profiles`)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError

Value = float | np.ndarray
"""A profile's value: a float, or an array of shape ``(n,)``."""


class CompiledProfile(NamedTuple):
    """A profile as the simulator's compiled step takes it (``native/environment.hpp``;
    :func:`~puma_control.trajectories.profiles.compiled_profile` makes it).

    Attributes:
        kind: ``"constant"``, ``"ramp"`` or ``"steps"``.
        times: A ramp's ``[t_start, t_end]`` or the switching times of steps, in [s].
        values: One row per value, each of the profile's size (1 for a scalar): the constant;
            a ramp's start value, end value and rate per second; the value before the first
            switching time, then the value from each on.
    """

    kind: str
    times: np.ndarray
    values: np.ndarray


def as_profile_value(value: object, name: str) -> np.ndarray:
    """``value`` as a finite float64 array of shape () or (n,), n >= 1 (a private copy).

    Args:
        value: A number or a 1-D array, in the profile's unit ([N], or [N] and [N m]).
        name: The argument's name, for error messages.
    """
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a number or a 1-D numeric array: {exc}; pass numbers") from None
    if array.ndim > 1 or (array.ndim == 1 and array.size == 0):
        raise InvalidInputError(
            f"{name} must be a number or a non-empty 1-D array, got shape {array.shape}; pass a number, a force (3,) or a wrench (6,)"
        )
    if not np.isfinite(array).all():
        raise InvalidInputError(f"{name} contains NaN or inf: {array}; pass finite values")
    return array


def common_shape(values: list[np.ndarray], names: list[str]) -> tuple[int, ...]:
    """The shared shape of values that may mix numbers and arrays of one shape.

    Args:
        values: Checked values (from :func:`as_profile_value`).
        names: Their argument names, for error messages.
    """
    shapes = {v.shape for v in values if v.ndim == 1}
    if len(shapes) > 1:
        described = ", ".join(f"{n} {v.shape}" for n, v in zip(names, values, strict=False))
        raise InvalidInputError(
            f"profile values must all have the same shape, got {described}; give every value the same shape"
        )
    return shapes.pop() if shapes else ()


def packed_value(array: np.ndarray, shape: tuple[int, ...]) -> Value:
    """A stored value: a float for scalar profiles, a read-only array of ``shape`` otherwise.

    Args:
        array: A checked value (from :func:`as_profile_value`).
        shape: The profile's shape (from :func:`common_shape`).
    """
    if shape == ():
        return float(array)
    out = np.broadcast_to(array, shape).copy()
    out.flags.writeable = False
    return out


def handed_out(value: Value) -> Value:
    """A value to hand out: floats as they are, arrays as fresh writable copies.

    Args:
        value: A stored value (from :func:`packed_value`).
    """
    return value.copy() if isinstance(value, np.ndarray) else value


class Profile(ABC):
    """Base class of the profiles: ``profile(t)`` and ``profile.sample(times)``.

    Attributes:
        shape: ``()`` for a scalar profile (calls return ``float``), ``(n,)`` for a vector
            profile (calls return a new array of shape ``(n,)``).
    """

    shape: tuple[int, ...] = ()

    @abstractmethod
    def __call__(self, t: float) -> Value:
        """The value at time ``t`` in [s]."""

    def sample(self, times: ArrayLike) -> np.ndarray:
        """Values at an array of times in [s], shape ``(N,) + shape``, for plots."""
        t = np.asarray(times, dtype=np.float64).reshape(-1)
        out = np.empty((t.size, *self.shape))
        for k, tk in enumerate(t):
            out[k] = self(float(tk))
        return out
