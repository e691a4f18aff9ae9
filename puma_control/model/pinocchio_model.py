"""``PinocchioModel``: the :class:`~puma_control.model.protocol.RobotModel` implementation on
Pinocchio, built from any URDF file, optionally with joints locked.

Each instance owns its ``pinocchio.Data``. Every method returns a fresh array that no later
call changes (Pinocchio 3+ returns copies; the mass matrix is symmetrised into a new array).

Input checking is a constructor option, ``check_inputs`` (default on): every method then
checks the shape and finiteness of its array arguments and raises
:class:`~puma_control.errors.InvalidInputError` naming the argument. Inner loops that pass
arrays they made themselves use :meth:`PinocchioModel.without_input_checks`, a twin that
shares the ``pinocchio.Model`` and skips the checks (they cost about as much as one RNEA).

This module holds loading and the joint-space dynamics; the state, sizes and names are in
:mod:`~puma_control.model.pinocchio_base`, frame kinematics in
:mod:`~puma_control.model.pinocchio_frames`, inertial parameters and derived models (payload,
armature, perturbation) in :mod:`~puma_control.model.pinocchio_inertials`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from puma_control.errors import URDFError, unknown_name
from puma_control.model.pinocchio_frames import PinocchioFrames
from puma_control.model.pinocchio_inertials import PinocchioInertials
from puma_control.model.urdf_inertia import check_mass_matrix
from puma_control.model.urdf_io import check_urdf_file
from puma_control.validation import as_finite_scalar


class PinocchioModel(PinocchioFrames, PinocchioInertials):
    """Rigid-body dynamics of a fixed-base arm, backed by Pinocchio.

    Build it with :meth:`from_urdf` (any URDF) or :func:`puma_control.load_puma`, or from a
    ``pinocchio.Model`` with the arguments of
    :class:`~puma_control.model.pinocchio_base.PinocchioBase` (``model``, ``name``,
    ``ee_frame``, ``metadata``, ``named_configurations``, ``check_inputs``). Task-space
    methods take a frame name (default :attr:`ee_frame`) and use world axes. See
    :mod:`puma_control.model.protocol` for the conventions.
    """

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
        if not self._check_inputs:  # a controller's update, after checking its measurement
            return pin.rnea(self._model, self._data, q, v, a)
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

    def __repr__(self) -> str:
        return f"PinocchioModel(name={self.name!r}, nq={self.nq}, ee_frame={self.ee_frame!r})"
