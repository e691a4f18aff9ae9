"""Environment elements, at the element level (end-effector states made by hand): force
profiles, unilateral penalty walls, wall bodies (prescribed force, spring-damper), the applied
wrench and the Environment composite.

Sign convention under test: an element returns f_ext, the wrench on the end-effector in world
axes; a wall's normal n points out of the wall toward the robot; it pushes along +n only.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from puma_control.environment import (
    DEFAULT_CONTACT_STIFFNESS,
    AppliedWrench,
    Constant,
    EndEffectorState,
    Environment,
    EnvironmentElement,
    PenaltyWall,
    PrescribedForceWall,
    Ramp,
    SpringWall,
    Step,
    Steps,
    as_profile,
    critical_damping,
    penalty_force,
)
from puma_control.errors import InvalidInputError

# Identities that hold up to round-off of O(1)-O(1e4) quantities (forces of ~1e2 [N] built
# from a few products): relative 1e-12.
ROUND_OFF_RTOL = 1e-12
ROUND_OFF_ATOL = 1e-9  # [N], for values that should be zero or tiny
# Steady state of a wall body integrated with RK4 (dt = 1 ms): the slowest mode decays at
# ~70 [1/s], so after >= 3 s of settling the transient is below exp(-200); what is left is
# round-off. 1e-6 [N] against a 20 [N] force leaves a wide margin.
STEADY_FORCE_TOL = 1e-6
# Period from zero crossings (dt = 1e-4 s, linear interpolation of crossings, RK4 with
# omega dt ~ 3e-3): crossing errors ~1e-10 [s] over a ~2 [s] span; relative 1e-6 on the
# period is generous yet 100 times finer than the 1e-4-1e-2 frequency shifts we distinguish.
PERIOD_RTOL = 1e-6

SEED = 20240607
NORMALS = [np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, -1.0]), np.array([0.3, -0.5, 0.8])]


def ee_state(position, velocity=(0.0, 0.0, 0.0), rotation=None, angular_velocity=(0.0, 0.0, 0.0)):
    return EndEffectorState(
        position=np.asarray(position, dtype=float),
        velocity=np.asarray(velocity, dtype=float),
        rotation=np.eye(3) if rotation is None else np.asarray(rotation, dtype=float),
        angular_velocity=np.asarray(angular_velocity, dtype=float),
    )


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def rk4(derivative, y0, t0, t1, dt):
    """Fixed-step RK4 of y' = derivative(t, y); returns the times and the states."""
    steps = int(round((t1 - t0) / dt))
    ts = t0 + dt * np.arange(steps + 1)
    ys = np.empty((steps + 1, len(y0)))
    ys[0] = y0
    y = np.array(y0, dtype=float)
    for k in range(steps):
        t = ts[k]
        k1 = derivative(t, y)
        k2 = derivative(t + dt / 2, y + dt / 2 * k1)
        k3 = derivative(t + dt / 2, y + dt / 2 * k2)
        k4 = derivative(t + dt, y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ys[k + 1] = y
    return ts, ys


def wall_derivative(wall, ee):
    def derivative(t, state):
        return wall.evaluate(t, ee, state)[1]

    return derivative


# Wall factories: (element, state) for a wall whose plane passes through `point` at the
# given state (bodies get a random state, with `point` shifted back so that the plane is there).
def make_fixed(point, normal, rng):
    return PenaltyWall(point, normal, stiffness=2.0e4, damping=300.0), np.zeros(0)


def make_pushing(point, normal, rng):
    s, s_dot = rng.uniform(-0.05, 0.05), rng.uniform(-0.5, 0.5)
    n = normal / np.linalg.norm(normal)
    wall = PrescribedForceWall(point - s * n, normal, Ramp(0.0, 1.0, 0.0, 20.0), stiffness=2.0e4, damping=300.0)
    return wall, np.array([s, s_dot])


def make_spring(point, normal, rng):
    s, s_dot = rng.uniform(-0.05, 0.05), rng.uniform(-0.5, 0.5)
    n = normal / np.linalg.norm(normal)
    wall = SpringWall(point - s * n, normal, stiffness=2.0e4, damping=300.0, ground_stiffness=500.0)
    return wall, np.array([s, s_dot])


WALL_FACTORIES = [make_fixed, make_pushing, make_spring]
WALL_IDS = ["fixed", "prescribed_force", "spring"]


def wall_speed(state):
    return float(state[1]) if state.size else 0.0


# ----------------------------------------------------------------------------------------
# Profiles
# ----------------------------------------------------------------------------------------


def test_constant_scalar_and_vector():
    assert Constant(3.5)(-10.0) == 3.5 and isinstance(Constant(3.5)(0.0), float)
    profile = Constant([1.0, 2.0, 3.0])
    assert profile.shape == (3,)
    value = profile(7.0)
    np.testing.assert_array_equal(value, [1.0, 2.0, 3.0])
    value[0] = 99.0  # a fresh array: modifying it does not change the profile
    np.testing.assert_array_equal(profile(7.0), [1.0, 2.0, 3.0])


def test_ramp_at_and_around_breakpoints():
    ramp = Ramp(2.0, 6.0, 0.0, 20.0)
    eps = 1e-9
    assert ramp(-100.0) == 0.0 and ramp(2.0 - eps) == 0.0 and ramp(2.0) == 0.0
    assert ramp(2.0 + eps) == pytest.approx(5.0 * eps, abs=1e-12) and ramp(2.0 + eps) > 0.0
    assert ramp(4.0) == pytest.approx(10.0, rel=ROUND_OFF_RTOL)
    assert ramp(6.0 - eps) == pytest.approx(20.0 - 5.0 * eps, abs=1e-12) and ramp(6.0 - eps) < 20.0
    assert ramp(6.0) == 20.0 and ramp(6.0 + eps) == 20.0 and ramp(1e6) == 20.0
    assert isinstance(ramp(4.0), float)
    falling = Ramp(1.0, 2.0, 5.0, -5.0)
    assert falling(0.0) == 5.0 and falling(1.5) == pytest.approx(0.0, abs=1e-15) and falling(3.0) == -5.0


def test_ramp_vector_broadcasts_a_number():
    ramp = Ramp(2.0, 6.0, 0.0, [20.0, 0.0, -4.0])
    assert ramp.shape == (3,)
    np.testing.assert_allclose(ramp(4.0), [10.0, 0.0, -2.0], rtol=ROUND_OFF_RTOL)
    np.testing.assert_array_equal(ramp(0.0), [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(ramp(10.0), [20.0, 0.0, -4.0])


def test_step_is_right_continuous():
    step = Step(1.5, 2.0, 7.0)
    assert step(-1.0) == 2.0 and step(np.nextafter(1.5, 0.0)) == 2.0
    assert step(1.5) == 7.0 and step(1.5 + 1e-12) == 7.0 and step(100.0) == 7.0
    vector = Step(1.0, 0.0, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    np.testing.assert_array_equal(vector(0.999), np.zeros(6))
    np.testing.assert_array_equal(vector(1.0), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0])


def test_steps_piecewise_constant():
    steps = Steps([2.0, 6.0, 10.0], [25.0, 10.0, 0.0], initial=-1.0)
    expected = {0.0: -1.0, 1.999: -1.0, 2.0: 25.0, 5.999: 25.0, 6.0: 10.0, 9.999: 10.0, 10.0: 0.0, 50.0: 0.0}
    for t, value in expected.items():
        assert steps(t) == value, t
    assert Steps([1.0], [3.0])(0.0) == 0.0  # default initial value
    vector = Steps([1.0, 2.0], [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])  # number initial broadcast
    np.testing.assert_array_equal(vector(0.0), np.zeros(3))
    np.testing.assert_array_equal(vector(1.5), [1.0, 0.0, 0.0])
    np.testing.assert_array_equal(vector(2.5), [0.0, 2.0, 0.0])


@pytest.mark.parametrize(
    "profile",
    [
        Constant(4.0),
        Constant([1.0, -2.0, 3.0]),
        Ramp(1.0, 3.0, -2.0, 8.0),
        Ramp(1.0, 3.0, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0], 1.0),
        Step(2.0, 1.0, -1.0),
        Steps([0.5, 1.0, 2.5], [1.0, 2.0, 3.0]),
        Steps([0.5, 1.0], [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], initial=[7.0, 8.0, 9.0]),
    ],
)
def test_sample_matches_calls(profile):
    rng = np.random.default_rng(SEED)
    times = np.concatenate([rng.uniform(-1.0, 4.0, 50), [0.5, 1.0, 2.0, 2.5, 3.0]])
    sampled = profile.sample(times)
    assert sampled.shape == (times.size, *profile.shape)
    np.testing.assert_allclose(sampled, np.array([profile(t) for t in times]), rtol=ROUND_OFF_RTOL, atol=1e-14)


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: Ramp(6.0, 2.0, 0.0, 20.0), "t_end must be after t_start"),
        (lambda: Ramp(2.0, 2.0, 0.0, 20.0), "use Step"),
        (lambda: Ramp(np.nan, 2.0, 0.0, 20.0), r"t_start \[s\] must be finite"),
        (lambda: Ramp(0.0, 1.0, [0.0, 0.0, 0.0], [1.0] * 6), "same shape"),
        (lambda: Ramp(0.0, 1.0, 0.0, np.inf), "NaN or inf"),
        (lambda: Step("soon", 0.0, 1.0), r"t_step \[s\] must be a number"),
        (lambda: Step(1.0, np.zeros((2, 3)), 1.0), "1-D array"),
        (lambda: Steps([2.0, 1.0], [1.0, 2.0]), "strictly increasing"),
        (lambda: Steps([1.0, 1.0], [1.0, 2.0]), "strictly increasing"),
        (lambda: Steps([1.0, 2.0], [1.0]), "one per switching time"),
        (lambda: Steps([], []), "non-empty"),
        (lambda: Steps([1.0, np.inf], [1.0, 2.0]), "NaN or inf"),
        (lambda: Steps([1.0], [[1.0, 2.0, 3.0]], initial=[0.0] * 6), "same shape"),
        (lambda: Constant("twenty"), "number or a 1-D"),
        (lambda: Constant([]), "non-empty"),
    ],
)
def test_profile_validation(build, match):
    with pytest.raises(InvalidInputError, match=match):
        build()


