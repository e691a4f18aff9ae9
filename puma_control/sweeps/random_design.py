"""Seeded random sweep designs: per-parameter distributions (:class:`Uniform`,
:class:`LogUniform`, :class:`IntegerRange`, :class:`Choice`) and :class:`RandomDesign`, which
draws its points from them (points, seeds and ids as in :mod:`puma_control.sweeps.design`).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.sweeps.design import Point, Value, check_parameter_names, check_seed, plain_value, point_seed


class Distribution(ABC):
    """A parameter's distribution: :meth:`draw` gives seeded samples."""

    def draw(self, rng: np.random.Generator, size: int) -> list[Value]:
        """``size`` samples, as plain Python values.

        Args:
            rng: Generator to draw from.
            size: Number of samples.
        """
        return self._sample(rng, size)

    @abstractmethod
    def _sample(self, rng: np.random.Generator, size: int) -> list[Value]:
        """``size`` samples (the distribution's own law)."""


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform distribution on ``[low, high]`` (in the parameter's unit).

    Attributes:
        low: Lower end.
        high: Upper end, > low.
    """

    low: float
    high: float

    def _sample(self, rng: np.random.Generator, size: int) -> list[Value]:
        return rng.uniform(self.low, self.high, size).tolist()


@dataclass(frozen=True)
class LogUniform(Distribution):
    """Log-uniform distribution on ``[low, high]``, both > 0 (for gains spanning decades).

    Attributes:
        low: Lower end, > 0.
        high: Upper end, > low.
    """

    low: float
    high: float

    def _sample(self, rng: np.random.Generator, size: int) -> list[Value]:
        return np.exp(rng.uniform(math.log(self.low), math.log(self.high), size)).tolist()


@dataclass(frozen=True)
class IntegerRange(Distribution):
    """Uniform integers in ``[low, high]`` (both included).

    Attributes:
        low: Smallest value.
        high: Largest value, >= low.
    """

    low: int
    high: int

    def _sample(self, rng: np.random.Generator, size: int) -> list[Value]:
        return [int(v) for v in rng.integers(self.low, self.high, size, endpoint=True)]


@dataclass(frozen=True)
class Choice(Distribution):
    """Uniform choice among ``options`` (numbers or strings).

    Attributes:
        options: The values to choose from, non-empty.
    """

    options: tuple[Value, ...]

    def _sample(self, rng: np.random.Generator, size: int) -> list[Value]:
        return [self.options[int(i)] for i in rng.integers(0, len(self.options), size)]


def check_distribution(name: str, dist: object) -> None:
    """Refuse an object that is not a valid distribution of this module.

    Args:
        name: The parameter's name, for error messages.
        dist: The distribution given.
    """
    if isinstance(dist, (Uniform, LogUniform)):
        if not (math.isfinite(dist.low) and math.isfinite(dist.high) and dist.low < dist.high):
            raise InvalidInputError(f"parameter {name!r}: need finite low < high, got {dist}")
        if isinstance(dist, LogUniform) and dist.low <= 0:
            raise InvalidInputError(f"parameter {name!r}: a log-uniform range needs low > 0, got {dist}")
    elif isinstance(dist, IntegerRange):
        if dist.low > dist.high:
            raise InvalidInputError(f"parameter {name!r}: need low <= high, got {dist}")
    elif isinstance(dist, Choice):
        if not dist.options:
            raise InvalidInputError(f"parameter {name!r}: a choice needs at least one option")
    else:
        raise InvalidInputError(
            f"parameter {name!r}: {dist!r} is not a distribution; use Uniform, LogUniform, IntegerRange or Choice"
        )


class RandomDesign:
    """``samples`` seeded random points; each parameter drawn independently from its
    distribution, each point from its own generator (see :meth:`points`).

    Args:
        distributions: Parameter name -> distribution.
        samples: Number of points, >= 1.
        seed: Seed of the draws and of the points' seeds.
        fixed: Extra parameters with one value for every point (for example a control
            period), name -> value.
    """

    def __init__(
        self,
        distributions: Mapping[str, Distribution],
        samples: int,
        *,
        seed: int = 0,
        fixed: Mapping[str, Value] | None = None,
    ) -> None:
        names = [*distributions, *(fixed or {})]
        check_parameter_names(names)
        if len(set(names)) != len(names):
            raise InvalidInputError(f"a parameter is both drawn and fixed: {names}")
        for name, dist in distributions.items():
            check_distribution(name, dist)
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise InvalidInputError(f"samples must be an integer >= 1, got {samples!r}")
        self._distributions = dict(distributions)
        self._fixed = {name: plain_value(value, name) for name, value in (fixed or {}).items()}
        self.samples = int(samples)
        self.seed = check_seed(seed)

    @property
    def parameters(self) -> tuple[str, ...]:
        """The parameter names, drawn ones first, in column order."""
        return (*self._distributions, *self._fixed)

    def points(self) -> list[Point]:
        """The ``samples`` points; the same seed always gives the same points, and point
        ``i`` does not depend on ``samples`` (each point draws from its own generator,
        ``SeedSequence(seed, spawn_key=(i, 1))``), so a larger design extends a smaller one."""
        points = []
        for index in range(self.samples):
            rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(index, 1)))
            drawn = {name: dist.draw(rng, 1)[0] for name, dist in self._distributions.items()}
            points.append(Point.make(index, {**drawn, **self._fixed}, point_seed(self.seed, index)))
        return points

    def describe(self) -> dict[str, Any]:
        """``{"kind": "random", "seed": ..., "samples": ..., "distributions": {...}, "fixed": {...}}``."""
        return {
            "kind": "random",
            "seed": self.seed,
            "samples": self.samples,
            "distributions": {
                name: {
                    "type": type(dist).__name__,
                    **{k: list(v) if isinstance(v, tuple) else v for k, v in vars(dist).items()},
                }
                for name, dist in self._distributions.items()
            },
            "fixed": dict(self._fixed),
        }
