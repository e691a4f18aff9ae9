"""The walls' contact state on each side of the plane, their logged offset, their defaults and
the arguments their errors name: what the environment group's mutation run left unchecked
(issue 15; ``scripts/mutation_results.md``).

Expected values are the penalty law written out by hand, ``delta = (p_w + s n - p) . n``,
``delta_dot = s_dot - p_dot . n``, ``f = max(0, k delta + c delta_dot)`` for ``delta > 0``
(:mod:`puma_control.environment.penalty`), on numbers exactly representable in binary so the
comparisons can be exact.
"""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.environment import (
    EndEffectorState,
    Environment,
    PenaltyWall,
    PrescribedForceWall,
    SpringWall,
)
from puma_control.environment.penalty import PenaltyContact, critical_damping, unit_normal
from puma_control.errors import InvalidInputError

K = 1000.0  # contact stiffness [N/m]
C = 20.0  # contact damping [N s/m]
Z = np.array([0.0, 0.0, 1.0])  # the wall's normal: its surface is the plane z = 0 (point at the origin)


def at(z: float, z_rate: float = 0.0) -> EndEffectorState:
    """The end-effector at height ``z`` [m] above the plane z = 0, moving at ``z_rate`` [m/s]."""
    return EndEffectorState(
        position=np.array([0.25, -0.5, z]),
        velocity=np.array([0.5, 0.25, z_rate]),
        rotation=np.eye(3),
        angular_velocity=np.zeros(3),
    )


def expected(depth: float, depth_rate: float) -> tuple[float, float, float, bool]:
    """The penalty law by hand: depth, its rate, the normal force and whether in contact."""
    force = max(0.0, K * depth + C * depth_rate) if depth > 0.0 else 0.0
    return depth, depth_rate, force, depth > 0.0


# ----------------------------------------------------------------------------------------
# Contact state on the free side, on the plane and inside
# ----------------------------------------------------------------------------------------

SIDES = [
    # (height of the end-effector [m], its rate along n [m/s])
    (0.125, -0.5),  # free side, approaching
    (0.0, -0.5),  # exactly on the plane: touching is not penetrating
    (-0.0625, -0.25),  # inside, going deeper: f = k delta + c delta_dot
    (-0.0625, 0.25),  # inside, leaving slowly: the damper takes some force off
    (-0.0625, 8.0),  # inside, leaving fast: the law never pulls
]


@pytest.mark.parametrize(("z", "z_rate"), SIDES)
def test_fixed_wall_contact_state_on_each_side(z, z_rate):
    wall = PenaltyWall([0.0, 0.0, 0.0], Z, stiffness=K, damping=C)
    state = wall.contact_state(at(z, z_rate))
    assert tuple(state) == expected(-z, -z_rate)
    log = wall.log(0.0, at(z, z_rate), np.zeros(0))
    assert log == {"offset": 0.0, "depth": -z, "force": expected(-z, -z_rate)[2], "in_contact": float(-z > 0.0)}
    wrench, derivative = wall.evaluate(0.0, at(z, z_rate), np.zeros(0))
    np.testing.assert_array_equal(wrench, np.concatenate((expected(-z, -z_rate)[2] * Z, np.zeros(3))))
    assert derivative.shape == (0,)


@pytest.mark.parametrize(("z", "z_rate"), SIDES)
@pytest.mark.parametrize("offset", [(0.0, 0.0), (0.03125, 0.75), (-0.25, -0.125)])
def test_wall_body_contact_state_reads_its_offset_and_rate(z, z_rate, offset):
    s, s_dot = offset
    for wall in (
        SpringWall([0.0, 0.0, 0.0], Z, stiffness=K, damping=C),
        PrescribedForceWall([0.0, 0.0, 0.0], Z, 5.0, stiffness=K, damping=C),
    ):
        state = wall.contact_state(at(z, z_rate), np.array([s, s_dot]))
        assert tuple(state) == expected(s - z, s_dot - z_rate)
        log = wall.log(0.0, at(z, z_rate), np.array([s, s_dot]))
        assert (log["offset"], log["velocity"], log["depth"], log["force"]) == (s, s_dot, s - z, state.force)


def test_penalty_contact_state_fields():
    contact = PenaltyContact([0.0, 0.0, 0.0], Z, K, C)
    state = contact.evaluate(at(-0.0625, -0.25), 0.0, 0.0)
    assert (state.depth, state.depth_rate, state.force, state.in_contact) == (0.0625, 0.25, 67.5, True)
    on_plane = contact.evaluate(at(0.0, -0.25))
    assert (on_plane.depth, on_plane.force, on_plane.in_contact) == (0.0, 0.0, False)


