"""Joint position limits in the simulator: error, recorded warning, end-stop spring-damper,
and the start check."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.environment.joint_limits import JointLimits
from puma_control.errors import InvalidInputError, JointLimitError
from puma_control.simulation.simulator import Simulator

Q_START = np.array([0.0, 0.3, -0.5])  # [rad], inside the limits; the passive arm falls from here
PUSH = 50.0  # [N m] pushing joint 2 into its lower stop
STATIC_RTOL = 1e-2


class Passive:
    """Zero joint torque: the arm falls under gravity."""

    def reset(self, t0, measurement):
        pass

    def update(self, t, measurement):
        return np.zeros(measurement.q.shape[0])


class PushJoint2:
    """Gravity compensation, a joint PD holding joints 1 and 3, and a constant torque driving
    joint 2 down onto its stop, damped."""

    def __init__(self, model, q_hold):
        self.model, self.q_hold = model, q_hold

    def reset(self, t0, measurement):
        pass

    def update(self, t, measurement):
        q, v = measurement.q, measurement.v
        tau = self.model.gravity(q) - 20.0 * v
        for j in (0, 2):
            tau[j] += -400.0 * (q[j] - self.q_hold[j])
        tau[1] -= PUSH
        return tau


@pytest.fixture(scope="module")
def puma():
    return load_puma()


def test_warn_records_the_passive_arm_passing_its_limits(puma):
    result = Simulator(puma, Passive()).run(2.0, q0=Q_START)  # "warn" is the default
    record = result.metadata["joint_limits"]
    assert record["mode"] == "warn"
    lower = puma.lower_position_limit
    assert result.q[:, 1].min() < lower[1]  # the arm did pass joint 2's limit
    joint2 = next(v for v in record["violations"] if v["joint"] == "joint2")
    first = int(np.argmax(result.q[:, 1] < lower[1]))
    assert joint2["first_time"] == pytest.approx(result.t[first])
    assert joint2["limit"] == pytest.approx(lower[1])
    assert joint2["largest_excess"] == pytest.approx(lower[1] - result.q[:, 1].min())


def test_error_mode_stops_at_the_first_step_outside(puma):
    with pytest.raises(JointLimitError, match="joint2") as caught:
        Simulator(puma, Passive(), joint_limits="error").run(2.0, q0=Q_START)
    inside = caught.value.result
    assert caught.value.time == pytest.approx(inside.t[-1] + 1e-3)
    assert (inside.q[:, 1] >= puma.lower_position_limit[1]).all()


def test_end_stop_is_a_unilateral_spring_damper(puma):
    stops = JointLimits(puma, "spring")
    k, c = stops.stiffness[1], stops.damping[1]
    low = puma.lower_position_limit[1]
    q = np.array([0.0, low - 0.01, 0.0])
    np.testing.assert_allclose(stops.torque(q, np.array([0.0, -0.1, 0.0])), [0.0, k * 0.01 + c * 0.1, 0.0])
    # Leaving the stop fast: the damper does not pull.
    assert stops.torque(q, np.array([0.0, 1e3, 0.0]))[1] == 0.0
    assert not stops.torque(np.array([0.0, low + 0.01, 0.0]), np.zeros(3)).any()
    assert not JointLimits(puma, "warn").torque(q, np.zeros(3)).any()


def test_end_stop_holds_a_push_at_k_times_depth(puma):
    stops = JointLimits(puma, "spring")
    q0 = np.array([0.0, puma.lower_position_limit[1] + 0.05, -1.0])
    result = Simulator(puma, PushJoint2(puma, q0), joint_limits=stops).run(3.0, q0=q0)
    depth = puma.lower_position_limit[1] - result.q[-1, 1]
    assert abs(result.v[-1]).max() < 1e-4
    assert stops.stiffness[1] * depth == pytest.approx(PUSH, rel=STATIC_RTOL)
    assert result.metadata["joint_limits"]["violations"][0]["joint"] == "joint2"


def test_start_outside_the_limits_is_an_error_unless_allowed(puma):
    with pytest.raises(InvalidInputError, match="q0 is outside the joint limits: joint1 = 10"):
        Simulator(puma, Passive()).run(0.01, q0=[10.0, 10.0, 10.0])
    allowed = JointLimits(puma, "warn", allow_start_outside=True)
    result = Simulator(puma, Passive(), joint_limits=allowed).run(0.01, q0=[10.0, 10.0, 10.0])
    assert {v["joint"] for v in result.metadata["joint_limits"]["violations"]} == {"joint1", "joint2", "joint3"}
    assert Simulator(puma, Passive(), joint_limits=None).run(0.01, q0=[10.0, 0.0, 0.0]).metadata["joint_limits"] is None
    with pytest.raises(InvalidInputError, match="joint-limit mode"):
        JointLimits(puma, "ignore")


def test_many_rows_at_once_record_what_row_by_row_checks_record(puma):
    """check_rows (a compiled run's warn mode) keeps the same first excursions and largest
    excesses as check on each row in turn, on seeded rows that cross both limits."""
    rng = np.random.default_rng(21)
    qs = rng.uniform(-4.0, 4.0, (200, puma.nq))
    times = 0.001 * np.arange(1, 201)
    one, many = JointLimits(puma, "warn"), JointLimits(puma, "warn")
    for t, q in zip(times, qs, strict=True):
        one.check(float(t), q)
    many.check_rows(times[:120], qs[:120])  # in two chunks, as the compiled loop hands them
    many.check_rows(times[120:], qs[120:])
    assert many.summary() == one.summary()
    assert one.summary()["violations"]  # the rows do leave the limits
