"""The interaction studies (impedance, parallel and hybrid force control) as scenarios: each
quick run shows what the physics says, and the registry, figures and saving work."""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.figure import Figure

from puma_control.cli import main
from puma_control.report.studies import get_scenario, scenarios
from puma_control.report.studies.force_control import PUSH_DIRECTION
from puma_control.report.studies.hybrid_force import KDF_VALUES
from puma_control.report.studies.impedance import second_order_overshoot
from puma_control.simulation.result import SimulationResult

NAMES = ("impedance-wall", "impedance-step", "parallel-force", "hybrid-force", "hybrid-kdf-sweep")
DISPLACEMENT_TOLERANCE_MM = 1.0  # the bar for the static displacement F/K
FORCE_ERROR_TOLERANCE_N = 0.1  # the bar for "zero steady-state force error"
OVERSHOOT_TOLERANCE = 0.5  # [percentage points]


@pytest.fixture(scope="module")
def runs():
    return {name: get_scenario(name).run(quick=True) for name in NAMES}


def test_registered_and_listed(capsys):
    assert set(NAMES) <= set(scenarios())
    assert main(["list"]) == 0
    listing = capsys.readouterr().out
    assert all(name in listing for name in NAMES)


def test_impedance_wall_static_displacement_is_f_over_k(runs):
    metrics = runs["impedance-wall"].metrics
    for label in ("planar", "true"):  # both plants share their gravity torques: the same static point
        assert abs(metrics[f"displacement_along_push_{label}_mm"] - 200.0) < DISPLACEMENT_TOLERANCE_MM
        assert abs(metrics[f"z_displacement_{label}_mm"]) < DISPLACEMENT_TOLERANCE_MM
        # Sign: the sensor reads the force the flange applies to the wall, +x here, equal to the push.
        assert metrics[f"wall_force_final_{label}_N"] == pytest.approx(20.0, abs=0.05)
    # An unknown 2 kg point mass at the flange is a pure task force along -z: x unchanged, z sags m g / K_zz.
    assert abs(metrics["displacement_along_push_payload_mm"] - 200.0) < DISPLACEMENT_TOLERANCE_MM
    assert metrics["z_displacement_payload_mm"] == pytest.approx(-2.0 * 9.81 / 1000.0 * 1e3, abs=0.2)
    # A tool whose COM lies beyond the flange: its weight's moment is a task force with an x part, so x shifts
    # by K^-1 (-J^-T (g_plant - g_model)), as the static balance at the end pose predicts.
    tool = metrics["displacement_along_push_payload_tool_mm"]
    assert tool - 200.0 > 5.0
    assert tool == pytest.approx(metrics["displacement_along_push_payload_tool_predicted_mm"], abs=0.5)


def test_impedance_step_overshoot_against_its_predictions(runs):
    metrics = runs["impedance-step"].metrics
    assert metrics["hp_xx_start_kg"] == pytest.approx(13.42, abs=1e-6)
    assert metrics["overshoot_scalar_prediction_percent"] == pytest.approx(
        second_order_overshoot(metrics["damping_ratio_scalar"])
    )
    # The promised closed loop, where Hp does not change along the motion.
    assert (
        abs(
            metrics["overshoot_linear_check_pose_planar_2N_percent"]
            - metrics["overshoot_linear_coupled_check_pose_percent"]
        )
        < OVERSHOOT_TOLERANCE
    )
    # At the report's pose Hp_xx falls along the 0.2 m path: more damping, less overshoot than predicted.
    assert metrics["hp_xx_at_peak_planar_20N_kg"] < 0.7 * metrics["hp_xx_start_kg"]
    assert (
        metrics["overshoot_planar_20N_percent"]
        < metrics["overshoot_planar_2N_percent"]
        < metrics["overshoot_linear_coupled_percent"]
    )
    assert metrics["overshoot_true_20N_percent"] == pytest.approx(metrics["overshoot_planar_20N_percent"], abs=0.05)


def test_parallel_force_tracks_every_step_with_zero_steady_state_error(runs):
    run = runs["parallel-force"]
    for plant in ("true", "planar"):
        for step in (1, 2, 3):
            assert abs(run.metrics[f"{plant}_force_error_end_step{step}_N"]) < FORCE_ERROR_TOLERANCE_N
            assert 0.0 < run.metrics[f"{plant}_settling_time_step{step}_s"] < 3.0
    result = run.results["true"]
    end_of_step1 = np.searchsorted(result.t, result.metadata["step_times"][1]) - 1
    # Sign: the measured contact force equals the desired one, both pushing +x into the wall.
    np.testing.assert_allclose(
        result.contact_force[end_of_step1],
        result.telemetry["force_desired"][end_of_step1],
        atol=FORCE_ERROR_TOLERANCE_N,
    )
    assert result.contact_force[end_of_step1] @ PUSH_DIRECTION == pytest.approx(25.0, abs=FORCE_ERROR_TOLERANCE_N)
    # The filter's integral action (Fig. 32): its velocity and acceleration die out within the step, while its
    # position holds the offset that puts the flange where the wall pushes back 25 N: 25 N (1/k + 1/k_g) = 27.5 mm
    # inside the wall's rest surface, 2.5 mm short of p_d (30 mm inside).
    step1 = (result.t >= result.metadata["step_times"][0]) & (result.t <= result.t[end_of_step1])
    for state in ("velocity", "acceleration"):
        signal = result.telemetry[f"filter_{state}"][step1, 0]
        assert abs(signal[-1]) < 0.02 * np.abs(signal).max(), state
    assert result.telemetry["filter_position"][end_of_step1, 0] == pytest.approx(-2.5e-3, abs=0.2e-3)


