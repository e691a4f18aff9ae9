"""Derived models: payload, perturbed parameters, other parameters, URDF output."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import PinocchioModel, load_puma
from puma_control.errors import InvalidInputError, UnsupportedOperationError

TOL = 1e-10


def test_point_payload_adds_its_gravity_and_inertia_through_the_flange_jacobian():
    """A point mass m at the flange: dg = -J^T m g_vec and dH = m J^T J (linear rows)."""
    base = load_puma("true")
    payload = base.with_payload(2.0)
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = rng.uniform(-2, 2, 3)
        linear = base.frame_jacobian(q)[:3]
        np.testing.assert_allclose(
            payload.gravity(q) - base.gravity(q), -linear.T @ (2.0 * base.gravity_vector), atol=TOL
        )
        np.testing.assert_allclose(payload.mass_matrix(q) - base.mass_matrix(q), 2.0 * linear.T @ linear, atol=TOL)
    assert payload.metadata["payload"]["mass"] == 2.0
    assert payload.body_masses.sum() == pytest.approx(base.body_masses.sum() + 2.0)


def test_payload_on_full_arm_then_locked_equals_payload_on_locked_arm(tmp_path):
    full = load_puma("true", "free").with_payload(1.5, com=[0.0, 0.0, 0.05])
    path = full.write_urdf(tmp_path / "payload.urdf")
    locked_after = PinocchioModel.from_urdf(path, locked_joints={"joint4": 0.0, "joint5": 0.0, "joint6": 0.0})
    locked_before = load_puma("true").with_payload(1.5, com=[0.0, 0.0, 0.05])
    rng = np.random.default_rng(8)
    for _ in range(5):
        q, v, a = rng.uniform(-2, 2, (3, 3))
        np.testing.assert_allclose(
            locked_after.inverse_dynamics(q, v, a), locked_before.inverse_dynamics(q, v, a), atol=TOL
        )


@pytest.mark.parametrize("variant", ["true", "planar"])
def test_write_urdf_round_trip_keeps_the_dynamics(tmp_path, variant):
    model = load_puma(variant, "free").perturbed(0.3, seed=3)
    reloaded = PinocchioModel.from_urdf(model.write_urdf(tmp_path / "perturbed.urdf"))
    np.testing.assert_allclose(reloaded.parameters(), model.parameters(), atol=1e-12)


def test_write_urdf_refuses_a_reduced_model(tmp_path):
    with pytest.raises(UnsupportedOperationError, match="locked joints"):
        load_puma("true").write_urdf(tmp_path / "x.urdf")


def test_perturbed_factors_are_bounded_seeded_and_keep_the_coms():
    base = load_puma("true", "free")
    one, same, other = base.perturbed(0.2, seed=7), base.perturbed(0.2, seed=7), base.perturbed(0.2, seed=8)
    np.testing.assert_array_equal(one.parameters(), same.parameters())
    assert not np.array_equal(one.parameters(), other.parameters())
    factors = one.metadata["perturbation"]
    for key in ("mass_factors", "inertia_factors"):
        assert all(0.8 <= f <= 1.2 for f in factors[key])
    for body, (b, p) in enumerate(
        zip(base.pinocchio_model.inertias[1:], one.pinocchio_model.inertias[1:], strict=False)
    ):
        assert p.mass == pytest.approx(b.mass * factors["mass_factors"][body], rel=1e-14)
        np.testing.assert_allclose(
            np.array(p.inertia), np.array(b.inertia) * factors["inertia_factors"][body], rtol=1e-14
        )
        if b.mass > 0:
            np.testing.assert_allclose(p.lever, b.lever, atol=1e-15)
    with pytest.raises(InvalidInputError):
        base.perturbed(1.0, seed=0)
