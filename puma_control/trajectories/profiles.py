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

Classes: :class:`Constant`, :class:`Ramp`, :class:`Step`, :class:`Steps` (in
:mod:`~puma_control.trajectories.profile_steps`), on the base :class:`Profile` (in
:mod:`~puma_control.trajectories.profile_base`); every one also has
``sample(times)`` for plots. Any other callable of ``t`` (``lambda t: 5 * np.sin(t)``) is
accepted wherever a profile is; :func:`as_profile` turns constants into :class:`Constant`.

Example:
    >>> from puma_control.trajectories.profiles import Ramp
    >>> push = Ramp(t_start=2.0, t_end=6.0, start_value=0.0, end_value=20.0)
    >>> push(1.0), push(4.0), push(9.0)
    (0.0, 10.0, 20.0)
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from puma_control.errors import InvalidInputError
from puma_control.trajectories.profile_base import (
    CompiledProfile,
    Profile,
    Value,
    as_profile_value,
    common_shape,
    handed_out,
    packed_value,
)
from puma_control.trajectories.profile_steps import Step, Steps
from puma_control.validation import as_finite_scalar

__all__ = ["Constant", "Profile", "ProfileLike", "Ramp", "Step", "Steps", "as_profile", "compiled_profile"]


class Constant(Profile):
    """The same value at every time: ``f(t) = value``.

    Args:
        value: A number in [N], or a force (3,) in [N] / wrench (6,) in [N], [N m].

    Raises:
        InvalidInputError: Not a number or 1-D array, or containing NaN or inf.
    """

    def __init__(self, value: float | ArrayLike) -> None:
        array = as_profile_value(value, "value")
        self.shape = array.shape
        self._value = packed_value(array, self.shape)

    @property
    def value(self) -> Value:
        """The held value (a copy for arrays)."""
        return handed_out(self._value)

    def __call__(self, t: float) -> Value:
        return handed_out(self._value)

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
        values = [as_profile_value(start_value, "start_value"), as_profile_value(end_value, "end_value")]
        self.shape = common_shape(values, ["start_value", "end_value"])
        self._start = packed_value(values[0], self.shape)
        self._end = packed_value(values[1], self.shape)
        self._rate = (self._end - self._start) / (self.t_end - self.t_start)

    @property
    def start_value(self) -> Value:
        """Value up to ``t_start`` (a copy for arrays)."""
        return handed_out(self._start)

    @property
    def end_value(self) -> Value:
        """Value from ``t_end`` on (a copy for arrays)."""
        return handed_out(self._end)

    def __call__(self, t: float) -> Value:
        if t <= self.t_start:
            return handed_out(self._start)
        if t >= self.t_end:
            return handed_out(self._end)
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
            raise InvalidInputError(
                f"{name}: {exc}" if "; " in str(exc) else f"{name}: {exc}; pass a valid profile"
            ) from None
    if shapes is not None and profile.shape not in shapes:  # type: ignore[attr-defined]
        wanted = " or ".join("a number" if s == () else f"shape {s}" for s in shapes)
        got = "a number" if profile.shape == () else f"shape {profile.shape}"  # type: ignore[attr-defined]
        raise InvalidInputError(f"{name} must give {wanted}, got {got}; pass a profile that gives {wanted}")
    return profile


def compiled_profile(profile: object) -> CompiledProfile | None:
    """``profile`` for the simulator's compiled step, or None for anything but the package's
    :class:`Constant`, :class:`Ramp`, :class:`Step` and :class:`Steps` (subclasses and other
    callables are called in Python).

    Args:
        profile: A profile, or any callable of time.
    """
    kind = type(profile)
    if kind is Constant:
        return CompiledProfile("constant", np.zeros(0), np.reshape(profile.value, (1, -1)).astype(np.float64))  # type: ignore[attr-defined]
    if kind is Ramp:
        ramp: Ramp = profile  # type: ignore[assignment]
        values = [np.reshape(value, -1) for value in (ramp._start, ramp._end, ramp._rate)]
        return CompiledProfile("ramp", np.array([ramp.t_start, ramp.t_end]), np.array(values, dtype=np.float64))
    if kind is Steps or kind is Step:
        steps: Steps = profile  # type: ignore[assignment]
        levels = np.array([np.reshape(level, -1) for level in steps._levels], dtype=np.float64)
        return CompiledProfile("steps", np.array(steps.times, dtype=np.float64), levels)
    return None
