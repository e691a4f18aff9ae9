"""Position inverse kinematics along a path (``model/kinematics.py``): the lean Newton loop
and the held-point skipping give the numbers of the straightforward per-point loop it
replaced, written out here, on seeded random paths; the force studies' cached desired joint
path equals a fresh one."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.errors import InvalidInputError, ModelError, UnknownNameError
from puma_control.model.kinematics import joint_path, position_inverse_kinematics
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.studies.force_control import FORCE_START_CONFIGURATION, desired_joint_path

POINTS = 120
"""Points of each random path."""


def _reference_ik(model, target, q, frame=None, tolerance=1e-10, max_iterations=100):
    """The per-point loop before the speed work, through the checked model methods."""
    q = np.array(q, dtype=np.float64)
    for _ in range(max_iterations):
        error = target - model.frame_position(q, frame)
        if float(np.linalg.norm(error)) <= tolerance:
            return q
        jacobian = model.frame_jacobian(q, frame)[:3]
        q = q + jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + 1e-6 * np.eye(3), error)
    raise ModelError("no convergence")


def _reference_path(model, path, q, frame=None):
    out, previous = np.empty((len(path), model.nq)), None
    for k, point in enumerate(path):
        if previous is None or not np.array_equal(point, previous):
            q = _reference_ik(model, point, q, frame)
        out[k] = q
        previous = point
    return out


def _random_path(model, seed):
    """A wandering path through reachable points, with runs of held points."""
    rng = np.random.default_rng(seed)
    q = FORCE_START_CONFIGURATION + np.cumsum(rng.normal(0.0, 0.01, (POINTS, 3)), axis=0)
    held = rng.random(POINTS) < 0.4
    for k in np.flatnonzero(held[1:]) + 1:
        q[k] = q[k - 1]
    return np.array([model.frame_position(row) for row in q])


class _Shifted(PinocchioModel):
    """A backend subclass with its own kinematics: the path must use its methods."""

    def frame_position(self, q, frame=None):
        return super().frame_position(q, frame) + np.array([0.01, 0.0, 0.0])


@pytest.mark.parametrize("variant", ["planar", "true"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_path_equals_the_per_point_loop(variant, seed):
    model = load_puma(variant)
    path = _random_path(model, seed)
    start = FORCE_START_CONFIGURATION + 0.02
    assert np.array_equal(joint_path(model, path, start), _reference_path(model, path, start))


def test_single_point_and_another_frame_equal_the_per_point_loop():
    model = load_puma("planar")
    rng = np.random.default_rng(3)
    frame = model.frame_names[-2]
    for _ in range(20):
        q = FORCE_START_CONFIGURATION + rng.normal(0.0, 0.2, 3)
        target = model.frame_position(q + rng.normal(0.0, 0.05, 3))
        assert np.array_equal(position_inverse_kinematics(model, target, q), _reference_ik(model, target, q))
        near = model.frame_position(q + 0.01, frame)
        assert np.array_equal(position_inverse_kinematics(model, near, q, frame), _reference_ik(model, near, q, frame))


def test_a_subclass_goes_through_its_own_kinematics():
    base = load_puma("planar")
    shifted = _Shifted(base.pinocchio_model, ee_frame=base.ee_frame)
    path = _random_path(base, 4)
    found = joint_path(shifted, path, FORCE_START_CONFIGURATION)
    assert np.array_equal(found, _reference_path(shifted, path, FORCE_START_CONFIGURATION))
    assert not np.allclose(found, joint_path(base, path, FORCE_START_CONFIGURATION))


def test_an_empty_path_has_no_joint_positions():
    assert joint_path(load_puma("planar"), np.zeros((0, 3)), FORCE_START_CONFIGURATION).shape == (0, 3)


def test_bad_paths_and_frames_are_refused_before_the_work():
    model = load_puma("planar")
    path = _random_path(model, 5)
    path[7, 1] = np.nan
    with pytest.raises(InvalidInputError, match="NaN"):
        joint_path(model, path, FORCE_START_CONFIGURATION)
    with pytest.raises(InvalidInputError):
        joint_path(model, path[:, :2], FORCE_START_CONFIGURATION)
    with pytest.raises(UnknownNameError):
        joint_path(model, path[:3], FORCE_START_CONFIGURATION, "no_such_frame")
    with pytest.raises(ModelError, match="did not reach"):
        position_inverse_kinematics(model, [5.0, 0.0, 0.0], FORCE_START_CONFIGURATION)


def test_the_cached_desired_joint_path_equals_a_fresh_one_and_is_a_copy():
    model = load_puma("planar")
    path = _random_path(model, 6)
    run = SimpleNamespace(telemetry={"p_desired": path})
    first = desired_joint_path(run, FORCE_START_CONFIGURATION)
    assert np.array_equal(first, _reference_path(model, path, FORCE_START_CONFIGURATION))
    first[:] = 0.0  # a caller's change must not reach the next caller
    again = desired_joint_path(SimpleNamespace(telemetry={"p_desired": path.copy()}), FORCE_START_CONFIGURATION)
    assert np.array_equal(again, _reference_path(model, path, FORCE_START_CONFIGURATION))
    moved = desired_joint_path(run, FORCE_START_CONFIGURATION + 0.01)  # another start: another entry
    assert np.array_equal(moved, _reference_path(model, path, FORCE_START_CONFIGURATION + 0.01))
