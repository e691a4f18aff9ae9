"""What a :class:`~puma_control.simulation.simulator.Simulator` records about a run besides its
rows: the metadata of the result (status, timing, plant, controller, environment, effects,
library versions), the sensed measurement handed to the controller, and the errors of a run
that stopped early, each carrying the rows computed before.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.environment.penalty import SurfaceProperties
from puma_control.errors import SimulationDivergedError, SimulationFailedError, SimulationInterruptedError
from puma_control.model.protocol import without_input_checks
from puma_control.simulation.plant_effects import MeasurementNoise
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.result import SimulationResult

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator


def sensed_measurement(
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    contact_force: np.ndarray | None,
    noise: MeasurementNoise | None,
    rng: np.random.Generator | None,
) -> Measurement:
    """The controller's measurement at ``t``: copies of the state, with Gaussian noise added.

    Args:
        t: Time, in [s].
        q: Joint positions, in [rad] (or [m]), shape (nq,).
        v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
        contact_force: Force the end-effector applies to the environment, world axes, in [N],
            shape (3,); ``None`` without an environment.
        noise: Standard deviations of the sensor noise (``None``: exact measurement).
        rng: The run's random generator (used only with ``noise``).
    """
    force = contact_force.copy() if contact_force is not None else None
    q, v = q.copy(), v.copy()
    if noise is not None and rng is not None:
        q = q + rng.normal(0.0, 1.0, q.shape) * noise.q_std
        v = v + rng.normal(0.0, 1.0, v.shape) * noise.v_std
        if force is not None:
            force = force + rng.normal(0.0, noise.force_std, 3)
    return Measurement(t=t, q=q, v=v, contact_force=force)


def run_metadata(simulator: Simulator, status: str, wall_time: float, failed_at: float | None = None) -> dict[str, Any]:
    """The ``metadata`` of a run's :class:`~puma_control.simulation.result.SimulationResult`.

    Args:
        simulator: The simulator that made the run.
        status: ``"completed"``, ``"diverged"``, ``"failed"``, ``"left joint limits"`` or
            ``"interrupted"``.
        wall_time: Wall-clock time of the run, in [s] (NaN for a run that stopped early).
        failed_at: Simulated time of the failure, in [s] (``None`` for a completed run).
    """
    import pinocchio

    from puma_control import __version__

    plant, controller, environment = simulator.plant, simulator.controller, simulator.environment
    describe = getattr(controller, "describe", None)
    return {
        "status": status,
        "failed_at": failed_at,
        "wall_time": wall_time,
        "dt": simulator.dt,
        "control_period": simulator.control_period,
        "integrator": simulator.integrator,
        "plant": {"name": plant.name, "ee_frame": getattr(plant, "ee_frame", None), **getattr(plant, "metadata", {})},
        "controller": describe() if describe is not None else {"controller": type(controller).__name__},
        "environment": [type(e).__name__ + ":" + e.name for e in environment.elements],
        "walls": [
            {"name": e.name, "point": e.point.tolist(), "normal": e.normal.tolist()}
            for e in environment.elements
            if isinstance(e, SurfaceProperties)
        ],
        "effects": simulator.effects.as_dict(),
        "joint_limits": simulator.joint_limits.summary() if simulator.joint_limits is not None else None,
        "versions": {"puma_control": __version__, "pinocchio": pinocchio.__version__, "numpy": np.__version__},
    }


def partial_result(simulator: Simulator, recorder: Recorder, status: str, t: float) -> SimulationResult:
    """The rows computed before a run stopped at ``t``.

    Args:
        simulator: The simulator that made the run.
        recorder: The run's recorder.
        status: Why the run stopped (see :func:`run_metadata`).
        t: Simulated time of the stop, in [s].
    """
    plant = None if simulator.environment else without_input_checks(simulator.plant)
    return recorder.result(run_metadata(simulator, status, float("nan"), t), plant)


def failed_error(simulator: Simulator, exc: Exception, t: float, recorder: Recorder) -> SimulationFailedError:
    """The error for an exception raised inside the loop, with the rows so far.

    Args:
        simulator: The simulator that made the run.
        exc: What the controller, the environment or the plant raised.
        t: Simulated time of the step that raised, in [s].
        recorder: The run's recorder.
    """
    return SimulationFailedError(
        f"the run stopped at t = {t:.6g} s: {type(exc).__name__}: {exc}; the error's result holds the "
        f"{recorder.rows} rows recorded before and its __cause__ the original exception; fix what raised it "
        "(the controller, an environment element or the plant)",
        time=t,
        result=partial_result(simulator, recorder, "failed", t),
    )


def interrupted_error(simulator: Simulator, t: float, recorder: Recorder) -> SimulationInterruptedError:
    """The error for a run interrupted by Ctrl-C (``KeyboardInterrupt``), with the rows so far.

    Args:
        simulator: The simulator that made the run.
        t: Simulated time of the step that was interrupted, in [s].
        recorder: The run's recorder.
    """
    return SimulationInterruptedError(
        f"the run was interrupted (Ctrl-C) at t = {t:.6g} s; the error's result holds the {recorder.rows} rows "
        "finished before, marked 'interrupted'; save them with error.result.save(path), or run again to finish",
        time=t,
        result=partial_result(simulator, recorder, "interrupted", t),
    )


def diverged_error(simulator: Simulator, message: str, t: float, recorder: Recorder) -> SimulationDivergedError:
    """The error for a run whose state became non-finite or too fast, with the rows so far.

    Args:
        simulator: The simulator that made the run.
        message: What diverged, and what to do.
        t: Simulated time of the divergence, in [s].
        recorder: The run's recorder.
    """
    if "; " not in message:  # the package's convention: the message ends with what to do
        message += (
            "; check the controller's gains and its inputs at that time (the error's result holds the rows before)"
        )
    return SimulationDivergedError(message, time=t, result=partial_result(simulator, recorder, "diverged", t))
