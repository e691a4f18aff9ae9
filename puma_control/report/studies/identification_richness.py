"""``adaptive-richness`` (beyond the report): the report's "sufficient richness" made concrete.

The report warns that the adaptive estimates need a sufficiently rich trajectory to converge
to the true parameters. Here the same Slotine-Li controller runs on two references: an
exciting trajectory (a Fourier series optimised for the condition number of the stacked base
regressor, :func:`~puma_control.model.excitation.optimise_excitation`) and the report's joint
path (:func:`~puma_control.report.setups.report_joint_trajectory`, which holds its end point
after 10 s). Setup as in the adaptive study, except that the 15 base parameters are adapted
(the standard ones are not identifiable, so only the base ones can converge): true-COM plant,
planar-COM model and initial estimate, ``K = 10 I`` [N m s/rad], ``Lambda = 10 I`` [1/s] and
the report's Fig. 8 gain ``P = I``, 1 ms steps. With ``P = 1000 I`` the estimates fit each
instant's torque so fast that they only turn within the regressor's instantaneous null space
(the error hardly falls on either trajectory); a slow adaptation averages the regressor over
the trajectory, whose richness then decides.

The measure is the relative base-parameter error ``|a_hat(t) - a| / |a|`` [%] along each run.
Claims: B04, on the exciting trajectory the error falls below :data:`CONVERGED_SHARE` of its
initial value; B05, on the report's path more than :data:`STALLED_SHARE` of it remains.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.model.base_parameters import BaseParameters, base_parameters
from puma_control.model.excitation import optimise_excitation, stacked_base_regressor
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.defaults import DT
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import report_joint_trajectory, timed
from puma_control.report.studies.adaptive import LAM, K
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Trajectory

ADAPTATION_GAIN = 1.0
"""P (times I) on the base parameters: the report's Fig. 8 gain."""
DURATION = 20.0
"""Run length, in [s] (10 s quick): two periods of the exciting trajectory."""
QUICK_DURATION = 10.0
"""Quick run length, in [s]: the report path's own length."""
CONVERGED_SHARE = 0.4
"""B04: the exciting run's final error must be below this share of the initial error."""
STALLED_SHARE = 0.8
"""B05: the report path's final error must stay above this share of the initial error."""
PATH_SAMPLES = 200
"""Samples of each reference at which the stacked base regressor's condition number is taken."""


@dataclass(frozen=True, kw_only=True)
class RichnessMetrics(StudyMetrics):
    """Relative base-parameter errors of the two adaptive runs, and the references' conditioning.

    Attributes:
        error_initial_percent: ``|a_hat(0) - a| / |a|`` (the planar model's estimate), in [%].
        error_final_exciting_percent: At the end of the exciting run, in [%].
        error_final_report_path_percent: At the end of the report-path run, in [%].
        condition_number_exciting_ratio: cond of the stacked base regressor along the exciting
            trajectory's run time.
        condition_number_report_path_ratio: The same along the report's path.
        rms_error_exciting_rad: RMS joint tracking error of the exciting run, in [rad].
        rms_error_report_path_rad: The same, report-path run.
        duration_s: Run length, in [s].
    """

    error_initial_percent: float
    error_final_exciting_percent: float
    error_final_report_path_percent: float
    condition_number_exciting_ratio: float
    condition_number_report_path_ratio: float
    rms_error_exciting_rad: float
    rms_error_report_path_rad: float
    duration_s: float


def base_parameter_error_percent(result: SimulationResult, truth: np.ndarray) -> np.ndarray:
    """``|a_hat(t) - a| / |a|`` [%] along a run that adapted the base parameters, shape (n,).

    Args:
        result: The run (telemetry ``parameter_estimate``: base parameters, shape (n, r)).
        truth: The true plant's base parameters, shape (r,).
    """
    estimates = result.telemetry["parameter_estimate"]
    return 100.0 * np.linalg.norm(estimates - truth, axis=1) / np.linalg.norm(truth)


def _run(reference: Trajectory, base: BaseParameters, duration: float) -> SimulationResult:
    model = load_puma("planar")
    controller = SlidingAdaptive(model, reference, k=K, lam=LAM, adaptation_gain=ADAPTATION_GAIN, base_parameters=base)
    start = reference.evaluate(0.0)
    return Simulator(load_puma("true"), controller, dt=DT).run(duration, q0=start.position, v0=start.velocity)


def _condition(reference: Trajectory, base: BaseParameters, duration: float) -> float:
    path = reference.sample(np.linspace(0.0, duration, PATH_SAMPLES))
    return float(np.linalg.cond(stacked_base_regressor(load_puma("true"), base, *path)))


