"""The sliding adaptive and robust studies: the report's observations, computed by running the
scenarios. Where our model gives another outcome than the report's, the test states ours
(and the scenario's notes say why).

All properties here are visible on the 2 s quick runs (the same path, five times faster), so
the tests use those; the Lyapunov check that needs the full run is in test_sliding_adaptive.py.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from puma_control.cli import main
from puma_control.report.studies import get_scenario, scenarios

ADAPTIVE = ("adaptive-p1000", "adaptive-p1", "adaptive-payload")
ROBUST = (
    "robust-bound",
    "robust-constant-150",
    "robust-constant-250",
    "robust-varying-150",
    "ct-disturbed-150",
    "robust-sign-150",
)
JOINTS = (1, 2, 3)


@pytest.fixture(scope="module")
def quick_runs():
    return {name: get_scenario(name).run(quick=True) for name in ADAPTIVE + ROBUST}


def test_scenarios_are_registered():
    assert set(ADAPTIVE + ROBUST) <= set(scenarios())


def test_quick_runs_are_two_seconds(quick_runs):
    for name in ADAPTIVE + ROBUST[1:]:
        assert quick_runs[name].results["main"].t[-1] == pytest.approx(2.0), name


def test_adaptive_p1000_tracks_better_than_computed_torque_and_p1(quick_runs):
    metrics = quick_runs["adaptive-p1000"].metrics
    assert metrics["rms_error_joints_rad"] < metrics["ct_rms_error_joints_rad"]
    assert metrics["rms_error_joints_rad"] < metrics["p1_rms_error_joints_rad"]
    assert metrics["p1_rms_error_joints_rad"] == pytest.approx(
        quick_runs["adaptive-p1"].metrics["rms_error_joints_rad"]
    )
    # P = 1 adapts too slowly to beat computed torque (the report's Fig. 8 "poor tracking").
    assert quick_runs["adaptive-p1"].metrics["rms_error_joints_rad"] > metrics["ct_rms_error_joints_rad"]


def test_adaptive_learns_the_payload(quick_runs):
    metrics = quick_runs["adaptive-payload"].metrics
    assert metrics["rms_error_joints_rad"] < 0.01 * metrics["ct_rms_error_joints_rad"]
    assert metrics["base_parameter_error_final_percent"] < metrics["base_parameter_error_initial_percent"]


def test_constant_bound_and_its_independence_of_joint_one(quick_runs):
    metrics = quick_runs["robust-bound"].metrics
    values = [metrics[f"constant_bound_joint{j}_rad_per_s2"] for j in JOINTS]
    assert all(value > 0 for value in values)
    assert (
        values[2] > values[0] and values[2] > values[1]
    )  # joint 3 is the lightest: the largest bound, as in the report
    assert metrics["q1_relative_change_max_ratio"] < 1e-12


def _inside(metrics, prefix=""):
    return [metrics[f"{prefix}in_layer_after_reaching_joint{j}_percent"] for j in JOINTS]


def test_robust_150_stays_in_the_layer(quick_runs):
    metrics = quick_runs["robust-constant-150"].metrics
    assert _inside(metrics) == [100.0] * 3
    assert [metrics[f"worst_case_in_layer_joint{j}_percent"] for j in JOINTS] == [100.0] * 3


def test_robust_250_leaves_the_layer_only_where_the_bound_is_exceeded(quick_runs):
    """Report: joint 2 leaves the layer at 250 N. Ours: along the trajectory the force stays
    below the bound (constant F is a worst case over all configurations and force directions),
    so every joint stays inside; held where a joint's bound is attained and pushed in the
    direction that attains it, 250 N pushes that joint out."""
    metrics = quick_runs["robust-constant-250"].metrics
    assert max(metrics[f"peak_disturbance_over_bound_joint{j}_ratio"] for j in JOINTS) < 1.0
    assert _inside(metrics) == [100.0] * 3
    for j in JOINTS:
        assert metrics[f"worst_case_in_layer_joint{j}_percent"] < 100.0
        assert metrics[f"worst_case_max_s_over_phi_joint{j}_ratio"] > 1.0


def test_state_varying_bound_draws_a_thinner_layer_with_the_same_s(quick_runs):
    """Report (Table 2): state-varying F gives a 3-5x smaller RMS |s|. Ours: equal RMS |s|
    (inside the layer ds/dt = -lambda s + disturbance whatever F is), a thinner layer."""
    metrics = quick_runs["robust-varying-150"].metrics
    assert _inside(metrics) == [100.0] * 3
    assert metrics["table2_relative_difference_max_ratio"] < 1e-9
    for j in JOINTS:
        assert metrics[f"phi_reduction_joint{j}_percent"] > 0.0


def test_computed_torque_under_150_N_leaves_the_layer(quick_runs):
    metrics = quick_runs["ct-disturbed-150"].metrics
    assert all(value < 100.0 for value in _inside(metrics))
    assert metrics["rms_error_joints_rad"] > 10 * metrics["robust_rms_error_joints_rad"]


def test_sign_switching_chatters_and_saturation_does_not(quick_runs):
    metrics = quick_runs["robust-sign-150"].metrics
    for j in JOINTS:
        assert metrics[f"sign_s_sign_changes_joint{j}_per_s"] > 100 * max(
            metrics[f"sat_s_sign_changes_joint{j}_per_s"], 1.0
        )
        assert metrics[f"sign_rms_torque_step_joint{j}_Nm"] > 100 * metrics[f"sat_rms_torque_step_joint{j}_Nm"]


def test_metric_names_carry_units(quick_runs):
    units = (
        "_rad",
        "_m",
        "_J",
        "_s",
        "_percent",
        "_ratio",
        "_rad_per_s",
        "_rad_per_s2",
        "_deg",
        "_per_s",
        "_Nm",
        "_count",
    )
    for run in quick_runs.values():
        for key, value in run.metrics.items():
            assert key.endswith(units), f"{run.name}: {key} has no unit suffix"
            assert np.isfinite(value) or "reach_time" in key, f"{run.name}: {key} = {value}"


def test_figures_are_named_with_the_report_figure_numbers(quick_runs):
    expected = {
        "adaptive-p1000": {"fig07_adaptive_p1000_joints", "fig07_adaptive_p1000_parameters"},
        "adaptive-p1": {"fig08_adaptive_p1_joints", "fig08_adaptive_p1_parameters"},
        "robust-bound": {"fig09_disturbance_bound_surfaces"},
        "robust-constant-250": {"fig14_robust_constant_250_joints", "fig15_robust_constant_250_sliding"},
        "robust-constant-150": {"fig16_robust_constant_150_joints", "fig17_robust_constant_150_sliding"},
        "robust-varying-150": {
            "fig18_robust_varying_150_joints",
            "fig19_robust_varying_150_sliding",
            "fig20_robust_varying_150_joint3_layer",
        },
        "ct-disturbed-150": {
            "fig21_ct_disturbed_150_joints",
            "fig22_ct_disturbed_150_sliding",
            "fig23_disturbed_150_cartesian",
        },
    }
    for name, stems in expected.items():
        assert stems <= set(quick_runs[name].figures()), name


def test_cli_runs_a_robust_scenario_with_figures(tmp_path, capsys):
    assert main(["run", "robust-varying-150", "--quick", "--plot", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "table2_varying_rms_s_joint1_rad_per_s" in out and "Table 2" in out
    folder = tmp_path / "robust-varying-150"
    saved = json.loads((folder / "robust-varying-150__metrics.json").read_text())
    assert saved["metrics"]["in_layer_after_reaching_joint2_percent"] == 100.0
    assert (folder / "fig19_robust_varying_150_sliding.png").is_file()
    assert (folder / "robust-varying-150__constant_F.npz").is_file()