def test_as_profile():
    assert as_profile(5.0, "f", shapes=((),))(3.0) == 5.0
    ramp = Ramp(0.0, 1.0, 0.0, 1.0)
    assert as_profile(ramp, "f") is ramp

    def custom(t):
        return 2.0 * t

    assert as_profile(custom, "f") is custom
    with pytest.raises(InvalidInputError, match="f must give a number, got shape \\(3,\\)"):
        as_profile([1.0, 2.0, 3.0], "f", shapes=((),))
    with pytest.raises(InvalidInputError, match="shape \\(3,\\) or shape \\(6,\\), got a number"):
        as_profile(ramp, "w", shapes=((3,), (6,)))


# ----------------------------------------------------------------------------------------
# Penalty walls: unilateral, along +n, k * depth at rest
# ----------------------------------------------------------------------------------------


def test_penalty_force_law():
    assert penalty_force(0.0, 10.0, 1e4, 100.0) == 0.0  # touching is not penetrating
    assert penalty_force(-1e-3, 10.0, 1e4, 100.0) == 0.0
    assert penalty_force(1e-3, 0.0, 1e4, 100.0) == pytest.approx(10.0, rel=ROUND_OFF_RTOL)
    assert penalty_force(1e-3, 0.05, 1e4, 100.0) == pytest.approx(15.0, rel=ROUND_OFF_RTOL)
    assert penalty_force(1e-3, -0.2, 1e4, 100.0) == 0.0  # the damper does not pull


