"""Checks of :meth:`Simulator.run`'s arguments, done before anything is allocated, so that the
simulator runs exactly what was asked or refuses with the reason.

- The duration must be a whole number of steps ``dt`` (0.3 s steps do not fit in 1.0 s: the
  run would end at 0.9 s), and at least one step.
- The run records at most :data:`MAX_ROWS` rows (``dt = 1e-12`` over 1 s would need terabytes).
- The plant must have a moving joint; ``q0``, ``v0`` and ``t0`` must be finite, of the right size.
"""

from __future__ import annotations

import math

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.validation import as_finite_scalar, as_positive_scalar, as_vector

MAX_ROWS = 10_000_000
"""Most rows one run may record (10 million: 10^4 s at 1 ms; about 1 GB for a 6-DOF arm)."""

STEP_TOLERANCE = 1e-9
"""Relative tolerance on ``duration / dt`` being a whole number (round-off of decimal steps)."""


def check_run_arguments(
    plant, dt: float, duration: float, q0: object, v0: object, t0: float
) -> tuple[float, np.ndarray, np.ndarray, float, int]:
    """Check a run's arguments against the plant and the step.

    Args:
        plant: The simulated :class:`~puma_control.model.protocol.RobotModel`.
        dt: The simulator's integration step, in [s].
        duration: Simulated time, in [s], a whole multiple of ``dt``.
        q0: Initial joint positions, in [rad], shape (nq,).
        v0: Initial joint velocities, in [rad/s], shape (nv,); None for zero.
        t0: Start time, in [s].

    Returns:
        ``(duration, q0, v0, t0, steps)`` as floats and float64 arrays, with ``steps`` the
        number of integration steps.

    Raises:
        InvalidInputError: What is wrong and what to pass instead.
    """
    if plant.nv == 0:
        raise InvalidInputError(
            f"the plant {getattr(plant, 'name', '')!r} has no moving joint, so there is nothing to simulate; "
            "pass a model with at least one revolute or prismatic joint that is not locked"
        )
    duration = as_positive_scalar(duration, "duration")
    t0 = as_finite_scalar(t0, "t0")
    q0 = as_vector(q0, plant.nq, "q0")
    v0 = np.zeros(plant.nv) if v0 is None else as_vector(v0, plant.nv, "v0")
    if dt > duration * (1 + STEP_TOLERANCE):
        raise InvalidInputError(
            f"dt = {dt:g} s is longer than the duration {duration:g} s, so not one step would run; "
            "lower dt or lengthen the run"
        )
    ratio = duration / dt
    steps = round(ratio)
    if abs(ratio - steps) > STEP_TOLERANCE * max(1.0, ratio):
        shorter, longer = math.floor(ratio) * dt, math.ceil(ratio) * dt
        raise InvalidInputError(
            f"duration {duration:g} s is not a whole number of steps dt = {dt:g} s ({ratio:.6g} steps); "
            f"pass duration={shorter:.6g} or {longer:.6g}, or a dt that divides it"
        )
    if steps + 1 > MAX_ROWS:
        raise InvalidInputError(
            f"duration {duration:g} s at dt = {dt:g} s would record {steps + 1:.3g} rows, more than the limit "
            f"of {MAX_ROWS:g}; raise dt or shorten the run"
        )
    return duration, q0, v0, t0, steps
