"""Physical checks of a robot's masses and inertias: per link from the URDF, and of the built
model's mass matrix.

Always errors: a negative mass, an inertia that is not positive semi-definite. Errors by
default, warnings (:class:`~puma_control.errors.PhysicalConsistencyWarning`) with
``strict_inertia=False``: principal moments that break the triangle inequality
``I1 + I2 >= I3`` (no rigid body has them), and a rotational inertia on a link of zero mass.
The published PUMA 560 table has both (link 3's moments and link 1's massless rotor inertia),
as do several files of example-robot-data, which is why the option exists.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from puma_control.errors import InvalidInputError, PhysicalConsistencyWarning, URDFError
from puma_control.model.urdf_checks import Inertial

INERTIA_TOLERANCE = 1e-9
"""Relative tolerance of the inertia checks, times the largest principal moment (round-off of
a URDF's printed numbers is far above machine precision)."""

INERTIA_FLOOR = 1e-12
"""Absolute tolerance of the inertia checks, in [kg m^2]: moments below it count as zero."""

SINGULAR_MASS_MATRIX = 1e-12
"""Smallest accepted eigenvalue of the mass matrix at the neutral configuration, in [kg m^2]."""


def inertia_matrix(moments: tuple[float, ...] | list[float]) -> np.ndarray:
    """The symmetric 3x3 matrix of URDF moments.

    Args:
        moments: ``(ixx, ixy, ixz, iyy, iyz, izz)``, in [kg m^2].
    """
    ixx, ixy, ixz, iyy, iyz, izz = moments
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=np.float64)


def inertia_problems(mass: float, inertia: np.ndarray) -> tuple[list[str], list[str]]:
    """What is physically wrong with a body's mass and rotational inertia about its COM.

    Args:
        mass: Mass, in [kg].
        inertia: Rotational inertia about the centre of mass, in [kg m^2], shape (3, 3).

    Returns:
        ``(errors, inconsistencies)``: always-fatal faults, and the ones that
        ``strict_inertia=False`` turns into warnings.
    """
    errors: list[str] = []
    inconsistencies: list[str] = []
    if not np.isfinite(mass) or not np.isfinite(inertia).all():
        return [f"mass {mass} or inertia {inertia.tolist()} is not finite"], []
    if mass < 0:
        errors.append(f"mass {mass} kg is negative; masses are >= 0")
    if not np.allclose(inertia, inertia.T, rtol=0.0, atol=INERTIA_TOLERANCE * max(1.0, np.abs(inertia).max())):
        errors.append(f"inertia {inertia.tolist()} is not symmetric")
        return errors, inconsistencies
    moments = np.linalg.eigvalsh(inertia)
    tolerance = max(INERTIA_TOLERANCE * float(np.abs(moments).max()), INERTIA_FLOOR)
    if moments.min() < -tolerance:
        errors.append(
            f"inertia has principal moments {moments.tolist()} kg m^2; a negative one is impossible "
            "(the matrix must be positive semi-definite)"
        )
        return errors, inconsistencies
    if moments[0] + moments[1] < moments[2] - tolerance:
        inconsistencies.append(
            f"principal moments {moments.tolist()} kg m^2 break the triangle inequality I1 + I2 >= I3, "
            "which every rigid body satisfies"
        )
    if mass == 0 and moments.max() > tolerance:
        inconsistencies.append(f"zero mass with a rotational inertia {moments.tolist()} kg m^2")
    return errors, inconsistencies


