"""The Slotine–Li regressor ``Y_SL`` with ``Y_SL(q, v, v_r, a_r) pi = H(q) a_r + C(q, v) v_r + g(q)``
(``pi``: the model's 10 inertial parameters per body, in [kg], [kg m] and [kg m^2]), the
regressor of :class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive`: ``q`` in
[rad], ``v`` and ``v_r`` in [rad/s], ``a_r`` in [rad/s^2]; ``Y_SL`` has shape
(nv, 10 nbodies), each column in [N m] per unit of its parameter.

One call of Pinocchio's ``computeJointTorqueRegressor`` gives
``Y(q, w, a) pi = H a + C(q, w) w + g``, not ``C(q, v) v_r``. Because ``C(q, v) w`` of the
Christoffel form is a symmetric bilinear form ``B(v, w)`` (and ``C(q, w) w = B(w, w)``), the
polarisation identity ``B(v, w) = (B(v+w, v+w) - B(v-w, v-w)) / 4`` gives

    three-call:  Y_SL = Y(q, 0, a_r) + (Y(q, v + v_r, 0) - Y(q, v - v_r, 0)) / 4,

where ``Y(q, 0, a_r)`` holds g once and the g of the two velocity terms cancel. Scaling the
arguments (``B`` is homogeneous of degree 2) folds it into two calls:

    two-call:    Y_SL = 5/4 Y(q, (v + v_r)/√5, 4/5 a_r) - 1/4 Y(q, v - v_r, 0)

(check: ``5/4 (4/5 H a_r + B(v+v_r)/5 + g) - 1/4 (B(v-v_r) + g) = H a_r + B(v, v_r) + g``).
Both are exact; the two-call form is the default (the regressor calls are the update's cost).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel
from puma_control.validation import as_vector

REGRESSOR_METHODS = ("two-call", "three-call")
"""How :func:`slotine_li_regressor` combines regressor calls (see the module docstring)."""

_SQRT5 = math.sqrt(5.0)


def combine_regressor_calls(
    call: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
    q: np.ndarray,
    v: np.ndarray,
    v_r: np.ndarray,
    a_r: np.ndarray,
    method: str,
    zeros: np.ndarray,
) -> np.ndarray:
    """``Y_SL`` from calls of a joint-torque regressor, without argument checks (the inner
    loop of :class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive`).

    Args:
        call: ``Y(q, w, a)`` with ``Y pi = H a + C(q, w) w + g`` (``RobotModel.regressor``).
        v_r: Reference velocity, in [rad/s], shape (nv,).
        a_r: Reference acceleration, in [rad/s^2], shape (nv,).
        method: One of :data:`REGRESSOR_METHODS`.
        zeros: A zero vector of shape (nv,), reused.
    """
    if method == "two-call":
        out = call(q, (v + v_r) / _SQRT5, 0.8 * a_r)
        out *= 1.25
        out -= 0.25 * call(q, v - v_r, zeros)
        return out
    out = call(q, v + v_r, zeros)
    out -= call(q, v - v_r, zeros)
    out *= 0.25
    out += call(q, zeros, a_r)
    return out


def slotine_li_regressor(
    model: RobotModel,
    q: np.ndarray,
    v: np.ndarray,
    v_r: np.ndarray,
    a_r: np.ndarray,
    *,
    method: str = "two-call",
) -> np.ndarray:
    """The Slotine–Li regressor with ``Y_SL @ model.parameters() == H a_r + C(q, v) v_r + g``.

    Args:
        model: Robot model (only its kinematics matter).
        q: Joint positions, in [rad], shape (nq,).
        v: Joint velocities, in [rad/s], shape (nv,).
        v_r: Reference velocity, in [rad/s], shape (nv,).
        a_r: Reference acceleration, in [rad/s^2], shape (nv,).
        method: ``"two-call"`` or ``"three-call"`` (the same matrix; see the module docstring).

    Returns:
        Y_SL, shape (nv, 10 * nbodies); its columns have the units of torque per parameter.
    """
    if method not in REGRESSOR_METHODS:
        raise InvalidInputError(f"method is {method!r}; use one of {REGRESSOR_METHODS}")
    nv = model.nv
    q = as_vector(q, model.nq, "q")
    v, v_r, a_r = as_vector(v, nv, "v"), as_vector(v_r, nv, "v_r"), as_vector(a_r, nv, "a_r")
    return combine_regressor_calls(model.regressor, q, v, v_r, a_r, method, np.zeros(nv))
