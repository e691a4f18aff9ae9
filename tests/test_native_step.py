"""The compiled plant step gives the Python step's numbers, and the simulator falls back to
Python cleanly where the compiled step does not apply or is not installed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from same_runs import assert_close, assert_same_runs

from puma_control import load_example_robot, load_puma
from puma_control.controllers import ComputedTorque
from puma_control.environment import SpringWall
from puma_control.errors import InvalidInputError, JointLimitError, SimulationDivergedError, SimulationFailedError
from puma_control.simulation import Simulator, native
from puma_control.simulation.compiled_law import compiled_law
from puma_control.simulation.integrators import JOINT_STEPPERS
from puma_control.simulation.plant_effects import JointFriction, MeasurementNoise, PlantEffects
from puma_control.simulation.recorder import Recorder
from puma_control.trajectories import MinimumJerk

needs_native = pytest.mark.skipif(not native.native_available(), reason=native.native_status())


def _robots():
    fingers = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    return {
        "puma 3-DOF": load_puma("true"),
        "puma 6-DOF": load_puma("true", wrist="free"),
        "panda 7-DOF": load_example_robot("panda", locked_joints=fingers),
    }


ROBOTS = _robots()


_close = assert_close


@needs_native
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_compiled_dynamics_equal_pinocchio_on_seeded_states(name):
    model = ROBOTS[name]
    twin, pin_model = native.native_plant(model), model.pinocchio_model
    data = pin_model.createData()
    rng = np.random.default_rng(12)
    for _ in range(50):
        q, v, tau = rng.uniform(-2.0, 2.0, (3, model.nv))
        _close(twin.aba(q, v, tau), pin.aba(pin_model, data, q, v, tau), f"{name} ABA")
        _close(twin.rnea(q, v, tau), pin.rnea(pin_model, data, q, v, tau), f"{name} RNEA")


@needs_native
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_compiled_frame_terms_equal_the_models_on_seeded_states(name):
    """What the compiled task-space laws build on: pose, Jacobian, drift, H, C v + g and g."""
    model = ROBOTS[name]
    twin, placement = native.native_plant(model), native.frame_on_joint(model)
    rng = np.random.default_rng(13)
    for _ in range(20):
        q, v = rng.uniform(-2.0, 2.0, (2, model.nv))
        rotation, position, jacobian, drift, mass, nle, gravity = twin.frame_terms(q, v, *placement)
        terms = model.frame_dynamics_terms(q, v)
        _close(rotation, terms.pose[:3, :3], f"{name} rotation")
        _close(position, terms.pose[:3, 3], f"{name} position")
        _close(jacobian, terms.jacobian, f"{name} Jacobian")
        _close(drift, terms.jacobian_dot_v, f"{name} J' v")
        _close(mass, terms.mass_matrix, f"{name} H")
        _close(nle, terms.nonlinear_effects, f"{name} C v + g")
        _close(gravity, terms.gravity, f"{name} g")


@needs_native
@pytest.mark.parametrize("integrator", sorted(JOINT_STEPPERS))
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_compiled_step_equals_the_python_step_on_seeded_states(name, integrator):
    model = ROBOTS[name]
    twin, pin_model = native.native_plant(model), model.pinocchio_model
    data = pin_model.createData()
    dt = 1e-3
    twin.configure(integrator, dt, 1e12, np.full(model.nv, -np.inf), np.full(model.nv, np.inf))
    python_step = JOINT_STEPPERS[integrator](model.nv, dt)
    rng = np.random.default_rng(7)
    for _ in range(50):
        q, v, tau = rng.uniform(-2.0, 2.0, (3, model.nv))
        qs, vs = np.zeros((2, model.nv)), np.zeros((2, model.nv))
        qs[0], vs[0] = q, v
        assert twin.step(qs, vs, 0, 50.0 * tau) == 0
        q_next, v_next = python_step(lambda q_, v_, t_: pin.aba(pin_model, data, q_, v_, t_), q, v, 50.0 * tau)
        _close(qs[1], q_next, f"{name} {integrator} q")
        _close(vs[1], v_next, f"{name} {integrator} v")


def _pair(plant, make_controller, **options):
    """The same run with the Python step and with the compiled one."""
    runs = []
    for use_native in (False, True):
        simulator = Simulator(plant, make_controller(), native=use_native, **options)
        assert simulator.uses_native_step is use_native
        runs.append(simulator)
    return runs


@needs_native
@pytest.mark.parametrize("integrator", sorted(JOINT_STEPPERS))
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_closed_loop_runs_are_the_same_with_either_step(name, integrator):
    plant = ROBOTS[name]
    q0 = 0.5 * (np.asarray(plant.lower_position_limit) + np.asarray(plant.upper_position_limit))
    reference = MinimumJerk(q0, q0 + 0.2, 0.2)
    effects = PlantEffects(
        torque_limit=np.full(plant.nv, 40.0), noise=MeasurementNoise(1e-4, 1e-3, seed=5), control_delay=1
    )
    for options in ({}, {"control_period": 2e-3, "effects": effects}):
        python, compiled = _pair(
            plant, lambda: ComputedTorque(plant, reference), integrator=integrator, joint_limits="warn", **options
        )
        assert_same_runs(python.run(0.3, q0), compiled.run(0.3, q0), f"{name} {integrator} {options}")


class _JointPD:
    """A user's own controller, written against the documented protocol only."""

    def __init__(self, q_goal):
        self.q_goal = q_goal

    def reset(self, t0, measurement):
        pass

    def update(self, t, measurement):
        return 400.0 * (self.q_goal - measurement.q) - 40.0 * measurement.v


