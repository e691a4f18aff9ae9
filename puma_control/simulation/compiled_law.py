"""The whole closed loop compiled, for the package's own computed-torque controller.

Where :class:`~puma_control.controllers.ComputedTorque` (the class itself, diagonal gains, its
reference sampled at the run's control instants by ``prepare``) runs on a plant with the
compiled step and without noise, delay or torque limits, :func:`run_compiled_law` runs the
law ``tau = RNEA(q, v, a_d - Kd (v - v_d) - Kp (q - q_d))`` and the plant step in one compiled
loop (``Plant.run_computed_torque`` of ``puma_control._native``), in chunks of about 1 % of
the run (progress, Ctrl-C). The arithmetic is the Python law's, in its order, and the
telemetry (``q_desired``, ``q_error``) is filled from the same numbers after each chunk, so the
rows equal those of the Python loop (``tests/test_native_step.py``). Any other controller,
including a user's own, runs through :mod:`puma_control.simulation.native_loop` (its update in
Python, only the plant step compiled).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.simulation.native import native_plant
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.step_status import after_step

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator


def compiled_law(simulator: Simulator, steps: int) -> dict[str, Any] | None:
    """What the compiled loop needs from the simulator's controller, or None where it does not apply.

    Args:
        simulator: The simulator (its controller and effects).
        steps: Integration steps of the coming run.
    """
    effects = simulator.effects
    if effects.noise is not None or effects.control_delay or effects.torque_limit is not None:
        return None
    law = getattr(simulator.controller, "compiled_law", None)
    spec = law() if callable(law) else None
    if spec is None or len(spec["q_d"]) != steps // simulator.control_steps + 1:
        return None
    twin = native_plant(spec["model"])
    if twin is None or twin.nv != simulator.plant.nv:
        return None
    return {**spec, "twin": twin}


def run_compiled_law(
    simulator: Simulator,
    native: Any,
    spec: dict[str, Any],
    recorder: Recorder,
    steps: int,
    t0: float,
    progress: Any,
    clock: list[float],
) -> None:
    """Fill ``recorder`` with the rows of a run from its row 0, law and plant compiled.

    Args:
        simulator: The simulator (controller, limits, step and periods).
        native: The plant's compiled twin, configured for the run.
        spec: :func:`compiled_law` of the simulator.
        recorder: The run's rows; row 0 holds ``q0`` and ``v0``.
        steps: Integration steps (the run has ``steps + 1`` rows).
        t0: Time of row 0, in [s].
        progress: ``progress(done, duration)`` callback [s], or None.
        clock: One-element list that holds the time of the row being computed, in [s].

    Raises:
        SimulationDivergedError: NaN, inf or a joint faster than the simulator's limit.
        JointLimitError: A joint left its limits in ``"error"`` mode.
    """
    dt, every, n = simulator.dt, simulator.control_steps, simulator.plant.nv
    qs, vs, taus = recorder.q, recorder.v, recorder.tau
    controller = simulator.controller
    controller.reset(t0, Measurement(t0, qs[0].copy(), vs[0].copy()))
    chunk = max(1, steps // 100)
    tau, row, filled = np.zeros(n), 0, 0
    desired = recorder.telemetry.setdefault("q_desired", np.full((steps + 1, n), np.nan))
    error = recorder.telemetry.setdefault("q_error", np.full((steps + 1, n), np.nan))
    try:
        while row <= steps:
            clock[0] = t0 + row * dt
            row, status = native.run_computed_torque(
                spec["twin"], qs, vs, taus, tau, spec["q_d"], spec["v_d"], spec["a_d"], spec["kp"], spec["kd"],
                every, row, min(row + chunk, steps), steps,
            )  # fmt: skip
            controls = np.arange(filled, row, every)  # the control rows this call computed
            filled = int(controls[-1]) + every if len(controls) else filled
            recorder.tau_command[controls] = taus[controls]
            desired[controls] = spec["q_d"][controls // every]
            error[controls] = qs[controls] - spec["q_d"][controls // every]
            recorder.rows = row
            if progress is not None:
                progress(min(row - 1, steps) * dt, steps * dt)
            if status:
                clock[0] = t0 + row * dt
                after_step(simulator, status, clock[0], qs[row], vs[row], recorder)
    finally:
        last = (recorder.rows - 1) // every * every
        if recorder.rows:  # the controller ends in the state of its last update, as in Python
            controller.update(t0 + last * dt, Measurement(t0 + last * dt, qs[last].copy(), vs[last].copy()))
