"""``PinocchioModel``: the :class:`~puma_control.model.protocol.RobotModel` implementation on
Pinocchio, built from any URDF file, optionally with joints locked.

Each instance owns its ``pinocchio.Data``. Every method returns a fresh array that no later
call changes (Pinocchio 3+ returns copies; the mass matrix is symmetrised into a new array).

Input checking is a constructor option, ``check_inputs`` (default on): every method then
checks the shape and finiteness of its array arguments and raises
:class:`~puma_control.errors.InvalidInputError` naming the argument. Inner loops that pass
arrays they made themselves use :meth:`PinocchioModel.without_input_checks`, a twin that
shares the ``pinocchio.Model`` and skips the checks (they cost about as much as one RNEA).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError, URDFError, unknown_name
from puma_control.model.protocol import FrameDynamicsTerms
from puma_control.model.urdf_inertia import check_body_inertias, check_mass_matrix
from puma_control.model.urdf_io import check_urdf_file, write_model_urdf
from puma_control.validation import as_finite_scalar, as_matrix, as_positive_scalar, as_vector

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _inertia_from_parameters(parameters: np.ndarray) -> pin.Inertia:
    """``pin.Inertia`` from 10 dynamic parameters, also for a massless body (PUMA link 1),
    where Pinocchio's ``FromDynamicParameters`` would divide by the zero mass."""
    if parameters[0] != 0.0:
        return pin.Inertia.FromDynamicParameters(parameters)
    if np.any(parameters[1:4] != 0.0):
        raise InvalidInputError(f"a body with zero mass cannot have a first moment m*c = {parameters[1:4]}")
    ixx, ixy, iyy, ixz, iyz, izz = parameters[4:]
    rotational = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return pin.Inertia(0.0, np.zeros(3), rotational)


_ONE_DOF_CONFIGURATIONS = {1, 2}
"""Configuration sizes of 1-DOF joints: revolute and prismatic (1), continuous (2: cos, sin)."""


def _check_one_dof_joints(model: pin.Model) -> None:
    """Refuse models with a joint of more than one velocity (floating base, spherical, planar)."""
    for joint_id in range(1, model.njoints):
        joint = model.joints[joint_id]
        if joint.nv != 1 or joint.nq not in _ONE_DOF_CONFIGURATIONS:
            raise InvalidInputError(
                f"joint {model.names[joint_id]!r} of {model.name!r} is a {joint.shortname()} with nq={joint.nq}, "
                f"nv={joint.nv}; only fixed-base arms of 1-DOF joints (revolute, prismatic, continuous) are "
                "supported (lock the joint, or load the robot without its floating base)"
            )