@needs_native
def test_a_users_own_controller_runs_unchanged_on_the_compiled_step():
    plant = ROBOTS["puma 3-DOF"]
    q0 = plant.named_configurations["qn"]
    python, compiled = _pair(plant, lambda: _JointPD(q0 + 0.2))
    assert_same_runs(python.run(0.5, q0), compiled.run(0.5, q0), "JointPD")


@needs_native
def test_divergence_and_joint_limit_errors_are_the_same_with_either_step():
    plant = ROBOTS["puma 3-DOF"]
    q0 = plant.named_configurations["qn"]
    errors = []
    for simulator in _pair(plant, lambda: _JointPD(q0 + 50.0), max_joint_speed=20.0, joint_limits=None):
        with pytest.raises(SimulationDivergedError) as caught:
            simulator.run(1.0, q0)
        errors.append(caught.value)
    assert errors[0].time == errors[1].time
    assert_same_runs(errors[0].result, errors[1].result, "diverged")
    errors = []
    for simulator in _pair(plant, lambda: _JointPD(q0 + np.array([0.0, 0.0, 4.0])), joint_limits="error"):
        with pytest.raises(JointLimitError) as caught:
            simulator.run(2.0, q0)
        errors.append(caught.value)
    assert errors[0].time == errors[1].time and str(errors[0]) == str(errors[1])
    warned = [s.run(2.0, q0) for s in _pair(plant, lambda: _JointPD(q0 + np.array([0.0, 0.0, 4.0])))]
    assert warned[0].metadata["joint_limits"]["violations"]
    assert_same_runs(warned[0], warned[1], "joint limits warn")


class _OwnSpringWall(SpringWall):
    """A subclass: its methods are the user's, so the environment integrates in Python."""


