"""The linearised normal loop of the hybrid motion/force study: the theory beside
:mod:`~puma_control.report.studies.hybrid_force` and :mod:`~puma_control.report.studies.hybrid_sweep`.

The flange's apparent mass ``m_x = 1 / (Hp^-1)_xx`` pushes, through the contact
spring-damper ``(k, c)``, a wall body of mass ``m_w`` on its ground spring-damper
``(k_g, b_g)``; the controller applies the normal component of its force command
(:class:`~puma_control.controllers.hybrid_force.HybridForceMotion`, docs/controllers.md) held
over each control period ``T``, and the wall's reaction ``-f`` acts continuously.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import expm

from puma_control.environment import SpringWall
from puma_control.model.kinematics import position_inverse_kinematics
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.studies.force_control import force_study_setup
from puma_control.robots.puma560 import load_puma

DESIRED_FORCE = 25.0
"""Desired contact force into the wall, in [N]."""


def contact_mass(model_variant: str = "planar") -> float:
    """The flange's apparent mass along x, ``1 / (Hp^-1)_xx`` [kg], at the static pressing
    pose (flange ``DESIRED_FORCE (1/k + 1/k_g)`` inside the wall's rest surface).

    Args:
        model_variant: The PUMA variant.
    """
    setup = force_study_setup()
    wall = setup.wall()
    model = load_puma(model_variant)
    depth = DESIRED_FORCE * (1.0 / wall.stiffness + 1.0 / wall.ground_stiffness)
    target = setup.reference.evaluate(setup.reference.t_end).position.copy()
    target[0] = setup.wall_point[0] + depth
    q = position_inverse_kinematics(model, target, setup.q0)
    inertia = task_space_dynamics(model, q, np.zeros(3)).inertia
    return float(1.0 / np.linalg.inv(inertia)[0, 0])


def normal_loop_matrices(
    mass: float, kf: float, kdf: float, wall: SpringWall
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The linearised normal loop in contact, state ``[x, x', w, w']`` (flange and wall
    surface positions along the push, [m], [m/s]).

    Args:
        mass: The flange's apparent mass, in [kg].
        kf: Force gain K_f, dimensionless.
        kdf: Force damping K_df, in [N s/m].
        wall: The wall (its stiffnesses, dampings and mass).

    Returns:
        ``(A_plant, B, K)``: ``state' = A_plant state + B u`` with ``u`` the controller's
        force [N], and the feedback ``u = K state`` (plus constants) of
        ``u = f_d + K_f (f_d - f) - K_df x'``; ``A_plant + B K`` is the continuous closed loop.
    """
    a, b = _plant_matrices(mass, _wall_constants(wall))
    contact = np.array([wall.stiffness, wall.damping, -wall.stiffness, -wall.damping])  # f = k (x - w) + c (x' - w')
    gain = -(kf * contact + np.array([0.0, kdf, 0.0, 0.0]))
    return a, b, gain


def _wall_constants(wall: SpringWall) -> tuple[float, float, float, float, float]:
    """``(k, c, k_g, b_g, m_w)`` of the wall: what the normal loop's plant depends on."""
    return (wall.stiffness, wall.damping, wall.ground_stiffness, wall.ground_damping, wall.mass)


def _plant_matrices(mass: float, constants: tuple[float, float, float, float, float]) -> tuple[np.ndarray, np.ndarray]:
    """``(A_plant, B)`` of :func:`normal_loop_matrices` from the wall's constants."""
    k, c, ground_stiffness, ground_damping, wall_mass = constants
    contact = np.array([k, c, -k, -c])
    a = np.zeros((4, 4))
    a[0, 1] = a[2, 3] = 1.0
    a[1] = -contact / mass
    a[3] = (contact - np.array([0.0, 0.0, ground_stiffness, ground_damping])) / wall_mass
    b = np.array([0.0, 1.0 / mass, 0.0, 0.0])
    return a, b


def normal_loop_decay_rate(mass: float, kf: float, kdf: float, wall: SpringWall) -> float:
    """Decay rate [1/s] of the least damped mode of the continuous normal loop.

    Args:
        mass: The flange's apparent mass, in [kg].
        kf: Force gain K_f, dimensionless.
        kdf: Force damping K_df, in [N s/m].
        wall: The wall.
    """
    a, b, gain = normal_loop_matrices(mass, kf, kdf, wall)
    return float(-np.linalg.eigvals(a + np.outer(b, gain)).real.max())


def normal_loop_spectral_radius(mass: float, kf: float, kdf: float, wall: SpringWall, period: float) -> float:
    """Spectral radius of the normal loop with the controller's force held over ``period``
    [s] (exact zero-order-hold discretisation): above 1 the sampled loop is unstable.

    Args:
        mass: The flange's apparent mass, in [kg].
        kf: Force gain K_f, dimensionless.
        kdf: Force damping K_df, in [N s/m].
        wall: The wall.
        period: Control period, in [s].
    """
    _, _, gain = normal_loop_matrices(mass, kf, kdf, wall)
    exponential = _held_plant_exponential(mass, _wall_constants(wall), period)
    closed = exponential[:4, :4] + np.outer(exponential[:4, 4], gain)
    return float(np.abs(np.linalg.eigvals(closed)).max())


@lru_cache(maxsize=16)
def _held_plant_exponential(
    mass: float, constants: tuple[float, float, float, float, float], period: float
) -> np.ndarray:
    """``expm([[A_plant, B], [0, 0]] T)``, the plant over one period with its input held
    (read-only): it does not depend on the gains, so a bisection over K_df computes it once."""
    a, b = _plant_matrices(mass, constants)
    block = np.zeros((5, 5))
    block[:4, :4] = a
    block[:4, 4] = b
    exponential = expm(block * period)
    exponential.flags.writeable = False
    return exponential


def normal_loop_threshold(
    mass: float, kf: float, wall: SpringWall, period: float, low: float = 1.0, high: float = 1e6
) -> float:
    """The K_df [N s/m] above which the sampled linear normal loop is unstable (bisection in
    log K_df to 0.1 %); NaN if it is stable or unstable over the whole bracket.

    Args:
        mass: The flange's apparent mass, in [kg].
        kf: Force gain K_f, dimensionless.
        wall: The wall.
        period: Control period, in [s].
        low: Lower end of the bracket, in [N s/m].
        high: Upper end, in [N s/m].
    """
    if (
        normal_loop_spectral_radius(mass, kf, low, wall, period) >= 1
        or normal_loop_spectral_radius(mass, kf, high, wall, period) < 1
    ):
        return float("nan")
    while high / low > 1.001:
        middle = float(np.sqrt(low * high))
        if normal_loop_spectral_radius(mass, kf, middle, wall, period) < 1:
            low = middle
        else:
            high = middle
    return float(np.sqrt(low * high))
