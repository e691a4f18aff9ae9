"""What the simulator's Python loop does around the integration (issue 15: the simulator group
of the mutation run): the controller's torque checked and converted at each control instant,
the torque limit, the progress callback and ``prepare``, the divergence and joint-limit stops
with the rows before them, errors raised inside the loop, and the hand-over to a compiled
plant step. Short runs of the 3-joint PUMA with ``native=False`` (the reference loop).
"""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.errors import (
    InvalidInputError,
    JointLimitError,
    SimulationDivergedError,
    SimulationFailedError,
    SimulationInterruptedError,
)
from puma_control.simulation import PlantEffects, Simulator
from puma_control.simulation import simulator as simulator_module

DT = 1e-3  # [s]
Q0 = np.array([0.1, 0.5, -2.2])  # [rad]


@pytest.fixture(scope="module")
def puma():
    return load_puma()


class Returns:
    """Returns what ``torque(k)`` gives at its k-th update (from 0)."""

    def __init__(self, torque):
        self.torque, self.calls = torque, 0

    def reset(self, t0, measurement):
        pass

    def update(self, t, measurement):
        self.calls += 1
        return self.torque(self.calls - 1)


def run(model, controller, duration=0.01, progress=None, **options):
    return Simulator(model, controller, dt=DT, native=False, **options).run(duration, q0=Q0, progress=progress)


def test_a_torque_of_ints_or_float32_or_a_list_runs_as_its_float64_values(puma):
    reference = run(puma, Returns(lambda k: np.array([1.0, 2.0, -3.0])))
    for torque in ([1, 2, -3], np.array([1, 2, -3]), np.array([1.0, 2.0, -3.0], dtype=np.float32)):
        result = run(puma, Returns(lambda k, torque=torque: torque))
        np.testing.assert_array_equal(result.q, reference.q)
        np.testing.assert_array_equal(result.tau, reference.tau)
        assert result.tau.dtype == np.float64


def test_a_torque_of_the_wrong_shape_is_refused_with_both_shapes(puma):
    with pytest.raises(SimulationFailedError) as info:
        run(puma, Returns(lambda k: np.zeros(2)))
    cause = info.value.__cause__
    assert isinstance(cause, InvalidInputError)
    assert str(cause).startswith("Returns.update returned shape (2,), expected (3,); return one torque per joint")


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_torque_stops_the_run_at_its_control_instant(puma, bad):
    with pytest.raises(SimulationDivergedError) as info:
        run(puma, Returns(lambda k: np.array([0.0, bad if k == 4 else 0.0, 0.0])), control_period=2 * DT)
    error = info.value
    assert error.time == pytest.approx(8 * DT, abs=1e-15)
    assert "non-finite torque" in str(error) and f"t = {8 * DT:.6g} s" in str(error)
    assert len(error.result) == 8  # the rows before the control instant that failed


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_a_huge_finite_torque_is_clipped_not_taken_for_a_divergence(puma):
    """1e200 squared overflows to inf, but every entry is finite: the limit clips it."""
    limit = np.array([5.0, 6.0, 7.0])
    result = run(puma, Returns(lambda k: np.array([1e200, -1e200, 1.0])), effects=PlantEffects(torque_limit=limit))
    assert result.completed
    np.testing.assert_array_equal(result.tau, np.tile([5.0, -6.0, 1.0], (len(result), 1)))
    np.testing.assert_array_equal(result.tau_command, np.tile([1e200, -1e200, 1.0], (len(result), 1)))


def test_a_completed_run_records_its_wall_time(puma):
    """Not a timing test: the recorded wall time lies between 0 and the time around the call."""
    import time

    started = time.perf_counter()
    result = run(puma, Returns(lambda k: np.zeros(3)))
    elapsed = time.perf_counter() - started
    assert result.metadata["status"] == "completed" and result.metadata["failed_at"] is None
    assert 0.0 < result.metadata["wall_time"] <= elapsed


