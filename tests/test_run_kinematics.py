"""Per-sample quantities of a whole run in one call (``model/run_kinematics.py``, the bound's
``matrices`` and ``values``, the constant bound's grid, the robust studies' disturbance peak)
give the numbers of the per-sample methods they replace, on seeded random states."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.errors import InvalidInputError, UnknownNameError
from puma_control.model.disturbance_bound import EndEffectorForceBound, bound_on_grid, maximum_bound
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.protocol import frame_pose_and_jacobian
from puma_control.model.run_kinematics import frame_positions, frame_rotations_and_jacobians, mass_matrices
from puma_control.report.setups import desired_ee_path
from puma_control.report.studies.robust import disturbance_peak

SAMPLES = 200
"""Random states per check."""
SOLVE_RTOL = 1e-13
"""Relative tolerance where a batched LAPACK solve replaces the per-sample one (round-off of a
3x3 or 6x6 factorisation; the same calls agree exactly)."""
WRENCH_RTOL = 1e-13
"""A wrench box's row sums, whose order may differ from BLAS's per-sample dot product."""

MODELS = {
    "true": lambda: load_puma("true"),
    "planar": lambda: load_puma("planar"),
    "6-DOF": lambda: load_puma("true", wrist="free"),
    "payload": lambda: load_puma("true").with_payload(2.0, (0.0, 0.0, 0.05)),
}


@pytest.fixture(scope="module", params=sorted(MODELS))
def model(request):
    return MODELS[request.param]()


def _states(model, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(model.lower_position_limit, model.upper_position_limit, (SAMPLES, model.nq))


def test_positions_and_mass_matrices_equal_the_per_sample_methods(model):
    q = _states(model)
    assert np.array_equal(frame_positions(model, q), np.array([model.frame_position(row) for row in q]))
    assert np.array_equal(mass_matrices(model, q), np.array([model.mass_matrix(row) for row in q]))
    assert np.array_equal(desired_ee_path(model, q), np.array([model.frame_position(row) for row in q]))
    frame = model.frame_names[-2]
    assert np.array_equal(frame_positions(model, q, frame), np.array([model.frame_position(row, frame) for row in q]))


def test_rotations_and_jacobians_equal_the_fused_per_sample_call(model):
    q = _states(model, seed=1)
    rotations, jacobians = frame_rotations_and_jacobians(model, q)
    for k, row in enumerate(q):
        pose, jacobian = frame_pose_and_jacobian(model, row)
        assert np.array_equal(rotations[k], pose[:3, :3])
        assert np.array_equal(jacobians[k], jacobian)


def test_the_model_is_left_as_it_was():
    """The batch works on a workspace of its own: the model's last result stays valid."""
    model = load_puma("planar")
    q = np.array([0.3, 0.8, -2.4])
    before = model.frame_position(q)
    frame_rotations_and_jacobians(model, _states(model))
    assert np.array_equal(model.frame_pose(q)[:3, 3], before)


class _Heavier(PinocchioModel):
    """A backend subclass with its own numbers: the batch must use its methods."""

    def mass_matrix(self, q):
        return 2.0 * super().mass_matrix(q)

    def frame_position(self, q, frame=None):
        return super().frame_position(q, frame) + 1.0


def test_a_subclass_goes_through_its_own_methods():
    base = load_puma("planar")
    heavier = _Heavier(base.pinocchio_model, ee_frame=base.ee_frame)
    q = _states(base, seed=2)
    np.testing.assert_array_equal(mass_matrices(heavier, q), 2.0 * mass_matrices(base, q))
    np.testing.assert_array_equal(frame_positions(heavier, q), frame_positions(base, q) + 1.0)
    bound = EndEffectorForceBound(heavier, 200.0)
    np.testing.assert_allclose(bound.matrices(q), 0.5 * EndEffectorForceBound(base, 200.0).matrices(q), rtol=SOLVE_RTOL)


@pytest.mark.parametrize(
    "bad, error",
    [
        (np.zeros((4, 2)), InvalidInputError),
        (np.zeros(3), InvalidInputError),
        (np.array([[0.0, np.nan, 0.0]]), InvalidInputError),
    ],
)
def test_bad_samples_are_refused_before_any_work(bad, error):
    model = load_puma("planar")
    for function in (frame_positions, mass_matrices, frame_rotations_and_jacobians):
        with pytest.raises(error):
            function(model, bad)


def test_an_unknown_frame_names_the_known_ones():
    with pytest.raises(UnknownNameError, match="ee"):
        frame_positions(load_puma("planar"), np.zeros((2, 3)), "no_such_frame")


@pytest.mark.parametrize("axes", ["ee", "world"])
@pytest.mark.parametrize("d_max", [200.0, (150.0, 250.0, 50.0), (10.0, 20.0, 30.0, 1.0, 2.0, 3.0)])
def test_bound_matrices_and_values_equal_the_per_sample_ones(model, axes, d_max):
    bound = EndEffectorForceBound(model, d_max, axes=axes)
    q = _states(model, seed=3)
    np.testing.assert_allclose(bound.matrices(q), np.array([bound.matrix(row) for row in q]), rtol=SOLVE_RTOL, atol=0)
    per_sample = np.array([bound(row) for row in q])
    if len(bound.d_max) == 3 and model.nv == 3:
        assert np.array_equal(bound.values(q), per_sample)  # what the studies' constant bound needs
    np.testing.assert_allclose(bound.values(q), per_sample, rtol=WRENCH_RTOL, atol=0)


def test_grid_and_maximum_use_the_bound_at_each_point():
    bound = EndEffectorForceBound(load_puma("planar"), 200.0)
    grid = bound_on_grid(bound, (1, 2), points=7, q_fixed=np.array([0.4, 0.0, 0.0]))
    for i, qa in enumerate(grid.axis_a):
        for k, qb in enumerate(grid.axis_b):
            assert np.array_equal(grid.values[i, k], bound(np.array([0.4, qa, qb])))
    found = maximum_bound(bound, points=9)
    low, high = bound.model.lower_position_limit[1:], bound.model.upper_position_limit[1:]
    mesh = np.stack(np.meshgrid(np.linspace(low[0], high[0], 9), np.linspace(low[1], high[1], 9), indexing="ij"), -1)
    per_point = np.array([bound(np.array([0.0, *point])) for point in mesh.reshape(-1, 2)])
    assert np.array_equal(found.grid_values, per_point.max(axis=0))
    for j in range(3):
        np.testing.assert_allclose(bound(found.maximisers[j])[j], found.values[j], rtol=1e-14)


def test_disturbance_peak_is_the_largest_per_sample_effect():
    plant = load_puma("true")
    q = _states(plant, seed=4)
    result = SimpleNamespace(q=q)  # the peak reads only the run's joint positions
    effect, force = EndEffectorForceBound(plant, 1.0), np.full(3, 150.0)
    expected = np.max(np.abs([effect.matrix(row) @ force for row in q]), axis=0)
    np.testing.assert_allclose(disturbance_peak(result, plant, 150.0), expected, rtol=SOLVE_RTOL, atol=0)
