"""The computed-torque study: scenarios run and give what the physics says."""

from __future__ import annotations

import json

import numpy as np
import pytest

from puma_control.cli import main
from puma_control.report.setups import report_joint_trajectory
from puma_control.report.studies import get_scenario, scenarios
from puma_control.report.studies.computed_torque import run_computed_torque

MATCHED_RMS_LIMIT = 1e-4  # [rad], the bar for "perfect tracking"


@pytest.fixture(scope="module")
def full_runs():
    return {name: get_scenario(name).run() for name in ("ct-matched", "ct-mismatched", "ct-payload")}


def test_shared_trajectory_moves_all_three_joints_and_rests_at_the_ends():
    reference = report_joint_trajectory()
    samples = reference.sample(np.linspace(0.0, 10.0, 1001))
    assert np.all(np.ptp(samples.position, axis=0) > 0.5)
    np.testing.assert_allclose(samples.velocity[[0, -1]], 0.0, atol=1e-12)


def test_matched_models_track_perfectly(full_runs):
    metrics = full_runs["ct-matched"].metrics
    assert metrics["rms_error_joints_rad"] < MATCHED_RMS_LIMIT
    for j in (1, 2, 3):
        assert metrics[f"rms_error_joint{j}_rad"] < MATCHED_RMS_LIMIT


def test_model_errors_degrade_tracking(full_runs):
    matched = full_runs["ct-matched"].metrics["rms_error_joints_rad"]
    mismatched = full_runs["ct-mismatched"].metrics
    payload = full_runs["ct-payload"].metrics["rms_error_joints_rad"]
    assert mismatched["rms_error_joints_rad"] > 10 * matched
    assert payload > mismatched["rms_error_joints_rad"]
    # The planar model's error is in H11 (joint-1 inertia): joint 1 suffers most, joint 2 least.
    assert mismatched["rms_error_joint1_rad"] > mismatched["rms_error_joint3_rad"] > mismatched["rms_error_joint2_rad"]


def test_matched_error_shrinks_with_the_step():
    """The matched run's residual is the zero-order hold's: halving dt halves it."""
    from puma_control.controllers import ComputedTorque
    from puma_control.robots import load_puma
    from puma_control.simulation import Simulator

    reference = report_joint_trajectory(2.0)
    errors = []
    for dt in (2e-3, 1e-3):
        controller = ComputedTorque(load_puma("planar"), reference, kp=100.0, kd=20.0)
        result = Simulator(load_puma("planar"), controller, dt=dt).run(2.0, q0=reference.evaluate(0.0).position)
        errors.append(np.sqrt(np.mean(result.telemetry["q_error"] ** 2)))
    assert 1.6 < errors[0] / errors[1] < 2.4


def test_registry_and_cli_run_write_results_metrics_and_figures(tmp_path, capsys):
    assert {"ct-matched", "ct-mismatched", "ct-payload"} <= set(scenarios())
    assert main(["list"]) == 0
    assert "ct-payload" in capsys.readouterr().out
    assert main(["run", "ct-mismatched", "--quick", "--plot", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "rms_error_joints_rad" in out and "wall time" in out
    folder = tmp_path / "ct-mismatched"
    assert (folder / "ct-mismatched__main.npz").is_file()
    saved = json.loads((folder / "ct-mismatched__metrics.json").read_text())
    assert saved["metrics"]["rms_error_joints_rad"] > 0
    assert sorted(p.name for p in folder.glob("*.png")) == [
        "ct_mismatched_errors.png",
        "fig04_ct_mismatched_joints.png",
        "fig05_ct_mismatched_cartesian.png",
    ]


def test_unknown_scenario_is_a_clear_error(capsys):
    assert main(["run", "ct-nope"]) == 2
    assert "unknown scenario 'ct-nope'" in capsys.readouterr().err


def test_quick_run_is_short():
    result, _, _ = run_computed_torque("planar", quick=True)
    assert result.t[-1] == pytest.approx(2.0)
