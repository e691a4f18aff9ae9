"""The any-arm studies: the catalogue, the posture task on redundant arms, the wall and force
studies with transferred gains, and the ``arms`` command."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.cli import main
from puma_control.controllers import gains
from puma_control.controllers.impedance import TaskSpaceImpedance
from puma_control.controllers.posture import PostureTask, WithPosture
from puma_control.model.task_space import task_space_dynamics
from puma_control.report import arm_table
from puma_control.robots.catalogue import ARMS, load_arm
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant

FLANGE_TOL = 1e-3  # [m], the hold requirement
DRIFT_TOL = 1e-3  # [rad]
WALL_FORCE_TOL_PERCENT = 1.0
FORCE_TOL = 0.5  # [N] of 10 N
PROJECTOR_TOL = 1e-9

TWO_LINK_URDF = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0 0 0.25"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0 0 0.25"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
</robot>
"""


@pytest.fixture(scope="module")
def panda():
    return load_arm("panda")


@pytest.mark.parametrize("name", list(ARMS))
def test_catalogue_start_poses_are_inside_the_limits_and_regular(name):
    model = load_arm(name)
    q0 = model.named_configurations["start"]
    low, high = model.lower_position_limit, model.upper_position_limit
    finite = np.isfinite(low) & np.isfinite(high) & (model.nq == model.nv)
    assert ((q0 >= low) | ~finite).all() and ((q0 <= high) | ~finite).all()
    sigma = np.linalg.svd(model.frame_jacobian(q0)[:3], compute_uv=False)
    assert sigma.min() > 0.05  # [m/rad]: the position task is regular at the start


def test_the_null_space_torque_exerts_no_task_force(panda):
    rng = np.random.default_rng(5)
    posture = PostureTask(reference=panda.named_configurations["start"])
    for _ in range(5):
        q = panda.named_configurations["start"] + rng.uniform(-0.3, 0.3, 7)
        v = rng.uniform(-1, 1, 7)
        dynamics = task_space_dynamics(panda, q, v)
        torque = posture.torque(panda, q, v, dynamics)
        assert np.abs(dynamics.jacobian_inverse_transpose @ torque).max() < PROJECTOR_TOL * np.abs(torque).max()


def test_panda_holds_its_flange_for_10_s_with_the_posture_task(panda):
    metrics = arm_table.impedance_hold(panda)
    assert metrics["flange_error_m"] < FLANGE_TOL
    assert metrics["joint_drift_rad"] < DRIFT_TOL


def test_without_the_posture_task_the_panda_drifts(panda):
    q0 = panda.named_configurations["start"]
    p0 = panda.frame_position(q0)
    k = gains.task_gains(panda, q0, 10.0, 1.0)
    result = Simulator(panda, TaskSpaceImpedance(panda, Constant(p0), k.stiffness, k.damping)).run(1.0, q0=q0)
    assert np.abs(result.q - q0).max() > 100 * DRIFT_TOL
    held = Simulator(panda, WithPosture(TaskSpaceImpedance(panda, Constant(p0), k.stiffness, k.damping))).run(
        1.0, q0=q0
    )
    assert np.abs(held.q - q0).max() < DRIFT_TOL
    assert "posture_error" in held.telemetry and held.metadata["controller"]["posture"]["bandwidth"] > 0


@pytest.mark.parametrize("name", ["panda", "puma560_6dof"])
def test_impedance_against_a_wall_settles_at_k_times_depth(name):
    metrics = arm_table.impedance_wall(load_arm(name))
    assert metrics["wall_force_N"] > 1.0
    assert metrics["wall_force_error_percent"] < WALL_FORCE_TOL_PERCENT


@pytest.mark.parametrize("name", ["panda", "puma560_6dof"])
def test_hybrid_force_reaches_its_target_without_divergence(name):
    metrics = arm_table.hybrid_force(load_arm(name))
    assert "diverged_at_s" not in metrics
    assert abs(metrics["force_error_N"]) < FORCE_TOL


def test_arms_command_prints_the_table(capsys):
    assert main(["arms", "--robot", "puma560_3dof", "--study", "computed_torque", "--quick", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "| puma560_3dof (3, 3) |" in out and " rad |" in out


def test_an_arm_that_cannot_run_a_study_gets_a_package_error(tmp_path, capsys):
    urdf = tmp_path / "two_link.urdf"
    urdf.write_text(TWO_LINK_URDF)
    assert main(["arms", "--robot", str(urdf), "--study", "impedance_hold", "--quiet"]) == 2
    assert "has 2 joints; the task-space study 'impedance_hold' needs at least 3" in capsys.readouterr().err
    assert main(["arms", "--robot", "no_such_arm", "--quiet"]) == 2
    assert "unknown arm 'no_such_arm'" in capsys.readouterr().err
