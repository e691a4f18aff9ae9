"""Configurations and their tangent space, for arms with continuous joints (``nq != nv``).

A continuous joint stores its angle as ``(cos, sin)``: two configuration coordinates, one
velocity. Joint-space references are then given in the tangent space: ``nv`` joint angles
``theta`` measured from the neutral configuration (Pinocchio's ``integrate`` /
``difference``), so that a reference reads the same for every arm:

    q_d = integrate(neutral, theta_d),      e = difference(q_d, q)  (in (-pi, pi] per joint).

For an arm of revolute and prismatic joints (``nq == nv``) these are the identity and
``q - q_d``, computed as such (no extra calls). Every fixed-base arm of 1-DOF joints has a
commutative configuration group (R or SO(2) per joint), so ``theta -> integrate(q0, theta)``
turns a configuration path into a vector path whose rate is exactly ``v``: what the simulator
integrates.
"""

from __future__ import annotations

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel


def has_continuous_joints(model: RobotModel) -> bool:
    """Whether ``model`` has configuration coordinates beyond its velocities (``nq != nv``).

    Args:
        model: Robot model.
    """
    return model.nq != model.nv


def _method(model: RobotModel, name: str):
    method = getattr(model, name, None)
    if method is None:
        raise InvalidInputError(
            f"{type(model).__name__} has nq={model.nq} != nv={model.nv} but no {name}(); "
            "use a PinocchioModel for arms with continuous joints"
        )
    return method


def integrate(model: RobotModel, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``q (+) v``: ``q + v``, or the model's ``integrate`` for continuous joints, (nq,).

    Args:
        model: Robot model.
        q: Configuration, shape (nq,).
        v: Tangent displacement, in [rad] or [m], shape (nv,).
    """
    if model.nq == model.nv:
        return q + v
    return _method(model, "integrate")(q, v)


def difference(model: RobotModel, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """``q1 (-) q0``: ``q1 - q0``, or the model's ``difference`` for continuous joints, (nv,).

    Args:
        model: Robot model.
        q0: Start configuration, shape (nq,).
        q1: End configuration, shape (nq,).
    """
    if model.nq == model.nv:
        return q1 - q0
    return _method(model, "difference")(q0, q1)


def neutral(model: RobotModel) -> np.ndarray:
    """The neutral configuration (zeros for ``nq == nv``), shape (nq,).

    Args:
        model: Robot model.
    """
    if model.nq == model.nv:
        return np.zeros(model.nq)
    return _method(model, "neutral")()


def configuration_of(model: RobotModel, angles: np.ndarray) -> np.ndarray:
    """The configuration at tangent coordinates ``angles`` from the neutral one, (nq,).

    Args:
        model: Robot model.
        angles: Joint angles theta, in [rad] or [m], shape (nv,).
    """
    if model.nq == model.nv:
        return np.asarray(angles, dtype=np.float64)
    return integrate(model, neutral(model), angles)


def angles_of(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """Tangent coordinates of ``q`` from the neutral configuration, (nv,) (angles of
    continuous joints in (-pi, pi]).

    Args:
        model: Robot model.
        q: Configuration, shape (nq,).
    """
    if model.nq == model.nv:
        return np.asarray(q, dtype=np.float64)
    return difference(model, neutral(model), q)


def tracking_error(model: RobotModel, q: np.ndarray, reference_position: np.ndarray) -> np.ndarray:
    """``e = q (-) q_d`` for a joint reference in tangent coordinates, in [rad], (nv,).

    Args:
        model: Robot model.
        q: Measured configuration, shape (nq,).
        reference_position: The reference's position: ``q_d`` itself when ``nq == nv``,
            else the angles theta_d, shape (nv,).
    """
    if model.nq == model.nv:
        return q - reference_position
    return difference(model, configuration_of(model, reference_position), q)
