"""Full-pose impedance: orientation error on SO(3) and a pose held or reached on 6- and
7-joint arms."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from puma_control.controllers import gains
from puma_control.controllers.pose_impedance import PoseImpedance, orientation_error
from puma_control.controllers.posture import WithPosture
from puma_control.errors import InvalidInputError
from puma_control.robots.catalogue import load_arm
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant

SETTLED_ROTATION = 1e-4  # [rad] after 8 time constants
SETTLED_POSITION = 1e-4  # [m]


def test_orientation_error_is_the_rotation_vector_from_desired_to_actual():
    rng = np.random.default_rng(3)
    for _ in range(10):
        desired = pin.exp3(rng.uniform(-1, 1, 3))
        w = rng.uniform(-1, 1, 3)
        np.testing.assert_allclose(orientation_error(pin.exp3(w) @ desired, desired), w, atol=1e-12)


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_pose_impedance_turns_the_flange_to_the_desired_orientation(name):
    model = load_arm(name)
    q0 = model.named_configurations["start"]
    pose = model.frame_pose(q0)
    target = pin.exp3(np.array([0.1, -0.15, 0.05])) @ pose[:3, :3]
    k = gains.task_gains(model, q0, 10.0, 1.0, task="pose")
    controller = PoseImpedance(
        model,
        Constant(pose[:3, 3]),
        target,
        k.stiffness[:3, :3],
        k.damping[:3, :3],
        k.stiffness[3:, 3:],
        k.damping[3:, 3:],
    )
    if model.nv > 6:
        controller = WithPosture(controller)
    result = Simulator(model, controller).run(2.0, q0=q0)
    final = model.frame_pose(result.q[-1])
    assert np.linalg.norm(orientation_error(final[:3, :3], target)) < SETTLED_ROTATION
    assert np.linalg.norm(final[:3, 3] - pose[:3, 3]) < SETTLED_POSITION
    start_error = np.linalg.norm(orientation_error(pose[:3, :3], target))
    assert start_error == pytest.approx(np.linalg.norm([0.1, -0.15, 0.05]), rel=1e-9)


def test_pose_task_needs_six_joints():
    model = load_arm("puma560_3dof")
    with pytest.raises(InvalidInputError, match="at least 6 joints"):
        PoseImpedance(model, Constant(np.zeros(3)), np.eye(3), 1.0, 1.0, 1.0, 1.0)
