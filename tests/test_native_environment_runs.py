"""Runs with the compiled environment step that stop early keep their rows as the Python step
does (divergence, a non-finite command, joint limits, Ctrl-C), and the Python step is used
where an element has no compiled form."""

from __future__ import annotations

import numpy as np
import pytest
from test_native_environment import ROBOTS, _assert_same_runs, _elements, _pair, _swing

from puma_control.controllers import ComputedTorque
from puma_control.environment import AppliedWrench, PenaltyWall, PrescribedForceWall
from puma_control.errors import (
    InvalidInputError,
    JointLimitError,
    SimulationDivergedError,
    SimulationInterruptedError,
)
from puma_control.simulation import Simulator, native
from puma_control.trajectories import MinimumJerk, TrajectoryPoint

needs_native = pytest.mark.skipif(not native.native_available(), reason=native.native_status())


def _same_errors(make, elements, error, duration=0.4, **options):
    plant = ROBOTS["puma 3-DOF"]
    q0, _, _ = _swing(plant)
    caught = []
    for simulator in _pair(plant, make, elements, **options):
        with pytest.raises(error) as raised:
            simulator.run(duration, q0)
        caught.append(raised.value)
    assert caught[0].time == caught[1].time and str(caught[0]) == str(caught[1])
    _assert_same_runs(caught[0].result, caught[1].result, error.__name__)
    return caught


@needs_native
def test_a_diverging_run_in_an_environment_keeps_its_rows():
    plant = ROBOTS["puma 3-DOF"]
    q0, _, _ = _swing(plant)
    wild = lambda: ComputedTorque(plant, MinimumJerk(q0, q0 + 30.0, 0.05), kp=1e6, kd=2e3)  # noqa: E731
    errors = _same_errors(wild, _elements(plant, "spring wall"), SimulationDivergedError, max_joint_speed=50.0,
                          joint_limits=None)  # fmt: skip
    assert 1 < len(errors[1].result.t) < 400 and errors[1].result.environment["spring_wall.offset"].shape[0] > 1


class _FailingReference:
    """A joint reference whose values turn to NaN at 0.1 s: the law's command is not finite."""

    def __init__(self, q0):
        self.q0, self.dim, self.t_start, self.t_end = q0, len(q0), 0.0, 0.2

    def evaluate(self, t):
        value = self.q0 + (np.nan if t >= 0.1 else 0.0)
        return TrajectoryPoint(value, np.zeros(self.dim), np.zeros(self.dim))

    def sample(self, times):
        times = np.asarray(times)
        rows = self.q0 + np.where(times[:, None] >= 0.1, np.nan, 0.0)
        return TrajectoryPoint(rows, np.zeros_like(rows), np.zeros_like(rows))


@needs_native
def test_a_non_finite_command_stops_the_compiled_law_as_python_does():
    plant = ROBOTS["puma 3-DOF"]
    q0, _, _ = _swing(plant)
    errors = _same_errors(lambda: ComputedTorque(plant, _FailingReference(q0)), _elements(plant, "fixed wall"),
                          SimulationDivergedError)  # fmt: skip
    assert "non-finite torque" in str(errors[1]) and len(errors[1].result.t) == 100


@needs_native
def test_leaving_the_joint_limits_in_an_environment_keeps_the_rows():
    plant = ROBOTS["puma 3-DOF"]
    q0, _, _ = _swing(plant)
    far = lambda: ComputedTorque(plant, MinimumJerk(q0, q0 + np.array([0.0, 0.0, 4.0]), 0.3))  # noqa: E731
    _same_errors(far, _elements(plant, "world wrench"), JointLimitError, duration=1.0, joint_limits="error")
    warned = [s.run(1.0, q0) for s in _pair(plant, far, _elements(plant, "world wrench"))]
    assert warned[0].metadata["joint_limits"]["violations"]
    _assert_same_runs(warned[0], warned[1], "joint limits warn")


@needs_native
@pytest.mark.parametrize("compiled_law", [True, False])
def test_an_interrupted_run_in_an_environment_keeps_the_rows_finished_before(compiled_law):
    plant = ROBOTS["puma 6-DOF"]
    q0, reference, _ = _swing(plant)
    kind = ComputedTorque if compiled_law else type("OwnComputedTorque", (ComputedTorque,), {})
    python, compiled = _pair(plant, lambda: kind(plant, reference, kp=400.0, kd=40.0), _elements(plant, "pushing wall"))
    expected = python.run(0.4, q0)

    def stop(done, total):
        if done >= 0.15:
            raise KeyboardInterrupt

    with pytest.raises(SimulationInterruptedError) as caught:
        compiled.run(0.4, q0, progress=stop)
    partial = caught.value.result
    assert partial.metadata["status"] == "interrupted" and 150 < len(partial.t) < 200
    for key in ("q", "v", "tau", "ee_position", "contact_force", "external_wrench"):
        np.testing.assert_allclose(getattr(partial, key), getattr(expected, key)[: len(partial.t)], rtol=1e-12,
                                   atol=1e-12, err_msg=key)  # fmt: skip
    for key, column in partial.environment.items():
        np.testing.assert_allclose(column, expected.environment[key][: len(partial.t)], rtol=1e-12, atol=1e-12)


class _Magnet:
    """A user's own element, written against the documented protocol only."""

    name, contact, state_size = "magnet", True, 0

    def initial_state(self):
        return np.zeros(0)

    def evaluate(self, t, ee, state):
        return np.array([0.0, 0.0, -5.0 * ee.position[2], 0.0, 0.0, 0.0]), np.zeros(0)

    def log(self, t, ee, state):
        return {"pull": -5.0 * ee.position[2]}


class _OwnWall(PenaltyWall):
    """A subclass: its methods may differ, so it is integrated in Python."""


def _unsupported(plant):
    start = plant.frame_position(_swing(plant)[0])
    quiet = PenaltyWall(start + [0.05, 0.0, 0.0], [-1.0, 0.0, 0.0], ee_mass=2.0)
    quiet.contact = False  # not a contact: the compiled wall is always one
    return {
        "own element": [_Magnet()],
        "subclass": [_OwnWall(start + [0.05, 0.0, 0.0], [-1.0, 0.0, 0.0], ee_mass=2.0)],
        "function profile": [PrescribedForceWall(start, [-1.0, 0.0, 0.0], lambda t: 5.0 * t)],
        "function wrench": [AppliedWrench(lambda t: np.array([0.0, 0.0, 3.0 * t]))],
        "not a contact": [quiet],
        "one of several": [AppliedWrench([1.0, 0.0, 0.0]), _Magnet()],
    }


@pytest.mark.parametrize("case", sorted(_unsupported(ROBOTS["puma 3-DOF"])))
def test_an_element_without_a_compiled_form_keeps_the_python_step(case):
    plant = ROBOTS["puma 3-DOF"]
    q0, reference, _ = _swing(plant)
    elements = _unsupported(plant)[case]
    simulator = Simulator(plant, ComputedTorque(plant, reference), environment=elements)
    assert not simulator.uses_native_step
    assert simulator.run(0.05, q0).metadata["status"] == "completed"
    with pytest.raises(InvalidInputError, match="compiled plant step does not apply"):
        Simulator(plant, ComputedTorque(plant, reference), environment=elements, native=True)
