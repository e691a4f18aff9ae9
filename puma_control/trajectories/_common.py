"""Argument checks and a small base class shared by the trajectory classes."""

from __future__ import annotations

import math

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.validation import as_broadcast_vector, as_positive_scalar, as_vector


def as_signal_vector(value: object, name: str) -> np.ndarray:
    """Return ``value`` as a private finite float64 copy of shape ``(n,)``, ``n >= 1``.

    The length is not known beforehand: the first vector given to a constructor sets ``dim``.

    Raises:
        InvalidInputError: Not numeric, not 1-D, empty, or containing NaN or inf.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a 1-D numeric array: {exc}; pass numbers, one per dimension") from None
    if array.ndim != 1 or array.size == 0:
        raise InvalidInputError(
            f"{name} must be a non-empty 1-D array with one value per dimension, got shape "
            f"{array.shape}; wrap a single value as [value]"
        )
    return as_vector(array, array.size, name).copy()


def as_sized_vector(value: object, size: int, name: str, *, allow_scalar: bool = False) -> np.ndarray:
    """Return ``value`` as a private finite float64 copy of shape ``(size,)``.

    Args:
        value: Array-like input.
        size: Required length (the trajectory's ``dim``).
        name: Argument name used in the error message.
        allow_scalar: Broadcast a scalar to all ``size`` components.
    """
    if allow_scalar:
        return as_broadcast_vector(value, size, name)
    return as_vector(value, size, name).copy()


def as_duration(value: object, name: str = "duration", *, allow_inf: bool = False) -> float:
    """Return ``value`` as a duration in [s]: finite (or ``+inf`` if allowed) and > 0."""
    if allow_inf and isinstance(value, (float, int)) and value == math.inf:
        return math.inf
    try:
        return as_positive_scalar(value, name)
    except InvalidInputError as exc:
        hint = " or inf for no end" if allow_inf else ""
        raise InvalidInputError(f"{exc}; give the length of the motion in [s]{hint}") from None


def as_time(t: object) -> float:
    """Return the scalar time ``t`` in [s] as a finite float (cheap: called every step)."""
    if isinstance(t, (float, int, np.floating, np.integer)) and not isinstance(t, bool):
        value = float(t)
    elif isinstance(t, np.ndarray) and t.ndim == 0 and t.dtype.kind in "fiu":
        value = float(t)
    else:
        raise InvalidInputError(
            f"t must be a scalar time in [s], got {type(t).__name__} {t!r}; for an array of times use sample(t)"
        )
    if not math.isfinite(value):
        raise InvalidInputError(f"t must be finite, got {value}; pass a finite time in [s]")
    return value


def as_time_array(t: object) -> np.ndarray:
    """Return the times ``t`` in [s] as a finite float64 array of shape ``(m,)``."""
    try:
        array = np.asarray(t, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"t must be a 1-D numeric array of times in [s]: {exc}; pass numbers") from None
    if array.ndim != 1:
        raise InvalidInputError(
            f"t must be a 1-D array of times in [s], got shape {array.shape}; "
            f"for one time use evaluate(t), for a grid flatten it first"
        )
    if not np.isfinite(array).all():
        bad = np.flatnonzero(~np.isfinite(array)).tolist()
        raise InvalidInputError(f"t contains NaN or inf at index {bad}; pass finite times")
    return array


class TrajectoryBase:
    """Shared members of the trajectory classes: ``dim``, ``t_start``, ``t_end``,
    ``duration``.

    Subclasses set ``_dim``, ``_t_start`` and ``_t_end`` and implement ``evaluate`` and
    ``sample`` (see :class:`~puma_control.trajectories.Trajectory`).
    """

    _dim: int
    _t_start: float
    _t_end: float

    @property
    def dim(self) -> int:
        """Number of components ``n`` of the signal."""
        return self._dim

    @property
    def t_start(self) -> float:
        """Time in [s] at which the motion starts."""
        return self._t_start

    @property
    def t_end(self) -> float:
        """Time in [s] at which the motion ends (``inf`` if it never does)."""
        return self._t_end

    @property
    def duration(self) -> float:
        """``t_end - t_start``, in [s]."""
        return self._t_end - self._t_start