def test_parallel_force_has_priority_over_motion(runs):
    metrics = runs["parallel-force"].metrics
    assert metrics["true_reference_inside_wall_end_mm"] > 20.0  # p_d stays inside the wall...
    assert metrics["true_flange_gap_to_wall_end_mm"] > 5.0  # ...yet the flange has left it
    deviations = [metrics[f"true_joint_deviation_end_step{i}_rad"] for i in (1, 2, 3)]
    assert deviations[2] > 2 * max(deviations[:2])  # largest after the release


def test_hybrid_engages_force_control_only_in_contact(runs):
    for label, result in runs["hybrid-force"].results.items():
        contact = result.environment["spring_wall.in_contact"] > 0.5
        engaged = result.telemetry["engaged"] > 0.5
        first_contact = int(np.argmax(contact))
        assert contact.any() and not engaged[:first_contact].any(), label
        assert result.t[np.argmax(engaged)] - result.t[first_contact] <= 2e-3, label
        assert result.telemetry["engagements"][-1] == 1.0, label


def test_hybrid_force_damping_reduces_the_oscillation(runs):
    metrics = runs["hybrid-force"].metrics
    for suffix in ("", "_undamped_ground"):
        p2p = [metrics[f"true_kdf{k:g}{suffix}_force_peak_to_peak_N"] for k in KDF_VALUES]
        assert p2p[0] > p2p[1] > p2p[2], suffix
        for k in KDF_VALUES:  # the measured decay is the linear two-mass model's
            measured = metrics[f"true_kdf{k:g}{suffix}_force_decay_rate_per_s"]
            predicted = metrics[f"linear_model_decay_rate_kdf{k:g}{suffix}_per_s"]
            assert measured == pytest.approx(predicted, rel=0.1, abs=0.05), (k, suffix)
    assert metrics["true_kdf0_undamped_ground_force_peak_to_peak_N"] > 2 * metrics["true_kdf0_force_peak_to_peak_N"]


def test_hybrid_steady_state_force_equals_the_desired_one(runs):
    """At rest the law's equilibrium is f = f_d when the model's static terms are right (our two
    PUMA variants share their gravity): the settled runs end within 0.05 N of 25 N."""
    metrics = runs["hybrid-force"].metrics
    for plant in ("true", "planar"):
        for k in KDF_VALUES:
            assert abs(metrics[f"{plant}_kdf{k:g}_steady_state_force_error_N"]) < 0.05


def test_kdf_sweep_finds_the_sampled_loop_limit(runs):
    run = runs["hybrid-kdf-sweep"]
    found = run.metrics["kdf_threshold_true_1ms_Ns_per_m"]
    assert np.isfinite(found)
    assert found == pytest.approx(run.metrics["kdf_threshold_linear_model_1ms_Ns_per_m"], rel=0.15)
    assert found < run.metrics["sampled_damping_limit_2m_over_T_1ms_Ns_per_m"]
    stable, unstable = run.results["true_1ms_last_stable"], run.results["true_1ms_first_unstable"]
    assert (
        stable.telemetry["engagements"][-1] < unstable.telemetry["engagements"][-1]
    )  # beyond it contact is lost again and again


def test_figures_carry_the_reports_figure_numbers_and_results_save(runs, tmp_path):
    expected = {
        "impedance-wall": {
            "fig24_impedance_poses",
            "fig25_impedance_true_x_displacement",
            "fig26_impedance_planar_x_displacement",
        },
        "impedance-step": {"fig27_impedance_step_overshoot"},
        "parallel-force": {
            "fig29_parallel_poses",
            "fig30_parallel_force_tracking",
            "fig31_parallel_joint_positions",
            "fig32_parallel_filter_states",
        },
        "hybrid-force": {"fig35_hybrid_force_tracking", "fig36_hybrid_normalised_errors", "fig37_hybrid_force_damping"},
        "hybrid-kdf-sweep": {"hybrid_kdf_sweep_stability"},
    }
    for name, stems in expected.items():
        figures = runs[name].figures()
        assert stems <= set(figures), name
        assert all(isinstance(figure, Figure) for figure in figures.values())
    written = runs["parallel-force"].save(tmp_path, figures=True)
    assert sorted(p.name for p in written if p.suffix == ".png") == sorted(
        f"{stem}.png" for stem in expected["parallel-force"]
    )
    saved = json.loads((tmp_path / "parallel-force__metrics.json").read_text())
    assert all(key.endswith(("_s", "_s2", "_N", "_rad", "_mm", "_percent", "_per_m")) for key in saved["metrics"])
    loaded = SimulationResult.load(tmp_path / "parallel-force__true.npz")
    np.testing.assert_array_equal(
        loaded.telemetry["filter_position"], runs["parallel-force"].results["true"].telemetry["filter_position"]
    )
