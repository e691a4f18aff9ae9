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


def first_order(t: np.ndarray, start: float, tau: float, before: float, after: float) -> np.ndarray:
    """``before`` until ``start``, then an exponential approach to ``after`` with time constant tau."""
    rise = 1.0 - np.exp(-np.clip(t - start, 0.0, None) / tau)
    return np.where(t >= start, before + (after - before) * rise, before)


def test_parallel_metrics_per_step_and_the_filter_in_step_2_from_a_synthetic_run():
    from puma_control.report.studies.force_control import FORCE_LEVELS, force_study_setup
    from puma_control.report.studies.parallel_force import END_WINDOW, parallel_metrics

    model = load_puma("planar")
    setup = force_study_setup()
    steps = (1.0, 3.0, 5.0)  # [s]
    t = np.arange(7001) / 1000.0  # to 7 s; k / 1000 is the double nearest k ms, so 6.8 s = 7 s - 0.2 s is a sample
    levels = (0.0, *FORCE_LEVELS)  # 0 -> 25 -> 15 -> 0 N
    taus = (0.1, 0.2, 0.15)  # [s]
    offsets = (0.2, -0.1, 0.15)  # [N] where each step settles, inside its 2 % band
    force = np.zeros(t.size)
    for i, start in enumerate(steps):
        previous = force[np.searchsorted(t, start) - 1]
        segment = first_order(t, start, taus[i], previous, levels[i + 1] + offsets[i])
        force = np.where(t >= start, segment, force)
    contact_force = np.zeros((t.size, 3))
    contact_force[:, 0] = force  # along the push direction +x
    contact_force[:, 1] = 100.0  # across it: not part of the contact force along +x
    # joints off the desired path by a known amount at the end of each step
    joint_offsets = np.array([[0.01, 0.0, 0.0], [0.0, -0.02, 0.0], [0.0, 0.0, 0.03]])  # [rad]
    q = np.tile(setup.q0, (t.size, 1))
    for i, start in enumerate(steps):
        q[t >= start] = setup.q0 + joint_offsets[i]
    in_contact = np.ones(t.size)
    in_contact[t >= 6.9] = 0.0  # the last 0.1 s of the 0.2 s end window of step 3
    offset = np.linspace(0.0, 0.01, t.size)  # [m] the wall's surface moves 10 mm along its normal (-x) by the end
    depth = np.full(t.size, -0.004)  # [m] flange 4 mm off the surface at the end
    filter_position = np.zeros((t.size, 3))
    filter_position[:, 0] = np.where(t < steps[2], 4e-3 + 1e-3 * t, 9e-3)  # [m]
    filter_position[:, 1] = 1.0
    # in step 2 (from 3 s to 5 s) the filter's rate decays; 1 m/s outside step 2 must not count
    in_step2 = (t >= steps[1]) & (t < steps[2])
    decay = np.exp(-(t - steps[1]) / 0.3)
    velocity = np.zeros((t.size, 3))
    velocity[:, 0] = np.where(in_step2, -0.05 * decay, 1.0)  # [m/s]
    velocity[:, 1] = 5.0
    acceleration = np.zeros((t.size, 3))
    acceleration[:, 0] = np.where(in_step2, 0.2 * decay, -3.0)  # [m/s^2]
    acceleration[:, 2] = 7.0
    p_desired = np.tile(model.frame_position(setup.q0), (t.size, 1))
    run = synthetic_run(
        t,
        q,
        model,
        contact_force=contact_force,
        telemetry={
            "p_desired": p_desired,
            "filter_position": filter_position,
            "filter_velocity": velocity,
            "filter_acceleration": acceleration,
        },
        environment={"spring_wall.in_contact": in_contact, "spring_wall.offset": offset, "spring_wall.depth": depth},
    )
    run.metadata["step_times"] = list(steps)
    metrics = parallel_metrics(run, setup)

    # y = y_inf + A e^{-s/tau} with y_inf = level + c: inside |y - level| <= b |S| once
    # c + A e^{-s/tau} = sign(A) b |S|; the peak of z = (y - previous level) / S is y_inf's
    for i in range(3):
        size = levels[i + 1] - levels[i]
        start_value = levels[i] + (offsets[i - 1] if i else 0.0)
        final_value = levels[i + 1] + offsets[i]
        amplitude = start_value - final_value
        band = 0.02 * abs(size)
        expected = -taus[i] * np.log((np.sign(amplitude) * band - offsets[i]) / amplitude)
        assert metrics.settling_time_step_s[i] == pytest.approx(expected, abs=2 * DT)
        assert metrics.overshoot_step_percent[i] == pytest.approx(100.0 * max(0.0, offsets[i] / size), abs=1e-2)
        assert metrics.force_error_end_step_N[i] == pytest.approx(-offsets[i], abs=1e-3)
        assert metrics.joint_deviation_end_step_rad[i] == pytest.approx(np.abs(joint_offsets[i]).sum(), rel=1e-6)
    # end windows [end - 0.2 s, end): 200 samples; in step 3 the last 100 are out of contact
    np.testing.assert_allclose(metrics.in_contact_end_step_percent, [100.0, 100.0, 50.0], atol=1e-9)
    assert metrics.flange_gap_to_wall_end_mm == pytest.approx(4.0)
    # desired point 50 mm in front of the rest surface, which moved 10 mm toward it
    assert metrics.reference_inside_wall_end_mm == pytest.approx(-40.0, rel=1e-9)
    assert END_WINDOW == 0.2
    last_before_step3 = t[t < steps[2]][-1]
    assert metrics.filter_position_end_step2_mm == pytest.approx(4.0 + last_before_step3, rel=1e-9)
    assert metrics.filter_speed_peak_step2_mm_per_s == pytest.approx(50.0, rel=1e-6)
    assert metrics.filter_speed_end_step2_mm_per_s == pytest.approx(50.0 * np.exp(-1.8 / 0.3), rel=0.01)
    assert metrics.filter_acceleration_peak_step2_mm_per_s2 == pytest.approx(200.0, rel=1e-6)
    assert metrics.filter_acceleration_end_step2_mm_per_s2 == pytest.approx(200.0 * np.exp(-1.8 / 0.3), rel=0.01)


