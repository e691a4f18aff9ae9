"""The identification study's computation: an exciting trajectory for the 3-DOF PUMA, a
closed-loop run on it, least-squares base parameters from noisy measurements, and their
errors against the true plant.

Setup: the true-COM PUMA is the plant; computed torque with the planar-COM model
(``Kp = 100``, ``Kd = 20``) tracks the exciting trajectory, a Fourier series of
:data:`HARMONICS` harmonics at :data:`FREQUENCY` Hz within the joint limits (0.1 rad margin,
1.5 rad/s, 4 rad/s^2), optimised for the condition number of the stacked base regressor
(:func:`~puma_control.model.excitation.optimise_excitation`). The run lasts two periods;
the samples are taken every 10 ms. Noise: Gaussian on the torques, :data:`TORQUE_NOISE`
per joint (a few percent of the torques the run needs), seeded. The estimates use the first
quarter and the whole of the samples, ordinary and weighted least squares.

For comparison, the condition number of the same stacked regressor along the report's joint
trajectory (:func:`~puma_control.report.setups.report_joint_trajectory`), which was not
designed to excite the dynamics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.model.base_parameters import base_parameters
from puma_control.model.excitation import ExcitingTrajectory, optimise_excitation, stacked_base_regressor
from puma_control.model.identification import NoiseLevels, identify, measurements_from_run, relative_error
from puma_control.report.setups import report_joint_trajectory
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

HARMONICS = 4
"""Harmonics per joint of the exciting trajectory (3 in quick runs)."""
FREQUENCY = 0.1
"""Base frequency of the exciting trajectory, in [Hz] (a 10 s period)."""
TORQUE_NOISE = (1.0, 2.0, 0.5)
"""Standard deviation of the torque measurement noise per joint, in [N m]."""
SAMPLE_EVERY = 10
"""Keep every 10th row of the 1 ms run (100 Hz samples)."""
NOISE_SEEDS = 8
"""Noise draws over which the noisy errors are averaged."""


@dataclass(frozen=True)
class IdentificationOutcome:
    """What the identification study computed.

    Attributes:
        excitation: The optimised trajectory and its condition numbers.
        run: The closed-loop run on it (true plant).
        condition_number_report_path: cond of the stacked base regressor along the report's
            joint trajectory (100 samples over its 10 s).
        errors: Relative base-parameter errors, name -> value (see :func:`identification_run`).
        true_parameters: The true plant's base parameters, shape (r,).
        estimate: The weighted estimate from all noisy samples (first noise seed), shape (r,).
        standard_deviation: Its estimated standard deviations, shape (r,).
    """

    excitation: ExcitingTrajectory
    run: SimulationResult
    condition_number_report_path: float
    errors: dict[str, float]
    true_parameters: np.ndarray
    estimate: np.ndarray
    standard_deviation: np.ndarray


def identification_run(quick: bool = False) -> IdentificationOutcome:
    """Optimise the excitation, run it, identify, and measure the errors.

    Args:
        quick: Fewer harmonics, samples and optimiser iterations, one period (tests).

    Returns:
        The outcome; ``errors`` has ``noise_free_ols``, ``noise_free_wls`` and, for
        ``quarter`` and ``all`` of the samples, ``noisy_ols_*`` and ``noisy_wls_*`` (means over
        :data:`NOISE_SEEDS` noise draws).
    """
    plant = load_puma("true")
    base = base_parameters(plant)
    if quick:
        excitation = optimise_excitation(plant, harmonics=3, samples=40, max_iterations=40, seed=0, base=base)
    else:
        excitation = optimise_excitation(
            plant, harmonics=HARMONICS, frequency=FREQUENCY, samples=80, max_iterations=120, seed=0, base=base
        )
    series = excitation.trajectory
    start = series.evaluate(0.0)
    controller = ComputedTorque(load_puma("planar"), series, kp=100.0, kd=20.0)
    periods = 1 if quick else 2
    run = Simulator(plant, controller, dt=1e-3).run(periods * series.period, q0=start.position, v0=start.velocity)
    true = base.from_standard(plant.parameters())
    clean = measurements_from_run(run, plant, every=SAMPLE_EVERY)
    errors = {
        "noise_free_ols": relative_error(identify(plant, base, clean).parameters, true),
        "noise_free_wls": relative_error(identify(plant, base, clean, weighted=True).parameters, true),
    }
    noise = NoiseLevels(tau=np.array(TORQUE_NOISE))
    sums: dict[str, float] = {}
    first = None
    for seed in range(NOISE_SEEDS):
        noisy = measurements_from_run(run, plant, every=SAMPLE_EVERY, noise=noise, seed=seed)
        for label, count in (("quarter", len(noisy) // 4), ("all", len(noisy))):
            for weighted, kind in ((False, "ols"), (True, "wls")):
                estimate = identify(plant, base, noisy.head(count), weighted=weighted)
                key = f"noisy_{kind}_{label}"
                sums[key] = sums.get(key, 0.0) + relative_error(estimate.parameters, true) / NOISE_SEEDS
                if seed == 0 and label == "all" and weighted:
                    first = estimate
    errors.update(sums)
    assert first is not None
    reference = report_joint_trajectory()
    path = reference.sample(np.linspace(0.0, reference.t_end, 100))
    report_condition = float(np.linalg.cond(stacked_base_regressor(plant, base, *path)))
    return IdentificationOutcome(
        excitation=excitation,
        run=run,
        condition_number_report_path=report_condition,
        errors=errors,
        true_parameters=true,
        estimate=first.parameters,
        standard_deviation=first.standard_deviation,
    )


def identification_figures(outcome: IdentificationOutcome) -> dict[str, Figure]:
    """The exciting trajectory's joint positions over one period, and the weighted estimate
    against the true base parameters (relative deviation with its estimated 2-sigma band).

    Args:
        outcome: What :func:`identification_run` computed.
    """
    series = outcome.excitation.trajectory
    t = np.linspace(0.0, series.period, 500)
    trajectory = Figure(figsize=(7.0, 4.0), layout="constrained")
    axes = trajectory.add_subplot()
    for joint, column in enumerate(series.sample(t).position.T, start=1):
        axes.plot(t, column, label=f"q{joint}")
    axes.set_xlabel("t [s]")
    axes.set_ylabel("joint position [rad]")
    axes.legend()
    axes.grid(True, alpha=0.3)
    trajectory.suptitle(
        f"Exciting trajectory: cond(W) {outcome.excitation.condition_number:.1f} "
        f"(start {outcome.excitation.initial_condition_number:.0f}, report's path {outcome.condition_number_report_path:.0f})"
    )
    estimate = Figure(figsize=(7.0, 4.0), layout="constrained")
    axes = estimate.add_subplot()
    scale = np.maximum(np.abs(outcome.true_parameters), 1e-12)
    index = np.arange(1, outcome.true_parameters.size + 1)
    axes.errorbar(
        index,
        100.0 * (outcome.estimate - outcome.true_parameters) / scale,
        yerr=200.0 * outcome.standard_deviation / scale,
        fmt="o",
        capsize=3,
    )
    axes.axhline(0.0, color="grey", lw=0.8)
    axes.set_xlabel("base parameter")
    axes.set_ylabel("estimate - true [% of true], 2-sigma bars")
    axes.grid(True, alpha=0.3)
    estimate.suptitle("Weighted least squares from the noisy run: base parameters against the true plant")
    return {"identification_exciting_trajectory": trajectory, "identification_estimate": estimate}
