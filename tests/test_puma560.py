"""The PUMA 560 models against the parameter file, computed independently here."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from puma_control import load_puma, puma_configuration
from puma_control.model.urdf_io import check_urdf_file
from puma_control.robots.puma560 import puma_urdf_path, urdf_directory
from puma_control.robots.puma_urdf import URDF_FILENAMES, puma_urdf_string

# Typed from reference/puma560_parameters.md, independently of the package's table.
DH = [  # d, a, alpha
    (0.67183, 0.0, np.pi / 2),
    (0.0, 0.4318, 0.0),
    (0.15005, 0.0203, -np.pi / 2),
    (0.4318, 0.0, np.pi / 2),
    (0.0, 0.0, -np.pi / 2),
    (0.0, 0.0, 0.0),
]
CONFIGURATIONS = {
    "qz": [0, 0, 0, 0, 0, 0],
    "qr": [0, np.pi / 2, -np.pi / 2, 0, 0, 0],
    "qs": [0, 0, -np.pi / 2, 0, 0, 0],
    "qn": [0, np.pi / 4, -np.pi, 0, np.pi / 4, 0],  # the toolbox's +pi is outside joint 3's limits
}
MASSES = [1.0, 17.4, 4.8, 0.82, 0.34, 0.09]  # link 1: the portable files' 1 kg on its axis
FK_TOL = 1e-12  # [m]; products of a handful of exact rotations


def dh_transform(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]])


def dh_chain(q, upto=6):
    transform = np.eye(4)
    for theta, (d, a, alpha) in zip(q[:upto], DH[:upto], strict=False):
        transform = transform @ dh_transform(theta, d, a, alpha)
    return transform


@pytest.mark.parametrize("name", list(CONFIGURATIONS))
@pytest.mark.parametrize("variant", ["true", "planar"])
def test_forward_kinematics_matches_dh_product(name, variant):
    q6 = np.array(CONFIGURATIONS[name], dtype=float)
    expected_flange = dh_chain(q6)
    wrist_centre = dh_chain(q6, upto=4)[:3, 3]  # frame 4's origin: where the wrist axes meet
    full, reduced = load_puma(variant, "free"), load_puma(variant, "locked")
    np.testing.assert_allclose(full.frame_pose(q6, "ee"), expected_flange, atol=FK_TOL)
    np.testing.assert_allclose(full.frame_position(q6, "wrist_center"), wrist_centre, atol=FK_TOL)
    # The 3-DOF arm has the wrist locked at zero.
    q_locked = np.r_[q6[:3], 0.0, 0.0, 0.0]
    np.testing.assert_allclose(reduced.frame_pose(q6[:3], "ee"), dh_chain(q_locked), atol=FK_TOL)
    np.testing.assert_allclose(reduced.frame_position(q6[:3], "wrist_center"), wrist_centre, atol=FK_TOL)


def test_named_configurations():
    for name, values in CONFIGURATIONS.items():
        np.testing.assert_array_equal(load_puma(wrist="free").named_configurations[name], values)
        np.testing.assert_array_equal(load_puma().named_configurations[name], values[:3])
        np.testing.assert_array_equal(puma_configuration(name, dof=3), values[:3])


def test_l_pose_geometry():
    """q = 0: upper arm horizontal along x, forearm up (hand-derived from the table)."""
    position = load_puma(wrist="free").frame_position(np.zeros(6))
    np.testing.assert_allclose(position, [0.4318 + 0.0203, -0.15005, 0.67183 + 0.4318], atol=FK_TOL)


def test_gravity_direction_and_masses(puma_models):
    for (_variant, _wrist), model in puma_models.items():
        np.testing.assert_allclose(model.gravity_vector, [0.0, 0.0, -9.81])
        assert model.body_masses.sum() == pytest.approx(sum(MASSES), abs=1e-12)


def _joint_frame_com_of_dh_com(link, com_dh):
    """A COM given in DH frame i, expressed in link i's URDF joint frame: Tz(d) Tx(a) Rx(alpha)."""
    d, a, alpha = DH[link]
    c, s = np.cos(alpha), np.sin(alpha)
    rotation = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    return np.array([a, 0.0, d]) + rotation @ np.asarray(com_dh)


