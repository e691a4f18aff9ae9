"""What the control laws take in (issue 15: the controllers group's surviving mutants): the
measurement's checks and the names their messages give, the wrapped error of continuous joints,
the prepared reference looked up without evaluating the trajectory, the task frame and the
singularity options a task-space law hands on, the force sensor's messages, the Slotine-Li
regressor's number of calls, and the Lyapunov function written out."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from joint_references import reference

from puma_control.controllers import ComputedTorque, SlidingRobust
from puma_control.controllers.base import ExactMeasurement, Measurement
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.controllers.parallel_force import ParallelForceMotion
from puma_control.controllers.reference_samples import reference_samples
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.controllers.slotine_li_regressor import slotine_li_regressor
from puma_control.errors import InvalidInputError
from puma_control.model.configuration import configuration_of
from puma_control.model.task_space import task_space_dynamics
from puma_control.robots import load_puma
from puma_control.trajectories import Constant, Sinusoid

SEED = 2317
TORQUE_RTOL = 1e-12  # relative to the largest torque: the same law by two orders of the same terms


class CountingSinusoid(Sinusoid):
    """A sinusoid that counts its point evaluations (not its vectorised samples)."""

    evaluations = 0

    def evaluate(self, t):
        self.evaluations += 1
        return super().evaluate(t)


def counting_reference(n: int) -> CountingSinusoid:
    return CountingSinusoid(
        offset=np.linspace(0.1, 0.4, n),
        amplitude=np.linspace(0.3, 0.6, n),
        frequency=np.linspace(0.3, 0.7, n),
        phase=np.linspace(0.2, 1.2, n),
    )


@pytest.fixture(scope="module")
def planar():
    return load_puma("planar")


def computed_torque_by_hand(model, ref, t, q, v, kp=100.0, kd=20.0):
    desired = ref.evaluate(t)
    u = desired.acceleration - kd * (v - desired.velocity) - kp * (q - desired.position)
    return model.mass_matrix(q) @ u + model.nonlinear_effects(q, v)


# ---------------------------------------------------------------------- the measurement


def test_a_measurement_of_lists_or_other_dtypes_gives_the_float64_law(planar):
    """q and v as lists, tuples, float32, integer or object arrays are checked and converted:
    the same torque as for float64 vectors (of values exact in each type)."""
    ref = reference(3)
    q, v = np.array([0.25, -0.5, 0.75]), np.array([1.0, 0.0, -2.0])  # exact in float32 and as ints times 0.25
    expected = computed_torque_by_hand(planar, ref, 0.3, q, v)
    scale = np.abs(expected).max()
    for q_in, v_in in (
        (q.tolist(), v),
        (q, v.tolist()),
        (q.tolist(), v.tolist()),
        (q.astype(np.float32), v),
        (q, v.astype(np.float32)),
        (q, v.astype(np.int64)),
        (tuple(q), tuple(v)),
        (q.astype(object), v),
        (q, v.astype(object)),
        ((4 * q).astype(np.int64) / 4, v),
    ):
        tau = ComputedTorque(planar, ref, kp=100.0, kd=20.0).update(0.3, Measurement(0.3, q_in, v_in))
        assert tau.dtype == np.float64
        np.testing.assert_allclose(tau, expected, rtol=0, atol=TORQUE_RTOL * scale)


@pytest.mark.parametrize(
    ("kind", "form"), [(Measurement, "array"), (Measurement, "list"), (ExactMeasurement, "array")]
)  # the simulator's exact measurement holds arrays
@pytest.mark.parametrize("bad", ["q", "v"])
def test_a_measurement_of_the_wrong_size_is_refused_by_name(planar, kind, bad, form):
    """Wrong sizes are refused for every measurement, the simulator's exact one included (the
    controller's model may not be the plant's), naming measurement.q or measurement.v."""
    vectors = {"q": np.array([0.2, -0.3, 0.4]), "v": np.array([0.1, 0.0, -0.2])}
    vectors[bad] = np.append(vectors[bad], 0.5)
    if form == "list":
        vectors[bad] = vectors[bad].tolist()
    controller = ComputedTorque(planar, reference(3), kp=100.0, kd=20.0)
    controller.reset(0.0, Measurement(0.0, np.zeros(3), np.zeros(3)))
    with pytest.raises(InvalidInputError, match=rf"^measurement\.{bad} must have shape \(3,\), got shape \(4,\)"):
        controller.update(0.01, kind(0.01, vectors["q"], vectors["v"]))


@pytest.mark.parametrize("bad", ["q", "v"])
def test_a_measurement_with_nan_is_refused_by_name(planar, bad):
    vectors = {"q": np.array([0.2, -0.3, 0.4]), "v": np.array([0.1, 0.0, -0.2])}
    vectors[bad] = vectors[bad].copy()
    vectors[bad][1] = np.nan
    controller = ComputedTorque(planar, reference(3), kp=100.0, kd=20.0)
    with pytest.raises(InvalidInputError, match=rf"^measurement\.{bad} contains NaN or inf at index"):
        controller.update(0.01, Measurement(0.01, vectors["q"], vectors["v"]))


def test_the_exact_measurement_gives_the_same_law(planar):
    ref = reference(3)
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    exact = ComputedTorque(planar, ref, kp=100.0, kd=20.0).update(0.3, ExactMeasurement(0.3, q, v))
    np.testing.assert_array_equal(
        exact, ComputedTorque(planar, ref, kp=100.0, kd=20.0).update(0.3, Measurement(0.3, q, v))
    )


# ------------------------------------------------------------------- continuous joints


def test_continuous_joints_track_the_wrapped_error():
    """Kinova (joints 1, 4, 6 continuous, nq = 9, nv = 6): e = theta - theta_d wrapped to
    (-pi, pi] on the continuous joints, plain on the others; tau = H u + h with that e."""
    from puma_control.robots.example_robots import load_example_robot

    kinova = load_example_robot("kinova", ee_frame="j2s6s200_end_effector")
    assert (kinova.nq, kinova.nv) == (9, 6)
    theta_d = np.array([3.0, 3.6, 1.2, -3.0, 1.7, 0.1])
    ref = Constant(theta_d)
    theta = np.array([-3.0, 3.5, 1.25, 3.1, 1.6, -0.1])  # joints 1 and 4 across +-pi
    q, v = configuration_of(kinova, theta), np.array([0.3, -0.2, 0.1, 0.4, -0.3, 0.2])
    raw = theta - theta_d
    wrapped = raw.copy()
    for joint in (0, 3, 5):
        wrapped[joint] = (raw[joint] + np.pi) % (2.0 * np.pi) - np.pi
    assert np.abs(wrapped - raw).max() > 6.0  # the wrap matters here
    controller = ComputedTorque(kinova, ref, kp=100.0, kd=20.0)
    tau = controller.update(0.0, Measurement(0.0, q, v))
    np.testing.assert_allclose(controller.telemetry()["q_error"], wrapped, rtol=0, atol=1e-12)
    expected = kinova.mass_matrix(q) @ (-20.0 * v - 100.0 * wrapped) + kinova.nonlinear_effects(q, v)
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


# ------------------------------------------------------------------- prepared reference


def test_a_prepared_controller_looks_its_reference_up_without_evaluating_it(planar):
    """At the prepared instants the update uses the stored samples (no evaluation of the
    trajectory); off them it evaluates once. Same torques either way."""
    ref = counting_reference(3)
    times = 0.25 + np.arange(6) * 0.01
    controller = ComputedTorque(planar, ref, kp=100.0, kd=20.0)
    controller.prepare(times)
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    ref.evaluations = 0
    for t in times.tolist():
        controller.update(t, Measurement(t, q, v))
    assert ref.evaluations == 0
    tau = controller.update(0.305, Measurement(0.305, q, v))  # past the last instant: off the grid
    assert ref.evaluations == 1
    np.testing.assert_allclose(tau, computed_torque_by_hand(planar, reference(3), 0.305, q, v), rtol=0, atol=1e-10)


def test_samples_are_found_in_any_order_and_only_at_their_instants():
    """Looked up in turn, out of order, again after the last one: every instant is found in
    the table (no evaluation), with the table's values; a time between the instants, before
    the first, past the last (also exactly where the grid's half-step rounding would point
    past its end) is evaluated."""
    ref = counting_reference(2)
    times = 0.5 + np.arange(5) * 0.25  # exact doubles: 0.5, 0.75, ..., 1.5
    samples = reference_samples(ref, times)
    table = ref.sample(times)
    ref.evaluations = 0
    order = [0, 1, 2, 3, 4, 4, 0, 3, 1, 2, 0, 4, 2]
    for index in order:
        point = samples.at(float(times[index]))
        np.testing.assert_array_equal(point.position, table.position[index])
        np.testing.assert_array_equal(point.velocity, table.velocity[index])
        np.testing.assert_array_equal(point.acceleration, table.acceleration[index])
    assert ref.evaluations == 0
    for t in (0.6, 0.5 - 0.125, 1.5 + 0.125, 0.4, 2.0):  # 1.625: offset exactly 5.0, the count
        point = samples.at(t)
        np.testing.assert_array_equal(point.position, ref.evaluate(t).position)
    assert ref.evaluations == 10


def test_samples_on_an_uneven_grid_are_found_in_turn():
    """A run asks for its instants in turn: each is found after the one before it, even on a
    grid whose spacing varies (where the lookup by offset misses)."""
    ref = counting_reference(2)
    times = np.array([0.0, 0.125, 0.5, 0.625, 1.5, 1.75])
    samples = reference_samples(ref, times)
    table = ref.sample(times)
    ref.evaluations = 0
    for index, t in enumerate(times.tolist()):
        np.testing.assert_array_equal(samples.at(t).position, table.position[index])
    assert ref.evaluations == 0


# --------------------------------------------------------------------- task-space laws


def test_a_task_space_law_uses_its_frame_and_singularity_options(planar):
    """The task state is the chosen frame's (here the wrist centre, not the default flange),
    with the law's own threshold and damping: the impedance law written out from
    task_space_dynamics with those options, which differ from the defaults' here."""
    q, v = np.array([0.3, 0.2, -0.4]), np.array([0.2, -0.1, 0.3])
    p_d = planar.frame_position(q, "wrist_center") + np.array([0.01, -0.02, 0.015])
    options = {"singular_threshold": 0.5, "damping": 0.3}
    ts = task_space_dynamics(planar, q, v, "wrist_center", **options)
    default = task_space_dynamics(planar, q, v, "wrist_center")
    assert ts.damped and not default.damped  # the options matter at this state
    controller = TaskSpaceImpedance(
        planar, Constant(p_d), 400.0, 40.0, frame="wrist_center", singular_threshold=0.5, singular_damping=0.3
    )
    tau = controller.update(0.0, Measurement(0.0, q, v))
    error = planar.frame_position(q, "wrist_center") - p_d
    force = -40.0 * ts.velocity - 400.0 * error + ts.coriolis_force + ts.gravity_force
    expected = ts.jacobian.T @ force
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-10 * np.abs(expected).max())
    telemetry = controller.telemetry()
    np.testing.assert_allclose(telemetry["p_error"], error, rtol=0, atol=1e-15)
    assert telemetry["singular"] == 1.0 and telemetry["min_singular_value"] == ts.min_singular_value


