"""The stability and workspace maps: their points agree with the theory they sit beside."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puma_control.report.studies import adaptive_rate_map, hybrid_kdf_map, impedance_map
from puma_control.report.studies.impedance import REPORT_HP_XX
from puma_control.sweeps import Grid, run_sweep


def test_linear_kdf_boundary_falls_with_the_period_and_stays_below_the_damping_limit():
    periods = np.array([1e-3, 2e-3, 3e-3, 4e-3])
    linear = hybrid_kdf_map.linear_boundary_curve(periods)
    assert (np.diff(linear) < 0).all()
    mass = hybrid_kdf_map.contact_mass()
    assert (linear < 2.0 * mass / periods).all()
    assert math.isnan(hybrid_kdf_map.linear_boundary_curve(np.array([6e-3]))[0])


def test_where_the_linear_model_has_no_stable_kdf_the_simulation_is_unstable_at_zero():
    point = hybrid_kdf_map.kdf_boundary_point({"control_period": 6e-3, "duration": 2.5}, 0)
    assert math.isnan(point["kdf_boundary_linear_model_Ns_per_m"])
    assert point["kdf_boundary_Ns_per_m"] == 0.0 and point["probes_count"] == 1.0


def test_adaptive_prediction_separates_stable_from_diverged_runs():
    # P = 1000: omega = sqrt(1000) omega_1 ~ 550 rad/s, T_max ~ 3.6 ms.
    assert 3e-3 < adaptive_rate_map.predicted_largest_period(1000.0) < 4e-3
    grid = Grid({"adaptation_gain": [1000.0], "control_period": [3e-3, 4e-3], "duration": [2.0]})
    table = run_sweep(adaptive_rate_map.adaptive_point, grid, progress=False)
    assert [row.status for row in table.rows] == ["ok", "diverged"]
    stable = table.rows[0].metrics
    assert stable["omega_T_ratio"] < 2.0 and stable["rms_error_joints_rad"] < 0.05
    assert "adaptive_rate_map" in adaptive_rate_map.map_figures(table)


def test_impedance_point_at_the_study_start_and_out_of_reach():
    grid = Grid({"x": [0.709, 1.5], "quick": [True]})
    table = run_sweep(impedance_map.impedance_point, grid, progress=False)
    start, far = table.rows
    assert far.status == "error" and "out of reach" in far.message
    assert start.status == "ok"
    metrics = start.metrics
    assert metrics["hp_xx_kg"] == pytest.approx(REPORT_HP_XX, abs=0.05)
    zeta = 50.0 / (2.0 * math.sqrt(100.0 * metrics["hp_xx_kg"]))
    assert metrics["damping_ratio_scalar"] == pytest.approx(zeta, rel=1e-12)
    assert metrics["overshoot_predicted_percent"] == pytest.approx(
        100.0 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-12
    )
    # Hp_xx falls along the push, so the simulated overshoot is below the prediction.
    assert metrics["hp_xx_at_peak_kg"] < metrics["hp_xx_kg"]
    assert 0.0 <= metrics["overshoot_simulated_percent"] < metrics["overshoot_predicted_percent"]
    assert "impedance_workspace_map" in impedance_map.map_figures(table)
