"""Force profiles: forces (or wrenches) given as functions of time.

A profile is a callable ``profile(t) -> value`` with ``t`` in [s]. It is called at every
integration stage, so calls are cheap (plain float arithmetic for scalar profiles) and do not
check ``t``: pass a finite time.

Scalar or vector, one design: every class takes its values either as numbers or as 1-D
arrays, and returns what it was given:

- numbers give a *scalar* profile, ``shape == ()``, whose call returns a ``float`` in [N]
  (a wall's pushing force, a desired normal force);
- arrays of shape ``(3,)`` (a force [N]) or ``(6,)`` (a wrench ``[force; torque]`` in [N],
  [N m]) give a *vector* profile, ``shape == (n,)``, whose call returns a fresh array of that
  shape (the caller may modify it). Within one profile all values have the same shape; a
  number given next to arrays is broadcast (``Ramp(2, 6, 0.0, [20, 0, 0])``).

What the value means (which axes, which body) is up to the element that uses the profile;
see :class:`~puma_control.environment.wrench.AppliedWrench` and
:class:`~puma_control.environment.wall_bodies.PrescribedForceWall`.

Classes: :class:`Constant`, :class:`Ramp`, :class:`Step`, :class:`Steps`; every one also has
``sample(times)`` for plots. Any other callable of ``t`` (``lambda t: 5 * np.sin(t)``) is
accepted wherever a profile is; :func:`as_profile` turns constants into :class:`Constant`.

Example:
    >>> from puma_control.trajectories.profiles import Ramp
    >>> push = Ramp(t_start=2.0, t_end=6.0, start_value=0.0, end_value=20.0)
    >>> push(1.0), push(4.0), push(9.0)
    (0.0, 10.0, 20.0)
"""

from __future__ import annotations

import bisect
from abc import ABC, abstractmethod
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError
from puma_control.validation import as_finite_scalar

__all__ = ["Constant", "Profile", "ProfileLike", "Ramp", "Step", "Steps", "as_profile"]

Value = float | np.ndarray
"""A profile's value: a float, or an array of shape ``(n,)``."""


# ----------------------------------------------------------------------------------------
# Checks
# ----------------------------------------------------------------------------------------


