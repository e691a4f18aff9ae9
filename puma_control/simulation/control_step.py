"""One control instant of the simulator: the controller's torque, checked, and the torque
the plant gets (clipped to the torque limits), shared by the Python and the compiled loop.

:class:`ControlStep` binds what does not change during a run (the controller, the torque's
shape and limit, the recorder's columns) once, so that a control instant costs the
controller's ``update`` and little more; :func:`control_torques` is the same for one call.
"""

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

_FLOAT64 = np.dtype(np.float64)


class ControlStep:
    """The control instants of one run: ``step(k, t, measurement)`` calls the controller at
    row ``k`` (``reset`` first at row 0), records its output and returns the applied torque.

    Args:
        simulator: The simulator (its controller, plant size and torque limit).
        recorder: The run's rows (gets the torques and the telemetry at each control row).
    """

    def __init__(self, simulator: Simulator, recorder: Recorder) -> None:
        self.simulator = simulator
        self._controller = simulator.controller
        self._shape = (simulator.plant.nv,)
        self._limit = simulator.effects.torque_limit
        self._recorder = recorder
        self._tau, self._tau_command, self._telemetry = recorder.tau, recorder.tau_command, recorder.telemetry
        if self._limit is None:  # the command is the applied torque: recorded once
            recorder.command_is_applied = True

    def __call__(self, k: int, t: float, measurement: Measurement) -> np.ndarray:
        """The applied torque from row ``k`` on, in [N m], shape (nv,): the command clipped to
        the torque limit.

        Args:
            k: Row index of the control instant.
            t: Time of row ``k``, in [s].
            measurement: What the controller measures at ``t``.

        Raises:
            InvalidInputError: The controller returned a torque of the wrong shape.
            SimulationDivergedError: The controller returned NaN or inf.
        """
        controller = self._controller
        if k == 0:
            controller.reset(t, measurement)
        tau_command = controller.update(t, measurement)
        if type(tau_command) is not np.ndarray or tau_command.dtype is not _FLOAT64:
            tau_command = np.asarray(tau_command, dtype=np.float64)
        if tau_command.shape != self._shape:
            raise InvalidInputError(
                f"{type(controller).__name__}.update returned shape {tau_command.shape}, expected {self._shape}; "
                "return one torque per joint"
            )
        if not math.isfinite(tau_command.dot(tau_command)) and not np.isfinite(tau_command).all():
            raise diverged_error(
                self.simulator,
                f"the controller returned a non-finite torque {tau_command} at t = {t:.6g} s",
                t,
                self._recorder,
            )
        limit = self._limit
        if limit is None:
            tau = tau_command
        else:
            tau = np.clip(tau_command, -limit, limit)
            self._tau_command[k] = tau_command
        self._tau[k] = tau
        telemetry = getattr(controller, "telemetry", None)
        if telemetry is not None:
            columns = self._telemetry
            for key, value in telemetry().items():
                column = columns.get(key)
                if column is None:
                    column = self._recorder.telemetry_column(key, value)
                column[k] = value
        return tau


def control_torques(simulator: Simulator, k: int, t: float, measurement: Measurement, recorder: Recorder) -> np.ndarray:
    """Call the controller at row ``k``, record its output and return the applied torque
    (a call of the run's :class:`ControlStep`, made at its first control instant and kept by
    the recorder).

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
    step = recorder.control_step
    if step is None or step.simulator is not simulator:
        step = recorder.control_step = ControlStep(simulator, recorder)
    return step(k, t, measurement)
