"""Gains that transfer between arms: stated as a bandwidth and a damping ratio, scaled by the
model's joint-space or task-space inertia at the start pose.

A gain in [N m/rad] or [N/m] means nothing without the inertia it acts on: 1000 N/m is a
3.6 Hz spring on the 3-DOF PUMA's 14 kg end-effector and a 5 Hz one on a Panda's 1.1 kg.
Stated as a bandwidth ``omega`` [rad/s] and a damping ratio ``zeta``, the same numbers give
every arm the same second-order error dynamics at the start pose ``q0``:

- computed torque (the model's H is inverted): ``Kp = omega^2``, ``Kd = 2 zeta omega``, in
  [1/s^2] and [1/s], independent of the arm;
- joint torque gains (PD, sliding feedback): ``K = omega^2 H(q0)``, ``D = 2 zeta omega H(q0)``;
- task-space gains (impedance, motion part of force control): ``K = omega^2 Hp(q0)``,
  ``D = 2 zeta omega Hp(q0)`` with ``Hp = (J H^-1 J^T)^-1``, so that
  ``Hp^-1 K = omega^2 I``: every task direction responds alike at ``q0``.

Away from ``q0`` the inertia changes and so does the response; the gains are constant
matrices (the laws' stability proofs need constant, or bounded-rate, gains).

**Sampled stability of the sliding adaptive law.** The controller holds ``tau_k`` for one
control period ``dt``. Its feedback ``-K s_k`` then acts on ``H ds/dt = -K s_k`` over the
period, which gives ``s_{k+1} = (I - dt H^-1 K) s_k``: stable only if

    rho_K = dt * lambda_max(H(q)^-1 K) < 2      (and without ringing for rho_K < 1),

which a gain stated in [N m s/rad] breaks on a light wrist (K = 10 on the 6-DOF PUMA's
4e-5 kg m^2 joint 6 gives rho_K = 250 at 1 kHz). The estimate's loop is the ``s``-``ã``
oscillator of :mod:`puma_control.controllers.sliding_adaptive`, stable for
``omega_a dt < 2`` with ``omega_a^2 = lambda_max(H^-1 Y_SL P Y_SL^T)``.
:func:`sliding_adaptive_gains` picks ``K = omega_s H(q0)`` (``rho_K = omega_s dt`` at ``q0``)
and scales ``P`` so that ``omega_a dt`` stays below :data:`ADAPTATION_SAMPLING_TARGET` along
the reference.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from puma_control.controllers.sliding_adaptive import slotine_li_regressor
from puma_control.errors import GainError, InvalidInputError
from puma_control.model.configuration import configuration_of
from puma_control.model.protocol import RobotModel
from puma_control.model.task_space import task_space_dynamics
from puma_control.trajectories import Trajectory
from puma_control.validation import as_positive_scalar, as_vector

FEEDBACK_SAMPLING_LIMIT = 2.0
"""``rho_K = dt lambda_max(H^-1 K)`` at and above which the held feedback diverges."""
ADAPTATION_SAMPLING_TARGET = 0.2
"""``omega_a dt`` that :func:`sliding_adaptive_gains` keeps the estimate's loop below."""
DEFAULT_SLIDING_BANDWIDTH = 20.0
"""``omega_s`` [1/s] of :func:`sliding_adaptive_gains`: ``K = omega_s H(q0)`` (the report's
K = 10 N m s/rad on the 3-DOF PUMA is 3-30 1/s)."""
REFERENCE_SAMPLES = 50
"""Points of the reference at which :func:`sliding_adaptive_gains` evaluates ``omega_a``."""


@dataclass(frozen=True)
class SecondOrderGains:
    """A stiffness and a damping gain with the bandwidth they were made from.

    Attributes:
        stiffness: K, shape (n, n): [N m/rad] (joint) or [N/m] (task), or [1/s^2] when the
            inertia is cancelled (computed torque).
        damping: D, shape (n, n), in [N m s/rad], [N s/m] or [1/s].
        bandwidth: omega, in [rad/s].
        damping_ratio: zeta, dimensionless.
    """

    stiffness: np.ndarray
    damping: np.ndarray
    bandwidth: float
    damping_ratio: float


def _rates(bandwidth: float, damping_ratio: float) -> tuple[float, float]:
    omega = as_positive_scalar(bandwidth, "bandwidth")
    zeta = as_positive_scalar(damping_ratio, "damping_ratio")
    return omega, zeta


def _symmetric(matrix: np.ndarray) -> np.ndarray:
    return 0.5 * (matrix + matrix.T)


