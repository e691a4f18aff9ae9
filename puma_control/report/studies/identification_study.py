"""``identification`` (beyond the report): base parameters of the 3-DOF PUMA from an
optimised exciting trajectory, by least squares, against the true plant.

The computation is :func:`~puma_control.report.studies.identification_run.identification_run`
(its module docs give the setup); this module makes it a registered study with typed metrics,
figures and claims B01-B03:

- B01: from a noise-free run the base parameters are recovered to 1e-6 relative (OLS and WLS);
- B02: with torque noise the relative error shrinks with more data (all samples against the
  first quarter, OLS and WLS);
- B03: the optimised trajectory's stacked base regressor is better conditioned than the
  report's joint path's by more than :data:`CONDITION_FACTOR`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.identification_run import (
    NOISE_SEEDS,
    SAMPLE_EVERY,
    TORQUE_NOISE,
    identification_run,
)
from puma_control.report.typed_metrics import StudyMetrics

NOISE_FREE_TOLERANCE = 1e-6
"""B01: largest relative base-parameter error of a noise-free identification."""
CONDITION_FACTOR = 10.0
"""B03: by how much the optimised trajectory's condition number must beat the report path's."""


@dataclass(frozen=True, kw_only=True)
class IdentificationMetrics(StudyMetrics):
    """Conditioning and relative base-parameter errors (``|a_hat - a| / |a|``).

    Attributes:
        condition_number_start_ratio: cond of the stacked base regressor at the seeded start.
        condition_number_optimised_ratio: The same at the optimum.
        condition_number_report_path_ratio: The same along the report's joint path.
        base_parameters_count: Number of base parameters.
        samples_count: Samples of the run used (100 Hz).
        error_noise_free_ols_ratio: Relative error, noise-free samples, ordinary least squares.
        error_noise_free_wls_ratio: The same, weighted least squares.
        error_noisy_ols_quarter_ratio: Noisy samples (mean over the noise draws), OLS, first quarter.
        error_noisy_ols_all_ratio: The same, all samples.
        error_noisy_wls_quarter_ratio: The same, WLS, first quarter.
        error_noisy_wls_all_ratio: The same, WLS, all samples.
    """

    condition_number_start_ratio: float
    condition_number_optimised_ratio: float
    condition_number_report_path_ratio: float
    base_parameters_count: float
    samples_count: float
    error_noise_free_ols_ratio: float
    error_noise_free_wls_ratio: float
    error_noisy_ols_quarter_ratio: float
    error_noisy_ols_all_ratio: float
    error_noisy_wls_quarter_ratio: float
    error_noisy_wls_all_ratio: float


def simulate(quick: bool) -> StudyRun:
    """``identification``.

    Args:
        quick: Fewer harmonics, samples and optimiser iterations, one period.
    """
    outcome, wall = timed(lambda: identification_run(quick=quick))
    errors = outcome.errors
    run = outcome.run
    run.metadata["base_parameters_true"] = [float(v) for v in outcome.true_parameters]
    run.metadata["base_parameters_estimate"] = [float(v) for v in outcome.estimate]
    run.metadata["base_parameters_standard_deviation"] = [float(v) for v in outcome.standard_deviation]
    run.metadata["period_s"] = float(outcome.excitation.trajectory.period)
    metrics = IdentificationMetrics(
        condition_number_start_ratio=outcome.excitation.initial_condition_number,
        condition_number_optimised_ratio=outcome.excitation.condition_number,
        condition_number_report_path_ratio=outcome.condition_number_report_path,
        base_parameters_count=float(outcome.true_parameters.size),
        samples_count=float(run.t[::SAMPLE_EVERY].size),
        **{f"error_{key}_ratio": float(value) for key, value in errors.items()},
    )
    return StudyRun({"exciting_run": run}, metrics, wall)


def figures(results: Results, metrics: IdentificationMetrics) -> dict[str, Figure]:
    """The exciting trajectory over one period and the weighted estimate against the truth.

    Args:
        results: The study's results (``exciting_run``).
        metrics: Its metrics (the condition numbers in the title).
    """
    run = results["exciting_run"]
    one_period = run.t <= run.metadata["period_s"]
    trajectory = Figure(figsize=(7.0, 4.0), layout="constrained")
    axes = trajectory.add_subplot()
    for joint, column in enumerate(run.telemetry["q_desired"][one_period].T, start=1):
        axes.plot(run.t[one_period], column, label=f"q{joint}")
    axes.set_xlabel("t [s]")
    axes.set_ylabel("joint position [rad]")
    axes.legend()
    axes.grid(True, alpha=0.3)
    trajectory.suptitle(
        f"Exciting trajectory: cond(W) {metrics.condition_number_optimised_ratio:.1f} (start "
        f"{metrics.condition_number_start_ratio:.0f}, report's path {metrics.condition_number_report_path_ratio:.0f})"
    )
    true = np.array(run.metadata["base_parameters_true"])
    estimate = np.array(run.metadata["base_parameters_estimate"])
    deviation = np.array(run.metadata["base_parameters_standard_deviation"])
    scale = np.maximum(np.abs(true), 1e-12)
    comparison = Figure(figsize=(7.0, 4.0), layout="constrained")
    axes = comparison.add_subplot()
    index = np.arange(1, true.size + 1)
    axes.errorbar(index, 100.0 * (estimate - true) / scale, yerr=200.0 * deviation / scale, fmt="o", capsize=3)
    axes.axhline(0.0, color="grey", lw=0.8)
    axes.set_xlabel("base parameter")
    axes.set_ylabel("estimate - true [% of true], 2-sigma bars")
    axes.grid(True, alpha=0.3)
    comparison.suptitle("Weighted least squares from the noisy run: base parameters against the true plant")
    return {"identification_exciting_trajectory": trajectory, "identification_estimate": comparison}


def notes(metrics: IdentificationMetrics) -> list[str]:
    """The study's findings in words, with this run's numbers.

    Args:
        metrics: Its metrics.
    """
    m = metrics
    return [
        f"The optimised Fourier trajectory conditions the stacked base regressor ({m.base_parameters_count:.0f} "
        f"base parameters) to {m.condition_number_optimised_ratio:.1f}, from {m.condition_number_start_ratio:.1f} "
        f"at the seeded start; the report's joint path gives {m.condition_number_report_path_ratio:.0f}.",
        f"Noise-free samples ({m.samples_count:.0f}) recover the base parameters to "
        f"{m.error_noise_free_ols_ratio:.1e} (OLS) and {m.error_noise_free_wls_ratio:.1e} (WLS) relative.",
        f"With torque noise of {TORQUE_NOISE} N m (mean over {NOISE_SEEDS} draws) OLS is off by "
        f"{100 * m.error_noisy_ols_quarter_ratio:.2f} % from a quarter of the samples and "
        f"{100 * m.error_noisy_ols_all_ratio:.2f} % from all; WLS by {100 * m.error_noisy_wls_quarter_ratio:.2f} % "
        f"and {100 * m.error_noisy_wls_all_ratio:.2f} %.",
    ]


def check_noise_free(m: Metrics) -> Verdict:
    """B01: noise-free identification is exact to 1e-6 relative.

    Args:
        m: This run's metrics.
    """
    run = m.get("identification", IdentificationMetrics)
    ols, wls = run.error_noise_free_ols_ratio, run.error_noise_free_wls_ratio
    return Verdict(f"OLS {ols:.1e}, WLS {wls:.1e}", "both <= 1e-6", max(ols, wls) <= NOISE_FREE_TOLERANCE)


def check_more_data(m: Metrics) -> Verdict:
    """B02: the noisy error shrinks with more data.

    Args:
        m: This run's metrics.
    """
    run = m.get("identification", IdentificationMetrics)
    return Verdict(
        f"OLS {100 * run.error_noisy_ols_quarter_ratio:.2f} % -> {100 * run.error_noisy_ols_all_ratio:.2f} %, WLS "
        f"{100 * run.error_noisy_wls_quarter_ratio:.2f} % -> {100 * run.error_noisy_wls_all_ratio:.2f} %",
        "all samples < first quarter, for OLS and WLS",
        run.error_noisy_ols_all_ratio < run.error_noisy_ols_quarter_ratio
        and run.error_noisy_wls_all_ratio < run.error_noisy_wls_quarter_ratio,
    )


def check_conditioning(m: Metrics) -> Verdict:
    """B03: the exciting trajectory conditions the regressor far better than the report's path.

    Args:
        m: This run's metrics.
    """
    run = m.get("identification", IdentificationMetrics)
    optimised, path = run.condition_number_optimised_ratio, run.condition_number_report_path_ratio
    return Verdict(
        f"cond {optimised:.1f} vs {path:.0f} on the report's path",
        f"at least {CONDITION_FACTOR:g} times smaller",
        optimised * CONDITION_FACTOR < path,
    )


CLAIMS = (
    Claim("B01", "(beyond)", "Noise-free identification recovers the base parameters", "-", check_noise_free),
    Claim(
        "B02",
        "(beyond)",
        "With measurement noise the identification error shrinks with more data",
        "-",
        check_more_data,
    ),
    Claim(
        "B03", "(beyond)", "The optimised exciting trajectory conditions the base regressor", "-", check_conditioning
    ),
)

register(
    Study(
        "identification",
        "least-squares base parameters from an optimised exciting trajectory, against the true plant",
        "3-DOF PUMA 560, true-COM plant; computed torque (planar model, Kp = 100, Kd = 20) tracks a Fourier series "
        "(4 harmonics at 0.1 Hz within the joint limits; 3 harmonics quick) optimised for the condition number of the "
        "stacked base regressor; two periods (one quick), samples at 100 Hz; torque noise (1, 2, 0.5) N m, 8 draws; "
        "OLS and WLS",
        simulate,
        IdentificationMetrics,
        figures,
        notes,
        CLAIMS,
        order=100_100,
        beyond_report=True,
    )
)
