"""The simulator's Python loop against a loop written out here (issue 15: the simulator group of
the mutation run): zero-order hold of the torque over a control period, the classical RK4 or
the semi-implicit Euler step of ``[q, v, environment state]``, the plant's
``H a + C v + g = tau + tau_friction + tau_stops + J^T f_ext`` from the model's own forward
dynamics, the end-effector state from the model's frame pose and Jacobian, sensor noise drawn
in the documented order, and the control delay. Short runs (tens of steps) on the 3-joint
PUMA and on the Kinova's continuous joints, compared row by row.
"""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.environment.base import EndEffectorState, Environment
from puma_control.environment.joint_limits import JointLimits
from puma_control.robots.example_robots import load_example_robot
from puma_control.simulation import MeasurementNoise, PlantEffects, Simulator
from puma_control.simulation.plant_effects import JointFriction

REPLAY_RTOL = 1e-11  # the same arithmetic in another order: rounding only
REPLAY_ATOL = 1e-11
DT = 2e-3  # [s]
CONTROL_STEPS = 3
STEPS = 36
T0 = 0.25  # [s]: a start time other than 0, so that t0 + k dt is checked
Q0 = np.array([0.1, 0.5, -2.2])  # [rad]
V0 = np.array([0.4, -0.3, 0.6])  # [rad/s]
INTEGRATORS = ("rk4", "semi_implicit_euler")


@pytest.fixture(scope="module")
def puma():
    return load_puma()


@pytest.fixture(scope="module")
def kinova():
    return load_example_robot("kinova", ee_frame="j2s6s200_end_effector")


class TimedPD:
    """A law of t, q, v and the sensed force, so that each of them reaches the torque; it
    then scribbles over the measurement's arrays (the simulator must hand out copies; with a
    control delay it hands the same measurement more than once, so not there)."""

    def __init__(self, model, goal, gain=1.0, scribble=True):
        self.model, self.goal, self.gain, self.scribble = model, goal, gain, scribble
        self.seen, self.times, self.resets = [], [], []

    def reset(self, t0, measurement):
        self.resets.append((t0, measurement.q.copy()))

    def law(self, t, q, v, force):
        n = self.model.nv
        feedback = 30.0 * self.model.difference(q, self.goal) - 4.0 * v + 3.0 * np.sin(17.0 * t + np.arange(n))
        tau = 0.5 * self.model.gravity(q) + self.gain * feedback
        if force is not None:
            tau = tau + 0.01 * np.resize(force, n) * np.arange(1, n + 1)
        return tau

    def update(self, t, measurement):
        force = measurement.contact_force
        copies = (measurement.q.copy(), measurement.v.copy(), None if force is None else force.copy())
        self.seen.append((measurement.t, *copies))
        self.times.append(t)
        tau = self.law(t, measurement.q, measurement.v, force)
        for array in (measurement.q, measurement.v, force) if self.scribble else ():
            if array is not None:
                array[:] = 1e3
        return tau

    def telemetry(self):
        return {"time_seen": self.seen[-1][0], "q_seen": self.seen[-1][1]}


class Probe:
    """An environment element whose wrench and state rate depend on every field of the
    end-effector state, on t and on its own state (2 numbers)."""

    name, contact, state_size = "probe", True, 2

    def __init__(self, centre):
        self.centre = centre

    def initial_state(self):
        return np.array([0.3, -0.2])

    def evaluate(self, t, ee, state):
        offset = ee.position - self.centre
        force = -200.0 * offset - 5.0 * ee.velocity + state[0] * ee.rotation[:, 2]
        torque = -0.5 * ee.angular_velocity + 0.1 * ee.rotation[0] + state[1]
        rate = np.array([-3.0 * state[0] + offset[0], np.sin(5.0 * t) - state[1] + ee.angular_velocity[2]])
        return np.concatenate((force, torque)), rate

    def log(self, t, ee, state):
        return {"state": state.copy(), "time": t, "position": ee.position.copy(), "velocity": ee.velocity.copy()}


class Push:
    """A non-contact element: a constant wrench the force sensor does not see."""

    name, contact, state_size = "push", False, 0

    def initial_state(self):
        return np.zeros(0)

    def evaluate(self, t, ee, state):
        return np.array([1.0, -2.0, 3.0, 0.1, 0.2, -0.3]), np.zeros(0)

    def log(self, t, ee, state):
        return {}