def test_a_wall_keeps_its_point_read_only():
    wall = PenaltyWall([0.0, 0.0, 0.0], Z, damping=C)
    with pytest.raises(ValueError, match="read-only"):
        wall.point[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        wall.normal[0] = 1.0


# ----------------------------------------------------------------------------------------
# Defaults: the names that prefix the logged signals, the damping a wall body is given
# ----------------------------------------------------------------------------------------


def test_default_names_prefix_the_logged_signals():
    walls = [
        PenaltyWall([0.0, 0.0, 0.0], Z, damping=C),
        SpringWall([0.0, 0.0, 1.0], Z),
        PrescribedForceWall([0.0, 0.0, 2.0], Z, 5.0),
    ]
    assert [wall.name for wall in walls] == ["wall", "spring_wall", "pushing_wall"]
    log = Environment(walls).log(0.0, at(0.5), np.zeros(4))
    assert {"wall.force", "spring_wall.force", "pushing_wall.applied_force"} <= set(log)


def test_a_wall_body_keeps_the_damping_it_is_given():
    assert SpringWall([0.0, 0.0, 0.0], Z, damping=5.0).damping == 5.0
    assert PrescribedForceWall([0.0, 0.0, 0.0], Z, 1.0, damping=5.0).damping == 5.0
    assert SpringWall([0.0, 0.0, 0.0], Z, mass=4.0, stiffness=400.0).damping == 80.0  # 2 sqrt(k m)


def test_zero_ground_spring_and_damping_are_allowed():
    """A free wall (no spring, no slide friction): its acceleration is the force balance alone."""
    spring = SpringWall([0.0, 0.0, 0.0], Z, stiffness=K, damping=C, mass=2.0, ground_stiffness=0.0, ground_damping=0.0)
    push = PrescribedForceWall([0.0, 0.0, 0.0], Z, 6.0, stiffness=K, damping=C, mass=2.0, ground_damping=0.0)
    state = np.array([0.25, 0.5])
    _, spring_rate = spring.evaluate(0.0, at(0.5), state)  # out of contact
    _, push_rate = push.evaluate(0.0, at(0.5), state)
    assert tuple(spring_rate) == (0.5, 0.0)
    assert tuple(push_rate) == (0.5, 3.0)  # F / m
    assert spring.damping_ratio == 0.0


# ----------------------------------------------------------------------------------------
# Errors name the bad argument (the name itself, not a longer word that contains it)
# ----------------------------------------------------------------------------------------


def named(argument: str) -> str:
    """Pattern of an error message that starts with the argument's exact name."""
    return rf"^{argument} must "


@pytest.mark.parametrize(
    ("build", "argument"),
    [
        (lambda: PenaltyWall([0.0, 0.0, 0.0], Z, stiffness=-1.0, damping=C), "stiffness"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], Z, ee_mass=-1.0), "ee_mass"),
        (lambda: PenaltyWall([0.0, 0.0, 0.0], Z, damping=-1.0), "damping"),
        (lambda: PenaltyContact([0.0, 0.0, 0.0], Z, 0.0, C), "stiffness"),
        (lambda: critical_damping(-1.0, 1.0), "stiffness"),
        (lambda: critical_damping(1.0, 0.0), "mass"),
        (lambda: unit_normal([1.0, 0.0]), "normal"),
        (lambda: SpringWall([0.0, 0.0, 0.0], Z, stiffness=0.0), "stiffness"),
        (lambda: SpringWall([0.0, 0.0, 0.0], Z, mass=-2.0), "mass"),
        (lambda: SpringWall([0.0, 0.0, 0.0], Z, ground_stiffness=-1.0), "ground_stiffness"),
        (lambda: SpringWall([0.0, 0.0, 0.0], Z, ground_damping=-1.0), "ground_damping"),
        (lambda: PrescribedForceWall([0.0, 0.0, 0.0], Z, 1.0, ground_damping=-1.0), "ground_damping"),
    ],
)
def test_errors_name_the_bad_argument(build, argument):
    with pytest.raises(InvalidInputError, match=named(argument)):
        build()


def test_a_fixed_wall_without_damping_or_mass_says_what_to_pass():
    with pytest.raises(InvalidInputError) as error:
        PenaltyWall([0.0, 0.0, 0.0], Z)
    assert str(error.value) == (
        "PenaltyWall needs its damping [N s/m] or the end-effector's apparent mass along the normal, "
        "ee_mass [kg], for a critically damped contact; pass ee_mass="
        "puma_control.controllers.gains.apparent_mass(model, q0, normal), or damping=..."
    )
