"""Pieces the task-space controllers share: the task state of one update, reference and force
checks and desired-force profiles.

Task: the position ``p`` of a frame's origin (default: the model's end-effector frame, the
PUMA's tool flange ``"ee"``), in world axes, in [m]. The task-space dynamics come from
:func:`~puma_control.model.task_space.task_space_dynamics`:

    Hp p'' + Cp p' + Gp = F + f_ext,      tau = J^T F,

with ``f_ext`` the force the environment applies to the end-effector (world axes, [N]). A force
sensor at the tool reads ``f_contact = -f_ext`` (the force the tool applies to the
environment), and desired forces are given the same way: a positive desired normal force
pushes into the wall.

Singularities: near one (smallest singular value of the position Jacobian below
``singular_threshold``) ``task_space_dynamics`` damps its inverse and says so; every
task-space controller reports it in its telemetry as ``singular`` (1.0 or 0.0) next to
``min_singular_value`` [m/rad], and returns finite torques.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.controllers.compiled_spec import CompiledLaw, NativeKit
from puma_control.controllers.force_samples import DesiredForce, ForceSamples
from puma_control.controllers.reference_samples import ReferenceSamples, reference_samples
from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel, without_input_checks
from puma_control.model.task_space import TaskSpaceDynamics, task_space_dynamics
from puma_control.trajectories import Trajectory, TrajectoryPoint
from puma_control.trajectories.profiles import ProfileLike, as_profile
from puma_control.validation import as_positive_scalar, as_vector

TASK_DIM = 3
"""Task coordinates: the frame origin's position in world axes."""


def as_task_reference(reference: object, name: str = "reference"):
    """Check that ``reference`` is a task-space trajectory of 3 components (positions in [m],
    world axes): an object with ``evaluate(t)`` and ``dim == 3``.

    Args:
        reference: The object to check.
        name: How the error message names it.
    """
    if not callable(getattr(reference, "evaluate", None)):
        raise InvalidInputError(
            f"{name} must be a trajectory with evaluate(t) (see puma_control.trajectories), "
            f"got {type(reference).__name__}; pass a trajectory of 3 positions, e.g. Constant(p) or MinimumJerk(...)"
        )
    dim = getattr(reference, "dim", None)
    if dim != TASK_DIM:
        raise InvalidInputError(
            f"{name} must be a task-space position trajectory of {TASK_DIM} components (world axes, [m]), got dim={dim}; pass a trajectory of 3 positions"
        )
    return reference


def force_reference(desired_force: ProfileLike, direction: object = None) -> Callable[[float], np.ndarray]:
    """A desired contact force as a function ``t -> f_d(t)``, world axes, in [N], shape (3,).

    ``f_d`` is the force the tool should apply to the environment (a positive normal force
    pushes into the wall), the same sign as the force sensor's reading.

    Args:
        desired_force: Either a scalar (a number, a scalar profile such as
            ``Steps([2, 6, 10], [25, 15, 0])``, or a callable of ``t`` in [s] returning a
            number) together with ``direction``; or a (3,) force (a constant, a vector profile,
            or a callable returning (3,)), world axes, in [N].
        direction: For a scalar ``desired_force``: the direction the tool pushes, world axes,
            (3,), any non-zero length (normalised here); into the wall, i.e. minus the wall's
            outward normal. Must be ``None`` for a vector ``desired_force``.

    Raises:
        InvalidInputError: A scalar force without a direction, a vector force with one, a
            zero direction, or values of the wrong shape.
    """
    profile = as_profile(desired_force, "desired_force", shapes=((), (3,)))
    shape = getattr(profile, "shape", None)
    if shape is None:  # a plain callable: look at one value
        shape = np.shape(profile(0.0))
        if shape not in ((), (3,)):
            raise InvalidInputError(
                f"desired_force must return a number or a (3,) force in [N], got shape {shape}; return one of those"
            )
    if shape == ():
        if direction is None:
            raise InvalidInputError(
                "a scalar desired_force needs a direction; pass direction=, the world-axes direction the tool pushes (into the wall)"
            )
        axis = as_vector(direction, 3, "direction")
        length = float(np.linalg.norm(axis))
        if length < 1e-12:
            raise InvalidInputError(f"direction must be a non-zero vector, got {axis}; give the direction of the force")
        return DesiredForce(profile, axis / length)
    if direction is not None:
        raise InvalidInputError("direction= is only for a scalar desired_force; a (3,) force already has one")
    return DesiredForce(profile)


def measured_contact_force(measurement: Measurement, controller: str) -> np.ndarray:
    """The force sensor's reading (the force the tool applies to the environment, world axes,
    [N], (3,)), checked finite.

    Args:
        measurement: The controller's measurement.
        controller: The controller's name, for the message.

    Raises:
        InvalidInputError: No sensor in the setup, or a reading of the wrong shape, NaN or inf.
    """
    force = measurement.contact_force
    if force is None:
        raise InvalidInputError(
            f"{controller} needs the measured contact force (Measurement.contact_force); "
            "simulate it with an environment (Simulator(..., environment=[wall]))"
        )
    return as_vector(force, 3, "measurement.contact_force")


