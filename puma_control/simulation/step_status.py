"""What a compiled step's status means for the run: a diverged state ends it, a joint past its
limits is recorded (and in ``"error"`` mode ends it), as in the Python loop."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from puma_control.errors import JointLimitError
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.run_record import diverged_error, partial_result

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator

_DIVERGED, _OUTSIDE_LIMITS = 1, 2
"""Status codes of the compiled step (0: the new state is fine)."""


def after_step(simulator: Simulator, status: int, t: float, q: np.ndarray, v: np.ndarray, recorder: Recorder) -> None:
    """Raise for a diverged step; record (and in ``"error"`` mode raise for) a limit excursion.

    Args:
        simulator: The simulator (its joint limits and speed limit).
        status: The compiled step's status: 1 diverged, 2 outside the joint limits.
        t: Time of the new row, in [s].
        q: Joint positions of the new row, in [rad], shape (nv,).
        v: Joint velocities of the new row, in [rad/s], shape (nv,).
        recorder: The run's rows (for the error's partial result).
    """
    if status == _DIVERGED:
        raise diverged_error(
            simulator,
            f"simulation diverged at t = {t:.6g} s: q = {q}, v = {v} (non-finite or a joint speed above "
            f"{simulator.max_joint_speed:g} rad/s); lower the gains or the step",
            t,
            recorder,
        )
    limits = simulator.joint_limits
    if status == _OUTSIDE_LIMITS and limits is not None:
        outside = limits.check(t, q)
        if outside is not None and limits.mode == "error":
            raise JointLimitError(
                f"a joint left its position limits at {outside}; choose joint_limits='warn' or 'spring' "
                "to go on, or keep the motion inside the limits",
                time=t,
                result=partial_result(simulator, recorder, "left joint limits", t),
            )