class PinocchioModel:
    """Rigid-body dynamics of a fixed-base arm, backed by Pinocchio.

    Build it with :meth:`from_urdf` (any URDF) or :func:`puma_control.load_puma`. Task-space
    methods take a frame name (default :attr:`ee_frame`) and use world axes. See
    :mod:`puma_control.model.protocol` for the conventions.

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
            raise InvalidInputError(f"model {model.name!r} has no moving joint; an arm needs at least one")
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

    def without_input_checks(self) -> PinocchioModel:
        """A twin with ``check_inputs=False`` (this model itself if it already has it).

        It shares this model's ``pinocchio.Model``, name, frames, metadata and named
        configurations, and has its own ``pinocchio.Data``, so calls on the two never
        disturb each other. For inner loops whose arguments are known to be good (the
        simulator's integration stages, a controller's update after checking its
        measurement).
        """
        if not self._check_inputs:
            return self
        twin = PinocchioModel(
            self._model, name=self.name, ee_frame=self.ee_frame, metadata=self.metadata, check_inputs=False
        )
        twin.named_configurations = self.named_configurations
        return twin

    # ----------------------------------------------------------------------------- building

    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        *,
        locked_joints: Mapping[str, float] | None = None,
        ee_frame: str | None = None,
        name: str | None = None,
        validate: bool = True,
        metadata: Mapping[str, Any] | None = None,
        strict_inertia: bool = True,
    ) -> PinocchioModel:
        """Load a fixed-base arm from a URDF file.

        Args:
            path: URDF file.
            locked_joints: Joints to lock, name -> position in [rad] or [m]. The locked links'
                mass stays on the body they are attached to (``pinocchio.buildReducedModel``).
            ee_frame: Default task-space frame (default: ``"ee"`` if present, else the last
                frame of the model).
            name: Model name (default: the URDF robot name).
            validate: Check the file first (structure, numbers, physics of the inertias; see
                :func:`~puma_control.model.urdf_io.check_urdf_file`) and the built model's mass
                matrix, for clear messages on bad files.
            metadata: Extra entries for :attr:`metadata`.
            strict_inertia: With ``validate``, refuse inertias that break the triangle
                inequality and inertia on a massless link (default); False warns instead.

        Raises:
            URDFFileNotFoundError: No such file.
            URDFError: Malformed or invalid URDF.
            UnknownNameError: A locked joint or ``ee_frame`` does not exist.
        """
        file = Path(path)
        if validate:
            check_urdf_file(file, strict_inertia=strict_inertia)
        elif not file.is_file():
            check_urdf_file(file)  # raises the file-not-found error
        try:
            model = pin.buildModelFromUrdf(str(file))
        except (ValueError, RuntimeError) as exc:
            raise URDFError(f"Pinocchio cannot build a model from {file}: {exc}") from exc
        locked = {
            key: as_finite_scalar(value, f"locked joint {key!r} position")
            for key, value in (locked_joints or {}).items()
        }
        if locked:
            known = list(model.names)[1:]
            reference = pin.neutral(model)
            joint_ids = []
            for joint_name, value in locked.items():
                if not model.existJointName(joint_name):
                    raise unknown_name("joint", joint_name, known)
                joint_id = model.getJointId(joint_name)
                reference[model.joints[joint_id].idx_q] = value
                joint_ids.append(joint_id)
            model = pin.buildReducedModel(model, joint_ids, reference)
        if validate:
            check_mass_matrix(model, file)
        info = {"urdf": str(file.resolve()), "locked_joints": locked, **(metadata or {})}
        return cls(model, name=name, ee_frame=ee_frame, metadata=info)

    def _derived(self, model: pin.Model, **extra_metadata: Any) -> PinocchioModel:
        """A new model with this one's name, frames, configurations and metadata."""
        return PinocchioModel(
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

    # ----------------------------------------------------------------------------- dynamics

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        mass = pin.crba(self._model, self._data, self._q(q))
        mass[self._lower] = mass.T[self._lower]  # crba fills only the upper triangle
        return mass

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return pin.computeCoriolisMatrix(self._model, self._data, self._q(q), self._v(v))

    def gravity(self, q: np.ndarray) -> np.ndarray:
        return pin.computeGeneralizedGravity(self._model, self._data, self._q(q))

    def nonlinear_effects(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return pin.nonLinearEffects(self._model, self._data, self._q(q), self._v(v))

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return pin.rnea(self._model, self._data, self._q(q), self._v(v), self._v(a, "a"))

    def forward_dynamics(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        f_ext: np.ndarray | None = None,
        frame: str | None = None,
    ) -> np.ndarray:
        if f_ext is None and not self._check_inputs:  # the simulator's inner loop
            return pin.aba(self._model, self._data, q, v, tau)
        q, v, tau = self._q(q), self._v(v), self._v(tau, "tau")
        if f_ext is not None:
            tau = tau + self.external_torque(q, f_ext, frame)
        return pin.aba(self._model, self._data, q, v, tau)

    def external_torque(self, q: np.ndarray, f_ext: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Joint torques ``J^T f_ext`` of a force (3,) or wrench (6,) that the environment
        applies at ``frame``'s origin, in world axes, in [N m].

        Args:
            f_ext: Force [N], shape (3,), or wrench [N; N m], shape (6,), applied by the
                environment, world axes.
        """
        force = np.asarray(f_ext, dtype=np.float64)
        if force.shape not in ((3,), (6,)):
            raise InvalidInputError(
                f"f_ext must be a force (3,) or a wrench (6,) in world axes, got shape {force.shape}"
            )
        force = as_vector(force, force.shape[0], "f_ext")
        jacobian = self.frame_jacobian(q, frame)
        return jacobian[: force.shape[0]].T @ force

    # ----------------------------------------------------------------------------- kinematics

    def frame_pose(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        pin.forwardKinematics(self._model, self._data, self._q(q))
        return pin.updateFramePlacement(self._model, self._data, frame_id).homogeneous

    def frame_position(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        return self.frame_pose(q, frame)[:3, 3].copy()

    def frame_velocity(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        pin.forwardKinematics(self._model, self._data, self._q(q), self._v(v))
        return pin.getFrameVelocity(self._model, self._data, frame_id, _LWA).vector

    def frame_jacobian(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        return pin.computeFrameJacobian(self._model, self._data, self._q(q), frame_id, _LWA)

    def frame_pose_and_jacobian(self, q: np.ndarray, frame: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`frame_pose` and :meth:`frame_jacobian` from one kinematics pass.

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            frame: Frame name (default: :attr:`ee_frame`).
        """
        frame_id = self._frame_id(frame)
        jacobian = pin.computeFrameJacobian(self._model, self._data, self._q(q), frame_id, _LWA)
        return self._data.oMf[frame_id].homogeneous, jacobian  # the call updated oMf[frame_id]

    def frame_positions_and_velocities(
        self, q: np.ndarray, v: np.ndarray, frame: str | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Origin and linear velocity of ``frame`` at many states, world axes (one forward
        kinematics pass per row).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (N, nq).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (N, nv).
            frame: Frame name (default: :attr:`ee_frame`).

        Returns:
            Positions in [m] and linear velocities in [m/s], each of shape (N, 3).
        """
        frame_id = self._frame_id(frame)
        model, data = self._model, self._data
        q, v = np.asarray(q, dtype=np.float64), np.asarray(v, dtype=np.float64)
        if q.ndim != 2 or q.shape[1] != model.nq or v.shape != (q.shape[0], model.nv):
            raise InvalidInputError(
                f"q and v must have shapes (N, {model.nq}) and (N, {model.nv}), got {q.shape} and {v.shape}"
            )
        if self._check_inputs and not (np.isfinite(q).all() and np.isfinite(v).all()):
            raise InvalidInputError("q or v contains NaN or inf")
        positions, velocities = np.empty((len(q), 3)), np.empty((len(q), 3))
        forward, placement, velocity = pin.forwardKinematics, pin.updateFramePlacement, pin.getFrameVelocity
        for k in range(len(q)):
            forward(model, data, q[k], v[k])
            positions[k] = placement(model, data, frame_id).translation
            velocities[k] = velocity(model, data, frame_id, _LWA).linear
        return positions, velocities

    def frame_dynamics_terms(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> FrameDynamicsTerms:
        """Pose, Jacobian, drift ``J' v``, H, ``C v + g`` and g from one ``computeAllTerms`` pass
        (see :class:`~puma_control.model.protocol.FrameDynamicsTerms`).

        Args:
            q: Joint positions, in [rad] (or [m]), shape (nq,).
            v: Joint velocities, in [rad/s] (or [m/s]), shape (nv,).
            frame: Frame name (default: :attr:`ee_frame`).
        """
        frame_id = self._frame_id(frame)
        model, data = self._model, self._data
        pin.computeAllTerms(model, data, self._q(q), self._v(v))  # kinematics at zero joint acceleration
        pose = pin.updateFramePlacement(model, data, frame_id).homogeneous
        jacobian = pin.getFrameJacobian(model, data, frame_id, _LWA)
        drift = pin.getFrameClassicalAcceleration(model, data, frame_id, _LWA).vector
        mass = data.M.copy()
        mass[self._lower] = mass.T[self._lower]
        return FrameDynamicsTerms(pose, jacobian, drift, mass, data.nle.copy(), data.g.copy())

    def frame_jacobian_dot_v(self, q: np.ndarray, v: np.ndarray, frame: str | None = None) -> np.ndarray:
        frame_id = self._frame_id(frame)
        q, v = self._q(q), self._v(v)
        pin.forwardKinematics(self._model, self._data, q, v, np.zeros(self._model.nv))
        return pin.getFrameClassicalAcceleration(self._model, self._data, frame_id, _LWA).vector

    # ----------------------------------------------------------------------------- parameters

    def regressor(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return pin.computeJointTorqueRegressor(self._model, self._data, self._q(q), self._v(v), self._v(a, "a"))

    def parameters(self) -> np.ndarray:
        return np.concatenate([inertia.toDynamicParameters() for inertia in self._model.inertias[1:]])

    def with_parameters(self, parameters: np.ndarray, *, allow_nonphysical: bool = False) -> PinocchioModel:
        """A copy with other inertial parameters (same order as :meth:`parameters`).

        A body with a negative mass or a rotational inertia (about its COM) that is not
        positive semi-definite is no rigid body, so it is refused unless ``allow_nonphysical``
        (identification and adaptation can give such estimates; the model is then built with a
        :class:`~puma_control.errors.PhysicalConsistencyWarning`, and its dynamics are not
        those of any rigid body).

        Args:
            parameters: 10 per body ``(m, m c, I about the joint frame)``, shape (10 nbodies,).
            allow_nonphysical: Accept physically impossible bodies with a warning.

        Raises:
            InvalidInputError: Wrong length, NaN or inf, a physically impossible body (unless
                ``allow_nonphysical``), or a massless body whose rotational inertia Pinocchio
                refuses.
        """
        params = as_vector(parameters, 10 * (self._model.njoints - 1), "parameters")
        model = pin.Model(self._model)
        for body in range(1, model.njoints):
            try:
                model.inertias[body] = _inertia_from_parameters(params[10 * (body - 1) : 10 * body])
            except RuntimeError as exc:  # Pinocchio refuses a non-positive rotational inertia
                raise InvalidInputError(
                    f"parameters of body {body} ({model.names[body]!r}) do not make an inertia: {exc}"
                ) from exc
        check_body_inertias(model, allow_nonphysical=allow_nonphysical)
        return self._derived(model, parameters_changed=True)

    def with_payload(
        self,
        mass: float,
        com: np.ndarray = (0.0, 0.0, 0.0),  # type: ignore[assignment]
        inertia: np.ndarray | None = None,
        frame: str | None = None,
    ) -> PinocchioModel:
        """A copy with a rigid payload fixed to ``frame`` (default: the end-effector frame).

        Args:
            mass: Payload mass, in [kg], >= 0.
            com: Payload centre of mass in ``frame``'s coordinates, in [m], shape (3,).
            inertia: Payload inertia about its COM in ``frame``'s axes, in [kg m^2], shape
                (3, 3); default zero (a point mass).
            frame: Frame the payload is attached to.
        """
        mass = as_positive_scalar(mass, "payload mass", allow_zero=True)
        com = as_vector(com, 3, "payload com")
        inertia = np.zeros((3, 3)) if inertia is None else as_matrix(inertia, (3, 3), "payload inertia")
        frame_id = self._frame_id(frame)
        model = pin.Model(self._model)
        placement = model.frames[frame_id].placement  # frame -> parent joint
        parent = model.frames[frame_id].parentJoint
        try:
            added = pin.Inertia(mass, com, inertia)
        except RuntimeError as exc:  # Pinocchio refuses non-symmetric and non-positive inertias
            raise InvalidInputError(
                f"payload inertia must be symmetric positive semi-definite in [kg m^2] ({exc}), got {inertia.tolist()}"
            ) from exc
        model.inertias[parent] = model.inertias[parent] + placement.act(added)
        payload = {"mass": mass, "com": com.tolist(), "inertia": inertia.tolist(), "frame": model.frames[frame_id].name}
        return self._derived(model, payload=payload)

    def with_armature(self, armature: np.ndarray) -> PinocchioModel:
        """A copy with reflected rotor inertia on each joint (``G^2 Jm`` of a drive train).

        Pinocchio adds it to the diagonal of H in CRBA, RNEA and ABA. It is not an inertial
        parameter of a body, so :meth:`regressor` does not contain it.

        Args:
            armature: Per-joint armature, in [kg m^2], shape (nv,), >= 0.
        """
        values = as_vector(armature, self.nv, "armature")
        if (values < 0).any():
            raise InvalidInputError(f"armature must be >= 0, got {values}")
        model = pin.Model(self._model)
        model.armature = values
        return self._derived(model, armature=values.tolist())

    def perturbed(self, fraction: float, seed: int) -> PinocchioModel:
        """A copy with each body's mass and rotational inertia (about its COM) scaled by
        independent factors drawn uniformly in ``[1 - fraction, 1 + fraction]``; the COM
        positions stay. The textbook robustness exercise.

        Args:
            fraction: Relative half-width p of the uniform distribution, in [0, 1).
            seed: Seed of ``numpy.random.default_rng``.
        """
        fraction = as_positive_scalar(fraction, "fraction", allow_zero=True)
        if fraction >= 1:
            raise InvalidInputError(f"fraction must be < 1 so that masses stay positive, got {fraction}")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise InvalidInputError(f"seed must be an integer >= 0, got {seed!r}")
        rng = np.random.default_rng(seed)
        factors = rng.uniform(1 - fraction, 1 + fraction, size=(self._model.njoints - 1, 2))
        model = pin.Model(self._model)
        for body, (mass_factor, inertia_factor) in enumerate(factors, start=1):
            old = model.inertias[body]
            model.inertias[body] = pin.Inertia(old.mass * mass_factor, old.lever, old.inertia * inertia_factor)
        perturbation = {
            "fraction": fraction,
            "seed": int(seed),
            "mass_factors": factors[:, 0].tolist(),
            "inertia_factors": factors[:, 1].tolist(),
        }
        return self._derived(model, perturbation=perturbation)

    def write_urdf(self, path: str | Path) -> Path:
        """Write this model (with its current inertial parameters) as a URDF file, using
        yourdfpy. Only for models without locked joints.

        Args:
            path: Output file path.
        """
        return write_model_urdf(self._model, self.metadata, path)

    def __repr__(self) -> str:
        return f"PinocchioModel(name={self.name!r}, nq={self.nq}, ee_frame={self.ee_frame!r})"