class _RecordedAdaptive:
    """What adaptive_run_metrics reads of a controller: its Lyapunov function along a run and
    its base-parameter map (None: estimates are standard parameters)."""

    base = None

    def __init__(self, lyapunov: np.ndarray) -> None:
        self._lyapunov = lyapunov
        self.asked: list[tuple] = []

    def lyapunov(self, result, plant) -> np.ndarray:
        self.asked.append((result, plant))
        return self._lyapunov


def test_adaptive_run_metrics_lyapunov_and_base_parameter_errors():
    from puma_control.model.base_parameters import base_parameters
    from puma_control.report.studies.adaptive import adaptive_run_metrics

    model = load_puma("planar")
    t = np.arange(0.0, 0.5 + DT / 2, DT)
    q = np.tile([0.0, 0.8, -2.4], (t.size, 1))
    truth = model.parameters()
    estimates = np.tile(truth, (t.size, 1))
    estimates[0] = 1.1 * truth  # every parameter 10 % high at the start, exact at the end
    lyapunov = np.full(t.size, 5.0)  # [J]
    lyapunov[100:] = 2.0
    lyapunov[300:] = 2.7  # a rise of 0.7 J over the running minimum (not over the start)
    run = synthetic_run(t, q, model, telemetry={"q_desired": q, "parameter_estimate": estimates})
    recorded = _RecordedAdaptive(lyapunov)
    metrics = adaptive_run_metrics(run, model, recorded)
    assert len(recorded.asked) == 1 and recorded.asked[0][0] is run and recorded.asked[0][1] is model
    assert metrics.lyapunov_initial_J == 5.0
    assert metrics.lyapunov_final_J == 2.7
    assert metrics.lyapunov_max_rise_J == pytest.approx(0.7, rel=1e-9)
    # the base parameters are linear in the standard ones: 10 % high stays 10 % high
    assert metrics.base_parameter_error_initial_percent == pytest.approx(10.0, rel=1e-9)
    assert metrics.base_parameter_error_final_percent == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_array_equal(run.telemetry["lyapunov_J"], lyapunov)
    assert run.metadata["true_parameters"] == [float(v) for v in truth]
    assert metrics.tracking.rms_error_joints_rad == 0.0
    # estimates already in base coordinates (a controller with a base map) are compared directly
    base = base_parameters(model)
    recorded = _RecordedAdaptive(lyapunov)
    recorded.base = base
    in_base = np.tile(base.from_standard(truth), (t.size, 1))
    in_base[-1] *= 0.8
    run_base = synthetic_run(t, q, model, telemetry={"q_desired": q, "parameter_estimate": in_base})
    metrics_base = adaptive_run_metrics(run_base, model, recorded)
    assert metrics_base.base_parameter_error_initial_percent == pytest.approx(0.0, abs=1e-9)
    assert metrics_base.base_parameter_error_final_percent == pytest.approx(20.0, rel=1e-9)