def simulate(quick: bool) -> StudyRun:
    """``adaptive-richness``: the optimised trajectory and the report's path, same controller.

    Args:
        quick: 10 s runs instead of 20 s.
    """
    plant = load_puma("true")
    base = base_parameters(plant)
    truth = base.from_standard(plant.parameters())
    duration = QUICK_DURATION if quick else DURATION

    def compute() -> tuple[dict[str, SimulationResult], dict[str, float]]:
        exciting = optimise_excitation(plant, harmonics=3, samples=40, max_iterations=40, seed=0, base=base).trajectory
        references: dict[str, Trajectory] = {"exciting": exciting, "report_path": report_joint_trajectory()}
        runs = {label: _run(reference, base, duration) for label, reference in references.items()}
        values = {}
        for label, result in runs.items():
            errors = base_parameter_error_percent(result, truth)
            result.telemetry["base_parameter_error_percent"] = errors
            values[f"error_final_{label}_percent"] = float(errors[-1])
            values["error_initial_percent"] = float(errors[0])
            values[f"condition_number_{label}_ratio"] = _condition(references[label], base, duration)
            values[f"rms_error_{label}_rad"] = float(np.sqrt(np.mean(result.telemetry["q_error"] ** 2)))
        return runs, values

    (runs, values), wall = timed(compute)
    return StudyRun(dict(runs), RichnessMetrics(duration_s=duration, **values), wall)


def figures(results: Results, metrics: RichnessMetrics) -> dict[str, Figure]:
    """``adaptive_richness_parameter_error``: the relative base-parameter error against time on
    both references.

    Args:
        results: The study's results (``exciting``, ``report_path``).
        metrics: Its metrics (the conditioning in the legend).
    """
    figure = Figure(figsize=(7.5, 4.2), layout="constrained")
    axes = figure.add_subplot()
    labels = {
        "exciting": f"exciting trajectory (cond {metrics.condition_number_exciting_ratio:.0f})",
        "report_path": f"report's joint path (cond {metrics.condition_number_report_path_ratio:.0f})",
    }
    for key, label in labels.items():
        result = results[key]
        axes.plot(result.t, result.telemetry["base_parameter_error_percent"], label=label)
    axes.set_xlabel("t [s]")
    axes.set_ylabel("|a_hat - a| / |a| [%] (15 base parameters)")
    axes.set_ylim(bottom=0.0)
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.suptitle(f"Slotine-Li estimates (P = {ADAPTATION_GAIN:g} I): convergence needs a rich trajectory")
    return {"adaptive_richness_parameter_error": figure}


def notes(metrics: RichnessMetrics) -> list[str]:
    """The study's findings in words, with this run's numbers.

    Args:
        metrics: Its metrics.
    """
    m = metrics
    return [
        f"From the planar model's estimate ({m.error_initial_percent:.2f} % off the true base parameters), "
        f"{m.duration_s:g} s of the exciting trajectory bring the error to {m.error_final_exciting_percent:.2f} %; "
        f"the report's path leaves {m.error_final_report_path_percent:.2f} %.",
        f"The stacked base regressor's condition number is {m.condition_number_exciting_ratio:.0f} along the "
        f"exciting trajectory and {m.condition_number_report_path_ratio:.0f} along the report's path; tracking is "
        f"tight on both ({m.rms_error_exciting_rad:.1e} and {m.rms_error_report_path_rad:.1e} rad RMS), so small "
        "tracking errors say nothing about the estimates.",
    ]


def check_converges(m: Metrics) -> Verdict:
    """B04: on the exciting trajectory the estimates converge toward the true base parameters.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-richness", RichnessMetrics)
    share = run.error_final_exciting_percent / run.error_initial_percent
    return Verdict(
        f"{run.error_initial_percent:.2f} % -> {run.error_final_exciting_percent:.2f} % ({100 * share:.0f} % left)",
        f"final error < {100 * CONVERGED_SHARE:.0f} % of the initial",
        share < CONVERGED_SHARE,
    )


def check_stalls(m: Metrics) -> Verdict:
    """B05: on the report's path they do not.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-richness", RichnessMetrics)
    share = run.error_final_report_path_percent / run.error_initial_percent
    return Verdict(
        f"{run.error_initial_percent:.2f} % -> {run.error_final_report_path_percent:.2f} % ({100 * share:.0f} % left)",
        f"final error > {100 * STALLED_SHARE:.0f} % of the initial",
        share > STALLED_SHARE,
    )


CLAIMS = (
    Claim(
        "B04",
        "(beyond)",
        "Adaptive estimates converge on a sufficiently rich (exciting) trajectory",
        "-",
        check_converges,
    ),
    Claim("B05", "(beyond)", "Adaptive estimates do not converge on the report's joint path", "-", check_stalls),
)

register(
    Study(
        "adaptive-richness",
        "Slotine-Li estimates converge on an exciting trajectory and not on the report's path",
        "3-DOF PUMA 560, true-COM plant; Slotine-Li with the planar-COM model and initial estimate, the 15 base "
        "parameters adapted, K = 10 I, Lambda = 10 I, P = I; an optimised Fourier trajectory (3 harmonics, 0.1 Hz) "
        "and the report's joint path; 20 s runs (10 s quick)",
        simulate,
        RichnessMetrics,
        figures,
        notes,
        CLAIMS,
        order=100_200,
        beyond_report=True,
    )
)
