"""The controller contract: a discrete-time object that maps measurements to joint torques.

The simulator calls :meth:`Controller.reset` once, then :meth:`Controller.update` at the
control rate (every ``control_period``) and holds the returned torque until the next call
(zero-order hold), as on a real robot. Internal states (adaptive estimates, filters, contact
switches) advance by one control period inside ``update``. A controller owns its reference
trajectory and its own :class:`~puma_control.model.protocol.RobotModel`, which may differ
from the plant's.

Writing one takes a few lines::

    class JointPD:
        def __init__(self, q_goal, kp=50.0, kd=10.0):
            self.q_goal, self.kp, self.kd = q_goal, kp, kd

        def reset(self, t0, measurement):
            pass

        def update(self, t, measurement):
            return self.kp * (self.q_goal - measurement.q) - self.kd * measurement.v

An optional ``telemetry()`` returns a dict of arrays (same keys and shapes every call) that
the simulator records after each ``update``; an optional ``describe()`` returns the settings
(gains, model name) as plain values for the result's metadata.
An optional ``prepare(times)`` receives, before ``reset``, the instants in [s] at which the
simulator will call ``update`` (shape (m,)), so that what depends on time alone (the
reference) can be computed once, in one vectorised pass
(:mod:`puma_control.controllers.reference_samples`).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from puma_control.errors import GainError, InvalidInputError
from puma_control.validation import as_broadcast_vector


class Measurement(NamedTuple):
    """What the controller sees at one control instant (immutable; built by the simulator at
    every control step, so it is a light named tuple).

    Attributes:
        t: Time, in [s].
        q: Measured joint positions, in [rad], shape (nq,).
        v: Measured joint velocities, in [rad/s], shape (nv,).
        contact_force: Force the tool applies to the environment (the force sensor's
            reading, ``-f_ext`` of the contacts), world axes, in [N], shape (3,); ``None``
            if the setup has no force sensor.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    contact_force: np.ndarray | None = None


class ExactMeasurement(Measurement):
    """A :class:`Measurement` that the simulator made from its own state, without sensor
    noise: ``q`` and ``v`` are finite float64 vectors (the run's start is checked, and every
    step checks the state it makes) held as read-only views of the run's record. A
    controller may skip its finiteness checks of ``q`` and ``v`` for it (but not the sizes:
    the controller's model may not be the plant's)."""

    __slots__ = ()


@runtime_checkable
class Controller(Protocol):
    """A discrete-time joint-torque controller."""

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Start (or restart) at time ``t0`` from ``measurement``.

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        ...

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Joint torques to apply until the next call, in [N m], shape (nv,).

        Args:
            t: Time, in [s].
            measurement: What the controller measures at ``t``.
        """
        ...


def gain_matrix(
    value: object, size: int, name: str, *, positive_definite: bool = True, allow_zero: bool = False
) -> np.ndarray:
    """A gain as a (size, size) matrix: scalars and vectors broadcast to diagonal matrices.

    Args:
        value: Scalar, vector of shape (size,), or matrix of shape (size, size).
        size: Dimension.
        name: Gain name for error messages.
        positive_definite: Require a symmetric positive-definite matrix (semi-definite with
            ``allow_zero``), as the stability proofs do.
        allow_zero: Accept zero (and positive semi-definite) gains.

    Raises:
        GainError: Wrong shape, not finite, not symmetric, or not (semi-)definite.
    """
    if np.asarray(value, dtype=object).ndim == 2:
        try:
            array = np.asarray(value, dtype=np.float64) if not np.iscomplexobj(value) else None  # type: ignore[arg-type]
        except (TypeError, ValueError):
            array = None
        if array is None:
            raise GainError(f"{name} must be a matrix of real numbers, got {value!r}; pass numbers")
        if array.shape != (size, size):
            raise GainError(
                f"{name} has shape {array.shape}; pass a scalar, a vector of {size} or a {size}x{size} matrix"
            )
        if not np.isfinite(array).all():
            raise GainError(f"{name} contains NaN or inf; pass finite gains")
    else:
        array = np.diag(
            as_broadcast_vector(value, size, name, other_forms=(f"a {size}x{size} matrix",), error=GainError)
        )
    if positive_definite:
        if not np.allclose(array, array.T, rtol=1e-12, atol=1e-12):
            raise GainError(
                f"{name} must be symmetric, got\n{array}\n; pass a symmetric matrix (or a vector of its diagonal)"
            )
        smallest = float(np.linalg.eigvalsh(array).min())
        if smallest < 0 or (smallest == 0 and not allow_zero):
            need = "positive semi-definite" if allow_zero else "positive definite"
            raise GainError(f"{name} must be {need} (smallest eigenvalue {smallest:g}); use positive gains")
    return array


def diagonal_of(matrix: np.ndarray) -> np.ndarray | None:
    """The diagonal of a diagonal matrix, else None: a gain that is diagonal is applied as an
    elementwise product, which gives the same numbers as the matrix product for less time.

    Args:
        matrix: Square matrix, shape (n, n).
    """
    diagonal = np.diag(matrix).copy()
    return diagonal if np.array_equal(np.diag(diagonal), matrix) else None


def elapsed(previous: float | None, t: float) -> float:
    """Time since the previous update, in [s]: the period over which a controller advances its
    internal states (the control period when the simulator calls it).

    Args:
        previous: Time of the previous update (or of ``reset``), in [s]; None if neither ran.
        t: Time of this update, in [s].

    Raises:
        InvalidInputError: ``t`` is before ``previous`` (call ``reset`` to restart), or the
            controller was never reset.
    """
    if previous is None:
        raise InvalidInputError("the controller was not reset; call reset(t0, measurement) before update")
    dt = float(t) - previous
    if dt < 0.0:
        raise InvalidInputError(
            f"update at t = {t} s is before the previous one at {previous} s; call reset() to restart"
        )
    return dt


def joint_reference(reference, model):  # -> Trajectory
    """Check that ``reference`` is a joint-space trajectory for ``model`` (one component per
    joint, with ``evaluate(t)``) and return it.

    Args:
        reference: The candidate trajectory, positions in [rad] (or [m]).
        model: The controller's :class:`~puma_control.model.protocol.RobotModel`.

    Raises:
        InvalidInputError: No ``evaluate(t)``, or ``dim`` other than the model's ``nq``.
    """
    if not callable(getattr(reference, "evaluate", None)):
        raise InvalidInputError(
            f"the reference must be a trajectory with evaluate(t) (see puma_control.trajectories), got {type(reference).__name__}; pass a trajectory, e.g. Constant(q) or MinimumJerk(...)"
        )
    if getattr(reference, "dim", None) != model.nv:
        continuous = " (joint angles from the neutral configuration: continuous joints have nq > nv)"
        raise InvalidInputError(
            f"the reference has {getattr(reference, 'dim', None)} components but the model has nv = {model.nv} "
            f"joints{continuous if model.nq != model.nv else ''}; pass a trajectory of {model.nv} components"
        )
    return reference
