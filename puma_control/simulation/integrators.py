"""Fixed-step integrators for the stacked state ``y = [q, v, environment state]``, and the
same steps for a plant without environment state, on ``(q, v)`` directly.

``derivative(t, y)`` returns ``dy/dt = [v, a, environment rates]`` with the joint torque held
constant over the step (zero-order hold), so both integrators see one smooth vector field.
The joint-state forms take ``forward_dynamics(q, v, tau)`` instead and do the same arithmetic on the
two halves of ``y``, so they give the same numbers without stacking and slicing ``y`` at
every stage.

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
    """One classical Runge-Kutta step.

    Args:
        derivative: ``(t, y) -> dy/dt``.
        t: Time at the start of the step, in [s].
        y: State at the start of the step.
        dt: Step, in [s].
        nq: Unused (the same signature as :func:`semi_implicit_euler_step`).
    """
    half = 0.5 * dt
    k1 = derivative(t, y)
    k2 = derivative(t + half, y + half * k1)
    k3 = derivative(t + half, y + half * k2)
    k4 = derivative(t + dt, y + dt * k3)
    return y + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)


def semi_implicit_euler_step(derivative: Derivative, t: float, y: np.ndarray, dt: float, nq: int) -> np.ndarray:
    """One semi-implicit Euler step for ``y = [q (nq), v (nq), rest]``.

    Args:
        derivative: ``(t, y) -> dy/dt``.
        t: Time at the start of the step, in [s].
        y: State at the start of the step.
        dt: Step, in [s].
        nq: Size of q (and of v).
    """
    rate = derivative(t, y)
    out = y + dt * rate  # v and the environment: explicit Euler
    out[:nq] = y[:nq] + dt * out[nq : 2 * nq]  # q with the new velocity
    return out


ForwardDynamics = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
JointStep = Callable[[ForwardDynamics, np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def rk4_joint_stepper(n: int, dt: float) -> JointStep:
    """:func:`rk4_step` for ``y = [q, v]``, as ``step(forward_dynamics, q, v, tau) -> (q, v)``.

    The step's constants are vectors of length ``n`` made once: numpy multiplies two arrays
    faster than a Python float by an array, with the same products.

    Args:
        n: Number of joints (size of q and v).
        dt: Step, in [s].
    """
    half, full, sixth, two = (np.full(n, value) for value in (0.5 * dt, dt, dt / 6.0, 2.0))

    def step(
        forward_dynamics: ForwardDynamics, q: np.ndarray, v: np.ndarray, tau: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        a1 = forward_dynamics(q, v, tau)
        v2 = v + half * a1
        a2 = forward_dynamics(q + half * v, v2, tau)
        v3 = v + half * a2
        a3 = forward_dynamics(q + half * v2, v3, tau)
        v4 = v + full * a3
        a4 = forward_dynamics(q + full * v3, v4, tau)
        return q + sixth * (v + two * (v2 + v3) + v4), v + sixth * (a1 + two * (a2 + a3) + a4)

    return step


def semi_implicit_euler_joint_stepper(n: int, dt: float) -> JointStep:
    """:func:`semi_implicit_euler_step` for ``y = [q, v]``, as
    ``step(forward_dynamics, q, v, tau) -> (q, v)``.

    Args:
        n: Number of joints (size of q and v).
        dt: Step, in [s].
    """
    full = np.full(n, dt)

    def step(
        forward_dynamics: ForwardDynamics, q: np.ndarray, v: np.ndarray, tau: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        v_next = v + full * forward_dynamics(q, v, tau)
        return q + full * v_next, v_next

    return step


INTEGRATORS = {"rk4": rk4_step, "semi_implicit_euler": semi_implicit_euler_step}
"""Integrators of the stacked state by name."""
JOINT_STEPPERS = {"rk4": rk4_joint_stepper, "semi_implicit_euler": semi_implicit_euler_joint_stepper}
"""Makers of the same integrators on ``(q, v)``, by name: ``maker(n, dt) -> step``."""
