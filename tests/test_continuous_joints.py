"""Arms with continuous joints (nq != nv): the Kinova of example-robot-data, whose joints 1, 4
and 6 store (cos, sin). Model, simulator and joint-space controllers in the tangent space."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from puma_control.controllers import gains
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.errors import InvalidInputError
from puma_control.model.configuration import angles_of, configuration_of, tracking_error
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.robots.example_robots import load_example_robot
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Quintic

CONTINUOUS = (0, 3, 5)  # joints 1, 4, 6
THETA0 = np.array([-2.5, 3.6, 1.2, 0.5, 1.7, 0.0])  # [rad], inside the revolute joints' limits
TURN = np.array([5.0, 0.3, 0.3, 0.5, 0.3, 5.0])  # [rad]: joints 1 and 6 pass +-pi
ENERGY_RTOL = 5e-6  # RK4 at 0.25 ms on a 1 s passive swing (the wrist reaches 330 rad/s)
TRACKING_TOL = 1e-3  # [rad]


@pytest.fixture(scope="module")
def kinova():
    return load_example_robot("kinova", ee_frame="j2s6s200_end_effector")


def test_tangent_space_of_a_continuous_joint(kinova):
    assert (kinova.nq, kinova.nv) == (9, 6)
    rng = np.random.default_rng(4)
    for _ in range(10):
        theta, step = rng.uniform(-3, 3, 6), rng.uniform(-3, 3, 6)
        q = configuration_of(kinova, theta)
        moved = kinova.integrate(q, step)
        np.testing.assert_allclose(kinova.difference(q, moved), (step + np.pi) % (2 * np.pi) - np.pi, atol=1e-12)
        back = angles_of(kinova, q)
        np.testing.assert_allclose(np.cos(back), np.cos(theta), atol=1e-12)
        np.testing.assert_allclose(back[1], theta[1], atol=1e-12)  # revolute: no wrap
    # A continuous joint stores (cos, sin).
    q = configuration_of(kinova, np.full(6, 0.4))
    np.testing.assert_allclose(q[:2], [np.cos(0.4), np.sin(0.4)], atol=1e-15)
    # e = q (-) q_d wraps: 3.1 and -3.1 rad are 0.083 rad apart.
    e = tracking_error(kinova, configuration_of(kinova, np.r_[3.1, np.zeros(5)]), np.r_[-3.1, np.zeros(5)])
    assert e[0] == pytest.approx(6.2 - 2 * np.pi, abs=1e-12)


def test_floating_base_and_spherical_joints_are_refused():
    model = pin.Model()
    model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    with pytest.raises(InvalidInputError, match="only fixed-base arms of 1-DOF joints"):
        PinocchioModel(model)


def test_passive_swing_conserves_energy(kinova):
    """Simulator on the chart q = integrate(q0, theta): with no torque, kinetic plus potential
    energy stays constant (an independent check of the dynamics on the continuous joints)."""

    class Passive:
        def reset(self, t0, measurement):
            pass

        def update(self, t, measurement):
            return np.zeros(6)

    q0 = configuration_of(kinova, THETA0)
    v0 = np.array([2.0, 0.0, 0.0, -3.0, 0.0, 4.0])
    pin_model = kinova.pinocchio_model
    data = pin_model.createData()

    def energy_spread(dt):
        result = Simulator(kinova, Passive(), dt=dt, max_joint_speed=1e4).run(1.0, q0=q0, v0=v0)
        energies = [
            0.5 * v @ kinova.mass_matrix(q) @ v + pin.computePotentialEnergy(pin_model, data, q)
            for q, v in zip(result.q, result.v, strict=True)
        ]
        return np.ptp(energies), abs(np.array(energies)).max(), result

    coarse, _, _ = energy_spread(5e-4)
    fine, scale, result = energy_spread(2.5e-4)
    assert fine < ENERGY_RTOL * scale
    assert coarse / fine > 10.0  # fourth order (16 in theory): the chart adds no first-order error
    np.testing.assert_allclose(np.linalg.norm(result.q[:, :2], axis=1), 1.0, atol=1e-12)  # cos^2 + sin^2
    assert abs(result.v[:, 0]).max() > 0.5  # joint 1 did move


def test_computed_torque_tracks_through_the_wrap(kinova):
    reference = Quintic(THETA0, THETA0 + TURN, 2.0)
    assert reference.dim == kinova.nv
    result = Simulator(kinova, ComputedTorque(kinova, reference, 100.0, 20.0), dt=1e-3).run(
        3.0, q0=configuration_of(kinova, THETA0)
    )
    assert np.abs(result.telemetry["q_error"]).max() < TRACKING_TOL
    final = angles_of(kinova, result.q[-1])
    wrapped = np.angle(np.exp(1j * (THETA0 + TURN)))
    for joint in range(6):
        target = wrapped[joint] if joint in CONTINUOUS else (THETA0 + TURN)[joint]
        assert final[joint] == pytest.approx(target, abs=TRACKING_TOL)


def test_sliding_adaptive_with_transferred_gains_on_the_kinova(kinova):
    reference = Quintic(THETA0, THETA0 + TURN, 2.0)
    chosen = gains.sliding_adaptive_gains(kinova, reference, 1e-3)
    plant = kinova.with_payload(0.5)  # unknown to the controller
    result = Simulator(plant, SlidingAdaptive(kinova, reference, **chosen), dt=1e-3).run(
        3.0, q0=configuration_of(kinova, THETA0)
    )
    assert np.sqrt(np.mean(result.telemetry["q_error"] ** 2)) < 0.02  # [rad]


def test_a_reference_in_configuration_coordinates_is_refused(kinova):
    with pytest.raises(InvalidInputError, match="nv = 6 joints .*continuous joints"):
        ComputedTorque(kinova, Quintic(np.zeros(9), np.zeros(9), 1.0))
