"""Least-squares identification of the base inertial parameters from joint measurements.

With ``N`` samples ``(q_k, v_k, a_k, tau_k)`` the joint torques are linear in the base
parameters (:mod:`puma_control.model.base_parameters`):

    tau_k = Y_b(q_k, v_k, a_k) beta + e_k,        stacked:  y = W beta + e.

- Ordinary least squares: ``beta = argmin ||y - W beta||`` (``numpy.linalg.lstsq``),
  covariance ``sigma^2 (W^T W)^-1`` with ``sigma^2 = ||y - W beta||^2 / (N nv - r)``.
- Weighted least squares (Gautier & Poignet 2001): each joint's residual variance
  ``sigma_j^2 = ||y_j - W_j beta_ols||^2 / (N - r / nv)`` from the ordinary fit, then rows of
  joint ``j`` divided by ``sigma_j``, so that a noisy joint does not swamp a quiet one;
  covariance ``(W^T S^-1 W)^-1``.

:func:`measurements_from_run` turns a simulation into samples, with seeded Gaussian
measurement noise; :func:`relative_error` compares an estimate with the true plant's base
parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.model.base_parameters import BaseParameters
from puma_control.model.excitation import stacked_base_regressor
from puma_control.model.protocol import RobotModel


@dataclass(frozen=True)
class JointSamples:
    """Measured joint signals at ``N`` instants.

    Attributes:
        q: Joint positions, in [rad], shape (N, nq).
        v: Joint velocities, in [rad/s], shape (N, nv).
        a: Joint accelerations, in [rad/s^2], shape (N, nv).
        tau: Joint torques, in [N m], shape (N, nv).
    """

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def head(self, count: int) -> JointSamples:
        """The first ``count`` samples.

        Args:
            count: Number of samples to keep.
        """
        return JointSamples(self.q[:count], self.v[:count], self.a[:count], self.tau[:count])


@dataclass(frozen=True)
class NoiseLevels:
    """Standard deviations of zero-mean Gaussian measurement noise, per joint or scalar.

    Attributes:
        q: On joint positions, in [rad].
        v: On joint velocities, in [rad/s].
        a: On joint accelerations, in [rad/s^2].
        tau: On joint torques, in [N m].
    """

    q: float | np.ndarray = 0.0
    v: float | np.ndarray = 0.0
    a: float | np.ndarray = 0.0
    tau: float | np.ndarray = 0.0


def measurements_from_run(
    result, plant: RobotModel, *, every: int = 1, noise: NoiseLevels | None = None, seed: int = 0
) -> JointSamples:
    """Samples of a simulated run, as sensors would give them.

    The acceleration at sample ``k`` is the plant's ``forward_dynamics(q_k, v_k, tau_k)``:
    the joint acceleration right after ``t_k`` under the torque held from ``t_k`` (what an
    ideal accelerometer, or exact differentiation, reads). Noise is added afterwards.

    Args:
        result: A :class:`~puma_control.simulation.result.SimulationResult` without
            external forces (the regression has no ``J^T f_ext`` term).
        plant: The simulated plant (for the accelerations).
        every: Keep every ``every``-th row, >= 1.
        noise: Measurement noise (default none).
        seed: Seed of ``numpy.random.default_rng`` for the noise.

    Raises:
        InvalidInputError: ``every`` < 1, or the run had external forces.
    """
    if every < 1:
        raise InvalidInputError(f"every must be >= 1, got {every}")
    if np.abs(result.external_wrench).max(initial=0.0) > 0.0:
        raise InvalidInputError("the run has external forces; identify from a free-motion run")
    rows = slice(0, len(result.t), every)
    q, v, tau = result.q[rows], result.v[rows], result.tau[rows]
    a = np.array([plant.forward_dynamics(qk, vk, tk) for qk, vk, tk in zip(q, v, tau, strict=True)])
    noise = noise or NoiseLevels()
    rng = np.random.default_rng(seed)
    noisy = [
        x + rng.normal(size=x.shape) * np.asarray(std)
        for x, std in ((q, noise.q), (v, noise.v), (a, noise.a), (tau, noise.tau))
    ]
    return JointSamples(*noisy)


@dataclass(frozen=True)
class Estimate:
    """A least-squares estimate of the base parameters.

    Attributes:
        parameters: Estimated base parameters ``beta``, shape (r,).
        covariance: Their estimated covariance, shape (r, r).
        residual_std: Residual standard deviation per joint, in [N m], shape (nv,).
        condition_number: ``cond(W)`` of the (weighted) stacked regressor.
        rows: Rows of the regression, ``N nv``.
        weighted: Whether it is the weighted estimate.
    """

    parameters: np.ndarray
    covariance: np.ndarray
    residual_std: np.ndarray
    condition_number: float
    rows: int
    weighted: bool

    @property
    def standard_deviation(self) -> np.ndarray:
        """Estimated standard deviation of each base parameter, shape (r,)."""
        return np.sqrt(np.diag(self.covariance))


def identify(model: RobotModel, base: BaseParameters, samples: JointSamples, *, weighted: bool = False) -> Estimate:
    """Ordinary (or weighted) least-squares base parameters of ``samples``.

    Args:
        model: Robot model with the plant's kinematics (only its regressor is used).
        base: The base-parameter set.
        samples: Measured ``(q, v, a, tau)``.
        weighted: Weighted least squares with per-joint residual variances.

    Raises:
        InvalidInputError: Fewer rows than base parameters.
    """
    nv, r = model.nv, base.rank
    if len(samples) * nv < r:
        raise InvalidInputError(
            f"{len(samples)} samples give {len(samples) * nv} rows for {r} base parameters; record more"
        )
    regressor = stacked_base_regressor(model, base, samples.q, samples.v, samples.a)
    torque = samples.tau.reshape(-1)
    beta, *_ = np.linalg.lstsq(regressor, torque, rcond=None)
    residual = (torque - regressor @ beta).reshape(-1, nv)
    dof = max(len(samples) - r / nv, 1.0)
    sigma = np.sqrt((residual**2).sum(axis=0) / dof)
    if weighted:
        scale = 1.0 / np.tile(np.maximum(sigma, 1e-12 * max(float(sigma.max()), 1e-300)), len(samples))
        regressor, torque = regressor * scale[:, None], torque * scale
        beta, *_ = np.linalg.lstsq(regressor, torque, rcond=None)
        residual = (
            samples.tau.reshape(-1) - stacked_base_regressor(model, base, samples.q, samples.v, samples.a) @ beta
        ).reshape(-1, nv)
        covariance = np.linalg.pinv(regressor.T @ regressor)
    else:
        covariance = float((residual**2).sum() / max(len(torque) - r, 1)) * np.linalg.pinv(regressor.T @ regressor)
    singular = np.linalg.svd(regressor, compute_uv=False)
    return Estimate(
        parameters=beta,
        covariance=covariance,
        residual_std=np.sqrt((residual**2).sum(axis=0) / dof),
        condition_number=float(singular[0] / singular[-1]),
        rows=int(len(torque)),
        weighted=weighted,
    )


def relative_error(estimate: np.ndarray, true: np.ndarray) -> float:
    """``||estimate - true|| / ||true||`` of two base-parameter vectors.

    Args:
        estimate: Estimated base parameters, shape (r,).
        true: True base parameters, shape (r,).
    """
    estimate, true = np.asarray(estimate, dtype=float), np.asarray(true, dtype=float)
    if estimate.shape != true.shape:
        raise InvalidInputError(f"estimate and true parameters differ in shape: {estimate.shape} vs {true.shape}")
    return float(np.linalg.norm(estimate - true) / np.linalg.norm(true))
