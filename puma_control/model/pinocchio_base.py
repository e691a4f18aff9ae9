"""``PinocchioBase``: what every part of :class:`~puma_control.model.pinocchio_model.PinocchioModel`
shares: the ``pinocchio.Model`` and its own ``pinocchio.Data``, sizes, names, limits,
configurations, frame look-up and the ``check_inputs`` option.

The model's methods are split by concept over its base classes: frame kinematics in
:mod:`puma_control.model.pinocchio_frames`, inertial parameters and derived models in
:mod:`puma_control.model.pinocchio_inertials`, joint-space dynamics and loading in
:mod:`puma_control.model.pinocchio_model`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError, unknown_name
from puma_control.validation import as_vector

LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
"""Pinocchio's reference frame of every task-space quantity: the frame's origin, world axes."""

_ONE_DOF_CONFIGURATIONS = {1, 2}
"""Configuration sizes of 1-DOF joints: revolute and prismatic (1), continuous (2: cos, sin)."""

SelfModel = TypeVar("SelfModel", bound="PinocchioBase")
"""The type of a method's own model, for methods that return a model of their own class."""


def _check_one_dof_joints(model: pin.Model) -> None:
    """Refuse models with a joint of more than one velocity (floating base, spherical, planar)."""
    for joint_id in range(1, model.njoints):
        joint = model.joints[joint_id]
        if joint.nv != 1 or joint.nq not in _ONE_DOF_CONFIGURATIONS:
            raise InvalidInputError(
                f"joint {model.names[joint_id]!r} of {model.name!r} is a {joint.shortname()} with nq={joint.nq}, "
                f"nv={joint.nv}, and only fixed-base arms of 1-DOF joints (revolute, prismatic, continuous) are "
                "supported; lock the joint (locked_joints=...), or load the robot without its floating base"
            )