def test_flat_joint_tracking_metrics_are_the_typed_ones_under_a_prefix():
    from puma_control.report.setups import joint_tracking_metrics

    model = load_puma("planar")
    t = np.arange(0.0, 0.2 + DT / 2, DT)
    q_desired = np.tile([0.0, 0.8, -2.4], (t.size, 1))
    offset = np.array([0.01, -0.02, 0.04])  # [rad]
    run = synthetic_run(t, q_desired + offset, model, telemetry={"q_desired": q_desired})
    flat = joint_tracking_metrics(run, model, "ct_")
    for j in range(3):
        assert flat[f"ct_rms_error_joint{j + 1}_rad"] == pytest.approx(abs(offset[j]), rel=1e-9)
        assert flat[f"ct_max_error_joint{j + 1}_rad"] == pytest.approx(abs(offset[j]), rel=1e-9)
    assert flat["ct_rms_error_joints_rad"] == pytest.approx(np.sqrt(np.mean(offset**2)), rel=1e-9)
    assert set(joint_tracking_metrics(run, model)) == {key.removeprefix("ct_") for key in flat}


BINARY_DT = 2.0**-10  # [s] a step whose multiples are exact: window edges fall on samples


def hybrid_run(error: np.ndarray, t: np.ndarray, t_contact: float, engaged: np.ndarray, z_error: np.ndarray):
    """A hybrid run with the force error f_d - f = ``error`` from ``t_contact`` on (0 N before),
    the engagement flags ``engaged`` and z_d - z = ``z_error``."""
    from puma_control.report.studies.hybrid_loop import DESIRED_FORCE

    model = load_puma("planar")
    q = np.tile([0.0, 1.13, -2.7], (t.size, 1))
    contact_force = np.zeros((t.size, 3))
    contact_force[:, 0] = np.where(t >= t_contact, DESIRED_FORCE - error, 0.0)
    contact_force[:, 2] = 40.0  # across the push direction: not part of the contact force
    p_error = np.zeros((t.size, 3))
    p_error[:, 2] = -z_error  # telemetry p_error is p - p_d
    p_error[:, 0] = 1.0
    rises = np.diff(engaged, prepend=0.0) > 0
    return synthetic_run(
        t,
        q,
        model,
        contact_force=contact_force,
        telemetry={"engaged": engaged, "engagements": np.cumsum(rises), "p_error": p_error},
        environment={"spring_wall.in_contact": (t >= t_contact).astype(float)},
    )


def test_hybrid_windows_settling_and_engagements_at_exact_sample_edges():
    from puma_control.report.studies.hybrid_force import hybrid_metrics

    t = np.arange(4097) * BINARY_DT  # 0 ... 4 s
    t_contact, t_engage = 0.25, 0.5  # [s]
    # f_d - f: outside the 2 % band (0.5 N) to 2.5 s; exactly on the band's edge to 3 s; 0.1 N then
    error = np.select(
        [t < 0.75, t == 0.75, t < 1.75, t == 1.75, t <= 2.5, t <= 3.0],
        [5.0, 2.0, 0.9, -1.0, -0.8, 0.5],
        0.1,
    )
    engaged = (t >= t_engage).astype(float)
    engaged[-2] = 0.0  # lost and regained on the last sample: two engagements in all
    z_error = np.where(t < t_engage, 0.010, 0.001)  # [m]
    z_error[t == t_engage] = 0.003  # the largest z error after engagement is at engagement
    metrics = hybrid_metrics(hybrid_run(error, t, t_contact, engaged, z_error))
    assert metrics.first_contact_s == t_contact and metrics.engaged_s == t_engage
    assert metrics.engagements_count == 2
    # window [t_e + 0.25, t_e + 1.25] = [0.75, 1.75] s, both edges included: 2.0 - (-1.0) N
    assert metrics.force_peak_to_peak_N == pytest.approx(3.0, abs=1e-12)
    # last sample outside the band at 2.5 s (the band's edge is inside): settled one sample later
    assert metrics.force_settling_time_s == pytest.approx(2.5 + BINARY_DT - t_engage, abs=1e-12)
    assert metrics.steady_state_force_error_N == pytest.approx(0.1, abs=1e-12)
    assert metrics.z_position_error_peak_mm == pytest.approx(3.0, rel=1e-12)


