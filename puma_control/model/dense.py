"""Dense linear algebra on the small matrices of one control step (3 to 7 rows), through
LAPACK directly.

``numpy.linalg`` wraps each call in several microseconds of Python-level bookkeeping, more
than the factorisation of a 3x3 matrix costs; these functions call the same LAPACK routines
(``gesv``, ``gesdd``) through :mod:`scipy.linalg.lapack` and so give the same numbers as
``numpy.linalg.solve``, ``numpy.linalg.inv`` and ``numpy.linalg.svd(compute_uv=False)``.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from puma_control.errors import ModelError


def solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``matrix^-1 rhs`` by LU with partial pivoting (LAPACK ``dgesv``).

    Args:
        matrix: Square matrix, shape (n, n).
        rhs: Right-hand side, shape (n,) or (n, k).

    Raises:
        ModelError: The matrix is singular.
    """
    _, _, solution, info = lapack.dgesv(matrix, rhs)
    if info != 0:
        raise ModelError(f"singular matrix (LAPACK dgesv info {info}):\n{matrix}")
    return solution


def inverse(matrix: np.ndarray) -> np.ndarray:
    """``matrix^-1`` (LAPACK ``dgesv`` against the identity, as ``numpy.linalg.inv``).

    Args:
        matrix: Square matrix, shape (n, n).

    Raises:
        ModelError: The matrix is singular.
    """
    return solve(matrix, np.eye(matrix.shape[0]))


def singular_values(matrix: np.ndarray) -> np.ndarray:
    """Singular values in decreasing order (LAPACK ``dgesdd``), shape (min(m, n),).

    Args:
        matrix: Any matrix, shape (m, n).

    Raises:
        ModelError: The iteration did not converge.
    """
    _, values, _, info = lapack.dgesdd(matrix, compute_uv=0)
    if info != 0:
        raise ModelError(f"the singular value decomposition did not converge (LAPACK dgesdd info {info})")
    return values
