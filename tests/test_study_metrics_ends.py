"""Study metrics that read the first or the last samples of a run, or a window whose edge
falls on a sample: synthetic runs whose values differ at exactly those samples, so reading a
neighbouring sample or dropping the edge one changes the answer."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.robots import load_puma
from puma_control.simulation.result import SimulationResult

DT = 1e-3  # [s]


def synthetic_run(t: np.ndarray, q: np.ndarray, model, **extra) -> SimulationResult:
    """A run with the given joint path (the end-effector from the model's kinematics)."""
    n = t.size
    return SimulationResult(
        t=t,
        q=q,
        v=np.gradient(q, t, axis=0),
        tau=np.zeros_like(q),
        tau_command=np.zeros_like(q),
        ee_position=np.array([model.frame_position(qi) for qi in q]),
        ee_velocity=np.zeros((n, 3)),
        external_wrench=np.zeros((n, 6)),
        contact_force=extra.pop("contact_force", np.zeros((n, 3))),
        telemetry=extra.pop("telemetry", {}),
        environment=extra.pop("environment", {}),
    )


class _RecordedAdaptive:
    """What adaptive_run_metrics reads of a controller: a recorded Lyapunov function and no
    base-parameter map (estimates are standard parameters)."""

    base = None

    def __init__(self, lyapunov: np.ndarray) -> None:
        self._lyapunov = lyapunov

    def lyapunov(self, result, plant) -> np.ndarray:
        return self._lyapunov


def test_the_lyapunov_function_is_read_at_the_first_and_the_last_sample():
    from puma_control.report.studies.adaptive import adaptive_run_metrics

    model = load_puma("planar")
    t = np.arange(0.0, 0.1 + DT / 2, DT)
    q = np.tile([0.0, 0.8, -2.4], (t.size, 1))
    estimates = np.tile(model.parameters(), (t.size, 1))
    lyapunov = np.linspace(6.0, 2.0, t.size)  # [J] a different value at every sample
    run = synthetic_run(t, q, model, telemetry={"q_desired": q, "parameter_estimate": estimates})
    metrics = adaptive_run_metrics(run, model, _RecordedAdaptive(lyapunov))
    assert metrics.lyapunov_initial_J == 6.0
    assert metrics.lyapunov_final_J == 2.0


def test_parallel_metrics_read_the_last_sample_and_the_step_2_windows_at_their_edges():
    from puma_control.report.studies.force_control import FORCE_LEVELS, PUSH_DIRECTION, force_study_setup
    from puma_control.report.studies.parallel_force import END_WINDOW, parallel_metrics

    model = load_puma("planar")
    setup = force_study_setup()
    assert np.array_equal(PUSH_DIRECTION, [1.0, 0.0, 0.0])
    steps = (0.5, 1.0, 1.5)  # [s]
    t = np.arange(2001) / 1000.0  # to 2 s; k / 1000 is the double nearest k ms
    edge = int(np.searchsorted(t, steps[2] - END_WINDOW))  # first sample of step 2's end window
    assert t[edge] == steps[2] - END_WINDOW  # the window's edge is a sample
    last_in_step2 = int(np.searchsorted(t, steps[2])) - 1
    levels = (0.0, *FORCE_LEVELS)
    contact_force = np.zeros((t.size, 3))
    for i, start in enumerate(steps):
        contact_force[t >= start, 0] = levels[i + 1]  # the force follows each step at once
    # filter speed [m/s]: 1 m/s outside step 2 must not count; in step 2 a 50 mm/s peak
    # before the end window and a 30 mm/s one on its first sample, 10 mm/s elsewhere
    in_step2 = (t >= steps[1]) & (t < steps[2])
    velocity = np.zeros((t.size, 3))
    velocity[:, 0] = np.where(in_step2, 0.01, 1.0)
    velocity[int(np.searchsorted(t, 1.2)), 0] = -0.05
    velocity[edge, 0] = 0.03
    velocity[edge - 1, 0] = 0.04  # just before the end window
    # filter acceleration [m/s^2]: largest on the last sample of step 2 (in both windows)
    acceleration = np.zeros((t.size, 3))
    acceleration[:, 0] = np.where(in_step2, 0.1, 9.0)
    acceleration[last_in_step2, 0] = -0.4
    # the flange's depth creeps to -4 mm and the reference moves 1 mm toward the wall on the
    # last sample only: the end values are those of that sample
    depth = np.linspace(-0.010, -0.004, t.size)  # [m]
    p_desired = np.tile(model.frame_position(setup.q0), (t.size, 1))
    p_desired[-1, 0] += 0.001
    run = synthetic_run(
        t,
        np.tile(setup.q0, (t.size, 1)),
        model,
        contact_force=contact_force,
        telemetry={
            "p_desired": p_desired,
            "filter_position": np.zeros((t.size, 3)),
            "filter_velocity": velocity,
            "filter_acceleration": acceleration,
        },
        environment={
            "spring_wall.in_contact": np.ones(t.size),
            "spring_wall.offset": np.zeros(t.size),
            "spring_wall.depth": depth,
        },
    )
    run.metadata["step_times"] = list(steps)
    metrics = parallel_metrics(run, setup)
    assert metrics.flange_gap_to_wall_end_mm == pytest.approx(4.0, rel=1e-12)
    # the reference starts 50 mm in front of the wall's surface (the setup's geometry)
    assert metrics.reference_inside_wall_end_mm == pytest.approx(-50.0 + 1.0, rel=1e-9)
    assert metrics.filter_speed_peak_step2_mm_per_s == pytest.approx(50.0, rel=1e-12)
    assert metrics.filter_speed_end_step2_mm_per_s == pytest.approx(30.0, rel=1e-12)
    assert metrics.filter_acceleration_peak_step2_mm_per_s2 == pytest.approx(400.0, rel=1e-12)
    assert metrics.filter_acceleration_end_step2_mm_per_s2 == pytest.approx(400.0, rel=1e-12)
    np.testing.assert_allclose(metrics.force_error_end_step_N, 0.0, atol=1e-12)