def test_hybrid_settling_on_the_last_sample_and_never():
    from puma_control.report.studies.hybrid_force import hybrid_metrics

    t = np.arange(4097) * BINARY_DT
    engaged = (t >= 0.5).astype(float)
    z_error = np.full(t.size, 0.001)
    error = np.where(t < t[-1], 3.0 + 0.1 * np.sin(40 * t), 0.0)  # inside the band only at the last sample
    settled_last = hybrid_metrics(hybrid_run(error, t, 0.25, engaged, z_error))
    assert settled_last.force_settling_time_s == pytest.approx(t[-1] - 0.5, abs=1e-12)
    never = hybrid_metrics(hybrid_run(3.0 + 0.1 * np.sin(40 * t), t, 0.25, engaged, z_error))
    assert np.isnan(never.force_settling_time_s)


def test_hybrid_metrics_of_a_run_that_never_touches_the_wall_are_nan():
    from puma_control.report.studies.hybrid_force import hybrid_metrics

    t = np.arange(2049) * BINARY_DT
    run = hybrid_run(np.full(t.size, 1.0), t, np.inf, np.zeros(t.size), np.zeros(t.size))
    metrics = hybrid_metrics(run)
    assert np.isnan(metrics.first_contact_s) and np.isnan(metrics.engaged_s)
    assert metrics.engagements_count == 0
    assert np.isnan(metrics.force_peak_to_peak_N) and np.isnan(metrics.z_position_error_peak_mm)
    assert np.isnan(metrics.force_decay_rate_per_s) and np.isnan(metrics.force_z_error_phase_deg)


def test_hybrid_phase_over_whole_periods_from_the_window_start_and_the_decay_window():
    from puma_control.report.studies.hybrid_force import hybrid_metrics

    t = np.arange(4097) * BINARY_DT
    t_engage = 0.5
    engaged = (t >= t_engage).astype(float)
    late = t >= t_engage + 0.25
    periods = 13  # whole periods over the samples from t_e + 0.25 s to the end
    frequency = periods / (late.sum() * BINARY_DT)
    omega, lag = 2 * np.pi * frequency, np.radians(-120.0)
    error = np.where(late, 2.0 * np.cos(omega * (t - 0.75)), 1.0)
    z_error = np.where(late, 0.002 * np.cos(omega * (t - 0.75) + lag), 0.0)
    metrics = hybrid_metrics(hybrid_run(error, t, 0.25, engaged, z_error))
    assert metrics.force_z_error_phase_deg == pytest.approx(-120.0, abs=1e-6)

    # decay: extrema of a zigzag error after engagement, not on one exponential; the fit uses
    # those from t_e + 0.3 s to t_e + 2 s
    samples = 512 + np.array([0, 410, 614, 922, 1229, 1536, 1843, 2458, 2765, 3000])
    values = np.array([0.0, 4.0, -2.0, 1.5, -0.6, 0.5, -0.1, 0.08, -0.07, 0.0])
    zigzag = np.interp(t, t[samples], values)
    metrics = hybrid_metrics(hybrid_run(zigzag, t, 0.25, engaged, np.zeros(t.size)))
    fitted = samples[1:7]
    slope = np.polyfit(t[fitted], np.log(np.abs(values[1:7])), 1)[0]
    assert metrics.force_decay_rate_per_s == pytest.approx(-slope, rel=1e-9)


def test_share_of_time_counts_the_reaching_sample_and_a_strict_factor_of_ten():
    from puma_control.report.studies.robust_varying import wider_than_s

    t = np.arange(9) * 0.125  # [s]
    phi = np.ones(9)
    s = np.ones(9)
    s[4] = 0.0  # phi > 10 |s| at the reaching sample only
    s[6] = 0.1  # phi = 10 |s| exactly: not wider
    share, longest = wider_than_s(t, s, phi, reach_time=t[4])
    assert share == pytest.approx(100.0 * 0.125 / 0.5)  # one step of the 0.5 s after reaching
    assert longest == pytest.approx(0.125)