def computed_torque_gains(bandwidth: float, damping_ratio: float, nv: int) -> SecondOrderGains:
    """Outer-loop gains of computed torque, ``Kp = omega^2 I``, ``Kd = 2 zeta omega I``: the
    model's H already normalises the inertia, so they are the same on every arm.

    Args:
        bandwidth: omega, in [rad/s].
        damping_ratio: zeta.
        nv: Number of joints.
    """
    omega, zeta = _rates(bandwidth, damping_ratio)
    eye = np.eye(int(nv))
    return SecondOrderGains(omega**2 * eye, 2.0 * zeta * omega * eye, omega, zeta)


def joint_gains(model: RobotModel, q0: np.ndarray, bandwidth: float, damping_ratio: float) -> SecondOrderGains:
    """Joint torque gains ``K = omega^2 H(q0)``, ``D = 2 zeta omega H(q0)``.

    Args:
        model: The controller's model.
        q0: Start configuration, shape (nq,).
        bandwidth: omega, in [rad/s].
        damping_ratio: zeta.
    """
    omega, zeta = _rates(bandwidth, damping_ratio)
    inertia = _symmetric(model.mass_matrix(as_vector(q0, model.nq, "q0")))
    return SecondOrderGains(omega**2 * inertia, 2.0 * zeta * omega * inertia, omega, zeta)


def task_inertia(model: RobotModel, q0: np.ndarray, frame: str | None = None, task: str = "position") -> np.ndarray:
    """Task-space inertia ``Hp = (J H^-1 J^T)^-1`` at ``q0``, in [kg] (and [kg m^2] for the
    rotation rows of a ``"pose"`` task), world axes, shape (3, 3) or (6, 6).

    Args:
        model: The controller's model.
        q0: Configuration, shape (nq,).
        frame: Task frame (default: the model's end-effector frame).
        task: ``"position"`` or ``"pose"``.
    """
    q0 = as_vector(q0, model.nq, "q0")
    dynamics = task_space_dynamics(model, q0, np.zeros(model.nv), frame, task=task)
    if dynamics.damped:
        raise GainError(
            f"the {task} Jacobian of {model.name!r} is near-singular at q0 (smallest singular value "
            f"{dynamics.min_singular_value:.3g}); scale the task gains at a regular start pose"
        )
    return dynamics.inertia


def task_gains(
    model: RobotModel,
    q0: np.ndarray,
    bandwidth: float,
    damping_ratio: float,
    frame: str | None = None,
    task: str = "position",
) -> SecondOrderGains:
    """Task-space gains ``K = omega^2 Hp(q0)``, ``D = 2 zeta omega Hp(q0)``: at ``q0`` the
    error ``Hp e'' + D e' + K e = 0`` decays alike in every direction.

    Args:
        model: The controller's model.
        q0: Start configuration, shape (nq,).
        bandwidth: omega, in [rad/s].
        damping_ratio: zeta.
        frame: Task frame (default: the model's end-effector frame).
        task: ``"position"`` (3 coordinates) or ``"pose"`` (6).
    """
    omega, zeta = _rates(bandwidth, damping_ratio)
    inertia = task_inertia(model, q0, frame, task)
    return SecondOrderGains(omega**2 * inertia, 2.0 * zeta * omega * inertia, omega, zeta)


def apparent_mass(model: RobotModel, q0: np.ndarray, direction: object, frame: str | None = None) -> float:
    """The end-effector's apparent mass along a direction, ``1 / (n^T J H^-1 J^T n)``, in [kg]:
    the mass an impact along ``n`` meets (for the critical damping of a wall).

    Args:
        model: Robot model.
        q0: Configuration, shape (nq,).
        direction: Direction ``n`` in world axes, shape (3,), any non-zero length.
        frame: Frame whose origin moves (default: the model's end-effector frame).
    """
    n = as_vector(direction, 3, "direction")
    length = float(np.linalg.norm(n))
    if length == 0.0:
        raise InvalidInputError("direction must be a non-zero vector (3,); give the direction of the motion or force")
    n = n / length
    q0 = as_vector(q0, model.nq, "q0")
    jacobian = model.frame_jacobian(q0, frame)[:3]
    mobility = jacobian @ np.linalg.solve(model.mass_matrix(q0), jacobian.T)
    return float(1.0 / (n @ mobility @ n))


