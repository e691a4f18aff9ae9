"""Exciting trajectories for identification: a finite Fourier series per joint, within the
joint limits, whose stacked base regressor is as well conditioned as an optimiser finds.

The least-squares estimate of the base parameters ``beta`` from ``tau = W beta + noise`` has
covariance ``sigma^2 (W^T W)^-1``; the condition number ``cond(W)`` of the stacked base
regressor ``W = [Y_b(q(t_k), q'(t_k), q''(t_k))]_k`` bounds how much the noise is amplified
in the worst direction (Gautier & Khalil 1992; Swevers et al. 1997). We minimise
``log cond(W)`` over the series' offsets and coefficients (:class:`FourierSeries`) with SLSQP
(``scipy.optimize.minimize``), subject to, at every sample of one period,

    lower + margin <= q(t_k) <= upper - margin,    |q'(t_k)| <= max_speed,
    |q''(t_k)| <= max_acceleration.

The start is seeded: random coefficients scaled into the limits around the middle of the
joint range. Self-collision is not checked (the PUMA's limits keep its links apart).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from puma_control.errors import InvalidInputError
from puma_control.model.base_parameters import BaseParameters, base_parameters
from puma_control.model.protocol import RobotModel
from puma_control.trajectories.fourier import FourierSeries
from puma_control.validation import as_positive_scalar


@dataclass(frozen=True)
class ExcitationLimits:
    """What the exciting trajectory must respect.

    Attributes:
        margin: Distance kept from each joint limit, in [rad].
        max_speed: Joint speed bound, in [rad/s].
        max_acceleration: Joint acceleration bound, in [rad/s^2].
    """

    margin: float = 0.1
    max_speed: float = 1.5
    max_acceleration: float = 4.0


@dataclass(frozen=True)
class ExcitingTrajectory:
    """An optimised exciting trajectory.

    Attributes:
        trajectory: The Fourier series (one period is ``trajectory.period``).
        condition_number: ``cond(W)`` of the stacked base regressor at the optimum.
        initial_condition_number: ``cond(W)`` at the seeded start.
        feasible: Whether every limit holds at the optimum (within 1e-6).
        iterations: Optimiser iterations.
    """

    trajectory: FourierSeries
    condition_number: float
    initial_condition_number: float
    feasible: bool
    iterations: int


def stacked_base_regressor(
    model: RobotModel, base: BaseParameters, q: np.ndarray, v: np.ndarray, a: np.ndarray
) -> np.ndarray:
    """``W = [Y_b(q_k, v_k, a_k)]_k``, shape ``(N nv, r)``, rows joint-major per sample.

    Args:
        model: Robot model with a regressor.
        base: Its base parameters.
        q: Joint positions, in [rad], shape (N, nq).
        v: Joint velocities, in [rad/s], shape (N, nv).
        a: Joint accelerations, in [rad/s^2], shape (N, nv).
    """
    return np.vstack([base.regressor(model.regressor(qk, vk, ak)) for qk, vk, ak in zip(q, v, a, strict=True)])


def optimise_excitation(
    model: RobotModel,
    *,
    harmonics: int = 5,
    frequency: float = 0.1,
    samples: int = 100,
    limits: ExcitationLimits | None = None,
    seed: int = 0,
    max_iterations: int = 150,
    base: BaseParameters | None = None,
) -> ExcitingTrajectory:
    """Optimise a Fourier-series trajectory for the condition number of the base regressor.

    Args:
        model: Robot model (its joint limits and regressor are used).
        harmonics: Harmonics L per joint, >= 1.
        frequency: Base frequency, in [Hz] (the period is ``1 / frequency``).
        samples: Samples of one period at which the regressor and the limits are evaluated.
        limits: Margin, speed and acceleration bounds (default :class:`ExcitationLimits`).
        seed: Seed of the start.
        max_iterations: SLSQP iteration limit.
        base: Base parameters of ``model`` (default: found with
            :func:`~puma_control.model.base_parameters.base_parameters`).

    Raises:
        InvalidInputError: Bad sizes, or joint limits too close for the margin.
    """
    limits = limits or ExcitationLimits()
    if harmonics < 1 or samples < 2 or max_iterations < 1:
        raise InvalidInputError(
            f"need harmonics >= 1, samples >= 2, max_iterations >= 1; got {harmonics}, {samples}, {max_iterations}"
        )
    frequency = as_positive_scalar(frequency, "frequency")
    for name in ("max_speed", "max_acceleration"):
        as_positive_scalar(getattr(limits, name), name)
    base = base or base_parameters(model)
    n, big = model.nv, 2 * np.pi
    lower = np.maximum(model.lower_position_limit, -big) + limits.margin
    upper = np.minimum(model.upper_position_limit, big) - limits.margin
    if (upper <= lower).any():
        raise InvalidInputError(f"joint limits leave no room for a margin of {limits.margin} rad: {lower} .. {upper}")
    times = np.arange(samples) / (samples * frequency)

    def series(x: np.ndarray) -> FourierSeries:
        return FourierSeries(
            x[:n],
            x[n : n + n * harmonics].reshape(n, harmonics),
            x[n + n * harmonics :].reshape(n, harmonics),
            frequency,
        )

    def log_condition(x: np.ndarray) -> float:
        point = series(x).sample(times)
        singular = np.linalg.svd(stacked_base_regressor(model, base, *point), compute_uv=False)
        return float(np.log(singular[0] / max(singular[-1], 1e-300)))

    def margins(x: np.ndarray) -> np.ndarray:
        q, v, a = series(x).sample(times)
        return np.concatenate(
            [
                (q - lower).ravel(),
                (upper - q).ravel(),
                (limits.max_speed - np.abs(v)).ravel(),
                (limits.max_acceleration - np.abs(a)).ravel(),
            ]
        )

    start = _seeded_start(n, harmonics, frequency, lower, upper, limits, seed, series, times)
    initial = float(np.exp(log_condition(start)))
    solution = scipy.optimize.minimize(
        log_condition,
        start,
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": margins}],
        options={"maxiter": max_iterations, "ftol": 1e-6},
    )
    best = solution.x if margins(solution.x).min() >= -1e-6 else start
    return ExcitingTrajectory(
        trajectory=series(best),
        condition_number=float(np.exp(log_condition(best))),
        initial_condition_number=initial,
        feasible=bool(margins(best).min() >= -1e-6),
        iterations=int(solution.nit),
    )


def _seeded_start(n, harmonics, frequency, lower, upper, limits, seed, series, times) -> np.ndarray:
    """Random coefficients around the middle of the range, scaled until every limit holds."""
    rng = np.random.default_rng(seed)
    centre = 0.5 * (lower + upper)
    coefficients = rng.normal(size=2 * n * harmonics)
    x = np.concatenate([centre, coefficients])
    q, v, a = series(x).sample(times)
    half = 0.5 * (upper - lower)
    scale = min(
        0.9 * float(np.min(half / np.maximum(np.abs(q - centre).max(axis=0), 1e-12))),
        0.9 * limits.max_speed / max(float(np.abs(v).max()), 1e-12),
        0.9 * limits.max_acceleration / max(float(np.abs(a).max()), 1e-12),
    )
    return np.concatenate([centre, scale * coefficients])
