"""The force sensor's sign end to end: each force controller, simulated against the spring wall
through the simulator's own sensor, ends at the desired contact force. With the sensor's sign
flipped (the simulator handing the controller -f instead of f) the force loops turn into
positive feedback and these tests fail (checked in the test below)."""

from __future__ import annotations

import contextlib
from unittest import mock

import numpy as np
import pytest

from puma_control.controllers import HybridForceMotion, ParallelForceMotion
from puma_control.environment import Steps
from puma_control.report.studies.force_control import PARALLEL_GAINS, PUSH_DIRECTION, force_study_setup
from puma_control.report.studies.hybrid_force import FORCE_SELECTION, GAINS, POSITION_SELECTION, ROTATION
from puma_control.robots import load_puma
from puma_control.simulation import Simulator
from puma_control.simulation import simulator as simulator_module

DT = 1e-3  # [s]
FORCE_N = 25.0  # desired contact force, into the wall
TOLERANCE_N = 1.0  # on the mean contact force over the last 0.2 s


def _hybrid() -> HybridForceMotion:
    setup = force_study_setup()
    return HybridForceMotion(
        load_puma("planar"),
        setup.reference,
        FORCE_N,
        force_direction=PUSH_DIRECTION,
        position_selection=POSITION_SELECTION,
        force_selection=FORCE_SELECTION,
        rotation=ROTATION,
        kdf=100.0,
        **GAINS,
    )


def _parallel() -> ParallelForceMotion:
    setup = force_study_setup()
    return ParallelForceMotion(
        load_puma("planar"),
        setup.reference,
        Steps((1.0,), (FORCE_N,)),
        force_direction=PUSH_DIRECTION,
        **PARALLEL_GAINS,
    )


CASES = {"hybrid": (_hybrid, 2.5), "parallel": (_parallel, 3.5)}


def final_contact_force(make, duration: float, *, flip_sensor: bool = False) -> float:
    """Mean force the tool applies to the wall along the push over the last 0.2 s, in [N]."""
    setup = force_study_setup()
    # The planted bug is in the Python loop's sensor, so that run is the Python one; the
    # compiled sensor gives the Python one's readings (tests/test_native_environment.py).
    native = False if flip_sensor else None
    simulator = Simulator(load_puma("planar"), make(), dt=DT, environment=[setup.wall()], native=native)
    sensor = contextlib.nullcontext()
    if flip_sensor:
        measure = simulator_module.sensed_measurement

        def flipped(t, q, v, contact_force, noise, rng):
            return measure(t, q, v, -contact_force, noise, rng)

        # the planted bug: the sensor reads f_ext instead of -f_ext
        sensor = mock.patch.object(simulator_module, "sensed_measurement", flipped)
    try:
        with sensor:
            result = simulator.run(duration, q0=setup.q0)
    except Exception as error:  # a diverging loop is also a failure of the force loop
        result = getattr(error, "result", None)
        if result is None:
            return float("nan")
    tail = result.t >= result.t[-1] - 0.2
    return float(np.mean(result.contact_force[tail] @ PUSH_DIRECTION))


@pytest.mark.parametrize("name", sorted(CASES))
def test_force_controllers_reach_the_desired_contact_force_through_the_simulators_sensor(name):
    make, duration = CASES[name]
    assert final_contact_force(make, duration) == pytest.approx(FORCE_N, abs=TOLERANCE_N)


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_flipped_sensor_sign_is_caught(name):
    make, duration = CASES[name]
    force = final_contact_force(make, duration, flip_sensor=True)
    assert not abs(force - FORCE_N) < TOLERANCE_N
