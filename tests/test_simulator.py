"""The closed-loop simulator: integrators, zero-order hold, plant effects, divergence, results."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers import ComputedTorque, Controller, Measurement
from puma_control.errors import InvalidInputError, SimulationDivergedError
from puma_control.robots import puma_armature, puma_friction
from puma_control.simulation import (
    MeasurementNoise,
    PlantEffects,
    SimulationResult,
    Simulator,
    rk4_step,
    semi_implicit_euler_step,
)
from puma_control.trajectories import Constant, MinimumJerk


class ZeroTorque:
    """A controller written against the protocol here, not one of the package's."""

    def reset(self, t0, measurement):
        self.calls = 0

    def update(self, t, measurement):
        self.calls += 1
        return np.zeros(measurement.q.shape)


class JointPD:
    def __init__(self, model, q_goal, kp, kd):
        self.model, self.q_goal, self.kp, self.kd = model, q_goal, kp, kd

    def reset(self, t0, measurement):
        self.seen = []

    def update(self, t, measurement):
        self.seen.append(measurement)
        return self.model.gravity(measurement.q) + self.kp * (self.q_goal - measurement.q) - self.kd * measurement.v

    def telemetry(self):
        return {"last_q": self.seen[-1].q}


def _oscillator_error(step, dt, t_end=2.0, omega=3.0):
    """Largest state error over [0, t_end] of y'' = -omega^2 y, y(0) = 1, y'(0) = 0, whose
    solution is (cos(omega t), -omega sin(omega t))."""
    derivative = lambda t, y: np.array([y[1], -(omega**2) * y[0]])  # noqa: E731
    y, worst = np.array([1.0, 0.0]), 0.0
    for k in range(1, int(round(t_end / dt)) + 1):
        y = step(derivative, (k - 1) * dt, y, dt, 1)
        exact = np.array([np.cos(omega * k * dt), -omega * np.sin(omega * k * dt)])
        worst = max(worst, float(np.linalg.norm(y - exact)))
    return worst


def test_rk4_converges_at_fourth_order():
    ratio = _oscillator_error(rk4_step, 0.02) / _oscillator_error(rk4_step, 0.01)
    assert 15.0 < ratio < 17.0  # 2^4 = 16


def test_semi_implicit_euler_converges_at_first_order():
    ratio = _oscillator_error(semi_implicit_euler_step, 0.002) / _oscillator_error(semi_implicit_euler_step, 0.001)
    assert 1.8 < ratio < 2.2  # 2^1 = 2


def test_user_controller_runs_and_satisfies_protocol():
    plant = load_puma()
    controller = JointPD(plant, np.array([0.1, 0.6, -2.9]), kp=200.0, kd=30.0)
    assert isinstance(controller, Controller)
    result = Simulator(plant, controller).run(2.0, q0=np.array([0.0, np.pi / 4, -np.pi]))
    np.testing.assert_allclose(result.q[-1], controller.q_goal, atol=2e-3)  # PD + gravity settles
    assert result.completed and len(result) == 2001
    np.testing.assert_array_equal(result.telemetry["last_q"][-1], controller.seen[-1].q)


def test_zero_order_hold_changes_torque_only_every_control_period():
    plant = load_puma()
    controller = JointPD(plant, np.array([0.3, 0.5, -2.8]), kp=100.0, kd=20.0)
    result = Simulator(plant, controller, dt=1e-3, control_period=5e-3).run(0.5, q0=np.array([0.0, np.pi / 4, -np.pi]))
    changes = np.flatnonzero(np.any(np.diff(result.tau, axis=0) != 0.0, axis=1)) + 1
    assert len(changes) > 50
    assert np.all(changes % 5 == 0)
    assert len(controller.seen) == 101  # t = 0, 5 ms, ..., 500 ms


def test_control_period_must_be_a_multiple_of_dt():
    with pytest.raises(InvalidInputError, match="whole multiple"):
        Simulator(load_puma(), ZeroTorque(), dt=1e-3, control_period=2.5e-3)


def test_free_fall_conserves_energy_and_friction_dissipates_it():
    """Zero torque: total energy is conserved (RK4); with friction, it drops by the work of
    the friction torque, integrated from the logged velocities."""
    plant = load_puma()
    q0 = np.array([0.2, 0.9, -2.5])

    def energy(result):
        kinetic = np.array([0.5 * v @ plant.mass_matrix(q) @ v for q, v in zip(result.q, result.v, strict=False)])
        nodes, weights = np.polynomial.legendre.leggauss(30)
        nodes, weights = 0.5 * (nodes + 1), 0.5 * weights
        potential = np.array(
            [sum(w * plant.gravity(s * q) @ q for s, w in zip(nodes, weights, strict=False)) for q in result.q]
        )
        return kinetic + potential

    free = Simulator(plant, ZeroTorque(), dt=1e-3).run(1.0, q0=q0)
    e_free = energy(free)
    assert np.ptp(e_free) < 1e-6 * max(1.0, abs(e_free).max())

    friction = puma_friction(3)
    damped = Simulator(plant, ZeroTorque(), dt=1e-4, effects=PlantEffects(friction=friction)).run(0.5, q0=q0)
    e_damped = energy(damped)
    power = np.array([friction.torque(v) @ v for v in damped.v])
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(damped.t))])
    assert e_damped[-1] < e_damped[0]
    np.testing.assert_allclose(e_damped - e_damped[0], work, atol=2e-3 * abs(work).max())


def test_armature_slows_the_fall():
    plant = load_puma()
    heavy = plant.with_armature(puma_armature(3))
    q0 = np.array([0.2, 0.9, -2.5])
    light_fall = Simulator(plant, ZeroTorque()).run(0.2, q0=q0).q[-1]
    heavy_fall = Simulator(heavy, ZeroTorque()).run(0.2, q0=q0).q[-1]
    assert np.linalg.norm(heavy_fall - q0) < np.linalg.norm(light_fall - q0)


