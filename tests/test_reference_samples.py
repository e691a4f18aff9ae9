"""A controller's reference sampled at the control instants equals the evaluated one, and any
other time falls back to evaluating the trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers import ComputedTorque, Measurement
from puma_control.controllers.reference_samples import reference_samples
from puma_control.errors import InvalidInputError
from puma_control.report.setups import report_joint_trajectory
from puma_control.simulation import Simulator

SAME_NUMBERS = 1e-12
"""Relative (and absolute, near zero) tolerance of "the same numbers"."""


def test_samples_at_the_instants_equal_the_evaluated_reference():
    reference = report_joint_trajectory()
    times = 0.25 + np.arange(0, 10001, 7) * 1e-3  # t0 + k dt, as the simulator computes them
    samples = reference_samples(reference, times)
    for t in times.tolist()[::50] + [times[-1]]:
        looked_up, evaluated = samples.at(t), reference.evaluate(t)
        for got, expected in zip(looked_up, evaluated, strict=True):
            np.testing.assert_allclose(got, expected, rtol=SAME_NUMBERS, atol=SAME_NUMBERS)


def test_a_time_off_the_instants_evaluates_the_trajectory():
    reference = report_joint_trajectory()
    samples = reference_samples(reference, np.arange(11) * 0.1)
    for t in (0.05, 0.1 + 1e-9, -0.3, 1.7, 12.0):
        for got, expected in zip(samples.at(t), reference.evaluate(t), strict=True):
            np.testing.assert_array_equal(got, expected)
    with pytest.raises(InvalidInputError):
        samples.at(float("nan"))


@pytest.mark.parametrize("times", [[0.0, 0.2, 0.1], [[0.0, 0.1]], [0.0, float("inf")]])
def test_bad_instants_are_refused(times):
    with pytest.raises(InvalidInputError, match="increasing finite times"):
        reference_samples(report_joint_trajectory(), times)


def test_a_run_gives_the_same_numbers_with_and_without_prepared_samples():
    plant, model = load_puma("true"), load_puma("planar")
    reference = report_joint_trajectory()
    q0 = reference.evaluate(0.0).position + 0.01

    class Unprepared(ComputedTorque):
        prepare = None  # the simulator then evaluates the reference at every update

    runs = [
        Simulator(plant, make(model, reference), control_period=2e-3).run(0.4, q0)
        for make in (ComputedTorque, Unprepared)
    ]
    for key in ("q", "v", "tau"):
        np.testing.assert_allclose(getattr(runs[0], key), getattr(runs[1], key), rtol=SAME_NUMBERS, atol=SAME_NUMBERS)
    np.testing.assert_allclose(
        runs[0].telemetry["q_desired"], runs[1].telemetry["q_desired"], rtol=SAME_NUMBERS, atol=SAME_NUMBERS
    )
    controller = ComputedTorque(model, reference)
    controller.prepare(np.arange(3) * 1e-3)
    tau = controller.update(0.5, Measurement(0.5, q0, np.zeros(3)))  # off the instants: evaluated
    np.testing.assert_allclose(tau, ComputedTorque(model, reference).update(0.5, Measurement(0.5, q0, np.zeros(3))))
