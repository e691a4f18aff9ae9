"""The compiled plant step, ``puma_control._native``, and when the simulator may use it.

The extension (the C++ of ``native/``: the plant in ``plant.cpp``, the compiled laws beside
it; built by ``pip install .`` where a C++ compiler exists, see ``hatch_build.py``) does one
whole integration step, RK4 or semi-implicit Euler with the joint torque held, in one call on
Pinocchio's own algorithms, and writes the next row of the recorder's arrays in place. It builds its ``pinocchio::Model`` from the Python
model's arrays (joint kinds, axes, placements, inertias, armature, gravity), so it does not
depend on the binary interface of the installed ``pin``.

It covers fixed-base arms of revolute and prismatic joints (``nq == nv``) without friction or
end stops, with or without an environment of the package's own elements
(:mod:`puma_control.simulation.native_environment`); everything else runs the Python step of
:mod:`puma_control.simulation.integrators`, which stays the reference implementation (the
tests hold the two equal). ``PUMA_CONTROL_NATIVE=0`` in the environment turns the compiled
step off.
"""

from __future__ import annotations

import importlib.util
import os
from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError

try:  # built only where a compiler was found at install time
    from puma_control import _native  # type: ignore[attr-defined]
except ImportError as exc:  # pragma: no cover - depends on the installation
    _native = None
    _IMPORT_ERROR: str | None = (
        "it was not built at install time: no C++ compiler, or PUMA_CONTROL_BUILD_NATIVE=0"
        if importlib.util.find_spec("puma_control._native") is None
        else f"it does not load: {exc}"
    )
else:
    _IMPORT_ERROR = None

NATIVE_JOINTS = frozenset(
    {
        "JointModelRX",
        "JointModelRY",
        "JointModelRZ",
        "JointModelRevoluteUnaligned",
        "JointModelPX",
        "JointModelPY",
        "JointModelPZ",
        "JointModelPrismaticUnaligned",
    }
)
"""Pinocchio joint kinds the compiled step builds (1-DOF, nq == nv)."""


def native_available() -> bool:
    """Whether the compiled plant step is installed and not turned off by
    ``PUMA_CONTROL_NATIVE=0``."""
    return _native is not None and os.environ.get("PUMA_CONTROL_NATIVE", "1") != "0"


def native_status() -> str:
    """One line saying which plant step the simulator uses, and why."""
    if _native is None:
        return f"plant step: pure Python (the compiled extension is not installed; {_IMPORT_ERROR})"
    if not native_available():
        return "plant step: pure Python (PUMA_CONTROL_NATIVE=0)"
    return "plant step: compiled (puma_control._native, RK4 and semi-implicit Euler on Pinocchio's algorithms)"


def native_plant(model: Any) -> Any | None:
    """The compiled twin of ``model``'s rigid-body dynamics, or None where the compiled step
    does not apply (not installed or turned off, not a Pinocchio model, a joint other than
    revolute or prismatic, mimic joints).

    Args:
        model: A :class:`~puma_control.model.protocol.RobotModel`; only a model with a
            ``pinocchio_model`` attribute (a :class:`~puma_control.model.pinocchio_model.PinocchioModel`)
            can have a compiled twin.
    """
    pin_model = getattr(model, "pinocchio_model", None)
    if not native_available() or pin_model is None or pin_model.nq != pin_model.nv:
        return None
    joints = [pin_model.joints[i] for i in range(1, pin_model.njoints)]
    if any(joint.shortname() not in NATIVE_JOINTS for joint in joints) or len(pin_model.mimicking_joints):
        return None
    axes = np.array([getattr(joint.extract(), "axis", np.zeros(3)) for joint in joints], dtype=np.float64)
    placements = list(pin_model.jointPlacements)[1:]
    inertias = list(pin_model.inertias)[1:]
    return _native.Plant(  # type: ignore[union-attr]
        [int(parent) for parent in list(pin_model.parents)[1:]],
        [joint.shortname() for joint in joints],
        axes.reshape(-1, 3),
        np.array([placement.rotation for placement in placements]),
        np.array([placement.translation for placement in placements]),
        np.array([inertia.mass for inertia in inertias]),
        np.array([inertia.lever for inertia in inertias]),
        np.array([inertia.inertia for inertia in inertias]),
        np.array(pin_model.armature, dtype=np.float64),
        np.array(pin_model.gravity.linear, dtype=np.float64),
    )


def simulator_twin(simulator: Any, wanted: bool | None) -> Any | None:
    """The compiled twin of a simulator's plant if its run may use it, else None.

    Args:
        simulator: The :class:`~puma_control.simulation.Simulator` (its plant, environment,
            effects and end stops).
        wanted: ``None``: where it applies; ``False``: never; ``True``: always.

    Raises:
        InvalidInputError: ``wanted`` is True and the compiled step does not apply.
    """
    applies = (
        compiled_elements(simulator.environment) and simulator.effects.friction is None and simulator._stops is None
    )
    twin = native_plant(simulator.plant) if wanted is not False and applies else None
    if wanted is True and twin is None:
        raise InvalidInputError(
            f"the compiled plant step does not apply here ({native_status()}; it needs no friction or end stops, "
            "revolute or prismatic joints, and an environment of the package's own elements); pass native=None "
            "to fall back to the Python step"
        )
    return twin


def compiled_elements(environment: Any) -> bool:
    """Whether every element of ``environment`` describes itself for the compiled step
    (``compiled_element()``, :mod:`puma_control.environment.compiled_spec`; true without
    elements).

    Args:
        environment: An :class:`~puma_control.environment.Environment`.
    """
    for element in environment.elements:
        describe = getattr(element, "compiled_element", None)
        if not callable(describe) or describe() is None:
            return False
    return True


def frame_on_joint(model: Any, frame: str | None = None) -> tuple[int, np.ndarray, np.ndarray]:
    """Where a frame of ``model`` sits, as the compiled plant takes it: the joint it is fixed
    to, and its placement in that joint's frame (rotation (3, 3), translation (3,) [m]).

    Args:
        model: A :class:`~puma_control.model.pinocchio_model.PinocchioModel`.
        frame: Frame name (default: the model's end-effector frame).
    """
    pin_model = model.pinocchio_model
    placed = pin_model.frames[pin_model.getFrameId(model.ee_frame if frame is None else frame)]
    return int(placed.parentJoint), np.array(placed.placement.rotation), np.array(placed.placement.translation)


def log_end_effector(model: Any, twin: Any, recorder: Any) -> None:
    """Fill the recorder's end-effector columns of its finished rows in one compiled pass
    (the post-run pass of :class:`~puma_control.simulation.recorder.Recorder`, compiled).

    Args:
        model: The plant, a :class:`~puma_control.model.pinocchio_model.PinocchioModel`.
        twin: Its compiled twin (:func:`native_plant`).
        recorder: The run's :class:`~puma_control.simulation.recorder.Recorder`.
    """
    joint, rotation, translation = frame_on_joint(model)
    twin.frame_positions_and_velocities(
        recorder.q, recorder.v, recorder.rows, joint, rotation, translation, recorder.ee_position, recorder.ee_velocity
    )
    recorder.ee_rows = recorder.rows
