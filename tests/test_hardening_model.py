"""Catalogue: bad arguments to the robot model (states, forces, frames, payloads, parameters,
perturbations) and to the PUMA loaders."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from test_hardening_catalogue import Case, case_ids, check_case

from puma_control import load_puma
from puma_control.errors import InvalidInputError, PhysicalConsistencyWarning, UnknownNameError
from puma_control.robots.puma560 import puma_configuration

Z = np.zeros(3)


@lru_cache(maxsize=1)
def puma():
    return load_puma()


def call(method: str, *args, **kwargs):
    """An action that calls ``puma().<method>(*args, **kwargs)``."""
    return lambda tmp_path: getattr(puma(), method)(*args, **kwargs)


def indefinite_inertia_parameters():
    """The PUMA's parameters with body 2's Ixx about its joint frame set to -1 kg m^2."""
    parameters = puma().parameters()
    parameters[14] = -1.0
    return parameters


CASES = [
    Case(
        "q of the wrong length",
        call("mass_matrix", np.zeros(6)),
        InvalidInputError,
        "q must have shape (3,), got shape (6,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "q as a column",
        call("mass_matrix", np.zeros((3, 1))),
        InvalidInputError,
        "q must have shape (3,), got shape (3, 1)",
        remedy="pass one value per degree of freedom",
    ),
    Case("q as text", call("gravity", "abc"), InvalidInputError, "q must be a numeric array", remedy="pass 3 numbers"),
    Case(
        "q with None",
        call("gravity", [0.0, None, 0.0]),
        InvalidInputError,
        "q contains NaN or inf at index [1]",
        remedy="pass finite values",
    ),
    Case(
        "q nested ragged list",
        call("gravity", [[0.0], 0.0, 0.0]),
        InvalidInputError,
        "q must be a numeric array",
        remedy="pass 3 numbers",
    ),
    Case(
        "NaN in q",
        call("gravity", [0.0, np.nan, 0.0]),
        InvalidInputError,
        "q contains NaN or inf at index [1]",
        remedy="pass finite values",
    ),
    Case(
        "infinite q",
        call("frame_pose", [np.inf, 0.0, 0.0]),
        InvalidInputError,
        "q contains NaN or inf at index [0]",
        remedy="pass finite values",
    ),
    Case(
        "complex q (imaginary part would be dropped)",
        call("mass_matrix", np.array([0.0, 1j, 0.0])),
        InvalidInputError,
        "q has complex values",
        remedy="pass the real part explicitly",
    ),
    Case(
        "v of the wrong length",
        call("coriolis_matrix", Z, np.zeros(2)),
        InvalidInputError,
        "v must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "NaN in v",
        call("nonlinear_effects", Z, [0.0, 0.0, np.nan]),
        InvalidInputError,
        "v contains NaN or inf at index [2]",
        remedy="pass finite values",
    ),
    Case(
        "a of the wrong length",
        call("inverse_dynamics", Z, Z, np.zeros(4)),
        InvalidInputError,
        "a must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "tau with NaN",
        call("forward_dynamics", Z, Z, [np.nan, 0.0, 0.0]),
        InvalidInputError,
        "tau contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "f_ext of 4 components",
        call("forward_dynamics", Z, Z, Z, f_ext=np.zeros(4)),
        InvalidInputError,
        "f_ext has shape (4,)",
        remedy="pass a force (3,) or a wrench (6,) in world axes",
    ),
    Case(
        "f_ext with NaN",
        call("external_torque", Z, [np.nan, 0.0, 0.0]),
        InvalidInputError,
        "f_ext contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "unknown frame",
        call("frame_position", Z, "tool"),
        UnknownNameError,
        "unknown frame 'tool'",
        remedy="use one of the known frames",
    ),
    Case(
        "regressor with complex a",
        call("regressor", Z, Z, np.array([1j, 0, 0])),
        InvalidInputError,
        "a has complex values",
        remedy="pass the real part explicitly",
    ),
    Case(
        "negative payload mass",
        call("with_payload", -1.0),
        InvalidInputError,
        "payload mass must be finite and >= 0",
        remedy="pass a finite number >= 0",
    ),
    Case(
        "NaN payload mass",
        call("with_payload", np.nan),
        InvalidInputError,
        "payload mass must be finite",
        remedy="pass a finite number >= 0",
    ),
    Case(
        "payload COM of 2 components",
        call("with_payload", 1.0, com=[0.0, 0.1]),
        InvalidInputError,
        "payload com must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "payload inertia not 3x3",
        call("with_payload", 1.0, inertia=np.eye(2)),
        InvalidInputError,
        "payload inertia must have shape (3, 3)",
        remedy="pass a (3, 3) array",
    ),
    Case(
        "negative payload inertia",
        call("with_payload", 1.0, inertia=-np.eye(3)),
        InvalidInputError,
        "payload inertia must be symmetric positive semi-definite",
        remedy="pass the inertia about the payload's COM",
    ),
    Case(
        "non-symmetric payload inertia",
        call("with_payload", 1.0, inertia=np.array([[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]])),
        InvalidInputError,
        "payload inertia must be symmetric",
        remedy="pass the inertia about the payload's COM",
    ),
    Case(
        "payload on an unknown frame",
        call("with_payload", 1.0, frame="gripper"),
        UnknownNameError,
        "unknown frame 'gripper'",
        remedy="use one of the known frames",
    ),
    Case(
        "parameters of the wrong length",
        call("with_parameters", np.ones(7)),
        InvalidInputError,
        "parameters must have shape (30,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "NaN parameters",
        call("with_parameters", np.full(30, np.nan)),
        InvalidInputError,
        "parameters contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "negated parameters (negative masses)",
        lambda p: puma().with_parameters(-puma().parameters()),
        InvalidInputError,
        "mass -1.0 kg is negative",
        remedy="pass physically valid parameters, or with_parameters(..., allow_nonphysical=True) to",
    ),
    Case(
        "one body with a negative mass",
        lambda p: puma().with_parameters(np.concatenate([[-2.0], puma().parameters()[1:]])),
        InvalidInputError,
        "body 1 ('joint1'): mass -2.0 kg is negative",
        remedy="pass physically valid parameters, or with_parameters(..., allow_nonphysical=True) to",
    ),
    Case(
        "a rotational inertia that is not positive semi-definite",
        lambda p: puma().with_parameters(indefinite_inertia_parameters()),
        InvalidInputError,
        "a negative one is impossible",
        remedy="pass physically valid parameters, or with_parameters(..., allow_nonphysical=True) to",
    ),
    Case(
        "negated parameters with allow_nonphysical=True (an estimate)",
        lambda p: puma().with_parameters(-puma().parameters(), allow_nonphysical=True),
        PhysicalConsistencyWarning,
        "mass -1.0 kg is negative",
        remedy="pass physically valid parameters for a rigid-body model",
    ),
    Case(
        "massless body with a negative rotational inertia",
        lambda p: puma().with_parameters(
            np.concatenate([[0.0, 0, 0, 0, -1.0, 0, 1.0, 0, 0, 1.0], puma().parameters()[10:]])
        ),
        InvalidInputError,
        "do not make an inertia",
        remedy="pass a positive semi-definite rotational inertia",
    ),
    Case(
        "negative armature",
        call("with_armature", [-1.0, 0.0, 0.0]),
        InvalidInputError,
        "armature must be >= 0",
        remedy="pass rotor inertias >= 0 in [kg m^2]",
    ),
    Case(
        "armature of the wrong length",
        call("with_armature", [1.0]),
        InvalidInputError,
        "armature must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "perturbation fraction of 1",
        call("perturbed", 1.0, seed=0),
        InvalidInputError,
        "fraction must be < 1",
        remedy="pass a fraction in [0, 1)",
    ),
    Case(
        "negative perturbation fraction",
        call("perturbed", -0.1, seed=0),
        InvalidInputError,
        "fraction must be finite and >= 0",
        remedy="pass a finite number >= 0",
    ),
    Case(
        "NaN perturbation fraction",
        call("perturbed", np.nan, seed=0),
        InvalidInputError,
        "fraction must be finite",
        remedy="pass a finite number >= 0",
    ),
    Case(
        "perturbation seed -1",
        call("perturbed", 0.1, seed=-1),
        InvalidInputError,
        "seed must be an integer >= 0, got -1",
        remedy="pass a whole number >= 0",
    ),
    Case(
        "fractional perturbation seed",
        call("perturbed", 0.1, seed=2.5),
        InvalidInputError,
        "seed must be an integer",
        remedy="pass a whole number >= 0",
    ),
    Case(
        "perturbation seed as text",
        call("perturbed", 0.1, seed="7"),
        InvalidInputError,
        "seed must be an integer",
        remedy="pass a whole number >= 0",
    ),
    Case(
        "unknown PUMA variant",
        lambda p: load_puma("real"),
        UnknownNameError,
        "unknown variant 'real'",
        remedy="use one of the known variants",
    ),
    Case(
        "unknown wrist mode",
        lambda p: load_puma("true", "loose"),
        UnknownNameError,
        "unknown wrist mode 'loose'",
        remedy="use one of the known wrist modes",
    ),
    Case(
        "unknown named configuration",
        lambda p: puma_configuration("qx"),
        UnknownNameError,
        "unknown configuration 'qx'",
        remedy="use one of the known configurations",
    ),
    Case(
        "unknown example robot",
        lambda p: __import__("puma_control.robots.example_robots", fromlist=["x"]).load_example_robot("r2d2"),
        UnknownNameError,
        "unknown example robot 'r2d2'",
        remedy="use one of the known example robots",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_model_input(case, tmp_path):
    check_case(case, tmp_path)
