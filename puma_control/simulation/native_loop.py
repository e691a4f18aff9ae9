"""The simulator's loop for a plant without friction or end stops whose plant step is compiled
(:mod:`puma_control.simulation.native`); a compiled law or an environment runs the loops of
:mod:`puma_control.simulation.native_law_loop`.

It is the loop of :meth:`~puma_control.simulation.Simulator.run` with the integration step,
the divergence check and the joint-limit check done in one call that writes the next row of
the recorder in place; the controller (any object with ``reset`` and ``update``, in Python),
the measurement, the torque checks, the zero-order hold and the recording are the same, so
the two loops give the same rows (``tests/test_native_step.py``).
"""

from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.controllers.base import ExactMeasurement, Measurement
from puma_control.errors import InvalidInputError
from puma_control.simulation.compiled_law import compiled_law
from puma_control.simulation.control_step import ControlStep
from puma_control.simulation.native import log_end_effector
from puma_control.simulation.native_environment import compiled_environment
from puma_control.simulation.native_law_loop import run_compiled_law, run_python_law_in_environment
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.run_record import sensed_measurement
from puma_control.simulation.step_status import after_step

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator


def run_native_loop(
    simulator: Simulator, native: Any, recorder: Recorder, steps: int, t0: float, progress: Any, clock: list[float]
) -> None:
    """Fill ``recorder`` with the rows of a run from its row 0 (the start state).

    Args:
        simulator: The simulator (controller, effects, limits, step and periods).
        native: The plant's compiled twin (:func:`~puma_control.simulation.native.native_plant`).
        recorder: The run's rows; row 0 holds ``q0`` and ``v0``.
        steps: Integration steps (the run has ``steps + 1`` rows).
        t0: Time of row 0, in [s].
        progress: ``progress(done, duration)`` callback [s], or None.
        clock: One-element list that holds the time of the row being computed, in [s], for
            the caller's error messages.

    Raises:
        SimulationDivergedError: NaN, inf or a joint faster than the simulator's limit.
        JointLimitError: A joint left its limits in ``"error"`` mode.
        InvalidInputError: The controller returned a torque of the wrong shape.
    """
    n, limits = simulator.plant.nv, simulator.joint_limits
    lower, upper = limits.position_bounds(n) if limits is not None else (np.full(n, -np.inf), np.full(n, np.inf))
    native.configure(simulator.integrator, simulator.dt, simulator.max_joint_speed, lower, upper)
    environment = compiled_environment(simulator.environment, simulator.plant) if simulator.environment else None
    if simulator.environment and environment is None:
        raise InvalidInputError(
            "an environment element lost its compiled form after the simulator was made; make a new Simulator"
        )
    spec = compiled_law(simulator)
    if spec is not None:  # a controller with a compiled twin: the law compiled too
        run_compiled_law(simulator, native, spec, environment, recorder, steps, t0, progress, clock)
    elif environment is not None:
        run_python_law_in_environment(simulator, native, environment, recorder, steps, t0, progress, clock)
    else:
        _run_python_law(simulator, native, recorder, steps, t0, progress, clock)
    if environment is None:  # with one, the loop recorded the end-effector at every row
        log_end_effector(simulator.plant, native, recorder)


def _run_python_law(
    simulator: Simulator, native: Any, recorder: Recorder, steps: int, t0: float, progress: Any, clock: list[float]
) -> None:
    """The loop with the controller's ``update`` in Python and the compiled plant step.

    A measurement without noise is an :class:`~puma_control.controllers.base.ExactMeasurement`:
    read-only views of the recorder's row (a row does not change once written, and the
    controller cannot alter the record through them) instead of copies.
    """
    dt, control_steps = simulator.dt, simulator.control_steps
    effects = simulator.effects
    step = native.step
    noise, delay = effects.noise, effects.control_delay
    rng = np.random.default_rng(noise.seed) if noise is not None else None
    delayed: deque[Measurement] = deque(maxlen=delay + 1)
    qs, vs = recorder.q, recorder.v
    q_rows, v_rows = qs.view(), vs.view()
    q_rows.flags.writeable = v_rows.flags.writeable = False
    control = ControlStep(simulator, recorder)
    duration = steps * dt
    report_every = max(1, steps // 100) if progress is not None else steps + 1
    tau = np.zeros(simulator.plant.nv)
    until_control = 0
    for k in range(steps + 1):
        t = t0 + k * dt
        clock[0] = t
        if until_control == 0:
            until_control = control_steps
            measurement = (
                ExactMeasurement(t, q_rows[k], v_rows[k])
                if noise is None
                else sensed_measurement(t, qs[k], vs[k], None, noise, rng)
            )
            if delay:
                delayed.append(measurement)
                measurement = delayed[0]
            tau = control(k, t, measurement)
        until_control -= 1
        recorder.rows = k + 1
        if progress is not None and (k % report_every == 0 or k == steps):
            progress(k * dt, duration)
        if k == steps:
            break
        status = step(qs, vs, k, tau)
        if status:
            after_step(simulator, status, t + dt, qs[k + 1], vs[k + 1], recorder)
