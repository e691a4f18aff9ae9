"""What the joint-space controllers share: the model and its check-free twin for the update's
inner calls, the checked reference, the tracking error ``e = q - q_d`` and its telemetry, and
the time between updates.

A subclass calls :meth:`JointSpaceController._track` once per update (it checks the
measurement and evaluates the reference), :meth:`JointSpaceController._advance` if it has
internal states that advance with time, and adds its own signals through
``_extra_telemetry``.
"""

from __future__ import annotations

import math

import numpy as np

from puma_control.controllers.base import ExactMeasurement, Measurement, elapsed, joint_reference
from puma_control.controllers.reference_samples import ReferenceSamples, reference_samples
from puma_control.model.configuration import tracking_error
from puma_control.model.protocol import RobotModel, without_input_checks
from puma_control.trajectories import Trajectory, TrajectoryPoint
from puma_control.validation import as_vector

_FLOAT64 = np.dtype(np.float64)


class JointSpaceController:
    """Base of the joint-space controllers.

    Args:
        model: The controller's model of the robot (may differ from the plant).
        reference: Joint trajectory ``q_d(t)`` with velocity and acceleration, in [rad],
            one component per joint of ``model``.

    Raises:
        InvalidInputError: ``reference`` is not a trajectory of ``model.nq`` components.

    Telemetry (each control step): ``q_desired`` (q_d, [rad]) and ``q_error`` (``q - q_d``,
    [rad]), then what the subclass adds.
    """

    def __init__(self, model: RobotModel, reference: Trajectory) -> None:
        self.model = model
        self.reference = joint_reference(reference, model)
        self._dynamics = without_input_checks(model)  # the update checks q and v once
        self._nq, self._nv = model.nq, model.nv  # read once: the update runs every step
        self._q_shape, self._v_shape = (model.nq,), (model.nv,)
        self._samples: ReferenceSamples | None = None
        self._t_prev: float | None = None
        self._desired = np.zeros(model.nv)
        self._error = np.zeros(model.nv)

    def prepare(self, times: np.ndarray) -> None:
        """Sample the reference at the coming run's control instants, in one pass (the
        simulator calls this before :meth:`reset`; see
        :mod:`puma_control.controllers.reference_samples`).

        Args:
            times: The control instants, in [s], shape (m,).
        """
        self._samples = reference_samples(self.reference, times)

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Start (or restart) at ``t0``.

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        self._t_prev = float(t0)

    def _track(self, t: float, measurement: Measurement) -> tuple[np.ndarray, np.ndarray, TrajectoryPoint, np.ndarray]:
        """Checked ``(q, v)``, the reference at ``t`` and the error ``e = q - q_d`` (kept for
        the telemetry)."""
        q, v = measurement.q, measurement.v
        # The simulator's exact measurement needs only its sizes checked; otherwise one check
        # of both in the common case (float64 vectors of the right sizes whose squared norms
        # sum to a finite number: every entry finite, barring an overflow that the full checks
        # then examine); anything else goes through the full checks.
        if type(measurement) is ExactMeasurement:
            exact = q.shape == self._q_shape and v.shape == self._v_shape
        else:
            exact = (
                type(q) is np.ndarray
                and type(v) is np.ndarray
                and q.dtype is _FLOAT64
                and v.dtype is _FLOAT64
                and q.shape == self._q_shape
                and v.shape == self._v_shape
                and math.isfinite(q.dot(q) + v.dot(v))
            )
        if not exact:
            q = as_vector(q, self._nq, "measurement.q")
            v = as_vector(v, self._nv, "measurement.v")
        desired = self.reference.evaluate(t) if self._samples is None else self._samples.at(t)
        if self._nq == self._nv:
            error = q - desired.position
        else:  # wrapped for continuous joints
            error = tracking_error(self.model, q, desired.position)
        self._desired, self._error = desired.position, error
        return q, v, desired, error

    def _advance(self, t: float, measurement: Measurement) -> float:
        """Time since the previous update (or reset), in [s]; resets first if never reset."""
        if self._t_prev is None:
            self.reset(t, measurement)
        dt = elapsed(self._t_prev, t)
        self._t_prev = float(t)
        return dt

    def _extra_telemetry(self) -> dict[str, np.ndarray]:
        return {}

    def telemetry(self) -> dict[str, np.ndarray]:
        """``q_desired`` and ``q_error`` [rad], then the subclass's signals (see its class
        docstring)."""
        return {"q_desired": self._desired, "q_error": self._error, **self._extra_telemetry()}

    def _describe(self, name: str, **settings: object) -> dict[str, object]:
        return {"controller": name, "model": self.model.name, **settings}