@pytest.mark.parametrize("factory", WALL_FACTORIES, ids=WALL_IDS)
def test_no_force_on_the_free_side(factory):
    rng = np.random.default_rng(SEED)
    for normal in NORMALS:
        n = normal / np.linalg.norm(normal)
        for _ in range(50):
            point = rng.uniform(-1.0, 1.0, 3)
            wall, state = factory(point, normal, rng)
            gap = rng.uniform(1e-6, 0.5)
            tangent = np.cross(n, rng.normal(size=3))
            ee = ee_state(point + gap * n + tangent, velocity=rng.uniform(-3.0, 3.0, 3))
            wrench, _ = wall.evaluate(0.5, ee, state)
            np.testing.assert_array_equal(wrench, np.zeros(6))
            log = wall.log(0.5, ee, state)
            assert log["in_contact"] == 0.0 and log["force"] == 0.0
            assert log["depth"] == pytest.approx(-gap, abs=1e-12)


@pytest.mark.parametrize("factory", WALL_FACTORIES, ids=WALL_IDS)
def test_never_pulls_when_separating_fast(factory):
    rng = np.random.default_rng(SEED + 1)
    clamped = 0
    for normal in NORMALS:
        n = normal / np.linalg.norm(normal)
        for _ in range(100):
            point = rng.uniform(-1.0, 1.0, 3)
            wall, state = factory(point, normal, rng)
            depth = rng.uniform(1e-5, 5e-3)
            leaving = rng.uniform(0.0, 20.0)  # speed of the end-effector out of the wall, [m/s]
            velocity = (wall_speed(state) + leaving) * n + np.cross(n, rng.normal(size=3))
            ee = ee_state(point - depth * n, velocity=velocity)
            wrench, _ = wall.evaluate(0.5, ee, state)
            along = float(wrench[:3] @ n)
            assert along >= 0.0
            np.testing.assert_allclose(wrench[:3], along * n, atol=ROUND_OFF_ATOL)  # no tangential part
            np.testing.assert_array_equal(wrench[3:], np.zeros(3))
            expected = max(0.0, wall.stiffness * depth - wall.damping * leaving)
            assert along == pytest.approx(expected, rel=1e-9, abs=ROUND_OFF_ATOL)
            assert wall.log(0.5, ee, state)["in_contact"] == 1.0
            clamped += expected == 0.0
    assert clamped > 50  # the case that matters (the damper would pull) did occur


