"""Plausible plants around a nominal model: seeded random spreads of every body's mass,
rotational inertia and centre of mass.

For each moving body ``i`` (mass ``m``, COM ``c`` in the joint frame, rotational inertia
``I_c`` about the COM in joint-frame axes), with independent draws:

    m'   = m (1 + u_m),           u_m ~ U[-mass_spread, mass_spread]
    I_c' = I_c (1 + u_I),         u_I ~ U[-inertia_spread, inertia_spread]
    c'   = c + d,                 d   ~ U[-com_offset, com_offset]^3   [m], joint-frame axes

A body without mass (the PUMA's link 1, whose mass is booked on link 2) keeps its zero mass
and COM; only its inertia is spread. Scaling ``I_c`` by a positive factor keeps it positive
definite and within the triangle inequalities, so every sample is a physical rigid body. The
mass and COM draws change the gravity torques ``g(q)`` (unlike the planar-COM variant of the
PUMA, whose only COM changes lie along joint axes), so the samples cover gravity-changing
mismatches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.validation import as_positive_scalar


@dataclass(frozen=True)
class PlantSpread:
    """How far sampled plants lie from the nominal one.

    Attributes:
        mass: Relative half-width of the mass factor, in [0, 1) (0.2 for +-20 %).
        inertia: Relative half-width of the rotational-inertia factor, in [0, 1).
        com: Half-width of each COM coordinate's offset, in [m], >= 0.
    """

    mass: float = 0.2
    inertia: float = 0.2
    com: float = 0.02

    def __post_init__(self) -> None:
        for name in ("mass", "inertia"):
            value = as_positive_scalar(getattr(self, name), f"{name} spread", allow_zero=True)
            if value >= 1.0:
                raise InvalidInputError(f"the {name} spread must be < 1 so that it stays positive, got {value}")
        as_positive_scalar(self.com, "COM offset", allow_zero=True)


def sample_plant(nominal: PinocchioModel, seed: int, spread: PlantSpread | None = None) -> PinocchioModel:
    """A plant drawn around ``nominal`` (see the module docstring for the law).

    Args:
        nominal: The model to perturb (its kinematics are kept).
        seed: Seed of ``numpy.random.default_rng``; the same seed gives the same plant.
        spread: Half-widths of the draws (default +-20 % mass and inertia, +-2 cm COM).

    Returns:
        A new model whose ``metadata["plant_sample"]`` records the seed, the spread and the
        drawn factors and offsets.
    """
    spread = spread or PlantSpread()
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInputError(f"seed must be an integer >= 0, got {seed!r}; pass a whole number >= 0")
    rng = np.random.default_rng(int(seed))
    bodies = nominal.pinocchio_model.njoints - 1
    mass_factors = 1.0 + rng.uniform(-spread.mass, spread.mass, bodies)
    inertia_factors = 1.0 + rng.uniform(-spread.inertia, spread.inertia, bodies)
    offsets = rng.uniform(-spread.com, spread.com, (bodies, 3))
    parameters = []
    for body, old in enumerate(nominal.pinocchio_model.inertias[1:]):
        if old.mass == 0.0:
            offsets[body] = 0.0
            inertia = pin.Inertia(0.0, np.zeros(3), old.inertia * inertia_factors[body])
            dynamic = np.concatenate([[0.0], np.zeros(3), _packed(inertia.inertia)])
        else:
            inertia = pin.Inertia(
                old.mass * mass_factors[body], old.lever + offsets[body], old.inertia * inertia_factors[body]
            )
            dynamic = inertia.toDynamicParameters()
        parameters.append(dynamic)
    plant = nominal.with_parameters(np.concatenate(parameters))
    plant.metadata["plant_sample"] = {
        "seed": int(seed),
        "spread": {"mass": spread.mass, "inertia": spread.inertia, "com_m": spread.com},
        "mass_factors": mass_factors.tolist(),
        "inertia_factors": inertia_factors.tolist(),
        "com_offsets_m": offsets.tolist(),
    }
    return plant


def _packed(rotational: np.ndarray) -> np.ndarray:
    """``[Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`` of a 3x3 inertia (Pinocchio's parameter order)."""
    return np.array(
        [rotational[0, 0], rotational[0, 1], rotational[1, 1], rotational[0, 2], rotational[1, 2], rotational[2, 2]]
    )
