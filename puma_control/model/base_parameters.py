"""Base (identifiable) inertial parameters of a robot model, from its regressor's column space.

The joint-torque regressor ``Y(q, v, a)`` of a serial arm has ``10 * nbodies`` columns, but
only ``r`` of them are linearly independent over all states: some parameters never act (the
mass and first moment of a body that turns about a fixed vertical axis), others act only in
fixed linear combinations (a link's mass and the next link's inertia about a shared axis).
The base parameters are ``r`` linear combinations of the standard ones that the dynamics
determine uniquely,

    Y(q, v, a) pi  ==  Y_b(q, v, a) beta       for every (q, v, a),

    Y_b = Y[:, independent],     beta = pi[independent] + X pi[dependent],

with ``Y[:, dependent] == Y[:, independent] X`` at every state.

Numerically (Gautier 1990): stack the regressor at ``N`` random states into ``W`` (shape
``(N nv, 10 nbodies)``), factor ``W P = Q R`` by QR with column pivoting, read the rank ``r``
from the diagonal of ``R`` (relative threshold ``tolerance``), take the first ``r`` pivots as the
independent columns and ``X = R11^-1 R12`` as the combination matrix. A structural dependence
holds exactly at every state, so the residual ``||W[:, dependent] - W[:, independent] X||`` is at
round-off level; :func:`base_parameters` checks it and raises if the sampling was too poor to
separate the rank (then raise ``samples``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from puma_control.errors import InvalidInputError, ModelError
from puma_control.model.protocol import RobotModel
from puma_control.validation import as_vector

DEFAULT_TOLERANCE = 1e-10
"""Relative threshold on ``|R_ii| / |R_00|`` below which a pivot counts as dependent. Random
states give a gap of ten or more orders of magnitude (the PUMA: ~0.1 against ~1e-16)."""

_COMBINATION_ROUNDING = 1e-12
"""Entries of X below this (relative to the largest) are round-off of exact zeros; they are
set to zero so that ``beta`` does not pick up 1e-17 multiples of unrelated parameters."""


@dataclass(frozen=True, eq=False)
class BaseParameters:
    """A base-parameter set: which standard parameters are kept and how the others fold in.

    Attributes:
        independent: Indices of the kept columns of the regressor, ascending, shape (r,).
        dependent: Indices of the other columns, ascending, shape (n - r,).
        combination: X with ``Y[:, dependent] == Y[:, independent] @ X``, shape (r, n - r).
        size: Number of standard parameters n (``10 * nbodies``).
    """

    independent: np.ndarray
    dependent: np.ndarray
    combination: np.ndarray
    size: int

    @property
    def rank(self) -> int:
        """Number of base parameters r."""
        return int(self.independent.shape[0])

    def matrix(self) -> np.ndarray:
        """The (r, n) matrix B with ``beta = B @ pi``."""
        out = np.zeros((self.rank, self.size))
        out[np.arange(self.rank), self.independent] = 1.0
        out[:, self.dependent] = self.combination
        return out

    def from_standard(self, parameters: np.ndarray) -> np.ndarray:
        """Base parameters ``beta = pi[independent] + X pi[dependent]`` of standard ones, (r,).

        Args:
            parameters: Standard parameters ``pi`` in Pinocchio's order, shape (n,).
        """
        pi = as_vector(parameters, self.size, "parameters")
        return pi[self.independent] + self.combination @ pi[self.dependent]

    def to_standard(self, base: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """A standard parameter vector with base parameters ``base`` whose dependent entries
        are those of ``reference`` (the dynamics do not see them), shape (n,).

        Args:
            base: Base parameters ``beta``, shape (r,).
            reference: Standard parameters that supply the dependent entries, shape (n,).
        """
        beta = as_vector(base, self.rank, "base parameters")
        out = as_vector(reference, self.size, "reference parameters").copy()
        out[self.independent] = beta - self.combination @ out[self.dependent]
        return out

    def regressor(self, regressor: np.ndarray) -> np.ndarray:
        """The base regressor ``Y[:, independent]`` of a standard one, shape (nv, r).

        Args:
            regressor: Standard joint-torque regressor ``Y(q, v, a)``, shape (nv, n).
        """
        return regressor[:, self.independent]


def _sample_states(model: RobotModel, rng: np.random.Generator, speed: float, acceleration: float):
    low = np.maximum(model.lower_position_limit, -np.pi)
    high = np.minimum(model.upper_position_limit, np.pi)
    q = rng.uniform(low, high)
    v = rng.uniform(-speed, speed, model.nv)
    a = rng.uniform(-acceleration, acceleration, model.nv)
    return q, v, a


def base_parameters(
    model: RobotModel,
    *,
    samples: int | None = None,
    seed: int = 0,
    tolerance: float = DEFAULT_TOLERANCE,
) -> BaseParameters:
    """Find the base parameters of ``model`` by QR with column pivoting over sampled states.

    Only the model's kinematics matter (the regressor does not depend on the inertial
    parameters), so every variant of the same arm (true COM, planar COM, with a payload) has
    the same base-parameter set.

    Args:
        model: Robot model with a :meth:`~puma_control.model.protocol.RobotModel.regressor`.
        samples: Number of random states (default: enough for four times as many rows as
            columns, at least 30). Positions are uniform within the joint limits (clipped to
            ``[-pi, pi]``), velocities in ``[-2, 2]`` [rad/s], accelerations in ``[-5, 5]``
            [rad/s^2].
        seed: Seed of ``numpy.random.default_rng``.
        tolerance: Relative rank threshold on the diagonal of R.

    Raises:
        InvalidInputError: ``samples`` or ``tolerance`` out of range.
        ModelError: The regressor is zero, or the dependent columns are not exact
            combinations of the independent ones over the samples (too few samples).
    """
    if not 0.0 < tolerance < 1.0:
        raise InvalidInputError(f"tolerance must be in (0, 1), got {tolerance}")
    rng = np.random.default_rng(seed)
    first = model.regressor(*_sample_states(model, rng, 2.0, 5.0))
    nv, size = first.shape
    count = max(30, int(np.ceil(4 * size / nv))) if samples is None else int(samples)
    if count * nv < size:
        raise InvalidInputError(f"samples must give at least as many rows as parameters: {count} x {nv} < {size}")
    stacked = np.vstack([first] + [model.regressor(*_sample_states(model, rng, 2.0, 5.0)) for _ in range(count - 1)])
    _, r_factor, pivots = scipy.linalg.qr(stacked, mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(r_factor))
    if diagonal[0] == 0.0:
        raise ModelError(f"the regressor of {getattr(model, 'name', 'the model')} is zero at every sampled state")
    rank = int(np.count_nonzero(diagonal > tolerance * diagonal[0]))
    combination = scipy.linalg.solve_triangular(r_factor[:rank, :rank], r_factor[:rank, rank:])
    # Report the indices in ascending order (rows and columns of X follow).
    rows, columns = np.argsort(pivots[:rank]), np.argsort(pivots[rank:])
    independent, dependent = pivots[:rank][rows], pivots[rank:][columns]
    combination = combination[rows][:, columns]
    scale = max(1.0, float(np.abs(combination).max(initial=0.0)))
    combination[np.abs(combination) < _COMBINATION_ROUNDING * scale] = 0.0
    residual = stacked[:, dependent] - stacked[:, independent] @ combination
    limit = 1e-8 * float(np.abs(stacked).max())
    if residual.size and float(np.abs(residual).max()) > limit:
        raise ModelError(
            f"the dependent regressor columns are not exact combinations of the independent ones "
            f"(residual {float(np.abs(residual).max()):.3g} > {limit:.3g}); sample more states"
        )
    return BaseParameters(independent=independent, dependent=dependent, combination=combination, size=size)