@pytest.mark.parametrize("factory", WALL_FACTORIES, ids=WALL_IDS)
def test_pushes_along_the_normal_when_pressing(factory):
    rng = np.random.default_rng(SEED + 2)
    for normal in NORMALS:
        n = normal / np.linalg.norm(normal)
        for _ in range(50):
            point = rng.uniform(-1.0, 1.0, 3)
            wall, state = factory(point, normal, rng)
            depth = rng.uniform(1e-5, 5e-3)
            entering = rng.uniform(0.0, 1.0)
            velocity = (wall_speed(state) - entering) * n + np.cross(n, rng.normal(size=3))
            ee = ee_state(point - depth * n, velocity=velocity)
            wrench, _ = wall.evaluate(0.5, ee, state)
            expected = wall.stiffness * depth + wall.damping * entering
            np.testing.assert_allclose(wrench[:3], expected * n, rtol=1e-9, atol=ROUND_OFF_ATOL)
            assert wall.log(0.5, ee, state)["force"] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("factory", WALL_FACTORIES, ids=WALL_IDS)
def test_static_penetration_gives_stiffness_times_depth(factory):
    rng = np.random.default_rng(SEED + 3)
    for normal in NORMALS:
        n = normal / np.linalg.norm(normal)
        point = rng.uniform(-1.0, 1.0, 3)
        wall, state = factory(point, normal, rng)
        if state.size:
            state[1] = 0.0  # the wall at rest as well
        for depth in (1e-4, 1e-3, 2.5e-3):
            wrench, _ = wall.evaluate(0.0, ee_state(point - depth * n), state)
            np.testing.assert_allclose(wrench[:3], wall.stiffness * depth * n, rtol=1e-9)
            log = wall.log(0.0, ee_state(point - depth * n), state)
            assert log["depth"] == pytest.approx(depth, rel=1e-9)


def test_static_penetration_exact_on_an_axis():
    """Axis-aligned plane through the origin: the depth is exactly d, the force exactly k d."""
    ee = ee_state([0.25, -0.5, -3e-3])
    for wall, state in (
        (PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], damping=300.0), np.zeros(0)),
        (PrescribedForceWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 7.0), np.zeros(2)),
        (SpringWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), np.zeros(2)),
    ):
        wrench, _ = wall.evaluate(0.0, ee, state)
        assert wrench[2] == wall.stiffness * 3e-3
        assert wrench[0] == 0.0 and wrench[1] == 0.0 and not wrench[3:].any()


