"""The shipped PUMA URDFs are physically valid and keep the published joint-space dynamics.

The published table (link 1 massless with one moment, link 3 breaking the triangle
inequality) is rebuilt here as a Pinocchio model with the files' kinematics, and compared with
the files on seeded states; MuJoCo, an independent rigid-body code, loads the files and must
give the same mass matrix and bias forces.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from puma_control import load_puma
from puma_control.robots.puma560 import puma_urdf_path
from puma_control.robots.puma560_parameters import DH_TABLE, VARIANTS, link_inertials

DYNAMICS_TOL = 1e-12  # [N m], [kg m^2]: the change is exact, only round-off remains
MUJOCO_TOL = 1e-10  # [N m], [kg m^2]: two codes, two summation orders
EIGENVALUE_FLOOR = 1e-6  # [kg m^2]: smallest principal moment that counts as positive
STATES = 20
WRIST = ("joint4", "joint5", "joint6")


def _published_model(variant: str, wrist: str) -> pin.Model:
    """The files' kinematics with the published table's inertias (today's model before the
    portable change), built here from the table: COM and inertia carried from DH frame i
    into link i's joint frame by ``Tz(d) Tx(a) Rx(alpha)``."""
    model = pin.buildModelFromUrdf(str(puma_urdf_path(variant)))
    for index, (row, inertial) in enumerate(zip(DH_TABLE, link_inertials(variant), strict=True), start=1):
        rotation = pin.utils.rotate("x", row.alpha)
        com = np.array([row.a, 0.0, row.d]) + rotation @ np.array(inertial.com)
        about_com = rotation @ np.diag(inertial.inertia_diagonal) @ rotation.T
        model.inertias[model.getJointId(f"joint{index}")] = pin.Inertia(inertial.mass, com, about_com)
    if wrist == "locked":
        model = pin.buildReducedModel(model, [model.getJointId(j) for j in WRIST], pin.neutral(model))
    return model


def _seeded_states(nv: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(STATES):
        yield rng.uniform(-np.pi, np.pi, nv), rng.uniform(-3, 3, nv), rng.uniform(-10, 10, nv)


@pytest.mark.parametrize("variant", VARIANTS)
def test_every_link_has_positive_mass_and_a_valid_inertia(variant):
    urdf = yourdfpy.URDF.load(str(puma_urdf_path(variant)), build_scene_graph=False, load_meshes=False)
    moving = {joint.child for joint in urdf.robot.joints if joint.type != "fixed"}
    checked = 0
    for link in urdf.robot.links:
        if link.inertial is None:
            assert link.name not in moving, f"moving link {link.name} has no inertial"
            continue
        assert link.inertial.mass > 0.0, link.name
        inertia = np.asarray(link.inertial.inertia)
        np.testing.assert_array_equal(inertia, inertia.T)
        principal = np.linalg.eigvalsh(inertia)
        assert principal.min() > EIGENVALUE_FLOOR, (link.name, principal)
        a, b, c = principal
        assert a + b >= c and b + c >= a and a + c >= b, (link.name, principal)
        checked += 1
    assert checked == 6


@pytest.mark.parametrize("wrist", ["locked", "free"])
@pytest.mark.parametrize("variant", VARIANTS)
def test_joint_space_dynamics_equal_the_published_table(variant, wrist):
    ours = load_puma(variant, wrist)
    published = _published_model(variant, wrist)
    data = published.createData()
    # The test would see the change: the inertias themselves differ.
    assert not np.allclose(ours.pinocchio_model.inertias[1].inertia, published.inertias[1].inertia)
    for q, v, a in _seeded_states(ours.nv, seed=7):
        expected_mass = pin.crba(published, data, q)
        expected_mass = np.triu(expected_mass) + np.triu(expected_mass, 1).T
        np.testing.assert_allclose(ours.mass_matrix(q), expected_mass, rtol=0, atol=DYNAMICS_TOL)
        np.testing.assert_allclose(
            ours.gravity(q), pin.computeGeneralizedGravity(published, data, q), rtol=0, atol=DYNAMICS_TOL
        )
        np.testing.assert_allclose(
            ours.inverse_dynamics(q, v, a), pin.rnea(published, data, q, v, a), rtol=0, atol=DYNAMICS_TOL
        )


def _mujoco_model(variant: str, wrist: str):
    mujoco = pytest.importorskip("mujoco")
    text = puma_urdf_path(variant).read_text()
    if wrist == "locked":  # MuJoCo fuses the links of fixed joints: its own lumping
        for joint in WRIST:
            text = text.replace(f'<joint name="{joint}" type="revolute">', f'<joint name="{joint}" type="fixed">')
        assert text.count('type="fixed"') == 5
    return mujoco, mujoco.MjModel.from_xml_string(text)


@pytest.mark.parametrize("wrist", ["locked", "free"])
@pytest.mark.parametrize("variant", VARIANTS)
def test_mujoco_loads_the_files_and_agrees(variant, wrist):
    mujoco, mj_model = _mujoco_model(variant, wrist)
    ours = load_puma(variant, wrist)
    assert (mj_model.nq, mj_model.nv, mj_model.ngeom) == (ours.nq, ours.nv, 0)  # fixed base, no collision
    np.testing.assert_allclose(mj_model.opt.gravity, ours.gravity_vector)
    mj_data = mujoco.MjData(mj_model)
    full_mass = np.zeros((ours.nv, ours.nv))
    for q, v, _ in _seeded_states(ours.nv, seed=3):
        mj_data.qpos[:], mj_data.qvel[:] = q, v
        mujoco.mj_forward(mj_model, mj_data)
        mujoco.mj_fullM(mj_model, mj_data, full_mass)
        np.testing.assert_allclose(full_mass, ours.mass_matrix(q), rtol=0, atol=MUJOCO_TOL)
        np.testing.assert_allclose(mj_data.qfrc_bias, ours.nonlinear_effects(q, v), rtol=0, atol=MUJOCO_TOL)
