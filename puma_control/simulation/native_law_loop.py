"""The simulator's loops on ``puma_control._native.ClosedLoop``: a compiled law
(:mod:`puma_control.simulation.compiled_law`) with the compiled plant step, with or without a
compiled environment, and a Python controller with the compiled environment step.

Both fill the recorder's rows as :meth:`~puma_control.simulation.Simulator.run` does: the
states, the torques and the controller's telemetry at the control rows, and with an
environment the interaction columns of every row (end-effector, wrench, sensed contact force,
the elements' logs; :mod:`puma_control.simulation.native_environment`). The compiled loop runs
chunks of about 1 % of the run between which progress is reported and Ctrl-C is seen; a run
that stops keeps the rows finished before (``tests/test_native_step.py``,
``tests/test_native_environment*.py``).
"""

from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.controllers.compiled_spec import CompiledLaw, FinalControl
from puma_control.simulation import native
from puma_control.simulation.control_step import control_torques
from puma_control.simulation.native_environment import CompiledEnvironment
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.run_record import diverged_error, sensed_measurement
from puma_control.simulation.step_status import after_step

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator

_NON_FINITE_COMMAND = 3
"""``ClosedLoop.run``'s status for a law whose command is not finite (native/closed_loop.hpp)."""


def _closed_loop(simulator: Simulator, twin: Any, recorder: Recorder, t0: float) -> Any:
    return native._native.ClosedLoop(  # type: ignore[union-attr]
        twin, simulator.control_steps, t0, recorder.q, recorder.v, recorder.tau, recorder.tau_command
    )


def _watch_limits(simulator: Simulator, loop: Any, recorder: Recorder) -> np.ndarray | None:
    """In ``"warn"`` mode, the row flags the loop sets for states outside the joint limits (so
    that an excursion does not end each chunk after one row); None otherwise."""
    limits = simulator.joint_limits
    if limits is None or limits.mode == "error":
        return None
    outside = np.zeros(recorder.t.shape[0])
    loop.record_outside(outside)
    return outside


def _record_outside(
    simulator: Simulator, outside: np.ndarray | None, recorder: Recorder, begin: int, end: int, t0: float
) -> None:
    """Record the excursions of the flagged rows ``begin..end`` as the Python loop's check of
    each new row does, at its time ``t + dt``."""
    if outside is None or simulator.joint_limits is None:
        return
    rows = np.flatnonzero(outside[begin : end + 1]) + begin
    if len(rows):
        times = (t0 + (rows - 1) * simulator.dt) + simulator.dt
        simulator.joint_limits.check_rows(times, recorder.q[rows])


def _check(simulator: Simulator, status: int, row: int, t0: float, recorder: Recorder) -> None:
    """Raise or record what a chunk that ended at ``row`` with ``status`` means."""
    dt = simulator.dt
    if status == _NON_FINITE_COMMAND:
        t = t0 + row * dt
        raise diverged_error(
            simulator, f"the controller returned a non-finite torque {recorder.tau_command[row]} at t = {t:.6g} s",
            t, recorder,
        )  # fmt: skip
    if status:
        after_step(simulator, status, (t0 + (row - 1) * dt) + dt, recorder.q[row], recorder.v[row], recorder)