class PinocchioBase:
    """State, sizes and names of a fixed-base arm backed by Pinocchio (see
    :class:`~puma_control.model.pinocchio_model.PinocchioModel`, the class to use).

    Args:
        model: The ``pinocchio.Model`` (fixed base, ``nq == nv``); the instance keeps it and
            creates its own ``pinocchio.Data``.
        name: Model name (default: ``model.name``).
        ee_frame: Default frame of task-space methods (default: ``"ee"`` if present, else the
            last frame).
        metadata: Where the model came from, plain JSON-compatible values.
        named_configurations: Named joint configurations, name -> q in [rad] (or [m]), (nq,).
        check_inputs: Check every method's array arguments (shape, float64, finite) and raise
            :class:`~puma_control.errors.InvalidInputError` for bad ones. ``False`` is for
            callers that pass only arrays they made and checked (see
            :meth:`without_input_checks`); bad arrays then give Pinocchio's own errors or
            wrong numbers.

    Attributes:
        name: Model name.
        ee_frame: Default frame of task-space methods.
        metadata: Where the model came from (URDF path, locked joints, variant, payload,
            perturbation), as plain JSON-compatible values.
        named_configurations: Named joint configurations, name -> q of shape (nq,).
        check_inputs: Whether the methods check their arguments (read-only).
    """

    def __init__(
        self,
        model: pin.Model,
        *,
        name: str | None = None,
        ee_frame: str | None = None,
        metadata: Mapping[str, Any] | None = None,
        named_configurations: Mapping[str, np.ndarray] | None = None,
        check_inputs: bool = True,
    ) -> None:
        _check_one_dof_joints(model)
        if model.nv == 0:
            raise InvalidInputError(
                f"model {model.name!r} has no moving joint, and an arm needs at least one; lock fewer joints or load an arm"
            )
        self._model = model
        self._data = model.createData()
        self.name = name or model.name
        self._frame_ids = {frame.name: i for i, frame in enumerate(model.frames)}
        self.ee_frame = (
            ee_frame if ee_frame is not None else ("ee" if "ee" in self._frame_ids else model.frames[-1].name)
        )
        self._frame_id(self.ee_frame)
        self.metadata: dict[str, Any] = dict(metadata or {})
        self.named_configurations: dict[str, np.ndarray] = {
            key: as_vector(value, model.nq, f"named configuration {key!r}")
            for key, value in (named_configurations or {}).items()
        }
        self._lower = np.tril_indices(model.nv, -1)
        self._check_inputs = bool(check_inputs)

    @property
    def check_inputs(self) -> bool:
        """Whether the methods check their array arguments (the constructor's option)."""
        return self._check_inputs

    def without_input_checks(self: SelfModel) -> SelfModel:
        """A twin with ``check_inputs=False`` (this model itself if it already has it).

        It shares this model's ``pinocchio.Model``, name, frames, metadata and named
        configurations, and has its own ``pinocchio.Data``, so calls on the two never
        disturb each other. For inner loops whose arguments are known to be good (the
        simulator's integration stages, a controller's update after checking its
        measurement).
        """
        if not self._check_inputs:
            return self
        twin = type(self)(
            self._model, name=self.name, ee_frame=self.ee_frame, metadata=self.metadata, check_inputs=False
        )
        twin.named_configurations = self.named_configurations
        return twin

    def _derived(self: SelfModel, model: pin.Model, **extra_metadata: Any) -> SelfModel:
        """A new model with this one's name, frames, configurations and metadata."""
        return type(self)(
            model,
            name=self.name,
            ee_frame=self.ee_frame,
            metadata={**self.metadata, **extra_metadata},
            named_configurations=self.named_configurations,
        )

    # ----------------------------------------------------------------------------- sizes, names

    @property
    def pinocchio_model(self) -> pin.Model:
        """The underlying ``pinocchio.Model`` (do not modify it; derive a new model instead)."""
        return self._model

    @property
    def nq(self) -> int:
        return self._model.nq

    @property
    def nv(self) -> int:
        return self._model.nv

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self._model.names)[1:]

    @property
    def frame_names(self) -> tuple[str, ...]:
        return tuple(self._frame_ids)

    @property
    def lower_position_limit(self) -> np.ndarray:
        return np.array(self._model.lowerPositionLimit)

    @property
    def upper_position_limit(self) -> np.ndarray:
        return np.array(self._model.upperPositionLimit)

    @property
    def velocity_limit(self) -> np.ndarray:
        return np.array(self._model.velocityLimit)

    @property
    def effort_limit(self) -> np.ndarray:
        return np.array(self._model.effortLimit)

    @property
    def gravity_vector(self) -> np.ndarray:
        """Gravity acceleration in world axes, in [m/s^2], shape (3,)."""
        return np.array(self._model.gravity.linear)

    @property
    def body_masses(self) -> np.ndarray:
        """Mass of each moving body (joint order, lumped links included), in [kg]."""
        return np.array([inertia.mass for inertia in self._model.inertias[1:]])

    @property
    def body_coms(self) -> np.ndarray:
        """Centre of mass of each moving body in its joint frame, in [m], shape (nbodies, 3)."""
        return np.array([inertia.lever for inertia in self._model.inertias[1:]])

    # ----------------------------------------------------------------------------- configurations

    def neutral(self) -> np.ndarray:
        """The neutral configuration (all angles zero; ``cos = 1, sin = 0`` for a continuous
        joint), shape (nq,)."""
        return np.array(pin.neutral(self._model))

    def integrate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The configuration reached from ``q`` by the tangent displacement ``v`` (joint angles
        in [rad] or [m], shape (nv,)) in unit time, shape (nq,): ``q + v`` for revolute and
        prismatic joints, a rotation of (cos, sin) for a continuous one."""
        return np.array(pin.integrate(self._model, self._q(q), self._v(v)))

    def difference(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        """The tangent displacement from ``q0`` to ``q1``, shape (nv,): ``q1 - q0``, wrapped
        into (-pi, pi] for continuous joints.

        Args:
            q0: Start configuration, shape (nq,).
            q1: End configuration, shape (nq,).
        """
        return np.array(pin.difference(self._model, self._q(q0), self._q(q1)))

    # ----------------------------------------------------------------------------- argument checks

    def _frame_id(self, frame: str | None) -> int:
        name = self.ee_frame if frame is None else frame
        try:
            return self._frame_ids[name]
        except KeyError:
            raise unknown_name("frame", name, list(self._frame_ids)) from None

    def _q(self, q: np.ndarray) -> np.ndarray:
        return as_vector(q, self._model.nq, "q") if self._check_inputs else q

    def _v(self, v: np.ndarray, name: str = "v") -> np.ndarray:
        return as_vector(v, self._model.nv, name) if self._check_inputs else v