def friction_torque(v):
    """-b v - c+ max(s, 0) + c- min(s, 0), s = tanh(v / 0.05), written out (FRICTION's values)."""
    s = np.tanh(v / 0.05)
    viscous, positive, negative = np.arange(1.0, v.size + 1), np.full(v.size, 2.0), np.full(v.size, -3.0)
    return -viscous * v - positive * np.maximum(s, 0.0) + negative * np.minimum(s, 0.0)


def friction(n):
    return JointFriction(np.arange(1.0, n + 1), np.full(n, 2.0), np.full(n, -3.0), smoothing=0.05)


def ee_state(model, q, v):
    pose, jacobian = model.frame_pose(q), model.frame_jacobian(q)
    twist = jacobian @ v
    return EndEffectorState(pose[:3, 3], twist[:3], pose[:3, :3], twist[3:]), jacobian


def reference_run(model, law, *, integrator, elements=(), extra=None, noise=None, delay=0, limit=None, q0, v0):
    """The loop written out: rows, the controller's inputs, the applied and commanded torques,
    the end-effector rows and the environment's logs."""
    n, chart = model.nv, model.nq != model.nv
    state = np.concatenate([e.initial_state() for e in elements]) if elements else np.zeros(0)
    sizes = np.cumsum([0] + [e.state_size for e in elements])
    y = np.concatenate((np.zeros(n) if chart else q0, v0, state))
    rng = np.random.default_rng(noise.seed) if noise is not None else None

    def configuration(coordinates):
        return model.integrate(q0, coordinates) if chart else coordinates

    def environment(t, q, v, s):
        ee, jacobian = ee_state(model, q, v)
        wrench, contact, rate = np.zeros(6), np.zeros(6), []
        for element, a, b in zip(elements, sizes[:-1], sizes[1:], strict=True):
            w, r = element.evaluate(t, ee, s[a:b])
            wrench, contact = wrench + w, contact + (w if element.contact else 0.0)
            rate.append(r)
        return ee, jacobian, wrench, contact, np.concatenate(rate) if rate else np.zeros(0)

    def derivative(t, y, tau):
        q, v = configuration(y[:n]), y[n : 2 * n]
        total = tau + (extra(q, v) if extra is not None else 0.0)
        rate = np.zeros(0)
        if elements:
            _, jacobian, wrench, _, rate = environment(t, q, v, y[2 * n :])
            total = total + jacobian.T @ wrench
        return np.concatenate((v, model.forward_dynamics(q, v, total), rate))

    rows = {"q": [], "v": [], "tau": [], "command": [], "inputs": [], "ee": [], "wrench": [], "force": [], "log": []}
    measurements, tau = [], np.zeros(n)
    for k in range(STEPS + 1):
        t = T0 + k * DT
        q, v = configuration(y[:n]), y[n : 2 * n].copy()
        rows["q"].append(q), rows["v"].append(v)
        force = None
        if elements:
            ee, _, wrench, contact, _ = environment(t, q, v, y[2 * n :])
            force = -contact[:3]
            rows["ee"].append(np.concatenate((ee.position, ee.velocity)))
            rows["wrench"].append(wrench), rows["force"].append(force)
            rows["log"].append(y[2 * n : 2 * n + 2].copy())  # the probe's state, logged
        if k % CONTROL_STEPS == 0:
            mq, mv, mf = q.copy(), v.copy(), None if force is None else force.copy()
            if noise is not None:
                mq = mq + rng.normal(0.0, 1.0, mq.shape) * noise.q_std
                mv = mv + rng.normal(0.0, 1.0, mv.shape) * noise.v_std
                if mf is not None:
                    mf = mf + rng.normal(0.0, noise.force_std, 3)
            measurements.append((t, mq, mv, mf))
            seen = measurements[max(0, len(measurements) - 1 - delay)]
            rows["inputs"].append(seen)
            command = law(t, *seen[1:])  # update(t, measurement): t is now, the measurement older
            tau = command if limit is None else np.clip(command, -limit, limit)
        rows["tau"].append(tau), rows["command"].append(command)
        if k == STEPS:
            break
        if integrator == "rk4":
            k1 = derivative(t, y, tau)
            k2 = derivative(t + DT / 2, y + DT / 2 * k1, tau)
            k3 = derivative(t + DT / 2, y + DT / 2 * k2, tau)
            k4 = derivative(t + DT, y + DT * k3, tau)
            y = y + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        else:
            rate = derivative(t, y, tau)
            v_next = y[n : 2 * n] + DT * rate[n : 2 * n]
            y = np.concatenate((y[:n] + DT * v_next, v_next, y[2 * n :] + DT * rate[2 * n :]))
    return {key: np.array(value, dtype=object if key == "inputs" else float) for key, value in rows.items() if value}