@pytest.mark.parametrize("bad", ["q", "v"])
def test_a_task_space_measurement_of_the_wrong_size_is_refused_by_name(planar, bad):
    vectors = {"q": np.array([0.2, -0.3, 0.4]), "v": np.array([0.1, 0.0, -0.2])}
    vectors[bad] = np.append(vectors[bad], 0.5)
    controller = TaskSpaceImpedance(planar, Constant(np.array([0.4, 0.1, 0.3])), 400.0, 40.0)
    with pytest.raises(InvalidInputError, match=rf"^measurement\.{bad} must have shape \(3,\)"):
        controller.update(0.0, Measurement(0.0, vectors["q"], vectors["v"]))


def parallel_controller(model):
    q0 = model.named_configurations["qn"]
    controller = ParallelForceMotion(
        model,
        Constant(model.frame_position(q0)),
        25.0,
        force_direction=np.array([1.0, 0.0, 0.0]),
        inertia=1.0,
        damping=50.0,
        stiffness=500.0,
        filter_inertia=1.0,
        filter_damping=50.0,
    )
    return controller, q0


def test_the_force_sensor_messages_name_the_law_and_the_reading(planar):
    controller, q0 = parallel_controller(planar)
    controller.reset(0.0, Measurement(0.0, q0, np.zeros(3), np.zeros(3)))
    with pytest.raises(
        InvalidInputError,
        match=r"^ParallelForceMotion needs the measured contact force \(Measurement\.contact_force\); "
        r"simulate it with an environment \(Simulator\(\.\.\., environment=\[wall\]\)\)$",
    ):
        controller.update(0.001, Measurement(0.001, q0, np.zeros(3)))
    with pytest.raises(InvalidInputError, match=r"^measurement\.contact_force must have shape \(3,\)"):
        controller.update(0.001, Measurement(0.001, q0, np.zeros(3), np.zeros(2)))