def check_link_inertials(file: Path, inertials: list[Inertial], *, strict_inertia: bool = True) -> None:
    """Check every link's ``<inertial>`` of a URDF file.

    Args:
        file: The URDF file (for the messages).
        inertials: The links' inertials as read by
            :func:`~puma_control.model.urdf_checks.check_urdf_structure`.
        strict_inertia: Treat triangle-inequality breaks and inertia without mass as errors
            (default); with False they are warnings.

    Raises:
        URDFError: The first link with a physically invalid mass or inertia.
    """
    for inertial in inertials:
        errors, inconsistencies = inertia_problems(inertial.mass, inertia_matrix(inertial.inertia))
        if errors:
            raise URDFError(f"invalid URDF file {file}: link {inertial.link!r}: {errors[0]}; correct its <inertial>")
        for problem in inconsistencies:
            if strict_inertia:
                raise URDFError(
                    f"invalid URDF file {file}: link {inertial.link!r}: {problem}; correct its <inertial>, "
                    "or load with strict_inertia=False to accept it with a warning"
                )
            warnings.warn(
                f"URDF file {file}: link {inertial.link!r}: {problem}; correct its <inertial> if it should be a rigid body",
                PhysicalConsistencyWarning,
                stacklevel=3,
            )


def check_mass_matrix(model, source: object) -> None:  # model: pinocchio.Model
    """Check that a built model has a moving joint and a positive-definite mass matrix at its
    neutral configuration (every joint moves some mass or inertia).

    Args:
        model: The ``pinocchio.Model``.
        source: Where it came from (a file name), for the messages.

    Raises:
        URDFError: No moving joint, or a singular or non-finite mass matrix.
    """
    import pinocchio as pin

    if model.nv == 0:
        raise URDFError(
            f"{source} has no moving joint, and puma-control needs an arm with at least one; "
            "give it a revolute or prismatic joint (or lock fewer joints)"
        )
    if any(model.joints[j].nv != 1 for j in range(1, model.njoints)):
        return  # a floating, planar or spherical joint: PinocchioModel refuses it with the reason
    data = model.createData()
    mass = pin.crba(model, data, pin.neutral(model))
    mass = np.triu(mass) + np.triu(mass, 1).T
    if not np.isfinite(mass).all():
        raise URDFError(
            f"{source}: the mass matrix at the neutral configuration is not finite; "
            "correct the masses, inertias and origins (a value overflows)"
        )
    values, vectors = np.linalg.eigh(mass)
    if values[0] <= SINGULAR_MASS_MATRIX:
        joint = int(np.argmax(np.abs(vectors[:, 0])))
        names = [model.names[j] for j in range(1, model.njoints) for _ in range(model.joints[j].nv)]
        raise URDFError(
            f"{source}: the mass matrix at the neutral configuration is singular (smallest eigenvalue "
            f"{values[0]:.3g} kg m^2), mostly along joint {names[joint]!r}: that joint moves no mass or inertia; "
            "give the links after it an <inertial>"
        )


def check_body_inertias(model, *, allow_nonphysical: bool = False) -> None:  # model: pinocchio.Model
    """Check that every body of ``model`` has a mass >= 0 and a positive semi-definite
    rotational inertia about its COM (what :meth:`PinocchioModel.with_parameters` is given).

    Args:
        model: The ``pinocchio.Model``.
        allow_nonphysical: Accept such bodies with a
            :class:`~puma_control.errors.PhysicalConsistencyWarning` each instead of an error
            (an identified or adaptive estimate may be one).

    Raises:
        InvalidInputError: The first impossible body, unless ``allow_nonphysical``.
    """
    for body in range(1, model.njoints):
        inertia = model.inertias[body]
        errors, _ = inertia_problems(float(inertia.mass), np.array(inertia.inertia))
        for problem in errors:
            where = f"body {body} ({model.names[body]!r}): {problem}"
            if not allow_nonphysical:
                raise InvalidInputError(
                    f"{where}, so no rigid body has these parameters; pass physically valid parameters, or "
                    "with_parameters(..., allow_nonphysical=True) to accept them with a warning "
                    "(for example an identified or adaptive estimate)"
                )
            warnings.warn(
                f"{where}, so its dynamics are not those of a rigid body (accepted with allow_nonphysical=True); "
                "pass physically valid parameters for a rigid-body model",
                PhysicalConsistencyWarning,
                stacklevel=3,
            )
