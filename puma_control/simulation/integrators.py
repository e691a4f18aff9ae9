"""Fixed-step integrators for the stacked state ``y = [q, v, environment state]``.

``derivative(t, y)`` returns ``dy/dt = [v, a, environment rates]`` with the joint torque held
constant over the step (zero-order hold), so both integrators see one smooth vector field.

- RK4: classical fourth-order Runge-Kutta; global error O(dt^4).
- Semi-implicit (symplectic) Euler: ``v+ = v + dt a(q, v)``, ``q+ = q + dt v+``; first order,
  but with bounded energy error on conservative systems. The environment state takes an
  explicit Euler step.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Derivative = Callable[[float, np.ndarray], np.ndarray]


def rk4_step(derivative: Derivative, t: float, y: np.ndarray, dt: float, nq: int) -> np.ndarray:
    """One classical Runge-Kutta step of size ``dt`` [s]; ``nq`` is unused (same signature
    as :func:`semi_implicit_euler_step`)."""
    half = 0.5 * dt
    k1 = derivative(t, y)
    k2 = derivative(t + half, y + half * k1)
    k3 = derivative(t + half, y + half * k2)
    k4 = derivative(t + dt, y + dt * k3)
    return y + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)


def semi_implicit_euler_step(derivative: Derivative, t: float, y: np.ndarray, dt: float, nq: int) -> np.ndarray:
    """One semi-implicit Euler step of size ``dt`` [s] for ``y = [q (nq), v (nq), rest]``."""
    rate = derivative(t, y)
    out = y + dt * rate  # v and the environment: explicit Euler
    out[:nq] = y[:nq] + dt * out[nq : 2 * nq]  # q with the new velocity
    return out


INTEGRATORS = {"rk4": rk4_step, "semi_implicit_euler": semi_implicit_euler_step}
"""Integrators by name."""
