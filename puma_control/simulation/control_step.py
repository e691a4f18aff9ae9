"""One control instant of the simulator: the controller's torque, checked, and the torque
the plant gets (clipped to the torque limits), shared by the Python and the compiled loop."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.errors import InvalidInputError
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.run_record import diverged_error

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator


def control_torques(simulator: Simulator, k: int, t: float, measurement: Measurement, recorder: Recorder) -> np.ndarray:
    """Call the controller at row ``k``, record its output and return the applied torque.

    Args:
        simulator: The simulator (its controller, plant size and torque limit).
        k: Row index of the control instant.
        t: Time of row ``k``, in [s].
        measurement: What the controller measures at ``t``.
        recorder: The run's rows (gets the torques and the telemetry at row ``k``).

    Returns:
        The applied torque, in [N m], shape (nv,): the command clipped to the torque limit.

    Raises:
        InvalidInputError: The controller returned a torque of the wrong shape.
        SimulationDivergedError: The controller returned NaN or inf.
    """
    controller, n = simulator.controller, simulator.plant.nv
    if k == 0:
        controller.reset(t, measurement)
    tau_command = controller.update(t, measurement)
    if type(tau_command) is not np.ndarray or tau_command.dtype != np.float64:
        tau_command = np.asarray(tau_command, dtype=np.float64)
    if tau_command.shape != (n,):
        raise InvalidInputError(
            f"{type(controller).__name__}.update returned shape {tau_command.shape}, expected ({n},); "
            "return one torque per joint"
        )
    if not math.isfinite(tau_command.dot(tau_command)) and not np.isfinite(tau_command).all():
        raise diverged_error(
            simulator, f"the controller returned a non-finite torque {tau_command} at t = {t:.6g} s", t, recorder
        )
    limit = simulator.effects.torque_limit
    tau = tau_command if limit is None else np.clip(tau_command, -limit, limit)
    telemetry = getattr(controller, "telemetry", None)
    recorder.control(k, tau, tau_command, telemetry() if telemetry is not None else {})
    return tau
