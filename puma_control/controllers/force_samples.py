"""A desired contact force at the control instants of a run, computed once.

The task-space force controllers (:mod:`~puma_control.controllers.parallel_force`,
:mod:`~puma_control.controllers.hybrid_force`) sample their desired force ``f_d(t)`` in their
``prepare(times)``, as their position reference is sampled
(:mod:`~puma_control.controllers.reference_samples`): the update looks the value up instead of
calling the profile, and the compiled twin of the law receives the whole table. The values are
the profile's own calls at those instants (or, for a piecewise-constant profile, its stored
values looked up in one pass), so a lookup returns exactly what a call returns.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from puma_control.trajectories.profiles import Constant, Step, Steps

EXACT_SAMPLES = (Constant, Steps, Step)
"""Profile classes whose ``sample(times)`` looks up the same stored values as their calls,
without arithmetic, so that one vectorised sample replaces the calls exactly; any other
profile (a ramp, a function, a subclass) is called at each instant."""


class DesiredForce:
    """A desired force ``t -> f_d(t)``, world axes, in [N], (3,): a (3,) profile, or a scalar
    profile along a fixed direction, ``f_d(t) = f(t) d``.

    Args:
        profile: ``t -> value``: a number in [N] (with ``axis``) or a (3,) force.
        axis: The unit direction ``d`` (world axes, (3,)) of a scalar profile; None for a (3,)
            profile.
    """

    def __init__(self, profile: Callable[[float], object], axis: np.ndarray | None = None) -> None:
        self.profile = profile
        self.axis = axis

    def __call__(self, t: float) -> np.ndarray:
        """``f_d(t)``, in [N], (3,).

        Args:
            t: Time, in [s].
        """
        if self.axis is None:
            return np.asarray(self.profile(t), dtype=np.float64)
        return float(self.profile(t)) * self.axis  # type: ignore[arg-type]

    def table(self, times: list[float]) -> np.ndarray:
        """``f_d`` at each of ``times`` [s], shape (m, 3): the same numbers as the calls (the
        direction applied to all values at once; :data:`EXACT_SAMPLES` sampled in one pass).

        Args:
            times: The instants, in [s].
        """
        profile = self.profile
        if type(profile) in EXACT_SAMPLES:
            values = np.asarray(profile.sample(times), dtype=np.float64)  # type: ignore[attr-defined]
        elif self.axis is None:
            values = np.array([np.asarray(profile(t), dtype=np.float64) for t in times])
        else:
            values = np.array([float(profile(t)) for t in times], dtype=np.float64)  # type: ignore[arg-type]
        if self.axis is None:
            return values.reshape(-1, 3)
        return values.reshape(-1)[:, None] * self.axis


class ForceSamples:
    """``f_d(t)`` at given instants, looked up by time.

    Args:
        desired_force: ``t -> f_d(t)``, world axes, in [N], shape (3,) (a
            :func:`~puma_control.controllers.task_space_base.force_reference`).
        times: The instants, in [s], shape (m,), increasing (checked by the caller) and evenly
            spaced (those of a run); an uneven grid only makes lookups miss.
    """

    def __init__(self, desired_force: Callable[[float], np.ndarray], times: np.ndarray) -> None:
        self.desired_force = desired_force
        self._times = np.asarray(times, dtype=np.float64).reshape(-1).tolist()
        table = getattr(desired_force, "table", None)
        values = table(self._times) if callable(table) else [desired_force(t) for t in self._times]
        self._table = np.ascontiguousarray(values, dtype=np.float64).reshape(-1, 3)
        self._table.flags.writeable = False  # the lookups hand out its rows
        self._count = len(self._times)
        self._t0 = self._times[0] if self._count else 0.0
        span = self._times[-1] - self._t0 if self._count > 1 else 0.0
        self._period = span / (self._count - 1) if span > 0.0 else 1.0

    def table(self) -> np.ndarray:
        """The forces at the instants, C-contiguous, shape (m, 3), read-only."""
        return self._table

    def at(self, t: float) -> np.ndarray:
        """``f_d(t)``, in [N], (3,): the stored sample if ``t`` is one of the instants, else a
        call of the profile.

        Args:
            t: Time, in [s].
        """
        offset = (t - self._t0) / self._period + 0.5  # NaN fails both comparisons
        if 0.0 <= offset < self._count:
            index = int(offset)
            if self._times[index] == t:
                return self._table[index]
        return self.desired_force(t)
