"""The arms the any-arm studies run on: how to load each, its flange frame and a start pose.

Every entry loads through :class:`~puma_control.model.pinocchio_model.PinocchioModel`, the
PUMA from the package's URDFs and the others from example-robot-data, grippers locked. A
start pose is regular (the flange's position Jacobian well away from a singularity) and inside
the joint limits. :func:`load_arm` also takes a URDF file path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from puma_control.errors import ModelError, unknown_name
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.robots.example_robots import load_example_robot
from puma_control.robots.puma560 import load_puma


@dataclass(frozen=True)
class ArmEntry:
    """One arm of the catalogue.

    Attributes:
        source: ``"puma3"``, ``"puma6"`` or an example-robot-data name.
        frame: Task frame (the flange or tool point).
        start: Start pose as joint angles, in [rad] (tangent coordinates from the neutral
            configuration for continuous joints), shape (nv,).
        locked: Joints to lock (grippers), name -> position.
    """

    source: str
    frame: str
    start: tuple[float, ...]
    locked: dict[str, float] = field(default_factory=dict)


ARMS: dict[str, ArmEntry] = {
    "puma560_3dof": ArmEntry("puma3", "ee", (0.0, 0.874, -2.445)),
    "puma560_6dof": ArmEntry("puma6", "ee", (0.0, 0.874, -2.445, 0.0, 0.6, 0.0)),
    "panda": ArmEntry(
        "panda",
        "panda_link8",
        (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785),
        {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0},
    ),
    "ur5": ArmEntry("ur5", "tool0", (0.0, -1.2, 1.6, -1.9, -1.57, 0.0)),
    "ur10": ArmEntry("ur10", "tool0", (0.0, -1.2, 1.6, -1.9, -1.57, 0.0)),
    "kinova": ArmEntry("kinova", "j2s6s200_end_effector", (0.0, 3.6, 1.2, 0.5, 1.7, 0.0)),
    "z1": ArmEntry("z1", "gripperStator", (0.0, 1.2, -1.1, -0.3, 0.0, 0.0), {"jointGripper": 0.0}),
    "xarm7": ArmEntry("xarm7", "link_eef", (0.0, 0.3, 0.0, 1.2, 0.0, 0.9, 0.0)),
}
"""The catalogue, by name."""


def load_arm(name: str) -> PinocchioModel:
    """Load a catalogue arm, or any fixed-base arm from a URDF file.

    The model's ``ee_frame`` is the entry's frame and its ``named_configurations["start"]``
    the entry's start pose (for a URDF file: its neutral configuration; its last frame).

    Args:
        name: A key of :data:`ARMS`, or the path of a ``.urdf`` file.

    Raises:
        UnknownNameError: Neither a catalogue name nor an existing ``.urdf`` file.
        ModelError: The robot is not a fixed-base arm.
    """
    if name.endswith(".urdf") or Path(name).is_file():
        model = PinocchioModel.from_urdf(name)
        model.named_configurations["start"] = model.neutral()
        return model
    if name not in ARMS:
        raise unknown_name("arm", name, sorted(ARMS))
    entry = ARMS[name]
    if entry.source in ("puma3", "puma6"):
        model = load_puma("true", "locked" if entry.source == "puma3" else "free")
        model.ee_frame = entry.frame
    else:
        model = load_example_robot(entry.source, ee_frame=entry.frame, locked_joints=entry.locked or None)
    if model.nv != len(entry.start):
        raise ModelError(
            f"the catalogue's start pose of {name!r} has {len(entry.start)} angles, the model nv={model.nv}; "
            "correct the catalogue entry"
        )
    model.name = name
    model.named_configurations["start"] = model.integrate(model.neutral(), np.array(entry.start))
    return model