def test_a_moving_wall_drives_the_depth_rate():
    """A still end-effector and a wall coming at it at s_dot: force k delta + c s_dot."""
    wall = PrescribedForceWall([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0)
    ee = ee_state([0.0, -1e-3, 0.0])
    wrench, _ = wall.evaluate(0.0, ee, np.array([0.0, 0.1]))
    expected = wall.stiffness * 1e-3 + wall.damping * 0.1
    np.testing.assert_allclose(wrench, [0.0, expected, 0.0, 0.0, 0.0, 0.0], rtol=ROUND_OFF_RTOL)
    # Moving away as fast as the end-effector follows: only the spring acts.
    ee = ee_state([0.0, -1e-3, 0.0], velocity=[0.0, 0.3, 0.0])
    wrench, _ = wall.evaluate(0.0, ee, np.array([0.0, 0.3]))
    assert wrench[1] == pytest.approx(wall.stiffness * 1e-3, rel=ROUND_OFF_RTOL)


def test_defaults_and_normalised_normal():
    wall = PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 2.0], ee_mass=13.42)
    np.testing.assert_array_equal(wall.normal, [0.0, 0.0, 1.0])
    assert wall.stiffness == DEFAULT_CONTACT_STIFFNESS
    assert wall.damping == pytest.approx(2.0 * math.sqrt(DEFAULT_CONTACT_STIFFNESS * 13.42))  # ~733 N s/m
    body = SpringWall([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], mass=2.0)
    assert body.damping == pytest.approx(critical_damping(DEFAULT_CONTACT_STIFFNESS, 2.0))
    assert PrescribedForceWall([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 5.0, damping=0.0).damping == 0.0
    for element in (wall, body):
        assert element.contact is True
    assert wall.state_size == 0 and body.state_size == 2
    np.testing.assert_array_equal(body.initial_state(), [0.0, 0.0])


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), "ee_mass"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], ee_mass=0.0), "ee_mass"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], ee_mass=1.0), "normal must be a non-zero"),
        (lambda: PenaltyWall([0.0, 0.0], [0.0, 0.0, 1.0], ee_mass=1.0), "point must have shape"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], stiffness=-1.0, ee_mass=1.0), "stiffness"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], damping=-1.0), "damping"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], name="a.b", ee_mass=1.0), "name"),
        (lambda: SpringWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], mass=0.0), "mass"),
        (lambda: SpringWall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], ground_stiffness=-5.0), "ground_stiffness"),
        (lambda: PrescribedForceWall([0, 0, 0], [0, 0, 1], 1.0, ground_damping=np.nan), "ground_damping"),
        (lambda: PrescribedForceWall([0, 0, 0], [0, 0, 1], [1.0, 2.0, 3.0]), "force_profile must give a number"),
    ],
)
def test_wall_validation(build, match):
    with pytest.raises(InvalidInputError, match=match):
        build()


# ----------------------------------------------------------------------------------------
# Wall bodies
# ----------------------------------------------------------------------------------------


def test_wall_body_equations_of_motion():
    rng = np.random.default_rng(SEED + 4)
    n = np.array([0.0, -1.0, 0.0])
    push = PrescribedForceWall([0.0, 0.0, 0.0], n, Ramp(0.0, 2.0, 0.0, 30.0), mass=2.0, ground_damping=7.0)
    spring = SpringWall([0.0, 0.0, 0.0], n, mass=2.0, ground_stiffness=800.0, ground_damping=7.0)
    for _ in range(100):
        t = rng.uniform(0.0, 3.0)
        state = np.array([rng.uniform(-0.01, 0.01), rng.uniform(-0.5, 0.5)])
        ee = ee_state([0.0, rng.uniform(-0.01, 0.01), 0.0], velocity=rng.uniform(-0.5, 0.5, 3))
        wrench, derivative = push.evaluate(t, ee, state)
        f_c = float(wrench[:3] @ n)
        assert derivative[0] == state[1]
        expected = (min(t / 2.0, 1.0) * 30.0 - f_c - 7.0 * state[1]) / 2.0
        assert derivative[1] == pytest.approx(expected, rel=1e-12, abs=1e-12)
        wrench, derivative = spring.evaluate(t, ee, state)
        f_c = float(wrench[:3] @ n)
        expected = (-800.0 * state[0] - 7.0 * state[1] - f_c) / 2.0
        assert derivative[0] == state[1] and derivative[1] == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_prescribed_force_wall_delivers_a_ramp():
    """The impedance study's wall (0 -> 20 N over 2-6 s) against a held end-effector that
    it touches at the start. Mid-ramp the wall creeps at s_dot = F'/k and its slide damping
    takes b s_dot of the force (an exact particular solution, which RK4 integrates exactly);
    at rest it delivers F."""
    normal = np.array([-1.0, 0.0, 0.0])
    profile = Ramp(2.0, 6.0, 0.0, 20.0)
    wall = PrescribedForceWall([0.5, 0.1, 0.3], normal, profile)
    ee = ee_state([0.5, 0.1, 0.3])
    ts, states = rk4(wall_derivative(wall, ee), wall.initial_state(), 0.0, 10.0, 1e-3)

    def force(k):
        return wall.log(ts[k], ee, states[k])["force"]

    k_mid = int(round(5.0 / 1e-3))
    lag = wall.ground_damping * (20.0 / 4.0) / wall.stiffness
    assert force(k_mid) == pytest.approx(profile(5.0) - lag, abs=STEADY_FORCE_TOL)
    assert force(len(ts) - 1) == pytest.approx(20.0, abs=STEADY_FORCE_TOL)
    assert states[-1, 0] == pytest.approx(20.0 / wall.stiffness, rel=1e-6)  # pressed 2 mm in
    assert force(int(round(1.9 / 1e-3))) == 0.0  # nothing before the ramp


