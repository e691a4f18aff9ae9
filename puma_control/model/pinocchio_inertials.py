"""Inertial parameters of :class:`~puma_control.model.pinocchio_model.PinocchioModel` and the
models derived from them: other parameters (adaptive estimates), a payload, rotor armature, a
random perturbation, and the URDF file of the result.

Parameters are Pinocchio's 10 per body ``(m, m c, I about the joint frame)`` in [kg], [kg m]
and [kg m^2], in joint order.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_base import PinocchioBase, SelfModel
from puma_control.model.urdf_inertia import check_body_inertias
from puma_control.model.urdf_io import write_model_urdf
from puma_control.validation import as_matrix, as_positive_scalar, as_vector


def _inertia_from_parameters(parameters: np.ndarray) -> pin.Inertia:
    """``pin.Inertia`` from 10 dynamic parameters, also for a massless body (PUMA link 1),
    where Pinocchio's ``FromDynamicParameters`` would divide by the zero mass."""
    if parameters[0] != 0.0:
        return pin.Inertia.FromDynamicParameters(parameters)
    if np.any(parameters[1:4] != 0.0):
        raise InvalidInputError(
            f"a body with zero mass cannot have a first moment m*c = {parameters[1:4]}; give it a mass or zero m*c"
        )
    ixx, ixy, iyy, ixz, iyz, izz = parameters[4:]
    rotational = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return pin.Inertia(0.0, np.zeros(3), rotational)


class PinocchioInertials(PinocchioBase):
    """The parameter methods of the :class:`~puma_control.model.protocol.RobotModel`
    protocol on Pinocchio, and the derived models (each a new model; this one is unchanged).
    Constructor arguments: those of :class:`~puma_control.model.pinocchio_base.PinocchioBase`.
    """

    def regressor(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return pin.computeJointTorqueRegressor(self._model, self._data, self._q(q), self._v(v), self._v(a, "a"))

    def parameters(self) -> np.ndarray:
        return np.concatenate([inertia.toDynamicParameters() for inertia in self._model.inertias[1:]])

    def with_parameters(self: SelfModel, parameters: np.ndarray, *, allow_nonphysical: bool = False) -> SelfModel:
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
                    f"parameters of body {body} ({model.names[body]!r}) do not make an inertia ({exc}); "
                    "pass a positive semi-definite rotational inertia (or a mass)"
                ) from exc
        check_body_inertias(model, allow_nonphysical=allow_nonphysical)
        return self._derived(model, parameters_changed=True)

    def with_payload(
        self: SelfModel,
        mass: float,
        com: np.ndarray = (0.0, 0.0, 0.0),  # type: ignore[assignment]
        inertia: np.ndarray | None = None,
        frame: str | None = None,
    ) -> SelfModel:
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
                f"payload inertia must be symmetric positive semi-definite in [kg m^2] ({exc}), got {inertia.tolist()}; "
                "pass the inertia about the payload's COM (a symmetric matrix with eigenvalues >= 0)"
            ) from exc
        model.inertias[parent] = model.inertias[parent] + placement.act(added)
        payload = {"mass": mass, "com": com.tolist(), "inertia": inertia.tolist(), "frame": model.frames[frame_id].name}
        return self._derived(model, payload=payload)

    def with_armature(self: SelfModel, armature: np.ndarray) -> SelfModel:
        """A copy with reflected rotor inertia on each joint (``G^2 Jm`` of a drive train).

        Pinocchio adds it to the diagonal of H in CRBA, RNEA and ABA. It is not an inertial
        parameter of a body, so :meth:`regressor` does not contain it.

        Args:
            armature: Per-joint armature, in [kg m^2], shape (nv,), >= 0.
        """
        values = as_vector(armature, self.nv, "armature")
        if (values < 0).any():
            raise InvalidInputError(f"armature must be >= 0, got {values}; pass rotor inertias >= 0 in [kg m^2]")
        model = pin.Model(self._model)
        model.armature = values
        return self._derived(model, armature=values.tolist())

    def perturbed(self: SelfModel, fraction: float, seed: int) -> SelfModel:
        """A copy with each body's mass and rotational inertia (about its COM) scaled by
        independent factors drawn uniformly in ``[1 - fraction, 1 + fraction]``; the COM
        positions stay. The textbook robustness exercise.

        Args:
            fraction: Relative half-width p of the uniform distribution, in [0, 1).
            seed: Seed of ``numpy.random.default_rng``.
        """
        fraction = as_positive_scalar(fraction, "fraction", allow_zero=True)
        if fraction >= 1:
            raise InvalidInputError(
                f"fraction must be < 1 so that masses stay positive, got {fraction}; pass a fraction in [0, 1)"
            )
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise InvalidInputError(f"seed must be an integer >= 0, got {seed!r}; pass a whole number >= 0")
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