def simulate(model, controller, *, integrator, elements=(), effects=None, joint_limits=None, q0, v0):
    simulator = Simulator(
        model,
        controller,
        dt=DT,
        control_period=CONTROL_STEPS * DT,
        integrator=integrator,
        environment=Environment(list(elements)) if elements else None,
        effects=effects,
        joint_limits=joint_limits,
        native=False,
    )
    return simulator.run(STEPS * DT, q0=q0, v0=v0, t0=T0)


def assert_same_run(result, controller, expected):
    close = {"rtol": REPLAY_RTOL, "atol": REPLAY_ATOL}
    assert len(result) == STEPS + 1 and result.completed
    np.testing.assert_allclose(result.t, T0 + np.arange(STEPS + 1) * DT, rtol=0, atol=1e-15)
    np.testing.assert_allclose(result.q, expected["q"], **close)
    np.testing.assert_allclose(result.v, expected["v"], **close)
    np.testing.assert_allclose(result.tau, expected["tau"], **close)
    np.testing.assert_allclose(result.tau_command, expected["command"], **close)
    assert len(controller.seen) == len(expected["inputs"]) == STEPS // CONTROL_STEPS + 1
    control_times = T0 + np.arange(0, STEPS + 1, CONTROL_STEPS) * DT
    np.testing.assert_allclose(controller.times, control_times, rtol=0, atol=1e-15)
    assert controller.resets[0][0] == T0 and len(controller.resets) == 1
    np.testing.assert_allclose(controller.resets[0][1], expected["inputs"][0][1], **close)
    for (t, q, v, force), (t_ref, q_ref, v_ref, force_ref) in zip(controller.seen, expected["inputs"], strict=True):
        assert t == pytest.approx(t_ref, abs=1e-15)
        np.testing.assert_allclose(q, q_ref, **close)
        np.testing.assert_allclose(v, v_ref, **close)
        assert (force is None) == (force_ref is None)
        if force is not None:
            np.testing.assert_allclose(force, force_ref, **close)
    control_rows = np.arange(STEPS + 1) // CONTROL_STEPS
    held_times = np.array([seen[0] for seen in controller.seen])[control_rows]
    np.testing.assert_array_equal(result.telemetry["time_seen"], held_times)
    np.testing.assert_array_equal(
        result.telemetry["q_seen"], np.array([seen[1] for seen in controller.seen])[control_rows]
    )
    if "ee" in expected:
        np.testing.assert_allclose(np.hstack((result.ee_position, result.ee_velocity)), expected["ee"], **close)
        np.testing.assert_allclose(result.external_wrench, expected["wrench"], **close)
        np.testing.assert_allclose(result.contact_force, expected["force"], **close)
        np.testing.assert_allclose(result.environment["probe.state"], expected["log"], **close)
        np.testing.assert_array_equal(result.environment["probe.time"], result.t)
        # the end-effector rows are the states the elements saw, not computed again after the run
        np.testing.assert_array_equal(result.ee_position, result.environment["probe.position"])
        np.testing.assert_array_equal(result.ee_velocity, result.environment["probe.velocity"])
    else:  # no environment: the end-effector rows from the recorded states, nothing pushes
        model = controller.model
        positions = [model.frame_position(q) for q in result.q]
        np.testing.assert_allclose(result.ee_position, positions, **close)
        assert not result.external_wrench.any() and not result.contact_force.any()


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_free_loop_is_the_hand_written_zero_order_hold_loop(puma, integrator):
    controller = TimedPD(puma, Q0 + 0.2)
    result = simulate(puma, controller, integrator=integrator, q0=Q0, v0=V0)
    assert_same_run(result, controller, reference_run(puma, controller.law, integrator=integrator, q0=Q0, v0=V0))


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("with_environment", [False, True], ids=["free", "environment"])
def test_friction_and_end_stops_enter_the_dynamics(puma, integrator, with_environment):
    """Joint 2 starts 2 cm below its lower stop: the stop's spring-damper pushes from the
    first stage on, with the friction written out here."""
    q0 = np.array([0.1, puma.lower_position_limit[1] - 0.02, -2.2])
    limits = JointLimits(puma, "spring", allow_start_outside=True)
    elements = (Probe(puma.frame_position(q0)), Push()) if with_environment else ()
    controller = TimedPD(puma, Q0 + 0.2)
    effects = PlantEffects(friction=friction(3))
    result = simulate(
        puma, controller, integrator=integrator, elements=elements, effects=effects, joint_limits=limits, q0=q0, v0=V0
    )

    def extra(q, v):
        return friction_torque(v) + limits.torque(q, v)

    assert limits.torque(q0, V0)[1] > 1.0  # the stop pushes joint 2 up
    expected = reference_run(puma, controller.law, integrator=integrator, elements=elements, extra=extra, q0=q0, v0=V0)
    assert_same_run(result, controller, expected)


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_environment_loop_is_the_hand_written_loop(puma, integrator):
    """Contact and non-contact elements, an element state, every end-effector field."""
    elements = (Probe(puma.frame_position(Q0) + np.array([0.01, -0.02, 0.005])), Push())
    controller = TimedPD(puma, Q0 + 0.2)
    result = simulate(puma, controller, integrator=integrator, elements=elements, q0=Q0, v0=V0)
    expected = reference_run(puma, controller.law, integrator=integrator, elements=elements, q0=Q0, v0=V0)
    assert_same_run(result, controller, expected)
    assert np.abs(result.contact_force + result.external_wrench[:, :3] - [1.0, -2.0, 3.0]).max() < REPLAY_ATOL


