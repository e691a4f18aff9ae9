"""Tests of puma_control.trajectories: derivatives, boundary values, continuity, hold, input
checks."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from puma_control.errors import InvalidInputError
from puma_control.trajectories import (
    Constant,
    MinimumJerk,
    Quintic,
    QuinticViaPoints,
    Sinusoid,
    Sum,
    Trajectory,
    TrajectoryPoint,
    via_point_derivatives,
)

SEEDS = [0, 1, 2]

FD_STEP = 1e-5
"""Central finite-difference step in [s]. The truncation error is h^2/6 times the next
derivative (at most ~1e4 for the random trajectories below, so ~2e-7) and the rounding error
about 1e-16 |x| / h ~ 1e-11: both far below FD_TOL."""
FD_TOL = 1e-6
"""Absolute and relative tolerance between analytic and finite-difference derivatives; a wrong
coefficient gives errors of order 1."""
EVAL_TOL = 1e-12
"""Rounding differences between the scalar and the vectorised code paths (different summation
order in the matrix products), and between closed forms and polynomial evaluation."""
BOUNDARY_TOL = 1e-9
"""Boundary values at the end of a segment: evaluating the monomial basis at tau = T cancels
terms up to ~1e4 in size, so rounding reaches ~1e-12; a wrong boundary condition is O(1)."""
CONTINUITY_EPS = 1e-10
"""Offset in [s] on either side of a via point for left and right limits."""
CONTINUITY_TOL = 1e-6
"""Change allowed across 2 CONTINUITY_EPS: the next derivative times 2e-10 [s], below 1e-6 while
the jerk stays below 5e3 (segments >= 0.5 s, values in [-2, 2] keep it below ~1e3); a jump from
mismatched segments is O(0.1) or more."""


# ---------------------------------------------------------------------------------------------
# Random trajectories: each factory returns (trajectory, (a, b)) where (a, b) is an interval on
# which the trajectory is smooth (no hold boundary with a velocity jump inside).


def make_constant(rng: np.random.Generator) -> tuple[Trajectory, tuple[float, float]]:
    return Constant(rng.uniform(-1, 1, 4)), (-1.0, 1.0)


def make_quintic(rng: np.random.Generator) -> tuple[Trajectory, tuple[float, float]]:
    n, t0, T = 3, rng.uniform(-1, 1), rng.uniform(0.5, 3.0)
    traj = Quintic(
        rng.uniform(-1, 1, n),
        rng.uniform(-1, 1, n),
        T,
        t_start=t0,
        start_velocity=rng.uniform(-1, 1, n),
        goal_velocity=rng.uniform(-1, 1, n),
        start_acceleration=rng.uniform(-2, 2, n),
        goal_acceleration=rng.uniform(-2, 2, n),
    )
    return traj, (t0, t0 + T)


def make_minimum_jerk(rng: np.random.Generator) -> tuple[Trajectory, tuple[float, float]]:
    t0, T = rng.uniform(-1, 1), rng.uniform(0.5, 3.0)
    traj = MinimumJerk(rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6), T, t_start=t0)
    # Rest to rest: C2 across the hold boundaries as well.
    return traj, (t0 - 1.0, t0 + T + 1.0)


def random_via_times(rng: np.random.Generator, m: int) -> np.ndarray:
    return rng.uniform(-1, 1) + np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, m - 1))])


def make_via_points(rng: np.random.Generator) -> tuple[Trajectory, tuple[float, float]]:
    times = random_via_times(rng, 6)
    traj = QuinticViaPoints(times, rng.uniform(-1, 1, (6, 3)))
    return traj, (times[0] - 1.0, times[-1] + 1.0)


def make_via_points_given_derivatives(
    rng: np.random.Generator,
) -> tuple[Trajectory, tuple[float, float]]:
    times = random_via_times(rng, 5)
    traj = QuinticViaPoints(
        times,
        rng.uniform(-1, 1, (5, 2)),
        velocities=rng.uniform(-1, 1, (5, 2)),
        accelerations=rng.uniform(-2, 2, (5, 2)),
    )
    return traj, (times[0], times[-1])


def make_sinusoid(rng: np.random.Generator) -> tuple[Trajectory, tuple[float, float]]:
    n, t0, T = 3, rng.uniform(-1, 1), rng.uniform(1.0, 4.0)
    traj = Sinusoid(
        rng.uniform(-1, 1, n),
        rng.uniform(-1, 1, n),
        rng.uniform(0.1, 1.5, n),
        rng.uniform(-math.pi, math.pi, n),
        t_start=t0,
        duration=T,
    )
    return traj, (t0, t0 + T)


def make_sum(rng: np.random.Generator) -> tuple[Trajectory, tuple[float, float]]:
    motion, _ = make_minimum_jerk(rng)
    wave = Sinusoid(np.zeros(6), 0.1, 0.5, t_start=motion.t_start, duration=motion.duration)
    return Sum(motion, wave, Constant(rng.uniform(-1, 1, 6))), (motion.t_start, motion.t_end)


FACTORIES: dict[str, Callable[[np.random.Generator], tuple[Trajectory, tuple[float, float]]]] = {
    "constant": make_constant,
    "quintic": make_quintic,
    "minimum_jerk": make_minimum_jerk,
    "via_points": make_via_points,
    "via_points_given_derivatives": make_via_points_given_derivatives,
    "sinusoid": make_sinusoid,
    "sum": make_sum,
}


@pytest.fixture(params=list(FACTORIES))
def factory(request: pytest.FixtureRequest):
    return FACTORIES[request.param]


def interior_times(rng: np.random.Generator, interval: tuple[float, float], count: int = 20):
    a, b = interval
    margin = 10 * FD_STEP
    return rng.uniform(a + margin, b - margin, count)


# ---------------------------------------------------------------------------------------------
# Properties common to every trajectory


@pytest.mark.parametrize("seed", SEEDS)
def test_velocity_is_derivative_of_position(factory, seed: int) -> None:
    rng = np.random.default_rng(seed)
    traj, interval = factory(rng)
    for t in interior_times(rng, interval):
        fd = (traj.evaluate(t + FD_STEP).position - traj.evaluate(t - FD_STEP).position) / (2 * FD_STEP)
        np.testing.assert_allclose(traj.evaluate(t).velocity, fd, rtol=FD_TOL, atol=FD_TOL)


@pytest.mark.parametrize("seed", SEEDS)
def test_acceleration_is_derivative_of_velocity(factory, seed: int) -> None:
    rng = np.random.default_rng(seed)
    traj, interval = factory(rng)
    for t in interior_times(rng, interval):
        fd = (traj.evaluate(t + FD_STEP).velocity - traj.evaluate(t - FD_STEP).velocity) / (2 * FD_STEP)
        np.testing.assert_allclose(traj.evaluate(t).acceleration, fd, rtol=FD_TOL, atol=FD_TOL)


@pytest.mark.parametrize("seed", SEEDS)
def test_sample_equals_stacked_evaluate(factory, seed: int) -> None:
    rng = np.random.default_rng(seed)
    traj, (a, b) = factory(rng)
    t = np.concatenate([rng.uniform(a - 2.0, b + 2.0, 50), [a, b, traj.t_start], [traj.t_end]])
    t = t[np.isfinite(t)]
    rng.shuffle(t)  # sample must not rely on sorted times
    sampled = traj.sample(t)
    assert isinstance(sampled, TrajectoryPoint)
    for field, name in zip(sampled, TrajectoryPoint._fields, strict=False):
        assert field.shape == (len(t), traj.dim), name
        stacked = np.stack([getattr(traj.evaluate(ti), name) for ti in t])
        np.testing.assert_allclose(field, stacked, rtol=EVAL_TOL, atol=EVAL_TOL, err_msg=name)


def test_sample_of_no_times_is_empty(factory) -> None:
    traj, _ = factory(np.random.default_rng(0))
    for field in traj.sample(np.array([])):
        assert field.shape == (0, traj.dim)


def test_follows_protocol(factory) -> None:
    traj, _ = factory(np.random.default_rng(0))
    assert isinstance(traj, Trajectory)
    assert traj.duration == traj.t_end - traj.t_start
    point = traj.evaluate(traj.t_start)
    assert isinstance(point, TrajectoryPoint)
    assert [field.shape for field in point] == [(traj.dim,)] * 3


@pytest.mark.parametrize("seed", SEEDS)
def test_holds_end_values_outside_time_window(factory, seed: int) -> None:
    rng = np.random.default_rng(seed)
    traj, _ = factory(rng)
    boundaries = [(traj.t_start, -1.0)]
    if math.isfinite(traj.t_end):
        boundaries.append((traj.t_end, 1.0))
    zeros = np.zeros(traj.dim)
    for boundary, direction in boundaries:
        held = traj.evaluate(boundary).position
        for offset in [1e-9, *rng.uniform(0.0, 100.0, 5)]:
            point = traj.evaluate(boundary + direction * offset)
            np.testing.assert_allclose(point.position, held, rtol=0, atol=BOUNDARY_TOL)
            np.testing.assert_array_equal(point.velocity, zeros)
            np.testing.assert_array_equal(point.acceleration, zeros)


def test_results_are_fresh_arrays(factory) -> None:
    traj, _ = factory(np.random.default_rng(0))
    times = [traj.t_start - 1.0, traj.t_start + 0.3]
    if math.isfinite(traj.t_end):
        times.append(traj.t_end + 1.0)
    for t in times:
        first = traj.evaluate(t)
        expected = [field.copy() for field in first]
        for field in first:
            field += 100.0
        for field, value in zip(traj.evaluate(t), expected, strict=False):
            np.testing.assert_array_equal(field, value)
        sampled = traj.sample([t])
        for field in sampled:
            field += 100.0
        for field, value in zip(traj.sample([t]), expected, strict=False):
            np.testing.assert_array_equal(field[0], value)


def test_accepts_numpy_and_integer_times() -> None:
    traj = MinimumJerk([0.0, 0.0], [1.0, 2.0], 2.0)
    expected = traj.evaluate(1.0)
    for t in [1, np.float64(1.0), np.int64(1), np.array(1.0)]:
        np.testing.assert_array_equal(traj.evaluate(t).position, expected.position)


# ---------------------------------------------------------------------------------------------
# Point to point


@pytest.mark.parametrize("seed", SEEDS)
def test_quintic_meets_boundary_conditions(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, t0, T = 4, rng.uniform(-1, 1), rng.uniform(0.5, 3.0)
    p0, p1, v0, v1 = rng.uniform(-1, 1, (4, n))
    a0, a1 = rng.uniform(-2, 2, (2, n))
    traj = Quintic(
        p0,
        p1,
        T,
        t_start=t0,
        start_velocity=v0,
        goal_velocity=v1,
        start_acceleration=a0,
        goal_acceleration=a1,
    )
    assert (traj.t_start, traj.t_end, traj.dim) == (t0, t0 + T, n)
    for t, expected in [(t0, (p0, v0, a0)), (t0 + T, (p1, v1, a1))]:
        for field, value in zip(traj.evaluate(t), expected, strict=False):
            np.testing.assert_allclose(field, value, rtol=0, atol=BOUNDARY_TOL)
    np.testing.assert_array_equal(traj.start, p0)
    np.testing.assert_array_equal(traj.goal, p1)


def test_quintic_defaults_to_rest_at_both_ends() -> None:
    traj = Quintic([0.0, 1.0], [2.0, -1.0], 1.5, t_start=0.5)
    for t in [0.5, 2.0]:
        point = traj.evaluate(t)
        np.testing.assert_allclose(point.velocity, 0.0, atol=BOUNDARY_TOL)
        np.testing.assert_allclose(point.acceleration, 0.0, atol=BOUNDARY_TOL)
    np.testing.assert_allclose(traj.evaluate(2.0).position, [2.0, -1.0], atol=BOUNDARY_TOL)


def test_quintic_holds_with_zero_velocity_even_if_boundary_velocity_is_not_zero() -> None:
    traj = Quintic([0.0], [1.0], 1.0, start_velocity=[0.5], goal_velocity=[2.0])
    assert traj.evaluate(0.0).velocity[0] == 0.5
    assert traj.evaluate(-0.1).velocity[0] == 0.0
    np.testing.assert_allclose(traj.evaluate(1.0).velocity, [2.0], atol=BOUNDARY_TOL)
    assert traj.evaluate(1.1).velocity[0] == 0.0
    assert traj.evaluate(1.1).position[0] == 1.0


def test_quintic_boundary_scalars_broadcast() -> None:
    broadcast = Quintic([0.0, 0.0], [1.0, 1.0], 1.0, start_velocity=0.3, goal_acceleration=-1.0)
    explicit = Quintic([0.0, 0.0], [1.0, 1.0], 1.0, start_velocity=[0.3, 0.3], goal_acceleration=[-1.0, -1.0])
    t = np.linspace(0.0, 1.0, 11)
    for a, b in zip(broadcast.sample(t), explicit.sample(t), strict=False):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("seed", SEEDS)
def test_minimum_jerk_matches_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, t0, T = 5, rng.uniform(-1, 1), rng.uniform(0.5, 3.0)
    p0, p1 = rng.uniform(-1, 1, (2, n))
    traj = MinimumJerk(p0, p1, T, t_start=t0)
    t = rng.uniform(t0, t0 + T, 40)
    s = ((t - t0) / T)[:, None]
    delta = p1 - p0
    expected = (
        p0 + delta * (10 * s**3 - 15 * s**4 + 6 * s**5),
        delta / T * (30 * s**2 - 60 * s**3 + 30 * s**4),
        delta / T**2 * (60 * s - 180 * s**2 + 120 * s**3),
    )
    for field, value in zip(traj.sample(t), expected, strict=False):
        np.testing.assert_allclose(field, value, rtol=EVAL_TOL, atol=EVAL_TOL)
    # Known landmarks: half way at mid-time with the peak speed 15/8 (p1 - p0) / T.
    mid = traj.evaluate(t0 + T / 2)
    np.testing.assert_allclose(mid.position, (p0 + p1) / 2, atol=EVAL_TOL)
    np.testing.assert_allclose(mid.velocity, 15 / 8 * delta / T, atol=EVAL_TOL)


def test_minimum_jerk_is_the_rest_to_rest_quintic() -> None:
    p0, p1 = np.array([0.1, -0.4]), np.array([1.2, 0.3])
    minimum_jerk = MinimumJerk(p0, p1, 2.0, t_start=0.5)
    quintic = Quintic(p0, p1, 2.0, t_start=0.5, start_velocity=0.0, goal_acceleration=0.0)
    assert isinstance(minimum_jerk, Quintic)
    t = np.linspace(0.0, 3.0, 31)
    for a, b in zip(minimum_jerk.sample(t), quintic.sample(t), strict=False):
        np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------------------------------------
# Via points


@pytest.mark.parametrize("seed", SEEDS)
def test_via_points_are_passed_exactly(seed: int) -> None:
    rng = np.random.default_rng(seed)
    times = random_via_times(rng, 7)
    positions = rng.uniform(-1, 1, (7, 3))
    traj = QuinticViaPoints(times, positions)
    assert (traj.t_start, traj.t_end, traj.dim) == (times[0], times[-1], 3)
    for i, t in enumerate(times):
        point = traj.evaluate(t)
        np.testing.assert_allclose(point.position, positions[i], rtol=0, atol=BOUNDARY_TOL)
        np.testing.assert_allclose(point.velocity, traj.knot_velocities[i], atol=BOUNDARY_TOL)
        np.testing.assert_allclose(point.acceleration, traj.knot_accelerations[i], atol=BOUNDARY_TOL)
    for i in range(len(times) - 1):  # the start of each segment is its constant coefficient
        np.testing.assert_array_equal(traj.evaluate(times[i]).position, positions[i])
    for end in (0, -1):  # rest at the ends by default
        np.testing.assert_array_equal(traj.knot_velocities[end], 0.0)
        np.testing.assert_array_equal(traj.knot_accelerations[end], 0.0)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("given_derivatives", [False, True])
def test_via_points_continuous_in_position_velocity_acceleration(seed: int, given_derivatives: bool) -> None:
    rng = np.random.default_rng(seed)
    times = random_via_times(rng, 6)
    positions = rng.uniform(-1, 1, (6, 2))
    if given_derivatives:
        derivatives = {
            "velocities": rng.uniform(-1, 1, (6, 2)),
            "accelerations": rng.uniform(-2, 2, (6, 2)),
        }
    else:
        derivatives = {}
    traj = QuinticViaPoints(times, positions, **derivatives)
    for t in times[1:-1]:
        left = traj.evaluate(t - CONTINUITY_EPS)
        right = traj.evaluate(t + CONTINUITY_EPS)
        for a, b, name in zip(left, right, TrajectoryPoint._fields, strict=False):
            np.testing.assert_allclose(a, b, rtol=0, atol=CONTINUITY_TOL, err_msg=name)
    if given_derivatives:
        np.testing.assert_array_equal(traj.knot_velocities, derivatives["velocities"])
        np.testing.assert_array_equal(traj.knot_accelerations, derivatives["accelerations"])


def test_via_point_heuristic_is_exact_for_quadratics() -> None:
    times = np.array([0.0, 1.0, 3.0, 4.0])  # non-uniform spacing
    positions = (times**2)[:, None]
    velocities, accelerations = via_point_derivatives(times, positions)
    np.testing.assert_allclose(velocities[1:-1, 0], 2 * times[1:-1], atol=EVAL_TOL)
    np.testing.assert_allclose(accelerations[1:-1, 0], 2.0, atol=EVAL_TOL)
    np.testing.assert_array_equal(velocities[[0, -1]], 0.0)
    np.testing.assert_array_equal(accelerations[[0, -1]], 0.0)


def test_via_point_heuristic_stops_at_reversals_without_overshoot() -> None:
    traj = QuinticViaPoints([0.0, 1.0, 3.0], [[0.0], [1.0], [0.8]])
    assert traj.knot_velocities[1, 0] == 0.0
    samples = traj.sample(np.linspace(0.0, 3.0, 3001)).position
    assert samples.max() <= 1.0 + EVAL_TOL


def test_two_via_points_are_minimum_jerk() -> None:
    via = QuinticViaPoints([0.5, 2.5], [[0.0, 1.0], [1.0, -1.0]])
    minimum_jerk = MinimumJerk([0.0, 1.0], [1.0, -1.0], 2.0, t_start=0.5)
    t = np.linspace(0.0, 3.0, 31)
    for a, b in zip(via.sample(t), minimum_jerk.sample(t), strict=False):
        np.testing.assert_allclose(a, b, rtol=EVAL_TOL, atol=EVAL_TOL)


def test_via_points_do_not_alias_inputs() -> None:
    times = np.array([0.0, 1.0, 2.0])
    positions = np.array([[0.0], [1.0], [0.0]])
    traj = QuinticViaPoints(times, positions)
    before = traj.sample(np.linspace(0, 2, 5))
    times[1] = 1.5
    positions[:] = 7.0
    for a, b in zip(traj.sample(np.linspace(0, 2, 5)), before, strict=False):
        np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------------------------------------
# Sinusoid, constant, sum


@pytest.mark.parametrize("seed", SEEDS)
def test_sinusoid_matches_analytic_derivatives(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, t0 = 3, rng.uniform(-1, 1)
    offset, amplitude = rng.uniform(-1, 1, (2, n))
    frequency, phase = rng.uniform(0.1, 3.0, n), rng.uniform(-math.pi, math.pi, n)
    traj = Sinusoid(offset, amplitude, frequency, phase, t_start=t0)
    assert traj.t_end == math.inf
    t = rng.uniform(t0, t0 + 10.0, 30)
    angle = 2 * math.pi * frequency * (t - t0)[:, None] + phase
    omega = 2 * math.pi * frequency
    expected = (
        offset + amplitude * np.sin(angle),
        amplitude * omega * np.cos(angle),
        -amplitude * omega**2 * np.sin(angle),
    )
    for field, value in zip(traj.sample(t), expected, strict=False):
        np.testing.assert_allclose(field, value, rtol=EVAL_TOL, atol=EVAL_TOL)
    before = traj.evaluate(t0 - 5.0)
    np.testing.assert_allclose(before.position, offset + amplitude * np.sin(phase), atol=EVAL_TOL)
    np.testing.assert_array_equal(before.velocity, 0.0)


def test_sinusoid_holds_after_finite_duration() -> None:
    traj = Sinusoid([1.0], [0.5], [0.25], t_start=1.0, duration=1.0)  # a quarter period
    after = traj.evaluate(10.0)
    np.testing.assert_allclose(after.position, [1.5], atol=EVAL_TOL)
    np.testing.assert_array_equal(after.velocity, [0.0])
    assert traj.t_end == 2.0


def test_sinusoid_scalars_broadcast() -> None:
    broadcast = Sinusoid([0.0, 1.0, 2.0], 0.5, 2.0, 0.1)
    explicit = Sinusoid([0.0, 1.0, 2.0], [0.5] * 3, [2.0] * 3, [0.1] * 3)
    t = np.linspace(0.0, 2.0, 21)
    for a, b in zip(broadcast.sample(t), explicit.sample(t), strict=False):
        np.testing.assert_array_equal(a, b)


def test_constant_is_constant() -> None:
    traj = Constant([0.5, -1.0, 2.0])
    assert (traj.dim, traj.t_start, traj.t_end, traj.duration) == (3, 0.0, 0.0, 0.0)
    for t in [-1e6, 0.0, 3.7, 1e6]:
        point = traj.evaluate(t)
        np.testing.assert_array_equal(point.position, [0.5, -1.0, 2.0])
        np.testing.assert_array_equal(point.velocity, 0.0)
        np.testing.assert_array_equal(point.acceleration, 0.0)


def test_sum_adds_terms_and_spans_their_windows() -> None:
    motion = MinimumJerk([0.0, 0.0], [1.0, 2.0], 2.0, t_start=1.0)
    wave = Sinusoid([0.0, 0.0], [0.1, 0.2], [1.0, 0.5], t_start=0.5, duration=3.0)
    offset = Constant([10.0, 20.0])
    total = Sum(motion, wave, offset)
    assert (total.dim, total.t_start, total.t_end) == (2, 0.5, 3.5)
    t = np.linspace(0.0, 4.0, 41)
    parts = [term.sample(t) for term in (motion, wave, offset)]
    for i, field in enumerate(total.sample(t)):
        np.testing.assert_allclose(field, sum(part[i] for part in parts), atol=EVAL_TOL)
    # The terms are not modified by summing.
    np.testing.assert_array_equal(motion.evaluate(4.0).position, [1.0, 2.0])


class _SharedArrayTrajectory:
    """A careless user trajectory that returns the same arrays on every call."""

    dim, t_start, t_end, duration = 2, 0.0, 1.0, 1.0

    def __init__(self) -> None:
        self.point = TrajectoryPoint(np.ones(2), np.ones(2), np.ones(2))
        self.samples = TrajectoryPoint(np.ones((3, 2)), np.ones((3, 2)), np.ones((3, 2)))

    def evaluate(self, t: float) -> TrajectoryPoint:
        return self.point

    def sample(self, t) -> TrajectoryPoint:
        return self.samples


def test_sum_does_not_modify_the_results_of_its_terms() -> None:
    careless = _SharedArrayTrajectory()
    total = Sum(careless, Constant([1.0, 2.0]))
    np.testing.assert_array_equal(total.evaluate(0.5).position, [2.0, 3.0])
    np.testing.assert_array_equal(total.sample([0.0, 0.5, 1.0]).position[0], [2.0, 3.0])
    for field in (*careless.point, *careless.samples):
        np.testing.assert_array_equal(field, 1.0)


# ---------------------------------------------------------------------------------------------
# Invalid input

INVALID: dict[str, tuple[Callable[[], object], str]] = {
    "start_2d": (lambda: Quintic([[0.0, 1.0]], [1.0, 2.0], 1.0), "start"),
    "start_empty": (lambda: Quintic([], [], 1.0), "start"),
    "start_scalar": (lambda: Quintic(0.0, 1.0, 1.0), "start"),
    "goal_wrong_size": (lambda: Quintic([0.0, 1.0], [1.0], 1.0), "goal"),
    "goal_nan": (lambda: Quintic([0.0], [math.nan], 1.0), "goal"),
    "start_inf": (lambda: Quintic([math.inf], [0.0], 1.0), "start"),
    "start_text": (lambda: Quintic(["a"], [0.0], 1.0), "start"),
    "duration_zero": (lambda: Quintic([0.0], [1.0], 0.0), "duration"),
    "duration_negative": (lambda: MinimumJerk([0.0], [1.0], -1.0), "duration"),
    "duration_nan": (lambda: MinimumJerk([0.0], [1.0], math.nan), "duration"),
    "duration_inf": (lambda: MinimumJerk([0.0], [1.0], math.inf), "duration"),
    "t_start_nan": (lambda: MinimumJerk([0.0], [1.0], 1.0, t_start=math.nan), "t_start"),
    "start_velocity_size": (
        lambda: Quintic([0.0, 0.0], [1.0, 1.0], 1.0, start_velocity=[1.0, 2.0, 3.0]),
        "start_velocity",
    ),
    "goal_acceleration_inf": (
        lambda: Quintic([0.0], [1.0], 1.0, goal_acceleration=math.inf),
        "goal_acceleration",
    ),
    "via_unsorted": (
        lambda: QuinticViaPoints([0.0, 2.0, 1.0], [[0.0], [1.0], [2.0]]),
        "strictly increasing",
    ),
    "via_duplicate_time": (
        lambda: QuinticViaPoints([0.0, 1.0, 1.0], [[0.0], [1.0], [2.0]]),
        "strictly increasing",
    ),
    "via_one_point": (lambda: QuinticViaPoints([0.0], [[0.0]]), "at least 2"),
    "via_times_2d": (lambda: QuinticViaPoints([[0.0, 1.0]], [[0.0], [1.0]]), "times"),
    "via_positions_rows": (lambda: QuinticViaPoints([0.0, 1.0], [[0.0], [1.0], [2.0]]), "positions"),
    "via_positions_1d": (lambda: QuinticViaPoints([0.0, 1.0], [0.0, 1.0]), "positions"),
    "via_times_nan": (lambda: QuinticViaPoints([0.0, math.nan], [[0.0], [1.0]]), "times"),
    "via_positions_inf": (lambda: QuinticViaPoints([0.0, 1.0], [[0.0], [math.inf]]), "positions"),
    "via_velocities_shape": (lambda: QuinticViaPoints([0.0, 1.0], [[0.0], [1.0]], velocities=[0.0, 1.0]), "velocities"),
    "via_accelerations_nan": (
        lambda: QuinticViaPoints([0.0, 1.0], [[0.0], [1.0]], accelerations=[[0.0], [math.nan]]),
        "accelerations",
    ),
    "sinusoid_amplitude_size": (lambda: Sinusoid([0.0, 0.0], [1.0, 2.0, 3.0], 1.0), "amplitude"),
    "sinusoid_negative_frequency": (lambda: Sinusoid([0.0], 1.0, -1.0), "frequency"),
    "sinusoid_phase_nan": (lambda: Sinusoid([0.0], 1.0, 1.0, math.nan), "phase"),
    "sinusoid_duration_zero": (lambda: Sinusoid([0.0], 1.0, 1.0, duration=0.0), "duration"),
    "constant_nan": (lambda: Constant([0.0, math.nan]), "position"),
    "sum_empty": (lambda: Sum(), "at least one"),
    "sum_not_trajectory": (lambda: Sum(MinimumJerk([0.0], [1.0], 1.0), [1.0]), "Constant"),
    "sum_dims": (lambda: Sum(Constant([0.0]), Constant([0.0, 1.0])), "same dim"),
    "evaluate_nan": (lambda: MinimumJerk([0.0], [1.0], 1.0).evaluate(math.nan), "finite"),
    "evaluate_inf": (lambda: QuinticViaPoints([0, 1], [[0], [1]]).evaluate(math.inf), "finite"),
    "evaluate_array": (lambda: MinimumJerk([0.0], [1.0], 1.0).evaluate(np.ones(3)), "sample"),
    "evaluate_text": (lambda: Sinusoid([0.0], 1.0, 1.0).evaluate("1.0"), "scalar"),
    "sample_2d": (lambda: MinimumJerk([0.0], [1.0], 1.0).sample(np.ones((2, 2))), "1-D"),
    "sample_scalar": (lambda: Constant([0.0]).sample(1.0), "1-D"),
    "sample_nan": (lambda: Sinusoid([0.0], 1.0, 1.0).sample([0.0, math.nan]), "index \\[1\\]"),
}


@pytest.mark.parametrize("case", list(INVALID))
def test_invalid_input_raises(case: str) -> None:
    build, match = INVALID[case]
    with pytest.raises(InvalidInputError, match=match):
        build()
