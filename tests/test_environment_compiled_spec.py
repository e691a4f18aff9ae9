"""Each environment element's description for the compiled step (``compiled_element()``)
against the element itself, without the extension: the wall's unit normal, height, contact
gains and body parameters computed here by hand from the constructor's arguments, the logged
signals' names and shapes in the order the element's own ``log()`` gives them, and the
profile's table evaluated by the rule ``native/environment.hpp`` documents, compared with the
Python profile. Subclasses, profiles of time without a compiled form and a contact law that is
not the package's get no description (their runs integrate in Python)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puma_control.environment import (
    AppliedWrench,
    Constant,
    EndEffectorState,
    PenaltyContact,
    PenaltyWall,
    PrescribedForceWall,
    Ramp,
    SpringWall,
    Step,
    Steps,
)

EXACT = 1e-15
"""Relative tolerance of numbers the description copies or normalises (round-off only)."""
TIMES = np.array([-1.0, 0.0, 0.05, 0.1, 0.2, 0.3, 0.45, 0.5, 0.7, 2.0])
"""Times at which a compiled profile's table is evaluated, in [s] (before, at and after the
breakpoints of the profiles below)."""
POINT = np.array([0.45, -0.1, 0.3])
"""A wall's point, in [m], world axes."""
NORMAL = np.array([0.0, 3.0, 4.0])
"""A wall's normal as given (not unit: the description must normalise it), world axes."""


def _table_value(profile, t):
    """The value of a compiled profile's table at ``t`` [s]: a constant's row; a ramp's start
    value before ``t_start``, start + rate (t - t_start) up to ``t_end``, its end value after;
    steps' first row before the first switching time and row i + 1 from switching time i on."""
    if profile.kind == "constant":
        return profile.values[0]
    if profile.kind == "ramp":
        (t_start, t_end), (start, end, rate) = profile.times, profile.values
        return start if t < t_start else end if t >= t_end else start + rate * (t - t_start)
    assert profile.kind == "steps"
    return profile.values[int(np.searchsorted(profile.times, t, side="right"))]


def _assert_profile(compiled, python_profile):
    assert compiled is not None
    for t in TIMES:
        expected = np.reshape(python_profile(t), -1)
        np.testing.assert_allclose(_table_value(compiled, t), expected, rtol=1e-12, atol=1e-12, err_msg=f"t = {t}")


def _ee():
    rotation = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    return EndEffectorState(POINT + np.array([0.0, 0.0, -0.002]), np.array([0.0, 0.1, -0.2]), rotation, np.zeros(3))


def _log_layout(element):
    """(name, shape) of each signal of the element's own log, in its order."""
    values = element.log(0.3, _ee(), element.initial_state())
    return tuple((name, np.shape(value)) for name, value in values.items())


def _assert_wall(description, kind, stiffness, damping, mass=1.0, ground_stiffness=0.0, ground_damping=0.0):
    unit = NORMAL / math.sqrt(float(NORMAL @ NORMAL))
    assert description is not None and description.kind == kind
    assert description.contact is True and description.ee_axes is False
    np.testing.assert_allclose(description.normal, unit, rtol=EXACT, atol=EXACT)
    assert description.normal.dtype == np.float64
    assert description.height == pytest.approx(float(POINT @ unit), rel=EXACT)
    assert description.stiffness == stiffness
    assert description.damping == pytest.approx(damping, rel=EXACT)
    assert description.mass == mass
    assert description.ground_stiffness == ground_stiffness
    assert description.ground_damping == ground_damping


def test_a_fixed_wall_is_described_by_its_plane_and_contact_gains():
    wall = PenaltyWall(POINT, NORMAL, stiffness=3.0e4, damping=120.0)
    description = wall.compiled_element()
    _assert_wall(description, "fixed", 3.0e4, 120.0)
    assert description.profile is None
    assert description.log == _log_layout(wall)
    # critically damped for the given end-effector mass: c = 2 sqrt(k m)
    _assert_wall(
        PenaltyWall(POINT, NORMAL, stiffness=3.0e4, ee_mass=2.0).compiled_element(),
        "fixed",
        3.0e4,
        2.0 * math.sqrt(3.0e4 * 2.0),
    )