def _as_value(value: object, name: str) -> np.ndarray:
    """``value`` as a finite float64 array of shape () or (n,), n >= 1 (a private copy)."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a number or a 1-D numeric array: {exc}") from None
    if array.ndim > 1 or (array.ndim == 1 and array.size == 0):
        raise InvalidInputError(
            f"{name} must be a number or a non-empty 1-D array (a force (3,) or a wrench (6,)), got shape {array.shape}"
        )
    if not np.isfinite(array).all():
        raise InvalidInputError(f"{name} contains NaN or inf: {array}")
    return array


def _common_shape(values: list[np.ndarray], names: list[str]) -> tuple[int, ...]:
    """The shared shape of values that may mix numbers and arrays of one shape."""
    shapes = {v.shape for v in values if v.ndim == 1}
    if len(shapes) > 1:
        described = ", ".join(f"{n} {v.shape}" for n, v in zip(names, values, strict=False))
        raise InvalidInputError(f"profile values must all have the same shape, got {described}")
    return shapes.pop() if shapes else ()


def _pack(array: np.ndarray, shape: tuple[int, ...]) -> Value:
    """A stored value: a float for scalar profiles, a read-only array of ``shape`` otherwise."""
    if shape == ():
        return float(array)
    out = np.broadcast_to(array, shape).copy()
    out.flags.writeable = False
    return out


def _out(value: Value) -> Value:
    """A value to hand out: floats as they are, arrays as fresh writable copies."""
    return value.copy() if isinstance(value, np.ndarray) else value


# ----------------------------------------------------------------------------------------
# Profiles
# ----------------------------------------------------------------------------------------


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


class Constant(Profile):
    """The same value at every time: ``f(t) = value``.

    Args:
        value: A number in [N], or a force (3,) in [N] / wrench (6,) in [N], [N m].

    Raises:
        InvalidInputError: Not a number or 1-D array, or containing NaN or inf.
    """

    def __init__(self, value: float | ArrayLike) -> None:
        array = _as_value(value, "value")
        self.shape = array.shape
        self._value = _pack(array, self.shape)

    @property
    def value(self) -> Value:
        """The held value (a copy for arrays)."""
        return _out(self._value)

    def __call__(self, t: float) -> Value:
        return _out(self._value)

    def sample(self, times: ArrayLike) -> np.ndarray:
        t = np.asarray(times, dtype=np.float64).reshape(-1)
        return np.broadcast_to(self._value, (t.size, *self.shape)).copy()

    def __repr__(self) -> str:
        return f"Constant({np.asarray(self._value).tolist()})"


class Ramp(Profile):
    """A linear change between two times, holding its end values outside them.

    .. math::

        f(t) = \\begin{cases} f_0 & t \\le t_0 \\\\
        f_0 + (f_1 - f_0) \\frac{t - t_0}{t_1 - t_0} & t_0 < t < t_1 \\\\
        f_1 & t \\ge t_1 \\end{cases}

    The impedance study's wall force is ``Ramp(2.0, 6.0, 0.0, 20.0)``.

    Args:
        t_start: Start of the change :math:`t_0`, in [s].
        t_end: End of the change :math:`t_1 > t_0`, in [s].
        start_value: Value :math:`f_0` up to ``t_start``, in [N] (or a (3,)/(6,) array).
        end_value: Value :math:`f_1` from ``t_end`` on, same unit and shape (a number is
            broadcast to the other value's shape).

    Raises:
        InvalidInputError: Non-finite times, ``t_end <= t_start`` (use :class:`Step` for a
            jump), or bad values.
    """

    def __init__(
        self, t_start: float, t_end: float, start_value: float | ArrayLike, end_value: float | ArrayLike
    ) -> None:
        self.t_start = as_finite_scalar(t_start, "t_start [s]")
        self.t_end = as_finite_scalar(t_end, "t_end [s]")
        if not self.t_end > self.t_start:
            raise InvalidInputError(
                f"t_end must be after t_start, got t_start={self.t_start}, t_end={self.t_end}; "
                f"use Step for an instantaneous change"
            )
        values = [_as_value(start_value, "start_value"), _as_value(end_value, "end_value")]
        self.shape = _common_shape(values, ["start_value", "end_value"])
        self._start = _pack(values[0], self.shape)
        self._end = _pack(values[1], self.shape)
        self._rate = (self._end - self._start) / (self.t_end - self.t_start)

    @property
    def start_value(self) -> Value:
        """Value up to ``t_start`` (a copy for arrays)."""
        return _out(self._start)

    @property
    def end_value(self) -> Value:
        """Value from ``t_end`` on (a copy for arrays)."""
        return _out(self._end)

    def __call__(self, t: float) -> Value:
        if t <= self.t_start:
            return _out(self._start)
        if t >= self.t_end:
            return _out(self._end)
        return self._start + self._rate * (t - self.t_start)

    def sample(self, times: ArrayLike) -> np.ndarray:
        t = np.asarray(times, dtype=np.float64).reshape(-1)
        elapsed = np.clip(t, self.t_start, self.t_end) - self.t_start
        if self.shape == ():
            return self._start + self._rate * elapsed
        return self._start + np.multiply.outer(elapsed, self._rate)

    def __repr__(self) -> str:
        return (
            f"Ramp(t_start={self.t_start}, t_end={self.t_end}, start_value={np.asarray(self._start).tolist()}, "
            f"end_value={np.asarray(self._end).tolist()})"
        )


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
            raise InvalidInputError(f"times must be a 1-D array of times in [s]: {exc}") from None
        if switch.ndim != 1 or switch.size == 0:
            raise InvalidInputError(f"times must be a non-empty 1-D array of times in [s], got shape {switch.shape}")
        if not np.isfinite(switch).all():
            raise InvalidInputError(f"times contains NaN or inf: {switch}")
        if np.any(np.diff(switch) <= 0.0):
            raise InvalidInputError(f"times must be strictly increasing (sort them and merge duplicates), got {switch}")
        try:
            levels = np.array(values, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"values must be numeric, one per switching time: {exc}") from None
        if levels.ndim not in (1, 2) or levels.shape[0] != switch.size:
            raise InvalidInputError(
                f"values must have shape ({switch.size},) or ({switch.size}, n), one per switching time, "
                f"got shape {levels.shape}"
            )
        items = [_as_value(level, f"values[{i}]") for i, level in enumerate(levels)]
        first = _as_value(initial, "initial")
        self.shape = _common_shape([first, *items], ["initial", *(f"values[{i}]" for i in range(len(items)))])
        self.times = tuple(float(x) for x in switch)
        self._levels = [_pack(first, self.shape), *(_pack(item, self.shape) for item in items)]
        self._table = np.array([np.broadcast_to(v, self.shape) for v in self._levels])

    @property
    def initial(self) -> Value:
        """Value before the first switching time (a copy for arrays)."""
        return _out(self._levels[0])

    @property
    def values(self) -> np.ndarray:
        """The values from each switching time on, shape ``(m,)`` or ``(m, n)`` (a copy)."""
        return self._table[1:].copy()

    def __call__(self, t: float) -> Value:
        return _out(self._levels[bisect.bisect_right(self.times, t)])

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
        values = [_as_value(before, "before"), _as_value(after, "after")]
        shape = _common_shape(values, ["before", "after"])
        super().__init__([t_jump], np.broadcast_to(values[1], shape)[np.newaxis], np.broadcast_to(values[0], shape))
        self.t_step = t_jump

    @property
    def before(self) -> Value:
        """Value before the jump (a copy for arrays)."""
        return _out(self._levels[0])

    @property
    def after(self) -> Value:
        """Value from the jump on (a copy for arrays)."""
        return _out(self._levels[1])

    def __repr__(self) -> str:
        return (
            f"Step(t_step={self.t_step}, before={np.asarray(self._levels[0]).tolist()}, "
            f"after={np.asarray(self._levels[1]).tolist()})"
        )


ProfileLike = Profile | Callable[[float], object] | float | ArrayLike
"""What elements accept as a profile: a :class:`Profile`, any callable of time, or a constant."""


def as_profile(
    value: ProfileLike, name: str, shapes: tuple[tuple[int, ...], ...] | None = None
) -> Callable[[float], Value]:
    """Turn a constant into :class:`Constant`; pass profiles and other callables through.

    Args:
        value: A :class:`Profile`, a callable of time ``t`` in [s], a number or a 1-D array.
        name: Argument name used in error messages.
        shapes: The value shapes the caller accepts (``((),)`` for a scalar force,
            ``((3,), (6,))`` for a force or wrench); ``None`` accepts any. A plain callable's
            shape is not known before it is called, so the caller checks its values.

    Raises:
        InvalidInputError: A constant or a :class:`Profile` of a shape not in ``shapes``.
    """
    profile: Callable[[float], Value]
    if isinstance(value, Profile):
        profile = value
    elif callable(value):
        return value  # type: ignore[return-value]
    else:
        try:
            profile = Constant(value)  # type: ignore[arg-type]
        except InvalidInputError as exc:
            raise InvalidInputError(f"{name}: {exc}") from None
    if shapes is not None and profile.shape not in shapes:  # type: ignore[attr-defined]
        wanted = " or ".join("a number" if s == () else f"shape {s}" for s in shapes)
        got = "a number" if profile.shape == () else f"shape {profile.shape}"  # type: ignore[attr-defined]
        raise InvalidInputError(f"{name} must give {wanted}, got {got}")
    return profile