@pytest.mark.parametrize("with_environment", [False, True], ids=["free", "environment"])
def test_continuous_joints_integrate_the_chart_from_q0(kinova, with_environment):
    """The Kinova (nq = 9, nv = 6): the loop integrates theta with q = integrate(q0, theta)."""
    rng = np.random.default_rng(1523)
    q0 = kinova.integrate(kinova.neutral(), rng.uniform(-0.5, 0.5, 6) + np.array([3.0, 0, 0, 0, 0, 0]))
    v0 = rng.uniform(-1.0, 1.0, 6)
    elements = (Probe(kinova.frame_position(q0) + 0.01),) if with_environment else ()
    controller = TimedPD(kinova, kinova.integrate(q0, np.full(6, 0.2)), gain=0.01)  # light wrist links
    result = simulate(kinova, controller, integrator="rk4", elements=elements, effects=None, q0=q0, v0=v0)
    expected = reference_run(kinova, controller.law, integrator="rk4", elements=elements, q0=q0, v0=v0)
    assert_same_run(result, controller, expected)


@pytest.mark.parametrize("with_environment", [False, True], ids=["free", "environment"])
def test_noise_and_delay_reach_the_controller_as_written_out(puma, with_environment):
    """Noise drawn q first, then v, then the force, from the seeded generator; the controller
    sees the measurement of two control instants before (the first one until then)."""
    noise = MeasurementNoise(q_std=np.array([1e-3, 2e-3, 3e-3]), v_std=0.02, force_std=0.5, seed=7)
    limit = np.array([40.0, 60.0, 3.0])
    effects = PlantEffects(noise=noise, control_delay=2, torque_limit=limit)
    elements = (Probe(puma.frame_position(Q0)),) if with_environment else ()
    controller = TimedPD(puma, Q0 + 0.2, scribble=False)
    result = simulate(puma, controller, integrator="rk4", elements=elements, effects=effects, q0=Q0, v0=V0)
    expected = reference_run(
        puma, controller.law, integrator="rk4", elements=elements, noise=noise, delay=2, limit=limit, q0=Q0, v0=V0
    )
    assert_same_run(result, controller, expected)
    assert (np.abs(expected["command"]) > limit).any()  # the limit clips