def test_prescribed_force_wall_delivers_a_step_across_a_gap():
    """The wall starts 5 mm from the end-effector, is pushed with 20 N from 0.5 s, hits it,
    and settles pressing with 20 N; the contact never pulls on the way."""
    normal = np.array([0.0, 0.0, 1.0])
    wall = PrescribedForceWall([0.0, 0.0, -5e-3], normal, Step(0.5, 0.0, 20.0), name="floor")
    ee = ee_state([0.0, 0.0, 0.0])
    ts, states = rk4(wall_derivative(wall, ee), wall.initial_state(), 0.0, 4.0, 1e-3)
    forces = np.array([wall.log(t, ee, s)["force"] for t, s in zip(ts, states, strict=False)])
    assert np.all(forces >= 0.0)
    assert forces[: int(0.5 / 1e-3)].max() == 0.0
    assert forces.max() > 20.0  # it did strike the end-effector
    assert forces[-1] == pytest.approx(20.0, abs=STEADY_FORCE_TOL)
    log = wall.log(ts[-1], ee, states[-1])
    assert log["in_contact"] == 1.0 and log["applied_force"] == 20.0
    assert log["velocity"] == pytest.approx(0.0, abs=1e-9)


def crossing_period(ts, signal):
    """Mean period from the linearly interpolated zero crossings (two per period)."""
    index = np.flatnonzero(np.sign(signal[:-1]) * np.sign(signal[1:]) < 0)
    crossings = ts[index] - signal[index] * (ts[index + 1] - ts[index]) / (signal[index + 1] - signal[index])
    return 2.0 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.2])
def test_spring_wall_rings_at_its_natural_frequency(zeta):
    """Struck (initial velocity), with the end-effector far away: free oscillation at
    omega_n sqrt(1 - zeta^2)."""
    mass, k_ground = 1.5, 1.2e3
    b_ground = 2.0 * zeta * math.sqrt(k_ground * mass)
    normal = np.array([1.0, 0.0, 0.0])
    wall = SpringWall([0.0, 0.0, 0.0], normal, mass=mass, ground_stiffness=k_ground, ground_damping=b_ground)
    assert wall.natural_frequency == pytest.approx(math.sqrt(k_ground / mass), rel=ROUND_OFF_RTOL)
    assert wall.damping_ratio == pytest.approx(zeta, rel=ROUND_OFF_RTOL)
    ee = ee_state([1.0, 0.0, 0.0])  # 1 m away; amplitude 0.1 / 28 ~ 3.5 mm
    ts, states = rk4(wall_derivative(wall, ee), np.array([0.0, 0.1]), 0.0, 1.5, 1e-4)
    assert np.abs(states[:, 0]).max() < 0.01  # never reached the end-effector
    measured = crossing_period(ts, states[:, 0])
    damped = 2.0 * math.pi / (wall.natural_frequency * math.sqrt(1.0 - zeta**2))
    assert measured == pytest.approx(damped, rel=PERIOD_RTOL)
    if zeta > 0.0:  # the check tells the damped period from the undamped one
        assert abs(measured - 2.0 * math.pi / wall.natural_frequency) > 10 * PERIOD_RTOL * damped


def test_spring_wall_pressed_is_two_springs_in_series():
    normal = np.array([0.0, 0.0, 1.0])
    wall = SpringWall([0.0, 0.0, 0.0], normal, ground_stiffness=1.0e3, ground_damping=10.0)
    depth0 = 2e-3  # the held end-effector 2 mm below the rest plane
    ee = ee_state([0.0, 0.0, -depth0])
    ts, states = rk4(wall_derivative(wall, ee), wall.initial_state(), 0.0, 3.0, 1e-3)
    k, k_g = wall.stiffness, wall.ground_stiffness
    expected = k * k_g / (k + k_g) * depth0
    log = wall.log(ts[-1], ee, states[-1])
    assert log["force"] == pytest.approx(expected, abs=STEADY_FORCE_TOL)
    assert log["offset"] == pytest.approx(-expected / k_g, abs=STEADY_FORCE_TOL / k_g)


# ----------------------------------------------------------------------------------------
# Applied wrench
# ----------------------------------------------------------------------------------------