def test_the_python_step_is_used_where_the_compiled_one_does_not_apply():
    plant = ROBOTS["puma 3-DOF"]
    q0 = plant.named_configurations["qn"]
    friction = PlantEffects(friction=JointFriction(np.full(3, 0.5), np.full(3, 1.0), np.full(3, -1.0)))
    wall = [_OwnSpringWall(plant.frame_position(q0) + [0.05, 0.0, 0.0], [-1.0, 0.0, 0.0])]
    for options in ({"effects": friction}, {"environment": wall}, {"joint_limits": "spring"}):
        assert not Simulator(plant, _JointPD(q0), **options).uses_native_step
        with pytest.raises(InvalidInputError, match="compiled plant step does not apply"):
            Simulator(plant, _JointPD(q0), native=True, **options)


def test_the_status_line_names_the_active_step(monkeypatch):
    monkeypatch.setenv("PUMA_CONTROL_NATIVE", "0")
    # The switch is reported as such whether or not this installation has the extension.
    monkeypatch.setattr(native, "_native", native._native or object())
    assert not native.native_available()
    assert native.native_status() == "plant step: pure Python (PUMA_CONTROL_NATIVE=0)"
    plant = ROBOTS["puma 3-DOF"]
    assert not Simulator(plant, _JointPD(plant.neutral())).uses_native_step
    monkeypatch.setattr(native, "_native", None)
    assert native.native_status().startswith("plant step: pure Python (the compiled extension is not installed;")
    assert native.native_plant(plant) is None


@needs_native
@pytest.mark.parametrize("control_period", [1e-3, 3e-3])
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_compiled_computed_torque_loop_gives_the_python_rows(name, control_period):
    plant = ROBOTS[name]
    q0 = 0.5 * (np.asarray(plant.lower_position_limit) + np.asarray(plant.upper_position_limit))
    reference = MinimumJerk(q0, q0 + 0.2, 0.25)
    python, compiled = _pair(plant, lambda: ComputedTorque(plant, reference), control_period=control_period)
    calls = []
    compiled_result = compiled.run(0.3, q0, progress=lambda done, total: calls.append(done))
    assert compiled_law(compiled) is not None  # the law itself ran compiled
    assert_same_runs(python.run(0.3, q0), compiled_result, f"{name} computed torque")
    assert 50 <= len(calls) <= 110 and calls[-1] == pytest.approx(0.3)
    for key, value in python.controller.telemetry().items():  # the controller ends in the same state
        _close(compiled.controller.telemetry()[key], value, key)


@needs_native
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_compiled_loop_clips_to_the_torque_limit_as_python_does(name):
    plant = ROBOTS[name]
    q0 = 0.5 * (np.asarray(plant.lower_position_limit) + np.asarray(plant.upper_position_limit))
    reference = MinimumJerk(q0, q0 + 0.3, 0.1)
    limit = PlantEffects(torque_limit=np.full(plant.nv, 5.0))
    python, compiled = _pair(plant, lambda: ComputedTorque(plant, reference, kp=400.0, kd=40.0), effects=limit)
    expected, result = python.run(0.2, q0), compiled.run(0.2, q0)
    assert compiled_law(compiled) is not None  # the law ran compiled
    assert (np.abs(expected.tau) == 5.0).any() and (expected.tau != expected.tau_command).any()  # it did clip
    assert_same_runs(expected, result, f"{name} torque limit")


def test_noise_and_delay_run_the_python_update():
    plant = ROBOTS["puma 3-DOF"]
    q0 = plant.named_configurations["qn"]
    reference = MinimumJerk(q0, q0 + 0.2, 0.2)
    for effects in (PlantEffects(noise=MeasurementNoise(1e-4, 1e-3, seed=5)), PlantEffects(control_delay=1)):
        simulator = Simulator(plant, ComputedTorque(plant, reference), effects=effects)
        simulator.controller.prepare(np.arange(0, 301) * 1e-3)
        assert compiled_law(simulator) is None


class _OwnComputedTorque(ComputedTorque):
    """A subclass: its update is the user's, so only the plant step runs compiled."""