# ------------------------------------------------------------------ sliding laws' parts


class RegressorCalls:
    """A model whose regressor calls are counted."""

    def __init__(self, model) -> None:
        self._model, self.calls = model, 0

    def __getattr__(self, name):
        return getattr(self._model, name)

    def regressor(self, q, v, a):
        self.calls += 1
        return self._model.regressor(q, v, a)


@pytest.mark.parametrize(("method", "calls"), [("two-call", 2), ("three-call", 3)])
def test_the_regressor_methods_make_the_number_of_calls_they_are_named_for(planar, method, calls):
    counted = RegressorCalls(planar)
    rng = np.random.default_rng(SEED)
    q, v, v_r, a_r = (rng.uniform(-1.0, 1.0, 3) for _ in range(4))
    y = slotine_li_regressor(counted, q, v, v_r, a_r, method=method)
    assert counted.calls == calls
    expected = planar.mass_matrix(q) @ a_r + planar.coriolis_matrix(q, v) @ v_r + planar.gravity(q)
    np.testing.assert_allclose(y @ planar.parameters(), expected, rtol=0, atol=1e-10)


def test_the_lyapunov_function_written_out(planar):
    """V = 1/2 s^T H(q) s + 1/2 (a - pi)^T P^-1 (a - pi) per row, with the plant's H and the
    given true parameters (not the plant's own when they are given); a record whose telemetry
    rows do not match its states is refused."""
    rng = np.random.default_rng(SEED)
    gain = np.linspace(20.0, 80.0, 30)
    controller = SlidingAdaptive(planar, reference(3), adaptation_gain=gain)
    plant = load_puma("true")
    truth = plant.parameters() + rng.uniform(-0.1, 0.1, 30)
    q = rng.uniform(-1.0, 1.0, (4, 3))
    s = rng.uniform(-0.5, 0.5, (4, 3))
    estimate = truth + rng.uniform(-0.2, 0.2, (4, 30))
    result = SimpleNamespace(q=q, telemetry={"s": s, "parameter_estimate": estimate})
    expected = [
        0.5 * s[i] @ plant.mass_matrix(q[i]) @ s[i] + 0.5 * (estimate[i] - truth) @ ((estimate[i] - truth) / gain)
        for i in range(4)
    ]
    np.testing.assert_allclose(controller.lyapunov(result, plant, truth), expected, rtol=1e-12)
    own = controller.lyapunov(result, plant)
    assert np.abs(own - np.array(expected)).max() > 1e-6  # the given parameters were used
    short = SimpleNamespace(q=q[:3], telemetry=result.telemetry)
    short_estimate = SimpleNamespace(q=q, telemetry={"s": s, "parameter_estimate": estimate[:3]})
    for record in (short, short_estimate):
        with pytest.raises(InvalidInputError, match="^the run's telemetry has not one row per state"):
            controller.lyapunov(record, plant, truth)


def test_a_bound_of_python_numbers_is_read_as_float64(planar):
    """A bound function may return a list of ints: the law reads it as float64 (its telemetry
    too, the record's signals are float64)."""
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    as_ints = SlidingRobust(planar, reference(3), lambda q: [2, 1, 0], lam=8.0, eta=0.5)
    as_floats = SlidingRobust(planar, reference(3), lambda q: np.array([2.0, 1.0, 0.0]), lam=8.0, eta=0.5)
    torques = []
    for controller in (as_ints, as_floats):
        controller.reset(0.0, Measurement(0.0, q, v))
        torques.append(controller.update(0.01, Measurement(0.01, q, v)))
        assert controller.telemetry()["bound"].dtype == np.float64
    np.testing.assert_array_equal(torques[0], torques[1])
