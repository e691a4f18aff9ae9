"""Piecewise-constant force profiles: :class:`Steps` and its one-jump case :class:`Step`."""

from __future__ import annotations

import bisect

import numpy as np
from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError
from puma_control.trajectories.profile_base import (
    Profile,
    Value,
    as_profile_value,
    common_shape,
    handed_out,
    packed_value,
)
from puma_control.validation import as_finite_scalar


class Steps(Profile):
    """Piecewise constant: ``initial`` before the first time, then ``values[i]`` from
    ``times[i]`` (included) to ``times[i + 1]`` (excluded).

    .. math::  f(t) = v_i \\quad \\text{for} \\quad t_i \\le t < t_{i+1},
               \\qquad f(t) = f_{\\mathrm{init}} \\quad \\text{for} \\quad t < t_0.

    The parallel force-control study's desired force, 25 N from 2 s, then other levels from
    6 s and 10 s, is ``Steps([2, 6, 10], [25, f2, f3])``.

    Args:
        times: Switching times, strictly increasing, shape ``(m,)``, ``m >= 1``, in [s].
        values: The value from each switching time on, ``m`` numbers in [N] or an array of
            shape ``(m, n)`` for vector values.
        initial: Value before ``times[0]``; a number is broadcast to vector values.

    Raises:
        InvalidInputError: Times not finite or not strictly increasing, ``len(values) !=
            len(times)``, or bad values.
    """

    def __init__(self, times: ArrayLike, values: ArrayLike, initial: float | ArrayLike = 0.0) -> None:
        try:
            switch = np.array(times, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"times must be a 1-D array of times in [s]: {exc}; pass numbers") from None
        if switch.ndim != 1 or switch.size == 0:
            raise InvalidInputError(
                f"times must be a non-empty 1-D array of times in [s], got shape {switch.shape}; pass a list of times"
            )
        if not np.isfinite(switch).all():
            raise InvalidInputError(f"times contains NaN or inf: {switch}; pass finite times")
        if np.any(np.diff(switch) <= 0.0):
            raise InvalidInputError(f"times must be strictly increasing, got {switch}; sort them and merge duplicates")
        try:
            levels = np.array(values, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"values must be numeric, one per switching time: {exc}; pass numbers") from None
        if levels.ndim not in (1, 2) or levels.shape[0] != switch.size:
            raise InvalidInputError(
                f"values must have shape ({switch.size},) or ({switch.size}, n), one per switching time, "
                f"got shape {levels.shape}; give one value per switching time"
            )
        items = [as_profile_value(level, f"values[{i}]") for i, level in enumerate(levels)]
        first = as_profile_value(initial, "initial")
        self.shape = common_shape([first, *items], ["initial", *(f"values[{i}]" for i in range(len(items)))])
        self.times = tuple(float(x) for x in switch)
        self._levels = [packed_value(first, self.shape), *(packed_value(item, self.shape) for item in items)]
        self._table = np.array([np.broadcast_to(v, self.shape) for v in self._levels])

    @property
    def initial(self) -> Value:
        """Value before the first switching time (a copy for arrays)."""
        return handed_out(self._levels[0])

    @property
    def values(self) -> np.ndarray:
        """The values from each switching time on, shape ``(m,)`` or ``(m, n)`` (a copy)."""
        return self._table[1:].copy()

    def __call__(self, t: float) -> Value:
        return handed_out(self._levels[bisect.bisect_right(self.times, t)])

    def sample(self, times: ArrayLike) -> np.ndarray:
        t = np.asarray(times, dtype=np.float64).reshape(-1)
        return self._table[np.searchsorted(self.times, t, side="right")]

    def __repr__(self) -> str:
        initial = np.asarray(self._levels[0]).tolist()
        return f"Steps(times={list(self.times)}, values={self.values.tolist()}, initial={initial})"


class Step(Steps):
    """One jump: ``before`` for ``t < t_step``, ``after`` for ``t >= t_step``.

    Args:
        t_step: Time of the jump, in [s]; the value at ``t_step`` is ``after``.
        before: Value before the jump, in [N] (or a (3,)/(6,) array).
        after: Value from the jump on, same unit and shape (a number is broadcast).

    Raises:
        InvalidInputError: Non-finite time, or bad values.
    """

    def __init__(self, t_step: float, before: float | ArrayLike, after: float | ArrayLike) -> None:
        t_jump = as_finite_scalar(t_step, "t_step [s]")
        values = [as_profile_value(before, "before"), as_profile_value(after, "after")]
        shape = common_shape(values, ["before", "after"])
        super().__init__([t_jump], np.broadcast_to(values[1], shape)[np.newaxis], np.broadcast_to(values[0], shape))
        self.t_step = t_jump

    @property
    def before(self) -> Value:
        """Value before the jump (a copy for arrays)."""
        return handed_out(self._levels[0])

    @property
    def after(self) -> Value:
        """Value from the jump on (a copy for arrays)."""
        return handed_out(self._levels[1])

    def __repr__(self) -> str:
        return (
            f"Step(t_step={self.t_step}, before={np.asarray(self._levels[0]).tolist()}, "
            f"after={np.asarray(self._levels[1]).tolist()})"
        )
