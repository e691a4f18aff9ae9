"""The study metrics that claims read, each against an independent computation on a
synthetic run whose answer is known (issue 15: every metric behind a claim)."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.report.setups import joint_tracking
from puma_control.robots import load_puma
from puma_control.simulation.result import SimulationResult

DT = 1e-3  # [s]


def synthetic_run(t: np.ndarray, q: np.ndarray, model, **extra) -> SimulationResult:
    """A run with the given joint path (the end-effector from the model's kinematics)."""
    n = t.size
    zeros3 = np.zeros((n, 3))
    return SimulationResult(
        t=t,
        q=q,
        v=np.gradient(q, t, axis=0),
        tau=np.zeros_like(q),
        tau_command=np.zeros_like(q),
        ee_position=np.array([model.frame_position(qi) for qi in q]),
        ee_velocity=zeros3,
        external_wrench=np.zeros((n, 6)),
        contact_force=extra.pop("contact_force", zeros3),
        telemetry=extra.pop("telemetry", {}),
        environment=extra.pop("environment", {}),
    )


def test_joint_and_cartesian_errors_are_measured_against_the_desired_path():
    model = load_puma("planar")
    t = np.arange(0.0, 1.0 + DT / 2, DT)
    q_desired = np.array([0.0, 0.8, -2.4]) + 0.2 * np.sin(2 * np.pi * t)[:, None] * np.array([1.0, 0.5, -0.5])
    offset = np.array([0.01, -0.02, 0.005])  # [rad], constant
    run = synthetic_run(t, q_desired + offset, model, telemetry={"q_desired": q_desired})
    metrics = joint_tracking(run, model)
    np.testing.assert_allclose(metrics.rms_error_joint_rad, np.abs(offset), rtol=1e-9)
    np.testing.assert_allclose(metrics.max_error_joint_rad, np.abs(offset), rtol=1e-9)
    assert metrics.rms_error_joints_rad == pytest.approx(np.sqrt(np.mean(offset**2)), rel=1e-9)
    desired = np.array([model.frame_position(qi) for qi in q_desired])
    distance = np.linalg.norm(run.ee_position - desired, axis=1)
    assert metrics.max_error_cartesian_m == pytest.approx(distance.max(), rel=1e-9)
    assert metrics.rms_error_cartesian_m == pytest.approx(np.sqrt(np.mean(distance**2)), rel=2e-3)
    assert metrics.max_error_cartesian_m > 1e-3  # an error against the actual path would be 0


def test_hybrid_phase_settling_and_engagement_from_a_synthetic_run():
    from puma_control.report.studies.hybrid_force import hybrid_metrics
    from puma_control.report.studies.hybrid_loop import DESIRED_FORCE

    model = load_puma("planar")
    t = np.arange(0.0, 4.0 + DT / 2, DT)
    q = np.tile([0.0, 1.13, -2.7], (t.size, 1))
    t_contact, omega, lag = 0.5, 2 * np.pi * 4.0, np.radians(-99.0)
    after = np.clip(t - t_contact, 0.0, None)
    envelope = np.where(t >= t_contact, np.exp(-1.5 * after), 0.0)
    # f_d - f = 10 e^{-1.5 t'} cos(w t'); z_d - z lags it by 99 degrees.
    force_error = 10.0 * envelope * np.cos(omega * after)
    z_error = 0.002 * envelope * np.cos(omega * after + lag)
    force = np.where(t >= t_contact, DESIRED_FORCE - force_error, 0.0)
    contact_force = np.zeros((t.size, 3))
    contact_force[:, 0] = force  # the tool pushes along +x
    p_error = np.zeros((t.size, 3))
    p_error[:, 2] = -z_error  # telemetry p_error is p - p_d
    engaged = (t >= t_contact).astype(float)
    run = synthetic_run(
        t,
        q,
        model,
        contact_force=contact_force,
        telemetry={"engaged": engaged, "engagements": np.cumsum(np.diff(engaged, prepend=0.0) > 0), "p_error": p_error},
        environment={"spring_wall.in_contact": engaged},
    )
    metrics = hybrid_metrics(run)
    assert metrics.first_contact_s == pytest.approx(t_contact) and metrics.engaged_s == pytest.approx(t_contact)
    assert metrics.engagements_count == 1
    # The decaying envelope biases the FFT phase by a few degrees; a flipped sign would give +81.
    assert metrics.force_z_error_phase_deg == pytest.approx(-99.0, abs=5.0)
    # |e| < 2 % of 25 N = 0.5 N for good once 10 e^{-1.5 t'} < 0.5 (envelope bound): t' < ln(20)/1.5.
    assert 0.0 < metrics.force_settling_time_s <= np.log(20.0) / 1.5 + DT
    assert metrics.force_decay_rate_per_s == pytest.approx(1.5, rel=0.05)
    assert metrics.steady_state_force_error_N == pytest.approx(np.mean(force_error[t >= t[-1] - 0.5]), abs=1e-12)
    assert metrics.z_position_error_peak_mm == pytest.approx(1e3 * np.abs(z_error).max(), rel=1e-9)


def test_share_of_time_the_layer_is_ten_times_wider_than_s():
    from puma_control.report.studies.robust_varying import wider_than_s

    t = np.arange(0.0, 2.0 + DT / 2, DT)
    phi = np.full(t.size, 1.0)
    s = 0.5 * np.sin(2 * np.pi * t)  # |s| < phi/10 = 0.1 where |sin| < 0.2
    share, longest = wider_than_s(t, s, phi, reach_time=0.0)
    expected = 4 * np.arcsin(0.2) / (2 * np.pi)  # share of a period with |sin| < 0.2
    assert share == pytest.approx(100.0 * expected, abs=0.3)
    assert longest == pytest.approx(2 * np.arcsin(0.2) / (2 * np.pi), abs=2 * DT)
    share_late, _ = wider_than_s(t, s, phi, reach_time=1.0)
    assert share_late == pytest.approx(share, abs=0.5)


def test_lyapunov_rise_of_the_adaptive_metrics_uses_the_running_minimum():
    from puma_control.analysis.signal_measures import largest_rise

    v = np.array([4.0, 3.0, 3.2, 1.0, 1.05, 0.5])
    assert largest_rise(v) == pytest.approx(0.2)
    assert largest_rise(v) != pytest.approx(np.max(v - np.maximum.accumulate(v)))