@needs_native
def test_divergence_and_limits_of_the_compiled_computed_torque_loop():
    plant = ROBOTS["puma 3-DOF"]
    q0 = plant.named_configurations["qn"]
    far = MinimumJerk(q0, q0 + np.array([0.0, 0.0, 4.0]), 0.5)
    for make in (lambda: ComputedTorque(plant, far), lambda: _OwnComputedTorque(plant, far)):
        errors = []
        for simulator in _pair(plant, make, joint_limits="error"):
            with pytest.raises(JointLimitError) as caught:
                simulator.run(1.0, q0)
            errors.append(caught.value)
        assert errors[0].time == errors[1].time and str(errors[0]) == str(errors[1])
        assert_same_runs(errors[0].result, errors[1].result, "limits")
        warned = [s.run(1.0, q0) for s in _pair(plant, make)]
        assert warned[0].metadata["joint_limits"]["violations"]
        assert_same_runs(warned[0], warned[1], "joint limits warn")
    wild = lambda: ComputedTorque(plant, MinimumJerk(q0, q0 + 30.0, 0.05), kp=1e6, kd=2e3)  # noqa: E731
    errors = []
    for simulator in _pair(plant, wild, max_joint_speed=50.0, joint_limits=None):
        with pytest.raises(SimulationDivergedError) as caught:
            simulator.run(1.0, q0)
        errors.append(caught.value)
    assert errors[0].time == errors[1].time
    assert_same_runs(errors[0].result, errors[1].result, "diverged")


@needs_native
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_compiled_end_effector_pass_equals_pinocchio(name):
    model = ROBOTS[name]
    rng = np.random.default_rng(3)
    recorder = Recorder(40, model.nq, model.nv, 1, 0.0, 1e-3)
    recorder.q[:], recorder.v[:] = rng.uniform(-2.0, 2.0, (2, 40, model.nv))
    recorder.rows = 40
    native.log_end_effector(model, native.native_plant(model), recorder)
    positions, velocities = model.frame_positions_and_velocities(recorder.q, recorder.v)
    _close(recorder.ee_position, positions, f"{name} ee position")
    _close(recorder.ee_velocity, velocities, f"{name} ee velocity")


class _MislabelledComputedTorque(ComputedTorque):
    """A law whose telemetry list does not match what the compiled law writes, or that says it
    reads the force sensor."""

    def __init__(self, *args, telemetry=None, needs_force=False, **kwargs):
        super().__init__(*args, **kwargs)
        self.listed, self.needs_force = telemetry, needs_force

    def compiled_law(self, native):
        kind, self.__class__ = self.__class__, ComputedTorque  # the package's law, then relabelled
        try:
            spec = ComputedTorque.compiled_law(self, native)
        finally:
            self.__class__ = kind
        return dataclasses.replace(spec, telemetry=self.listed or spec.telemetry, needs_force=self.needs_force)


@needs_native
def test_a_compiled_law_must_list_its_telemetry_and_one_that_needs_the_sensor_needs_an_environment():
    plant = ROBOTS["puma 3-DOF"]
    q0 = plant.named_configurations["qn"]
    reference = MinimumJerk(q0, q0 + 0.2, 0.2)
    wrong = _MislabelledComputedTorque(plant, reference, telemetry=(("q_desired", (3,)),))
    with pytest.raises(SimulationFailedError, match="at t = 0 s") as caught:  # before any row
        Simulator(plant, wrong).run(0.01, q0)
    assert isinstance(caught.value.__cause__, InvalidInputError) and "telemetry numbers" in str(caught.value)
    sensing = Simulator(plant, _MislabelledComputedTorque(plant, reference, needs_force=True))
    sensing.controller.prepare(np.arange(0, 11) * 1e-3)
    assert compiled_law(sensing) is None  # no environment, no sensor: the Python update runs
    python, compiled = (Simulator(plant, ComputedTorque(plant, reference), native=False), sensing)
    assert_same_runs(python.run(0.01, q0), compiled.run(0.01, q0), "sensing law without sensor")
