"""The lean path of a Python controller in the simulator's compiled-step loop: exact
measurements as read-only views of the record, one check of them, the command recorded once
when nothing clips it, and the reference looked up in turn, all with the numbers of the
all-Python loop."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers import ComputedTorque
from puma_control.controllers.base import ExactMeasurement, Measurement
from puma_control.controllers.reference_samples import reference_samples
from puma_control.errors import InvalidInputError, SimulationFailedError
from puma_control.simulation import Simulator, native
from puma_control.simulation.plant_effects import PlantEffects
from puma_control.trajectories import MinimumJerk

SAME_NUMBERS = 1e-12
"""Relative (and absolute, near zero) tolerance of "the same numbers": round-off only."""

needs_native = pytest.mark.skipif(not native.native_available(), reason=native.native_status())

PLANT = load_puma("true")
Q0 = np.array([0.1, -0.3, 0.2])
REFERENCE = MinimumJerk(Q0, Q0 + np.array([0.4, 0.3, -0.2]), 0.5)


class UserComputedTorque(ComputedTorque):
    """The package's law as a user's subclass: its update runs in Python at every step."""


class Recording:
    """A user's controller that keeps every measurement it got (a PD law)."""

    def __init__(self) -> None:
        self.seen: list[Measurement] = []

    def reset(self, t0, measurement) -> None:
        self.seen = []

    def update(self, t, measurement) -> np.ndarray:
        self.seen.append(measurement)
        return 50.0 * (Q0 - measurement.q) - 5.0 * measurement.v


class Writing(Recording):
    """A user's controller that writes into the measurement's arrays from its third update."""

    def update(self, t, measurement) -> np.ndarray:
        self.seen.append(measurement)
        if len(self.seen) > 2:
            measurement.q[0] += 1.0
        return np.zeros(3)


def _close(actual, expected, what):
    np.testing.assert_allclose(actual, expected, rtol=SAME_NUMBERS, atol=SAME_NUMBERS, err_msg=what)


@needs_native
@pytest.mark.parametrize("limit", [None, 40.0])
def test_a_python_law_gives_the_all_python_numbers_with_and_without_a_torque_limit(limit):
    effects = PlantEffects(torque_limit=np.full(3, limit)) if limit is not None else None
    runs = [
        Simulator(PLANT, UserComputedTorque(PLANT, REFERENCE, kp=400.0, kd=40.0), effects=effects, native=flag).run(
            0.3, Q0
        )
        for flag in (None, False)
    ]
    assert runs[0].metadata["status"] == "completed"
    for name in ("q", "v", "tau", "tau_command"):
        _close(getattr(runs[0], name), getattr(runs[1], name), name)
    for key in ("q_desired", "q_error"):
        _close(runs[0].telemetry[key], runs[1].telemetry[key], key)
    clipped = not np.array_equal(runs[0].tau, runs[0].tau_command)
    assert clipped == (limit is not None)  # 400/40 gains ask for more than 40 N m at the start
    if limit is not None:
        assert np.abs(runs[0].tau).max() <= limit < np.abs(runs[0].tau_command).max()


@needs_native
def test_exact_measurements_are_read_only_views_equal_to_the_recorded_rows():
    controller = Recording()
    result = Simulator(PLANT, controller, native=None).run(0.05, Q0)
    assert len(controller.seen) == len(result.t)
    for k, measurement in enumerate(controller.seen):
        assert type(measurement) is ExactMeasurement and measurement.t == result.t[k]
        assert not measurement.q.flags.writeable and not measurement.v.flags.writeable
        np.testing.assert_array_equal(measurement.q, result.q[k])  # kept ones still hold their row
        np.testing.assert_array_equal(measurement.v, result.v[k])


@needs_native
def test_a_controller_cannot_alter_the_record_through_its_measurement():
    with pytest.raises(SimulationFailedError, match="read-only") as caught:
        Simulator(PLANT, Writing(), native=None).run(0.05, Q0)
    assert len(caught.value.result.t) == 2  # the rows before the write
    np.testing.assert_array_equal(caught.value.result.q[0], Q0)


def test_an_exact_measurement_of_the_wrong_size_is_refused_by_the_controller():
    controller = ComputedTorque(PLANT, REFERENCE)
    controller.reset(0.0, Measurement(0.0, Q0, np.zeros(3)))
    with pytest.raises(InvalidInputError, match=r"measurement\.q must have shape \(3,\)"):
        controller.update(0.0, ExactMeasurement(0.0, np.zeros(4), np.zeros(3)))


def test_a_measurement_with_a_bad_entry_is_refused_after_the_one_check():
    controller = ComputedTorque(PLANT, REFERENCE)
    controller.reset(0.0, Measurement(0.0, Q0, np.zeros(3)))
    with pytest.raises(InvalidInputError, match=r"measurement\.v contains NaN"):
        controller.update(0.0, Measurement(0.0, Q0, np.array([0.0, np.nan, 0.0])))
    with pytest.raises(InvalidInputError, match=r"measurement\.q must have shape"):
        controller.update(0.0, Measurement(0.0, [0.1, 0.2], np.zeros(3)))
    np.testing.assert_array_equal(
        controller.update(0.0, Measurement(0.0, Q0.tolist(), [0.0, 0.0, 0.0])),
        controller.update(0.0, Measurement(0.0, Q0, np.zeros(3))),
    )


def test_lookups_in_any_order_give_the_samples_or_the_evaluated_reference():
    times = 0.01 * np.arange(30)
    samples = reference_samples(REFERENCE, times)
    rng = np.random.default_rng(5)
    order = list(range(30)) + list(rng.permutation(30)) + [0, 0, 29, 29]
    for index in order:
        point = samples.at(float(times[index]))
        expected = REFERENCE.evaluate(float(times[index]))
        _close(point.position, expected.position, f"position at {index}")
        _close(point.acceleration, expected.acceleration, f"acceleration at {index}")
    off = samples.at(0.015)  # between instants: evaluated
    np.testing.assert_array_equal(off.position, REFERENCE.evaluate(0.015).position)