def feedback_sampling_ratio(model: RobotModel, q: np.ndarray, k: np.ndarray, control_period: float) -> float:
    """``rho_K = dt lambda_max(H(q)^-1 K)`` of a held joint feedback ``-K s``; the loop
    diverges for ``rho_K >= 2`` (see the module docstring).

    Args:
        model: The controller's model.
        q: Configuration, shape (nq,).
        k: Feedback gain K, in [N m s/rad], shape (nv, nv).
        control_period: The controller's period dt, in [s].
    """
    dt = as_positive_scalar(control_period, "control_period")
    mass = _symmetric(model.mass_matrix(as_vector(q, model.nq, "q")))
    # H^-1 K is similar to L^-1 K L^-T (H = L L^T), which is symmetric for a symmetric K.
    factor = np.linalg.cholesky(mass)
    scaled = np.linalg.solve(factor, np.linalg.solve(factor, np.asarray(k, dtype=np.float64)).T)
    return float(dt * np.linalg.eigvalsh(_symmetric(scaled)).max())


def adaptation_sampling_ratio(
    model: RobotModel,
    q: np.ndarray,
    v: np.ndarray,
    v_r: np.ndarray,
    a_r: np.ndarray,
    adaptation_gain: np.ndarray,
    control_period: float,
) -> float:
    """``omega_a dt`` of the estimate's loop, ``omega_a^2 = lambda_max(H^-1 Y_SL P Y_SL^T)``,
    at one state; the sampled loop diverges for ``omega_a dt >= 2``.

    Args:
        model: The controller's model.
        q: Configuration, shape (nq,).
        v: Joint velocity, in [rad/s], shape (nv,).
        v_r: Reference velocity, in [rad/s], shape (nv,).
        a_r: Reference acceleration, in [rad/s^2], shape (nv,).
        adaptation_gain: P over the standard parameters, shape (p, p).
        control_period: The controller's period dt, in [s].
    """
    dt = as_positive_scalar(control_period, "control_period")
    regressor = slotine_li_regressor(model, q, v, v_r, a_r)
    coupling = regressor @ np.asarray(adaptation_gain, dtype=np.float64) @ regressor.T
    return float(dt * np.sqrt(max(feedback_sampling_ratio(model, q, coupling, 1.0), 0.0)))


def sliding_adaptive_gains(
    model: RobotModel,
    reference: Trajectory,
    control_period: float,
    *,
    sliding_bandwidth: float = DEFAULT_SLIDING_BANDWIDTH,
    lam: float = 10.0,
    adaptation_gain: float = 1000.0,
    duration: float | None = None,
) -> dict[str, Any]:
    """Keyword arguments ``k``, ``lam`` and ``adaptation_gain`` of
    :class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive` that are stable at
    the control rate on this arm.

    ``K = omega_s H(q_d(0))`` gives ``rho_K = omega_s dt`` at the start; ``P`` is
    ``adaptation_gain * I``, scaled down until ``omega_a dt`` along the reference (at
    :data:`REFERENCE_SAMPLES` points, on the reference itself) is at most
    :data:`ADAPTATION_SAMPLING_TARGET`.

    Args:
        model: The controller's model.
        reference: Joint trajectory q_d(t), in [rad].
        control_period: The controller's period dt, in [s].
        sliding_bandwidth: omega_s, in [1/s].
        lam: Lambda, in [1/s].
        adaptation_gain: Largest P, a scalar times the identity.
        duration: Time span of the reference to check, in [s] (default: its duration).

    Raises:
        GainError: ``omega_s dt`` or ``lam dt`` is not below 1.
    """
    dt = as_positive_scalar(control_period, "control_period")
    omega_s = as_positive_scalar(sliding_bandwidth, "sliding_bandwidth")
    lam = as_positive_scalar(lam, "lam")
    if omega_s * dt >= 1.0 or lam * dt >= 1.0:
        raise GainError(
            f"sliding_bandwidth * dt = {omega_s * dt:.3g} and lam * dt = {lam * dt:.3g} must be < 1 "
            "for the held feedback to settle without ringing; lower them or the control period"
        )
    span = duration if duration is not None else getattr(reference, "duration", 1.0)
    times = np.linspace(0.0, as_positive_scalar(span, "duration"), REFERENCE_SAMPLES)
    start = reference.evaluate(0.0)
    k = omega_s * _symmetric(model.mass_matrix(configuration_of(model, as_vector(start.position, model.nv, "q_d(0)"))))
    gain = as_positive_scalar(adaptation_gain, "adaptation_gain")
    identity = np.eye(model.parameters().shape[0])
    worst = 0.0
    for t in times:
        desired = reference.evaluate(float(t))
        worst = max(
            worst,
            adaptation_sampling_ratio(
                model,
                configuration_of(model, desired.position),
                desired.velocity,
                desired.velocity,
                desired.acceleration,
                identity,
                dt,
            ),
        )
    if worst > 0.0:  # omega_a grows as sqrt(P)
        gain = min(gain, (ADAPTATION_SAMPLING_TARGET / worst) ** 2)
    return {"k": k, "lam": lam, "adaptation_gain": gain}
