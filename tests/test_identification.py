"""Exciting trajectories and least-squares identification of the base parameters."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.errors import InvalidInputError
from puma_control.model import base_parameters
from puma_control.model.excitation import ExcitationLimits, optimise_excitation, stacked_base_regressor
from puma_control.model.identification import NoiseLevels, identify, measurements_from_run, relative_error
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories.fourier import FourierSeries

NOISE_FREE_TOLERANCE = 1e-6
"""Relative base-parameter error allowed without noise (the issue's requirement)."""
TORQUE_NOISE = np.array([1.0, 2.0, 0.5])
"""Torque measurement noise per joint, in [N m] (a few percent of the torques)."""


def test_fourier_series_derivatives_and_period():
    rng = np.random.default_rng(1)
    series = FourierSeries([0.1, -0.2], rng.normal(size=(2, 3)), rng.normal(size=(2, 3)), frequency=0.5)
    t, h = np.linspace(0.1, 1.9, 7), 1e-6
    point, ahead, behind = series.sample(t), series.sample(t + h), series.sample(t - h)
    np.testing.assert_allclose(point.velocity, (ahead.position - behind.position) / (2 * h), atol=1e-8)
    np.testing.assert_allclose(point.acceleration, (ahead.velocity - behind.velocity) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(series.sample(t + series.period).position, point.position, atol=1e-12)
    single = series.evaluate(0.7)
    np.testing.assert_allclose(single.position, series.sample([0.7]).position[0], atol=1e-15)


@pytest.mark.parametrize(
    "args",
    [([0.0], [[1.0]], [[1.0, 2.0]], 1.0), ([0.0], [[1.0]], [[1.0]], 0.0), ([0.0, 1.0], [[1.0]], [[1.0]], 1.0)],
)
def test_fourier_series_bad_input(args):
    with pytest.raises(InvalidInputError):
        FourierSeries(*args)


@pytest.fixture(scope="module")
def plant():
    return load_puma("true")


@pytest.fixture(scope="module")
def base(plant):
    return base_parameters(plant)


@pytest.fixture(scope="module")
def excitation(plant, base):
    return optimise_excitation(plant, harmonics=3, samples=40, max_iterations=40, seed=0, base=base)


def test_excitation_respects_limits_and_lowers_the_condition_number(plant, base, excitation):
    limits = ExcitationLimits()
    assert excitation.feasible
    assert excitation.condition_number < 0.5 * excitation.initial_condition_number
    series = excitation.trajectory
    times = np.arange(40) / 40 * series.period
    q, v, a = series.sample(times)
    assert (q >= plant.lower_position_limit + limits.margin - 1e-6).all()
    assert (q <= plant.upper_position_limit - limits.margin + 1e-6).all()
    assert np.abs(v).max() <= limits.max_speed + 1e-6 and np.abs(a).max() <= limits.max_acceleration + 1e-6
    # Between the samples the series stays close to the limits (it is band-limited).
    fine = series.sample(np.linspace(0.0, series.period, 2001))
    assert (fine.position >= plant.lower_position_limit + 0.5 * limits.margin).all()
    assert (fine.position <= plant.upper_position_limit - 0.5 * limits.margin).all()
    # The reported number is cond of the stacked base regressor, computed here independently.
    rows = np.vstack([plant.regressor(qk, vk, ak)[:, base.independent] for qk, vk, ak in zip(q, v, a, strict=True)])
    assert np.linalg.cond(rows) == pytest.approx(excitation.condition_number, rel=1e-9)


@pytest.fixture(scope="module")
def run(plant, excitation):
    series = excitation.trajectory
    start = series.evaluate(0.0)
    controller = ComputedTorque(load_puma("planar"), series, kp=100.0, kd=20.0)
    return Simulator(plant, controller, dt=1e-3).run(2 * series.period, q0=start.position, v0=start.velocity)


def test_noise_free_run_recovers_the_base_parameters(plant, base, run):
    true = base.from_standard(plant.parameters())
    samples = measurements_from_run(run, plant, every=10)
    for weighted in (False, True):
        estimate = identify(plant, base, samples, weighted=weighted)
        assert relative_error(estimate.parameters, true) < NOISE_FREE_TOLERANCE
    # The planar model's base parameters differ: the run tells the two plants apart.
    assert relative_error(base.from_standard(load_puma("planar").parameters()), true) > 0.05


def test_with_noise_the_error_shrinks_with_more_data(plant, base, run):
    true = base.from_standard(plant.parameters())
    noise = NoiseLevels(tau=TORQUE_NOISE)
    errors: dict[tuple[int, bool], list[float]] = {}
    normalised = []
    for seed in range(6):
        samples = measurements_from_run(run, plant, every=5, noise=noise, seed=seed)
        for count in (len(samples) // 8, len(samples)):
            for weighted in (False, True):
                estimate = identify(plant, base, samples.head(count), weighted=weighted)
                errors.setdefault((count, weighted), []).append(relative_error(estimate.parameters, true))
                if count == len(samples) and weighted:
                    normalised.extend((estimate.parameters - true) / estimate.standard_deviation)
    few, many = sorted({count for count, _ in errors})
    for weighted in (False, True):
        # Eight times the data: about sqrt(8) = 2.8 times smaller; ask for 2.
        assert np.mean(errors[(many, weighted)]) < 0.5 * np.mean(errors[(few, weighted)])
    # The estimated covariance matches the scatter (mean square of normalised errors ~ 1).
    assert 0.5 < np.mean(np.square(normalised)) < 2.0
    # Weighting by the per-joint noise helps when the joints' noise differs.
    assert np.mean(errors[(many, True)]) < np.mean(errors[(many, False)])


def test_identification_refuses_too_few_samples(plant, base, run):
    with pytest.raises(InvalidInputError, match="record more"):
        identify(plant, base, measurements_from_run(run, plant, every=10).head(2))


def test_stacked_regressor_matches_inverse_dynamics(plant, base):
    rng = np.random.default_rng(3)
    q, v, a = rng.normal(size=(5, 3)), rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    stacked = stacked_base_regressor(plant, base, q, v, a)
    torques = np.concatenate([plant.inverse_dynamics(*x) for x in zip(q, v, a, strict=True)])
    np.testing.assert_allclose(stacked @ base.from_standard(plant.parameters()), torques, atol=1e-10)


def test_identify_command_writes_numbers_and_figures(tmp_path, capsys):
    import json

    from puma_control.cli import main

    assert main(["identify", "--quick", "--out", str(tmp_path)]) == 0
    numbers = json.loads((tmp_path / "identification.json").read_text())
    assert numbers["relative_errors"]["noise_free_ols"] < NOISE_FREE_TOLERANCE
    assert numbers["relative_errors"]["noise_free_wls"] < NOISE_FREE_TOLERANCE
    assert numbers["relative_errors"]["noisy_wls_all"] < numbers["relative_errors"]["noisy_wls_quarter"]
    # The report's path was not designed to excite the dynamics: far worse conditioned.
    assert numbers["condition_number_optimised"] < 0.1 * numbers["condition_number_report_path"]
    assert (tmp_path / "identification_exciting_trajectory.png").is_file()
    assert (tmp_path / "identification_estimate.png").is_file() and (tmp_path / "identification_run.npz").is_file()
    assert "condition number" in capsys.readouterr().out