def test_torque_limits_clip_the_applied_torque():
    plant = load_puma()
    limit = np.array([5.0, 5.0, 5.0])
    controller = JointPD(plant, np.array([1.0, 1.0, -2.0]), kp=500.0, kd=10.0)
    result = Simulator(plant, controller, effects=PlantEffects(torque_limit=limit)).run(
        0.2, q0=np.array([0.0, 0.5, -2.5])
    )
    assert np.abs(result.tau).max() <= 5.0 + 1e-12
    assert np.abs(result.tau_command).max() > 5.0


def test_noise_is_seeded_and_delay_shifts_measurements():
    plant = load_puma()
    q0 = np.array([0.0, 0.8, -2.8])

    def noisy(seed):
        return Simulator(
            plant, JointPD(plant, q0, 50.0, 10.0), effects=PlantEffects(noise=MeasurementNoise(q_std=1e-3, seed=seed))
        )

    a, b, c = (noisy(s).run(0.1, q0=q0) for s in (1, 1, 2))
    np.testing.assert_array_equal(a.tau, b.tau)
    assert not np.array_equal(a.tau, c.tau)

    controller = JointPD(plant, q0, 50.0, 10.0)
    Simulator(plant, controller, effects=PlantEffects(control_delay=3)).run(0.05, q0=q0, v0=np.array([1.0, 0.0, 0.0]))
    times = [m.t for m in controller.seen]
    assert times[:4] == [0.0, 0.0, 0.0, 0.0] and times[10] == pytest.approx(0.007)


def test_divergence_raises_and_keeps_the_partial_result():
    plant = load_puma()
    reference = Constant(np.array([0.5, 0.5, -2.5]))
    controller = ComputedTorque(plant, reference, kp=1e8, kd=1e2)  # far beyond what 10 ms sampling allows
    with pytest.raises(SimulationDivergedError, match=r"t = [0-9.]+ s") as info:
        Simulator(plant, controller, dt=1e-3, control_period=1e-2).run(5.0, q0=np.array([0.0, 0.8, -2.8]))
    error = info.value
    partial = error.result
    assert isinstance(partial, SimulationResult) and not partial.completed
    assert 0 < len(partial) < 5001 and partial.t[-1] < error.time
    assert np.isfinite(partial.q).all()
    assert partial.metadata["failed_at"] == error.time


def test_save_then_load_gives_identical_arrays_and_metadata(tmp_path):
    plant = load_puma()
    reference = MinimumJerk(np.array([0.0, 0.8, -2.8]), np.array([0.3, 0.5, -2.5]), duration=0.3)
    result = Simulator(plant, ComputedTorque(load_puma("planar"), reference)).run(0.3, q0=np.array([0.0, 0.8, -2.8]))
    path = result.save(tmp_path / "run")
    assert path.suffix == ".npz"
    loaded = SimulationResult.load(path)
    for key, value in result.to_dict().items():
        np.testing.assert_array_equal(loaded.to_dict()[key], value)
    assert loaded.metadata == result.metadata
    assert loaded.metadata["controller"]["model"] == "puma560_planar_3dof"
    assert loaded.metadata["plant"]["variant"] == "true"
    with np.load(path, allow_pickle=False) as raw:  # loads without pickle
        assert "q" in raw.files


def test_measurement_carries_contact_force_only_with_an_environment():
    plant = load_puma()
    controller = JointPD(plant, np.array([0.0, 0.8, -2.8]), 50.0, 10.0)
    Simulator(plant, controller).run(0.01, q0=np.array([0.0, 0.8, -2.8]))
    assert isinstance(controller.seen[0], Measurement) and controller.seen[0].contact_force is None


def test_pushing_into_a_wall_measures_a_positive_contact_force_equal_to_k_times_depth():
    """Sign convention end to end: a joint PD whose goal lies 2 cm behind a wall (normal -x)
    presses into it; the sensor reads +x force (what the tool applies), equal to k * depth."""
    from puma_control.environment import Environment, PenaltyWall

    plant = load_puma()
    q_start = np.array([0.0, np.pi / 4, -np.pi])
    p_start = plant.frame_position(q_start)
    wall = PenaltyWall(
        point=p_start + np.array([0.01, 0.0, 0.0]), normal=[-1.0, 0.0, 0.0], stiffness=1e4, ee_mass=13.42
    )

    class PushX:  # task-space spring toward a point 3 cm beyond the start, plus gravity
        def reset(self, t0, measurement):
            pass

        def update(self, t, measurement):
            q, v = measurement.q, measurement.v
            jacobian = plant.frame_jacobian(q)[:3]
            force = 200.0 * (p_start + np.array([0.03, 0.0, 0.0]) - plant.frame_position(q)) - 30.0 * jacobian @ v
            return plant.gravity(q) + jacobian.T @ force - 2.0 * v

    result = Simulator(plant, PushX(), environment=Environment([wall])).run(3.0, q0=q_start)
    depth = result.environment["wall.depth"][-1]
    assert depth > 0.0
    # (the residual 1e-5 N is the contact damper: the arm still creeps at 1e-8 m/s after 3 s)
    np.testing.assert_allclose(result.contact_force[-1], [1e4 * depth, 0.0, 0.0], atol=1e-3)
    np.testing.assert_allclose(result.external_wrench[-1, :3], -result.contact_force[-1], atol=1e-12)
    # The spring of the controller (200 N/m over 3 cm - 1 cm - depth) balances the wall.
    assert result.contact_force[-1, 0] == pytest.approx(200.0 * (0.02 - depth), rel=1e-3)
