"""The studies beyond the source report: registered, listed, run by name, left out of the
plain reproduction; their quick runs decide their claims (B01-B10) and draw their figures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puma_control.report.claims import Metrics, evaluate_claims
from puma_control.report.registry import all_claims, get_study, studies
from puma_control.report.reproduction import study_names

BEYOND = ("identification", "adaptive-richness", "hybrid-kdf-map", "adaptive-rate-map", "impedance-map")


def test_beyond_studies_are_listed_but_not_in_the_plain_reproduction():
    assert set(BEYOND) <= set(studies(beyond=True)) and not set(BEYOND) & set(studies())
    assert not set(BEYOND) & set(study_names()) and set(BEYOND) <= set(study_names(beyond=True))
    assert list(studies(beyond=True))[-len(BEYOND) :] == list(BEYOND)  # after the report's studies
    report_keys = {claim.key for claim in all_claims()}
    beyond_keys = {claim.key for name in BEYOND for claim in get_study(name).claims}
    assert beyond_keys == {f"B{i:02d}" for i in range(1, 11)} and not beyond_keys & report_keys


@pytest.fixture(scope="module")
def quick_runs():
    return {name: get_study(name).run(quick=True) for name in BEYOND}


def test_quick_runs_confirm_every_beyond_claim(quick_runs):
    metrics = Metrics({name: run.metrics for name, run in quick_runs.items()})
    results = evaluate_claims([claim for name in BEYOND for claim in get_study(name).claims], metrics)
    failed = {r.claim.key: r.verdict.ours if r.verdict else r.problem for r in results if r.status != "pass"}
    assert not failed


def test_identification_numbers(quick_runs):
    m = quick_runs["identification"].metrics
    assert m.error_noise_free_ols_ratio < 1e-9 and m.condition_number_optimised_ratio < m.condition_number_start_ratio
    assert m.base_parameters_count == 15


def test_richness_error_curves_start_at_the_planar_estimate(quick_runs):
    run = quick_runs["adaptive-richness"]
    for label in ("exciting", "report_path"):
        errors = run.results[label].telemetry["base_parameter_error_percent"]
        assert errors[0] == pytest.approx(run.metrics.error_initial_percent)
    # The report's path is worse conditioned than the exciting trajectory.
    assert run.metrics.condition_number_exciting_ratio < run.metrics.condition_number_report_path_ratio


def test_maps_give_finite_numbers_and_figures(quick_runs):
    kdf = quick_runs["hybrid-kdf-map"].metrics
    (low,), (high,) = kdf.kdf_boundary_low_probe_Ns_per_m, kdf.kdf_boundary_high_probe_Ns_per_m
    assert low < kdf.kdf_boundary_probe_Ns_per_m[0] < high and math.isfinite(kdf.model_deviation_largest_ratio)
    rate = quick_runs["adaptive-rate-map"].metrics
    assert rate.stable_probe_count == (1.0, 0.0) and rate.omega_T_probe_ratio[0] < 2.0 < rate.omega_T_probe_ratio[1]
    impedance = quick_runs["impedance-map"].metrics
    assert len(impedance.hp_xx_probe_kg) + impedance.unreachable_count == 4
    assert np.isfinite(impedance.overshoot_simulated_probe_percent).all()
    for name, run in quick_runs.items():
        assert run.figures(), name
        assert run.notes, name