def test_planar_and_true_differ_exactly_where_the_parameter_file_says():
    true, planar = load_puma("true", "free"), load_puma("planar", "free")
    true_inertias, planar_inertias = true.pinocchio_model.inertias[1:], planar.pinocchio_model.inertias[1:]
    expected_com_change = {  # link index (0-based) -> COM change in DH frame i
        1: np.array([0.0, 0.0, 0.15005 - 0.2275]),
        2: np.array([0.0, 0.0 - (-0.0141), 0.0]),
    }
    for link, (t, p) in enumerate(zip(true_inertias, planar_inertias, strict=False)):
        assert t.mass == p.mass
        np.testing.assert_array_equal(np.array(t.inertia), np.array(p.inertia))  # about the COM
        change = expected_com_change.get(link, np.zeros(3))
        d, a, alpha = DH[link]
        rotation = pin.utils.rotate("x", alpha)
        np.testing.assert_allclose(p.lever - t.lever, rotation @ change, atol=1e-15)
    # The same kinematics.
    q = np.array(CONFIGURATIONS["qn"])
    np.testing.assert_allclose(true.frame_pose(q), planar.frame_pose(q), atol=0)


def test_true_com_positions_match_the_table():
    table = [(0, 0, 0), (-0.3638, 0.006, 0.2275), (-0.0203, -0.0141, 0.070), (0, 0.019, 0), (0, 0, 0), (0, 0, 0.032)]
    model = load_puma("true", "free")
    # Link 1 is massless in the table; the files give it 1 kg on joint 1's axis and move 0.01
    # of its vertical moment onto link 3 (see test_portable_urdf.py).
    link1 = model.pinocchio_model.inertias[1]
    assert link1.mass == 1.0
    np.testing.assert_allclose(link1.lever, [0.0, 0.0, 0.67183], atol=1e-15)
    assert link1.inertia[2, 2] == pytest.approx(0.35 - 0.01, abs=1e-15)
    for link, com in list(enumerate(table))[1:]:
        np.testing.assert_allclose(model.body_coms[link], _joint_frame_com_of_dh_com(link, com), atol=1e-12)


def test_planar_and_true_have_the_same_gravity_torques():
    """The changed COM components lie along horizontal joint axes, so gravity cannot see them."""
    rng = np.random.default_rng(11)
    true, planar = load_puma("true"), load_puma("planar")
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 3)
        np.testing.assert_allclose(true.gravity(q), planar.gravity(q), atol=1e-12)


def test_locked_wrist_keeps_its_mass_on_link3(puma_models):
    for variant in ("true", "planar"):
        full, reduced = puma_models[(variant, "free")], puma_models[(variant, "locked")]
        assert reduced.nq == 3
        assert reduced.body_masses[2] == pytest.approx(4.8 + 0.82 + 0.34 + 0.09, abs=1e-12)
        rng = np.random.default_rng(2)
        for _ in range(5):
            q3, v3, a3 = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
            q6, v6, a6 = np.r_[q3, 0, 0, 0], np.r_[v3, 0, 0, 0], np.r_[a3, 0, 0, 0]
            # With the wrist held at zero, the reduced arm is the full arm's top-left block and
            # the first three joint torques.
            np.testing.assert_allclose(reduced.mass_matrix(q3), full.mass_matrix(q6)[:3, :3], atol=1e-12)
            np.testing.assert_allclose(
                reduced.inverse_dynamics(q3, v3, a3), full.inverse_dynamics(q6, v6, a6)[:3], atol=1e-10
            )


@pytest.mark.parametrize("variant", ["true", "planar"])
def test_committed_urdf_is_what_the_generator_writes(variant):
    committed = puma_urdf_path(variant).read_text()
    assert committed == puma_urdf_string(variant), f"urdf/{URDF_FILENAMES[variant]} is stale: run `puma-control urdf`"


@pytest.mark.parametrize("variant", ["true", "planar"])
def test_urdf_validates_with_yourdfpy(variant):
    assert check_urdf_file(puma_urdf_path(variant)) == puma_urdf_path(variant)  # strict: physical inertias


def test_urdf_directory_holds_both_files():
    assert sorted(p.name for p in urdf_directory().glob("*.urdf")) == sorted(URDF_FILENAMES.values())