def run_compiled_law(
    simulator: Simulator,
    twin: Any,
    spec: CompiledLaw,
    environment: CompiledEnvironment | None,
    recorder: Recorder,
    steps: int,
    t0: float,
    progress: Any,
    clock: list[float],
) -> None:
    """Fill ``recorder`` with the rows of a run from its row 0, the law compiled.

    Args:
        simulator: The simulator (controller, effects, limits, step and periods).
        twin: The plant's compiled twin, configured for the run.
        spec: The controller's compiled law (:func:`~puma_control.simulation.compiled_law.compiled_law`).
        environment: The run's compiled environment, or None without one.
        recorder: The run's rows; row 0 holds ``q0`` and ``v0``.
        steps: Integration steps (the run has ``steps + 1`` rows).
        t0: Time of row 0, in [s].
        progress: ``progress(done, duration)`` callback [s], or None.
        clock: One-element list that holds the time of the row being computed, in [s].

    Raises:
        SimulationDivergedError: NaN, inf or a joint faster than the simulator's limit, or a
            non-finite command.
        JointLimitError: A joint left its limits in ``"error"`` mode.
    """
    dt, every = simulator.dt, simulator.control_steps
    loop = _closed_loop(simulator, twin, recorder, t0)
    table = np.full((steps // every + 1, spec.telemetry_width), np.nan)
    limit = simulator.effects.torque_limit
    loop.set_law(spec.law, table, np.zeros(0) if limit is None else np.asarray(limit, dtype=np.float64))
    if environment is not None:
        environment.attach(loop, recorder)
        loop.observe(0)
    simulator.controller.reset(t0, _measurement(recorder, 0, t0, environment))
    chunk, row = max(1, steps // 100), 0
    outside = _watch_limits(simulator, loop, recorder)
    try:
        while row <= steps:
            clock[0] = t0 + row * dt
            row, status = _run_rows(simulator, loop, outside, recorder, row, min(row + chunk, steps), steps, t0)
            if progress is not None:
                progress(min(row - 1, steps) * dt, steps * dt)
            if status:  # the error's partial result gets every column of the rows so far
                _record(spec, table, environment, recorder, every)
                _check(simulator, status, row, t0, recorder)
    finally:
        _finish(spec, _record(spec, table, environment, recorder, every), recorder, every, t0, dt, environment)


def _run_rows(
    simulator: Simulator, loop: Any, outside: Any, recorder: Recorder, begin: int, end: int, steps: int, t0: float
) -> tuple[int, int]:
    """Rows ``begin .. end`` by the compiled loop (fewer when it stops), each stepped to the next
    up to row ``steps``, the joint-limit excursions of the rows reached recorded; returns the
    first row not finished and the loop's status."""
    row, status = loop.run(begin, end)
    recorder.rows = row
    _record_outside(simulator, outside, recorder, begin + 1, min(row, steps), t0)
    return row, status


def _measurement(recorder: Recorder, k: int, t: float, environment: CompiledEnvironment | None) -> Measurement:
    force = recorder.contact_force[k].copy() if environment is not None else None
    return Measurement(t, recorder.q[k].copy(), recorder.v[k].copy(), force)


def _record(
    spec: CompiledLaw, table: np.ndarray, environment: CompiledEnvironment | None, recorder: Recorder, every: int
) -> dict[str, np.ndarray]:
    """The telemetry and environment columns of the finished rows into the recorder; returns
    the telemetry of the last control row (empty before the first)."""
    if environment is not None:
        environment.record(recorder)
    controls = np.arange(0, recorder.rows, every)  # the control rows the loop computed
    capacity, offset, last = recorder.t.shape[0], 0, {}
    for key, shape in spec.telemetry:
        size = int(np.prod(shape, dtype=np.int64))
        column = recorder.telemetry.get(key)
        if column is None:
            column = recorder.telemetry[key] = np.full((capacity, *shape), np.nan)
        column[controls] = table[: len(controls), offset : offset + size].reshape((len(controls), *shape))
        offset += size
        if len(controls):
            last[key] = column[controls[-1]].copy()
    return last


def _finish(
    spec: CompiledLaw,
    last: dict[str, np.ndarray],
    recorder: Recorder,
    every: int,
    t0: float,
    dt: float,
    environment: CompiledEnvironment | None,
) -> None:
    """The law's final state into the controller (``spec.finish``), after the last control row."""
    if recorder.rows and spec.finish is not None:
        k = (recorder.rows - 1) // every * every
        t = t0 + k * dt
        spec.finish(spec.law, FinalControl(t, _measurement(recorder, k, t, environment), last))


def run_python_law_in_environment(
    simulator: Simulator,
    twin: Any,
    environment: CompiledEnvironment,
    recorder: Recorder,
    steps: int,
    t0: float,
    progress: Any,
    clock: list[float],
) -> None:
    """Fill ``recorder`` with the rows of a run from its row 0: the controller's ``update`` in
    Python at each control row, the interaction and the steps between compiled.

    Args:
        simulator: The simulator (controller, effects, limits, step and periods).
        twin: The plant's compiled twin, configured for the run.
        environment: The run's compiled environment.
        recorder: The run's rows; row 0 holds ``q0`` and ``v0``.
        steps: Integration steps (the run has ``steps + 1`` rows).
        t0: Time of row 0, in [s].
        progress: ``progress(done, duration)`` callback [s], or None.
        clock: One-element list that holds the time of the row being computed, in [s].

    Raises:
        SimulationDivergedError: NaN, inf or a joint faster than the simulator's limit.
        JointLimitError: A joint left its limits in ``"error"`` mode.
        InvalidInputError: The controller returned a torque of the wrong shape.
    """
    dt, every = simulator.dt, simulator.control_steps
    noise, delay = simulator.effects.noise, simulator.effects.control_delay
    rng = np.random.default_rng(noise.seed) if noise is not None else None
    delayed: deque[Measurement] = deque(maxlen=delay + 1)
    loop = _closed_loop(simulator, twin, recorder, t0)
    environment.attach(loop, recorder)
    report_every = max(1, steps // 100) if progress is not None else steps + 1
    outside = _watch_limits(simulator, loop, recorder)
    k = 0
    try:
        while k <= steps:
            t = t0 + k * dt
            clock[0] = t
            if k % every == 0:
                loop.observe(k)
                measurement = sensed_measurement(t, recorder.q[k], recorder.v[k], recorder.contact_force[k], noise, rng)
                if delay:
                    delayed.append(measurement)
                    measurement = delayed[0]
                loop.hold(control_torques(simulator, k, t, measurement, recorder))
            row, status = _run_rows(
                simulator, loop, outside, recorder, k, min((k // every + 1) * every - 1, steps), steps, t0
            )
            if progress is not None:
                for done in range(k, row):
                    if done % report_every == 0 or done == steps:
                        progress(done * dt, steps * dt)
            if status:  # the error's partial result gets every column of the rows so far
                environment.record(recorder)
                _check(simulator, status, row, t0, recorder)
            k = row
    finally:
        environment.record(recorder)