class TaskState:
    """The task-space quantities of one update: position, velocity and dynamics.

    Attributes:
        position: Frame origin ``p``, world axes, in [m], shape (3,).
        velocity: ``p' = J v``, in [m/s], shape (3,).
        dynamics: :class:`~puma_control.model.task_space.TaskSpaceDynamics` (Hp, Cp p',
            Gp, J, ``damped`` flag).
    """

    __slots__ = ("dynamics", "position", "velocity")

    def __init__(self, position: np.ndarray, dynamics: TaskSpaceDynamics) -> None:
        self.position = position
        self.dynamics = dynamics
        self.velocity = dynamics.velocity


class TaskSpaceBase:
    """What the task-space controllers share: the model (with check-free inner-loop calls),
    the frame, the singularity handling and its telemetry.

    Args:
        model: The controller's robot model (may differ from the plant); ``nv >= 3``. For a
            redundant arm (``nv > 3``) the position task leaves the self-motion uncontrolled.
        frame: Task frame (default: the model's end-effector frame).
        singular_threshold: Smallest singular value of the position Jacobian, in [m/rad],
            below which the task-space inverse is damped.
        singular_damping: Dimensionless damping factor at the singularity itself, > 0 (so the
            inverse stays finite at the singularity).
    """

    def __init__(
        self,
        model: RobotModel,
        frame: str | None = None,
        singular_threshold: float = 1e-2,
        singular_damping: float = 0.1,
    ) -> None:
        if model.nv < TASK_DIM:
            raise InvalidInputError(
                f"a position task needs at least {TASK_DIM} joints, the model has {model.nv}; use a joint-space controller"
            )
        self.model = model
        self._model = without_input_checks(model)  # _task_state checks q and v once
        self.frame = model.ee_frame if frame is None else frame
        model.frame_jacobian(np.zeros(model.nq), self.frame)  # unknown frame: UnknownNameError now, not mid-run
        self.singular_threshold = as_positive_scalar(singular_threshold, "singular_threshold")
        self.singular_damping = as_positive_scalar(singular_damping, "singular_damping")
        self._singular = 0.0
        self._sigma_min = np.nan
        self.reference: Trajectory  # set by the subclass
        self.desired_force: Callable[[float], np.ndarray] | None = None  # the force controllers set it
        self._samples: ReferenceSamples | None = None
        self._forces: ForceSamples | None = None
        self._prepared_times = np.empty(0)

    def prepare(self, times: np.ndarray) -> None:
        """Sample the position reference (and the desired force, if any) at the coming run's
        control instants, in one pass (the simulator calls this before ``reset``; see
        :mod:`puma_control.controllers.reference_samples`).

        Args:
            times: The control instants, in [s], shape (m,), increasing.

        Raises:
            InvalidInputError: ``times`` is not a finite vector of increasing times.
        """
        self._samples = reference_samples(self.reference, times)
        self._prepared_times = np.asarray(times, dtype=np.float64).reshape(-1)
        if self.desired_force is not None:
            self._forces = ForceSamples(self.desired_force, self._prepared_times)

    _compiled_builder: Callable[[Any, NativeKit], CompiledLaw | None] | None = None
    """Builds the class's compiled law (:mod:`~puma_control.controllers.task_space_compiled`)."""

    def compiled_law(self, native: NativeKit) -> CompiledLaw | None:
        """This controller's law compiled (``native/task_space_laws.hpp``), for the simulator's
        compiled loop (:mod:`puma_control.simulation.compiled_law`); None for a class without a
        compiled twin, which includes every subclass of the package's controllers (their
        update may differ), and where
        :mod:`~puma_control.controllers.task_space_compiled` says so.

        Args:
            native: The compiled extension and the compiled twin of a model.
        """
        build = type(self).__dict__.get("_compiled_builder")  # the class's own, not inherited
        return None if build is None else build(self, native)

    def _reference_at(self, t: float) -> TrajectoryPoint:
        """The position reference at ``t`` [s]: the prepared sample, else evaluated."""
        return self.reference.evaluate(t) if self._samples is None else self._samples.at(t)

    def _desired_force_at(self, t: float) -> np.ndarray:
        """``f_d(t)`` [N] (3,): the prepared sample, else the profile's value."""
        if self._forces is None:
            assert self.desired_force is not None
            return self.desired_force(t)
        return self._forces.at(t)

    def _task_state(self, q: np.ndarray, v: np.ndarray) -> TaskState:
        model = self._model
        q, v = as_vector(q, model.nq, "measurement.q"), as_vector(v, model.nv, "measurement.v")
        dynamics = task_space_dynamics(
            model, q, v, self.frame, singular_threshold=self.singular_threshold, damping=self.singular_damping
        )
        self._singular = 1.0 if dynamics.damped else 0.0
        self._sigma_min = dynamics.min_singular_value
        return TaskState(dynamics.position, dynamics)

    def _singularity_telemetry(self) -> dict[str, object]:
        return {"singular": self._singular, "min_singular_value": self._sigma_min}

    def _describe(self, name: str, **gains: np.ndarray) -> dict[str, object]:
        out: dict[str, object] = {"controller": name, "model": self.model.name, "frame": self.frame}
        out.update({key: np.asarray(value).tolist() for key, value in gains.items()})
        out["singular_threshold"] = self.singular_threshold
        return out
