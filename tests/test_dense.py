"""The direct LAPACK calls of one control step give numpy.linalg's numbers."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.errors import ModelError
from puma_control.model.dense import inverse, singular_values, solve


def test_direct_lapack_calls_give_numpy_linalg_numbers():
    rng = np.random.default_rng(4)
    matrix = rng.normal(size=(4, 4)) + 4.0 * np.eye(4)
    rhs = rng.normal(size=(4, 3))
    np.testing.assert_array_equal(solve(matrix, rhs), np.linalg.solve(matrix, rhs))
    np.testing.assert_array_equal(inverse(matrix), np.linalg.inv(matrix))
    np.testing.assert_allclose(singular_values(rhs.T), np.linalg.svd(rhs.T, compute_uv=False), rtol=1e-14)
    with pytest.raises(ModelError, match="singular"):
        solve(np.zeros((3, 3)), np.ones(3))