def test_applied_wrench_in_the_ee_frame_is_rotated():
    rng = np.random.default_rng(SEED + 5)
    for _ in range(20):
        rotation = random_rotation(rng)
        value = rng.uniform(-200.0, 200.0, 6)
        ee = ee_state(rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), rotation, rng.uniform(-1, 1, 3))
        wrench, derivative = AppliedWrench(value, frame="ee").evaluate(0.0, ee, np.zeros(0))
        np.testing.assert_allclose(wrench[:3], rotation @ value[:3], rtol=ROUND_OFF_RTOL, atol=ROUND_OFF_ATOL)
        np.testing.assert_allclose(wrench[3:], rotation @ value[3:], rtol=ROUND_OFF_RTOL, atol=ROUND_OFF_ATOL)
        assert derivative.shape == (0,)
        world, _ = AppliedWrench(value, frame="world").evaluate(0.0, ee, np.zeros(0))
        np.testing.assert_array_equal(world, value)  # world axes ignore the rotation
        # The robust study's disturbance: 150 N along each end-effector axis, no torque.
        study = AppliedWrench([150.0, 150.0, 150.0], frame="ee").evaluate(0.0, ee, np.zeros(0))[0]
        np.testing.assert_allclose(study[:3], rotation.sum(axis=1) * 150.0, rtol=ROUND_OFF_RTOL)
        np.testing.assert_array_equal(study[3:], np.zeros(3))


def test_applied_wrench_identity_rotation_equals_world():
    rng = np.random.default_rng(SEED + 6)
    value = rng.uniform(-50.0, 50.0, 6)
    ee = ee_state([0.2, 0.0, 0.5])
    in_ee = AppliedWrench(value, frame="ee").evaluate(1.0, ee, np.zeros(0))[0]
    in_world = AppliedWrench(value, frame="world").evaluate(1.0, ee, np.zeros(0))[0]
    np.testing.assert_array_equal(in_ee, in_world)


def test_applied_wrench_follows_its_profile_and_is_not_a_contact():
    disturbance = AppliedWrench(Ramp(1.0, 2.0, 0.0, [0.0, 0.0, -40.0]), frame="world", name="push")
    assert disturbance.contact is False and disturbance.state_size == 0
    ee = ee_state([0.0, 0.0, 0.0])
    np.testing.assert_allclose(disturbance.evaluate(1.5, ee, np.zeros(0))[0], [0, 0, -20.0, 0, 0, 0])
    log = disturbance.log(1.5, ee, np.zeros(0))
    assert set(log) == {"force", "torque"} and log["force"].shape == (3,) and log["torque"].shape == (3,)
    np.testing.assert_allclose(log["force"], [0.0, 0.0, -20.0])
    assert AppliedWrench([1.0, 2.0, 3.0], contact=True).contact is True


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: AppliedWrench([1.0, 2.0, 3.0], frame="tool"), "frame is .tool.; use one of"),
        (lambda: AppliedWrench(150.0), "profile_or_constant must give shape"),
        (lambda: AppliedWrench([1.0, 2.0, 3.0, 4.0]), "profile_or_constant must give shape"),
        (lambda: AppliedWrench(Ramp(0.0, 1.0, 0.0, 5.0)), "got a number"),
        (lambda: AppliedWrench([1.0, 2.0, 3.0], name=""), "name"),
    ],
)
def test_applied_wrench_validation(build, match):
    with pytest.raises(InvalidInputError, match=match):
        build()


def test_applied_wrench_checks_a_callable_when_called():
    disturbance = AppliedWrench(lambda t: np.array([t, 0.0]))
    with pytest.raises(InvalidInputError, match="got shape \\(2,\\) at t=0.5"):
        disturbance.evaluate(0.5, ee_state([0.0, 0.0, 0.0]), np.zeros(0))


# ----------------------------------------------------------------------------------------
# Environment composite
# ----------------------------------------------------------------------------------------


def test_elements_follow_the_protocol():
    for element in (
        PenaltyWall([0, 0, 0], [0, 0, 1], ee_mass=1.0),
        PrescribedForceWall([0, 0, 0], [0, 0, 1], 1.0),
        SpringWall([0, 0, 0], [0, 0, 1]),
        AppliedWrench([0.0, 0.0, 1.0]),
    ):
        assert isinstance(element, EnvironmentElement)