def test_a_spring_wall_carries_its_mass_and_ground_spring():
    wall = SpringWall(POINT, NORMAL, stiffness=2.0e4, mass=2.5, ground_stiffness=800.0, ground_damping=15.0)
    description = wall.compiled_element()
    _assert_wall(description, "spring", 2.0e4, 2.0 * math.sqrt(2.0e4 * 2.5), 2.5, 800.0, 15.0)
    assert description.profile is None
    assert description.log == _log_layout(wall)


@pytest.mark.parametrize(
    "force", [Constant(4.0), Ramp(0.1, 0.45, 0.0, 12.0), Step(0.2, 1.0, -3.0), Steps([0.1, 0.5], [5.0, 2.0], 1.0)]
)
def test_a_pushed_wall_carries_its_force_profile(force):
    wall = PrescribedForceWall(POINT, NORMAL, force, stiffness=5.0e4, damping=80.0, mass=1.5, ground_damping=4.0)
    description = wall.compiled_element()
    _assert_wall(description, "prescribed", 5.0e4, 80.0, 1.5, 0.0, 4.0)
    _assert_profile(description.profile, wall.force_profile)
    assert description.log == _log_layout(wall)
    assert description.log[-1] == ("applied_force", ())


@pytest.mark.parametrize("frame", ["world", "ee"])
@pytest.mark.parametrize("contact", [False, True])
@pytest.mark.parametrize(
    "value",
    [
        Constant([1.0, -2.0, 3.0]),
        Ramp(0.0, 0.5, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [1.0, 2.0, 3.0, 0.1, 0.2, 0.3]),
        Steps([0.05, 0.3], [[0.0, 1.0, 0.0], [0.0, 0.0, 2.0]], [1.0, 0.0, 0.0]),
    ],
)
def test_an_applied_wrench_carries_its_profile_axes_and_sensing(value, frame, contact):
    wrench = AppliedWrench(value, frame=frame, contact=contact)
    description = wrench.compiled_element()
    assert description is not None and description.kind == "wrench"
    assert description.contact is contact and description.ee_axes is (frame == "ee")
    _assert_profile(description.profile, wrench.profile)
    assert description.profile.values.shape[1] == np.size(value(0.0))
    assert description.log == _log_layout(wrench) == (("force", (3,)), ("torque", (3,)))
    assert description.normal is None and description.stiffness == 0.0


def test_a_plain_array_wrench_is_a_constant():
    description = AppliedWrench(np.array([0.0, 0.0, -9.0])).compiled_element()
    assert description is not None and description.profile.kind == "constant"
    np.testing.assert_array_equal(description.profile.values, [[0.0, 0.0, -9.0]])
    assert description.contact is False and description.ee_axes is False


def test_what_the_compiled_step_would_not_reproduce_has_no_description():
    class OwnWall(PenaltyWall):
        pass

    class OwnSpring(SpringWall):
        pass

    class OwnPushed(PrescribedForceWall):
        pass

    class OwnWrench(AppliedWrench):
        pass

    class OwnContact(PenaltyContact):
        pass

    assert OwnWall(POINT, NORMAL, stiffness=1e4, damping=10.0).compiled_element() is None
    assert OwnSpring(POINT, NORMAL).compiled_element() is None
    assert OwnPushed(POINT, NORMAL, 3.0).compiled_element() is None
    assert OwnWrench([1.0, 0.0, 0.0]).compiled_element() is None
    # a profile given as a function of time runs in Python
    assert PrescribedForceWall(POINT, NORMAL, lambda t: 2.0 * t).compiled_element() is None
    assert AppliedWrench(lambda t: np.array([t, 0.0, 0.0])).compiled_element() is None
    # a contact law of the user's own
    wall = SpringWall(POINT, NORMAL)
    wall.surface = OwnContact(POINT, NORMAL, 1e4, 10.0)
    assert wall.compiled_element() is None
    # a frame changed after construction to one the compiled step does not know
    retargeted = AppliedWrench([1.0, 0.0, 0.0])
    retargeted.frame = "tool"
    assert retargeted.compiled_element() is None
    # an element that says it is not a contact is not the package's wall
    fixed = PenaltyWall(POINT, NORMAL, stiffness=1e4, damping=10.0)
    fixed.contact = False
    assert fixed.compiled_element() is None
