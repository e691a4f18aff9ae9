"""The compiled environment step gives the Python step's rows: each element type (the fixed
wall, the two wall bodies, the applied wrench in world and end-effector axes) with contact
made and broken, under a compiled law and under a Python controller, on the 3-DOF and 6-DOF
PUMA and the Panda; the elements and profiles alone equal their Python classes."""

from __future__ import annotations

import numpy as np
import pytest
from same_runs import METADATA_KEYS, assert_close, assert_same_runs

from puma_control import load_example_robot, load_puma
from puma_control.controllers import ComputedTorque
from puma_control.environment import (
    AppliedWrench,
    Constant,
    EndEffectorState,
    Environment,
    PenaltyWall,
    PrescribedForceWall,
    Ramp,
    SpringWall,
    Step,
    Steps,
)
from puma_control.simulation import Simulator, native
from puma_control.simulation.compiled_law import compiled_law
from puma_control.simulation.native_environment import compiled_environment
from puma_control.trajectories import Sinusoid

needs_native = pytest.mark.skipif(not native.native_available(), reason=native.native_status())

ROBOTS = {
    "puma 3-DOF": load_puma("true"),
    "puma 6-DOF": load_puma("true", wrist="free"),
    "panda 7-DOF": load_example_robot("panda", locked_joints={"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}),
}


_close = assert_close


def _start(plant):
    return 0.5 * (np.asarray(plant.lower_position_limit) + np.asarray(plant.upper_position_limit))


def _swing(plant):
    """A reference that swings every joint out and back in 0.5 s: the end-effector reaches
    its farthest point, ``far``, at 0.125 s and is back at the start at 0.25 s."""
    q0 = _start(plant)
    reference = Sinusoid(q0, 0.25, 2.0)
    return q0, reference, plant.frame_position(reference.evaluate(0.125).position)


def _elements(plant, case):
    """The environment of each case: a wall across the swing's path, which the end-effector
    enters and leaves, or a wrench that changes along the run."""
    q0, _, far = _swing(plant)
    start = plant.frame_position(q0)
    toward = (far - start) / np.linalg.norm(far - start)
    across = start + 0.4 * (far - start)  # the swing crosses this plane twice
    if case == "fixed wall":
        return [PenaltyWall(across, -toward, ee_mass=2.0)]
    if case == "pushing wall":
        return [PrescribedForceWall(across, -toward, Ramp(0.05, 0.3, 0.0, 20.0), ground_damping=40.0)]
    if case == "spring wall":
        return [SpringWall(across, -toward, stiffness=5e3, ground_stiffness=2e3, ground_damping=20.0)]
    if case == "world wrench":
        return [AppliedWrench(Steps([0.1, 0.2], [[5.0, -3.0, 8.0], [-4.0, 2.0, 1.0]]), name="push")]
    if case == "ee wrench":
        ramp = Ramp(0.05, 0.25, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [6.0, -4.0, 5.0, 0.3, -0.2, 0.1])
        return [AppliedWrench(ramp, frame="ee", name="twist"), PenaltyWall(across, -toward, damping=50.0)]
    if case == "sensed wrench":
        return [AppliedWrench(Step(0.1, [0.0, 0.0, 0.0], [3.0, 2.0, -6.0]), contact=True, name="hand")]
    raise ValueError(case)


CASES = ["fixed wall", "pushing wall", "spring wall", "world wrench", "ee wrench", "sensed wrench"]


class _SensingComputedTorque(ComputedTorque):
    """A user's subclass that reads the force sensor: its update runs in Python (the
    subclass has no compiled law), the environment step compiled."""

    def reset(self, t0, measurement):
        self.force = np.zeros(3)
        super().reset(t0, measurement)

    def update(self, t, measurement):
        self.force = measurement.contact_force.copy()
        return super().update(t, measurement)

    def _extra_telemetry(self):
        return {"sensed": self.force}


def _pair(plant, make_controller, elements, **options):
    runs = []
    for use_native in (False, True):
        simulator = Simulator(plant, make_controller(), environment=elements, native=use_native, **options)
        assert simulator.uses_native_step is use_native
        runs.append(simulator)
    return runs


def _assert_same_runs(python_result, native_result, what):
    assert_same_runs(python_result, native_result, what, metadata_keys=(*METADATA_KEYS, "environment", "walls"))


@needs_native
@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_a_compiled_law_in_an_environment_gives_the_python_rows(name, case):
    plant = ROBOTS[name]
    q0, reference, _ = _swing(plant)
    python, compiled = _pair(plant, lambda: ComputedTorque(plant, reference, kp=400.0, kd=40.0), _elements(plant, case))
    expected, result = python.run(0.4, q0), compiled.run(0.4, q0)
    assert compiled_law(compiled) is not None  # the law ran compiled too
    _assert_same_runs(expected, result, f"{name} {case}")
    if "wall" in case:  # the contact was made and broken again
        in_contact = next(v for k, v in expected.environment.items() if k.endswith("in_contact"))
        assert in_contact[0] == 0.0 and in_contact.max() == 1.0 and in_contact[-1] == 0.0
    for key, value in python.controller.telemetry().items():
        _close(compiled.controller.telemetry()[key], value, key)


@needs_native
@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_a_python_controller_in_a_compiled_environment_gets_the_python_measurements(name, case):
    plant = ROBOTS[name]
    q0, reference, _ = _swing(plant)
    make = lambda: _SensingComputedTorque(plant, reference, kp=400.0, kd=40.0)  # noqa: E731
    python, compiled = _pair(plant, make, _elements(plant, case), control_period=2e-3)
    assert compiled_law(compiled) is None
    expected, result = python.run(0.4, q0), compiled.run(0.4, q0)
    _assert_same_runs(expected, result, f"{name} {case}")
    sensed = expected.telemetry["sensed"]
    assert np.abs(sensed).max() > 0.0 if case != "world wrench" else np.abs(sensed).max() == 0.0


@needs_native
@pytest.mark.parametrize("integrator", ["rk4", "semi_implicit_euler"])
def test_both_integrators_and_control_periods_give_the_python_rows(integrator):
    plant = ROBOTS["puma 6-DOF"]
    q0, reference, _ = _swing(plant)
    elements = _elements(plant, "spring wall") + _elements(plant, "ee wrench")[:1]
    for cls in (ComputedTorque, _SensingComputedTorque):
        make = lambda: cls(plant, reference, kp=400.0, kd=40.0)  # noqa: E731,B023
        python, compiled = _pair(plant, make, elements, integrator=integrator, control_period=3e-3)
        _assert_same_runs(python.run(0.3, q0), compiled.run(0.3, q0), f"{integrator}")
        # a later start: the profiles' times are the run's, t0 + k dt and the stage times
        _assert_same_runs(python.run(0.2, q0, t0=0.0755), compiled.run(0.2, q0, t0=0.0755), f"{integrator} t0")


def _random_ee(rng):
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return EndEffectorState(rng.normal(0.3, 0.3, 3), rng.normal(0.0, 0.5, 3), rotation, rng.normal(0.0, 1.0, 3))


@needs_native
def test_the_compiled_elements_and_profiles_equal_their_python_classes():
    plant = ROBOTS["puma 3-DOF"]
    elements = [element for case in CASES for element in _elements(plant, case)]
    elements = [e for i, e in enumerate(elements) if e.name not in {x.name for x in elements[:i]}]  # unique names
    environment = Environment(elements)
    compiled = compiled_environment(environment, plant)
    assert compiled is not None
    rng = np.random.default_rng(21)
    for t in [0.0, 0.05, 0.0999999, 0.1, 0.15, 0.2, 0.25, 0.3, 0.45, *rng.uniform(0.0, 0.5, 30)]:
        ee = _random_ee(rng)
        state = rng.normal(0.0, 0.05, environment.state_size)
        wrench, contact, rate = environment.evaluate(float(t), ee, state)
        got = compiled.native.evaluate(float(t), *ee, state)
        for actual, value, what in zip(got, (wrench, contact, rate), ("wrench", "contact", "rate"), strict=True):
            _close(actual, value, f"{what} at {t}")
        logged = environment.log(float(t), ee, state)
        row = compiled.native.log(float(t), *ee, state)
        flat = np.concatenate([np.reshape(logged[key], -1) for key, _ in compiled.layout])
        assert [key for key, _ in compiled.layout] == list(logged)
        _close(row, flat, f"log at {t}")
    for profile in (
        Constant(3.5),
        Constant([1.0, 2.0, 3.0]),
        Ramp(1.0, 2.0, -2.0, 6.0),
        Steps([1.0, 2.0], [4.0, -1.0]),
    ):
        from puma_control.simulation.native_environment import _profile
        from puma_control.trajectories.profiles import compiled_profile

        twin = _profile(compiled_profile(profile))
        for t in (0.0, 1.0, 1.25, 1.9999, 2.0, 3.0):
            _close(twin(t), np.reshape(profile(t), -1), f"{profile!r} at {t}")