def test_environment_sums_separates_stacks_and_prefixes():
    rng = np.random.default_rng(SEED + 7)
    fixed = PenaltyWall([0.0, 0.0, 1e-3], [0.0, 0.0, 1.0], name="floor", ee_mass=13.42)  # 1 mm deep
    pushing = PrescribedForceWall([2e-3, 0.0, 0.0], [-1.0, 0.0, 0.0], Constant(20.0), name="pusher")
    disturbance = AppliedWrench([10.0, -20.0, 30.0, 1.0, 2.0, 3.0], frame="ee")
    spring = SpringWall([0.0, 1e-3, 0.0], [0.0, -1.0, 0.0], name="spring")
    elements = [fixed, pushing, disturbance, spring]
    environment = Environment(elements)
    assert environment.state_size == 4
    np.testing.assert_array_equal(environment.initial_state(), np.zeros(4))

    ee = ee_state([0.0, 0.0, 0.0], rng.uniform(-0.005, 0.005, 3), random_rotation(rng))
    # pusher [s, s_dot], spring [s, s_dot]: both planes moved to 1 mm past the end-effector
    state = np.array([3e-3, 0.01, 2e-3, -0.01])
    total, contact, derivative = environment.evaluate(1.0, ee, state)

    parts = {
        "floor": fixed.evaluate(1.0, ee, state[0:0]),
        "pusher": pushing.evaluate(1.0, ee, state[0:2]),
        "disturbance": disturbance.evaluate(1.0, ee, state[2:2]),
        "spring": spring.evaluate(1.0, ee, state[2:4]),
    }
    assert all(np.any(wrench != 0.0) for wrench, _ in parts.values())  # every element acts
    np.testing.assert_allclose(total, sum(w for w, _ in parts.values()), rtol=ROUND_OFF_RTOL)
    np.testing.assert_allclose(contact, total - parts["disturbance"][0], rtol=ROUND_OFF_RTOL, atol=ROUND_OFF_ATOL)
    np.testing.assert_array_equal(derivative, np.concatenate([parts["pusher"][1], parts["spring"][1]]))

    log = environment.log(1.0, ee, state)
    assert set(log) == {
        "floor.offset", "floor.depth", "floor.force", "floor.in_contact",
        "pusher.offset", "pusher.velocity", "pusher.depth", "pusher.force", "pusher.in_contact",
        "pusher.applied_force",
        "disturbance.force", "disturbance.torque",
        "spring.offset", "spring.velocity", "spring.depth", "spring.force", "spring.in_contact",
    }  # fmt: skip
    assert log["pusher.offset"] == 3e-3 and log["spring.velocity"] == -0.01
    assert log["floor.force"] == pytest.approx(DEFAULT_CONTACT_STIFFNESS * 1e-3 - fixed.damping * ee.velocity[2])
    assert log["disturbance.force"] == pytest.approx(ee.rotation @ [10.0, -20.0, 30.0])


def test_environment_rejects_duplicate_names():
    with pytest.raises(InvalidInputError, match="unique"):
        Environment([PenaltyWall([0, 0, 0], [0, 0, 1], damping=1.0), PenaltyWall([1, 0, 0], [1, 0, 0], damping=1.0)])


def test_critical_damping_is_two_sqrt_k_m_and_zero_without_a_spring():
    """c = 2 sqrt(k m) by hand; a zero stiffness is allowed (no spring, no damping)."""
    from puma_control.environment.penalty import critical_damping

    assert critical_damping(400.0, 4.0) == pytest.approx(80.0, rel=1e-15)
    assert critical_damping(0.0, 4.0) == 0.0


@pytest.mark.parametrize(
    ("stiffness", "mass", "name"), [(-1.0, 4.0, "stiffness must be"), (400.0, 0.0, "mass must be")]
)
def test_critical_damping_names_the_bad_argument(stiffness, mass, name):
    from puma_control.environment.penalty import critical_damping

    with pytest.raises(InvalidInputError, match=name):
        critical_damping(stiffness, mass)


def test_unit_normal_is_a_read_only_unit_vector_down_to_the_zero_threshold():
    """A length of exactly 1e-12 is still a direction; below it the error names the normal."""
    from puma_control.environment.penalty import unit_normal

    n = unit_normal([0.0, 3.0, 4.0])
    np.testing.assert_allclose(n, [0.0, 0.6, 0.8], rtol=0, atol=1e-16)
    assert not n.flags.writeable
    np.testing.assert_array_equal(unit_normal([1e-12, 0.0, 0.0]), [1.0, 0.0, 0.0])
    with pytest.raises(InvalidInputError, match="normal must be a non-zero vector"):
        unit_normal([1e-13, 0.0, 0.0])
    with pytest.raises(InvalidInputError, match="normal"):
        unit_normal([1.0, 0.0])