def test_without_a_limit_the_command_is_the_applied_torque(puma):
    result = run(puma, Returns(lambda k: np.array([1.0, 2.0, 3.0 + k])), control_period=2 * DT)
    np.testing.assert_array_equal(result.tau_command, result.tau)
    np.testing.assert_array_equal(result.tau[:, 2], 3.0 + np.arange(len(result)) // 2)


def test_progress_is_reported_every_hundredth_of_the_steps_and_at_the_end(puma):
    calls = []
    run(puma, Returns(lambda k: np.zeros(3)), duration=0.251, progress=lambda done, total: calls.append((done, total)))
    assert [done for done, _ in calls] == pytest.approx(list(np.arange(0, 251, 2) * DT) + [0.251], abs=1e-15)
    assert {total for _, total in calls} == {0.251}
    even = []  # 200 steps: every second one, the last among them
    run(puma, Returns(lambda k: np.zeros(3)), duration=0.2, progress=lambda done, total: even.append(done))
    assert even == pytest.approx(list(np.arange(0, 201, 2) * DT), abs=1e-15)
    short = []
    run(puma, Returns(lambda k: np.zeros(3)), duration=0.05, progress=lambda done, total: short.append(done))
    assert short == pytest.approx(list(np.arange(51) * DT), abs=1e-15)  # 50 steps: every one


def test_without_a_progress_argument_the_run_reports_to_the_context(puma):
    from puma_control.simulation.progress import reporting_progress

    calls = []
    with reporting_progress(lambda done, total: calls.append((done, total))):
        run(puma, Returns(lambda k: np.zeros(3)), duration=0.01)
    assert calls == [(pytest.approx(k * DT, abs=1e-15), 0.01) for k in range(11)]


def test_prepare_gets_the_control_instants_the_loop_uses(puma):
    seen = []

    class Prepared(Returns):
        def prepare(self, times):
            seen.append(np.array(times))

        def update(self, t, measurement):
            seen.append(t)
            return np.zeros(3)

    Simulator(puma, Prepared(None), dt=DT, control_period=3 * DT, native=False).run(0.02, q0=Q0, t0=0.5)
    np.testing.assert_allclose(seen[0], 0.5 + np.arange(0, 21, 3) * DT, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(seen[0], seen[1:])


@pytest.mark.parametrize("limit", [0.5, 1.5])
def test_a_joint_faster_than_the_limit_stops_the_run_after_the_step_that_made_it(puma, limit):
    """The passive arm falls; the first row whose speed passes the limit ends the run (one
    limit below 1 rad/s and one above, so that the quick check on |v|^2 must use the square
    of the limit)."""
    free = run(puma, Returns(lambda k: np.zeros(3)), duration=0.5)
    first = int(np.argmax(np.abs(free.v).max(axis=1) > limit))
    assert 0 < first < 500 and np.abs(free.v[first]).max() < 1.05 * limit
    with pytest.raises(SimulationDivergedError) as info:
        run(puma, Returns(lambda k: np.zeros(3)), duration=0.5, max_joint_speed=limit)
    error = info.value
    assert error.time == pytest.approx(first * DT, abs=1e-12)
    assert len(error.result) == first and not error.result.completed
    np.testing.assert_array_equal(error.result.q, free.q[:first])
    assert str(error).startswith(f"simulation diverged at t = {first * DT:.6g} s: q = ")
    assert f"joint speed above {limit:g} rad/s); lower the gains or the step" in str(error)
    assert error.result.metadata["status"] == "diverged"


def test_a_non_finite_state_stops_the_run(puma):
    """An environment element that pushes with NaN from 5 ms on."""
    from puma_control.environment.base import Environment

    class Broken:
        name, contact, state_size = "broken", True, 0

        def initial_state(self):
            return np.zeros(0)

        def evaluate(self, t, ee, state):
            return np.full(6, np.nan if t > 0.0045 else 0.0), np.zeros(0)

        def log(self, t, ee, state):
            return {}

    with pytest.raises(SimulationDivergedError, match=r"^simulation diverged at t = 0.005 s") as info:
        run(puma, Returns(lambda k: np.zeros(3)), environment=Environment([Broken()]))
    assert len(info.value.result) == 5


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_a_non_finite_state_without_environment_stops_the_run(puma):
    """Torques of 1e308 make q and v NaN in the first step (NaN is not above any speed)."""
    with pytest.raises(SimulationDivergedError, match=r"^simulation diverged at t = 0.001 s: q = \[nan") as info:
        run(puma, Returns(lambda k: np.array([1e308, -1e308, 1e308])), max_joint_speed=1e150)
    assert len(info.value.result) == 1


def test_a_non_finite_environment_state_stops_the_run(puma):
    """An element whose own state rate is NaN after 4.5 ms while it pushes with nothing (the
    step from 4 ms evaluates it at 5 ms)."""
    from puma_control.environment.base import Environment

    class Drifting:
        name, contact, state_size = "drifting", False, 1

        def initial_state(self):
            return np.zeros(1)

        def evaluate(self, t, ee, state):
            return np.zeros(6), np.array([np.nan if t > 0.0045 else 1.0])

        def log(self, t, ee, state):
            return {}

    with pytest.raises(SimulationDivergedError, match=r"^simulation diverged at t = 0.005 s") as info:
        run(puma, Returns(lambda k: np.zeros(3)), environment=Environment([Drifting()]))
    assert len(info.value.result) == 5


def test_a_speed_equal_to_the_limit_is_not_above_it(puma):
    """The limit set to the largest speed of row 1 exactly: the run goes on past row 1."""
    free = run(puma, Returns(lambda k: np.array([0.0, 5.0, 0.0])), duration=0.05)
    limit = float(np.abs(free.v[1]).max())
    assert free.v[1] @ free.v[1] > limit**2  # the quick check passes on to the exact one
    with pytest.raises(SimulationDivergedError) as info:
        run(puma, Returns(lambda k: np.array([0.0, 5.0, 0.0])), duration=0.05, max_joint_speed=limit)
    assert info.value.time > 1.5 * DT


def test_a_speed_limit_of_1e300_is_a_limit_like_any_other(puma):
    """Its square overflows a float: the run still goes (its quick check is then inf)."""
    result = run(puma, Returns(lambda k: np.zeros(3)), max_joint_speed=1e300)
    np.testing.assert_array_equal(result.q, run(puma, Returns(lambda k: np.zeros(3))).q)


def test_error_mode_stops_at_the_first_row_outside_the_limits(puma):
    q0 = np.array([0.0, 0.3, -0.5])
    free = Simulator(puma, Returns(lambda k: np.zeros(3)), dt=DT, native=False, joint_limits=None).run(0.4, q0=q0)
    lower, upper = puma.lower_position_limit, puma.upper_position_limit
    first = int(np.argmax(((free.q < lower) | (free.q > upper)).any(axis=1)))
    assert 0 < first < 400
    with pytest.raises(JointLimitError) as info:
        Simulator(puma, Returns(lambda k: np.zeros(3)), dt=DT, native=False, joint_limits="error").run(0.4, q0=q0)
    error = info.value
    assert error.time == pytest.approx(first * DT, abs=1e-12)
    assert str(error).startswith(f"a joint left its position limits at t = {first * DT:.6g} s: joint2 = ")
    assert str(error).endswith(
        "; choose joint_limits='warn' or 'spring' to go on, or keep the motion inside the limits"
    )
    assert error.result.metadata["status"] == "left joint limits" and len(error.result) == first
    assert error.result.metadata["failed_at"] == error.time
    warned = Simulator(puma, Returns(lambda k: np.zeros(3)), dt=DT, native=False, joint_limits="warn").run(0.4, q0=q0)
    np.testing.assert_array_equal(warned.q, free.q)
    assert warned.metadata["joint_limits"] != free.metadata["joint_limits"]


@pytest.mark.parametrize("raised", [ValueError("bad value"), KeyboardInterrupt()])
def test_an_exception_in_the_controller_stops_the_run_with_the_rows_before(puma, raised):
    def torque(k):
        if k == 3:
            raise raised
        return np.zeros(3)

    expected = SimulationInterruptedError if isinstance(raised, KeyboardInterrupt) else SimulationFailedError
    with pytest.raises(expected) as info:
        run(puma, Returns(torque), control_period=2 * DT)
    error = info.value
    assert error.__cause__ is raised
    assert error.time == pytest.approx(6 * DT, abs=1e-15)
    assert f"t = {6 * DT:.6g} s" in str(error) and len(error.result) == 6
    assert error.result.metadata["failed_at"] == error.time
    if isinstance(raised, ValueError):
        assert f"the run stopped at t = {6 * DT:.6g} s: ValueError: bad value; " in str(error)


def test_a_compiled_twin_gets_the_run_with_row_0_and_the_python_loop_does_not_run(puma, monkeypatch):
    """The hand-over to a compiled plant step (a stand-in here): row 0 holds q0 and v0, the
    loop fills the rest; an error raised there carries the time of its clock."""
    handed = {}

    def fake_loop(simulator, native, recorder, steps, t0, progress, clock):
        handed.update(q=recorder.q[0].copy(), v=recorder.v[0].copy(), native=native, steps=steps, t0=t0)
        handed["progress"] = progress
        recorder.q[1:], recorder.v[1:], recorder.tau[:] = 1.0, 2.0, 3.0
        recorder.rows = steps + 1
        if native == "broken":
            clock[0] = 0.123
            raise RuntimeError("compiled step failed")
        if native == "interrupted":
            clock[0] = 0.125
            raise KeyboardInterrupt

    controller = Returns(lambda k: pytest.fail("the Python loop ran"))
    simulator = Simulator(puma, controller, dt=DT, native=False)
    monkeypatch.setattr(simulator_module, "run_native_loop", fake_loop)
    simulator._native = "twin"
    v0 = np.array([0.5, -0.5, 0.25])
    report = []
    result = simulator.run(0.01, q0=Q0, v0=v0, t0=0.2, progress=report.append)
    assert handed["native"] == "twin" and handed["steps"] == 10 and handed["t0"] == 0.2
    assert handed["progress"] == report.append
    np.testing.assert_array_equal(handed["q"], Q0)
    np.testing.assert_array_equal(handed["v"], v0)
    assert len(result) == 11 and (result.q[1:] == 1.0).all() and controller.calls == 0
    simulator._native = "broken"
    with pytest.raises(SimulationFailedError) as info:
        simulator.run(0.01, q0=Q0)
    assert info.value.time == 0.123
    simulator._native = "interrupted"
    with pytest.raises(SimulationInterruptedError) as stopped:
        simulator.run(0.01, q0=Q0)
    assert stopped.value.time == 0.125


@pytest.mark.parametrize("command", [[1, 2, -3], np.array([1, 2, -3]), np.array([1.0, 2.0, -3.0], dtype=np.float32)])
def test_the_control_instant_hands_the_plant_a_float64_torque(puma, command):
    """The compiled plant step takes float64 torques: a command of ints or float32 is
    converted at the control instant, whatever the controller returns."""
    from puma_control.controllers.base import Measurement
    from puma_control.simulation.control_step import control_torques
    from puma_control.simulation.recorder import Recorder

    simulator = Simulator(puma, Returns(lambda k: command), dt=DT, native=False)
    recorder = Recorder(3, 3, 3, 1, 0.0, DT)
    tau = control_torques(simulator, 0, 0.0, Measurement(0.0, Q0.copy(), np.zeros(3)), recorder)
    assert type(tau) is np.ndarray and tau.dtype == np.float64
    np.testing.assert_array_equal(tau, [1.0, 2.0, -3.0])


def test_the_run_keeps_one_control_step_per_simulator(puma):
    """control_torques makes the run's ControlStep at its first call and the recorder keeps
    it; a call for another simulator makes a new one."""
    from puma_control.controllers.base import Measurement
    from puma_control.simulation.control_step import control_torques
    from puma_control.simulation.recorder import Recorder

    simulator = Simulator(puma, Returns(lambda k: np.zeros(3)), dt=DT, native=False)
    recorder = Recorder(3, 3, 3, 1, 0.0, DT)
    measurement = Measurement(0.0, Q0.copy(), np.zeros(3))
    control_torques(simulator, 0, 0.0, measurement, recorder)
    first = recorder.control_step
    control_torques(simulator, 1, DT, measurement, recorder)
    assert recorder.control_step is first and first.simulator is simulator
    other = Simulator(puma, Returns(lambda k: np.zeros(3)), dt=DT, native=False)
    control_torques(other, 0, 0.0, measurement, recorder)
    assert recorder.control_step is not first and recorder.control_step.simulator is other


def test_the_stacked_derivative_without_environment_is_v_and_the_forward_dynamics(puma):
    """``_derivative`` of a simulator without environment: [v, a(q, v, tau held)]."""
    simulator = Simulator(puma, Returns(lambda k: np.zeros(3)), dt=DT, native=False)
    simulator._tau = np.array([3.0, -20.0, 5.0])
    v = np.array([0.4, -0.3, 0.6])
    rate = simulator._derivative(0.0, np.concatenate((Q0, v)))
    np.testing.assert_array_equal(rate, np.concatenate((v, puma.forward_dynamics(Q0, v, simulator._tau))))


def test_a_generator_without_noise_gives_the_exact_state():
    from puma_control.simulation.run_record import sensed_measurement

    q, v, force = np.array([0.1, 0.2]), np.array([-1.0, 2.0]), np.array([1.0, 2.0, 3.0])
    measurement = sensed_measurement(0.5, q, v, force, None, np.random.default_rng(3))
    assert measurement.t == 0.5
    for got, exact in zip(measurement[1:], (q, v, force), strict=True):
        np.testing.assert_array_equal(got, exact)
        assert got is not exact


@pytest.mark.parametrize("integrator", ["rk4", "semi_implicit_euler"])
def test_the_free_loop_is_bit_for_bit_the_joint_stepper_on_the_plants_dynamics(puma, integrator):
    """No environment, friction or stops: q and v themselves are stepped (no chart from q0),
    so the rows are exactly those of the joint stepper, not merely close to them."""
    from puma_control.simulation.integrators import JOINT_STEPPERS

    def torque(k):
        return np.array([2.0, 30.0 + k, -4.0])

    result = run(puma, Returns(torque), duration=0.03, integrator=integrator)
    step = JOINT_STEPPERS[integrator](3, DT)
    q, v = Q0.copy(), np.zeros(3)
    for k in range(30):
        np.testing.assert_array_equal(result.q[k], q)
        np.testing.assert_array_equal(result.v[k], v)
        q, v = step(puma.forward_dynamics, q, v, torque(k))
    np.testing.assert_array_equal(result.q[30], q)
