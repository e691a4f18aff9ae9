"""Sweep designs: which points of a named parameter space to evaluate.

A design is an ordered, finite list of :class:`Point` s. Each point has

- ``index``: its position in the design (the row order of the table);
- ``values``: parameter name -> value (float, int, bool or str);
- ``seed``: an integer seed for whatever randomness the evaluation needs (a perturbed plant,
  sensor noise), derived from the design's seed and the index with
  ``numpy.random.SeedSequence``, so it does not depend on where or in which order the point
  runs;
- ``id``: a short hash of ``values`` and ``seed``, the key of the resume checkpoint.

:class:`Grid` is the Cartesian product of value lists; :class:`RandomDesign` draws seeded
samples from per-parameter distributions (:class:`Uniform`, :class:`LogUniform`,
:class:`IntegerRange`, :class:`Choice`).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from puma_control.errors import InvalidInputError

Value = float | int | bool | str
"""A parameter value: what a CSV cell and a JSON scalar can both hold exactly."""


def point_seed(design_seed: int, index: int) -> int:
    """The seed of point ``index`` of a design seeded with ``design_seed``: the first 32-bit
    word of ``SeedSequence(design_seed, spawn_key=(index,))``.

    Args:
        design_seed: The design's seed, >= 0.
        index: The point's position in the design, >= 0.
    """
    return int(np.random.SeedSequence(design_seed, spawn_key=(index,)).generate_state(1)[0])


def point_id(values: Mapping[str, Value], seed: int) -> str:
    """A 16-hex-digit hash of a point's values and seed (order of the names does not matter).

    Args:
        values: Parameter name -> value.
        seed: The point's seed.
    """
    text = json.dumps({"values": dict(sorted(values.items())), "seed": int(seed)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Point:
    """One point of a design.

    Attributes:
        index: Position in the design (row order of the table), >= 0.
        values: Parameter name -> value.
        seed: Seed for the evaluation's randomness.
        id: Hash of ``values`` and ``seed`` (:func:`point_id`), the checkpoint key.
    """

    index: int
    values: dict[str, Value]
    seed: int
    id: str

    @classmethod
    def make(cls, index: int, values: Mapping[str, Value], seed: int) -> Point:
        """A point with its id computed from ``values`` and ``seed``.

        Args:
            index: Position in the design.
            values: Parameter name -> value.
            seed: The point's seed.
        """
        clean = {name: _plain(value, name) for name, value in values.items()}
        return cls(index=index, values=clean, seed=int(seed), id=point_id(clean, seed))


def _plain(value: object, name: str) -> Value:
    """``value`` as a plain Python scalar that survives CSV and JSON unchanged."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            raise InvalidInputError(f"parameter {name!r} has a non-finite value {number}; give finite values")
        return number
    if isinstance(value, str):
        return value
    raise InvalidInputError(
        f"parameter {name!r} has value {value!r} of type {type(value).__name__}; use numbers or strings"
    )


def _check_names(names: Sequence[str]) -> None:
    for name in names:
        if not isinstance(name, str) or not name.isidentifier():
            raise InvalidInputError(f"parameter names must be Python identifiers, got {name!r}")


class Design(Protocol):
    """Anything that lists the points of a sweep."""

    @property
    def parameters(self) -> tuple[str, ...]:
        """The parameter names, in column order."""
        ...

    def points(self) -> list[Point]:
        """The points, in table order."""
        ...

    def describe(self) -> dict[str, Any]:
        """A JSON-compatible description (for the table's metadata)."""
        ...


class Grid:
    """The Cartesian product of value lists; the last parameter varies fastest.

    Args:
        axes: Parameter name -> the values it takes (a non-empty sequence of numbers or
            strings), in the given order.
        seed: Design seed from which each point's seed is derived (:func:`point_seed`).
    """

    def __init__(self, axes: Mapping[str, Sequence[Value]], *, seed: int = 0) -> None:
        if not axes:
            raise InvalidInputError("a grid needs at least one parameter axis")
        _check_names(list(axes))
        self._axes: dict[str, list[Value]] = {}
        for name, values in axes.items():
            listed = [_plain(v, name) for v in np.atleast_1d(np.asarray(values, dtype=object)).tolist()]
            if not listed:
                raise InvalidInputError(f"grid axis {name!r} has no values; give at least one")
            self._axes[name] = listed
        self.seed = _seed(seed)

    @property
    def parameters(self) -> tuple[str, ...]:
        """The parameter names, in column order."""
        return tuple(self._axes)

    @property
    def axes(self) -> dict[str, list[Value]]:
        """Parameter name -> its values (a copy)."""
        return {name: list(values) for name, values in self._axes.items()}

    def points(self) -> list[Point]:
        """Every combination, the last axis varying fastest."""
        names = list(self._axes)
        combos = itertools.product(*(self._axes[name] for name in names))
        return [
            Point.make(index, dict(zip(names, combo, strict=True)), point_seed(self.seed, index))
            for index, combo in enumerate(combos)
        ]

    def describe(self) -> dict[str, Any]:
        """``{"kind": "grid", "seed": ..., "axes": {...}}``."""
        return {"kind": "grid", "seed": self.seed, "axes": self.axes}


def _seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or int(seed) < 0:
        raise InvalidInputError(f"seed must be an integer >= 0, got {seed!r}")
    return int(seed)


@dataclass(frozen=True)
class Uniform:
    """Uniform distribution on ``[low, high]`` (in the parameter's unit).

    Attributes:
        low: Lower end.
        high: Upper end, > low.
    """

    low: float
    high: float

    def draw(self, rng: np.random.Generator, size: int) -> list[Value]:
        """``size`` samples.

        Args:
            rng: Generator to draw from.
            size: Number of samples.
        """
        return rng.uniform(self.low, self.high, size).tolist()


@dataclass(frozen=True)
class LogUniform:
    """Log-uniform distribution on ``[low, high]``, both > 0 (for gains spanning decades).

    Attributes:
        low: Lower end, > 0.
        high: Upper end, > low.
    """

    low: float
    high: float

    def draw(self, rng: np.random.Generator, size: int) -> list[Value]:
        """``size`` samples.

        Args:
            rng: Generator to draw from.
            size: Number of samples.
        """
        return np.exp(rng.uniform(math.log(self.low), math.log(self.high), size)).tolist()


@dataclass(frozen=True)
class IntegerRange:
    """Uniform integers in ``[low, high]`` (both included).

    Attributes:
        low: Smallest value.
        high: Largest value, >= low.
    """

    low: int
    high: int

    def draw(self, rng: np.random.Generator, size: int) -> list[Value]:
        """``size`` samples.

        Args:
            rng: Generator to draw from.
            size: Number of samples.
        """
        return [int(v) for v in rng.integers(self.low, self.high, size, endpoint=True)]


@dataclass(frozen=True)
class Choice:
    """Uniform choice among ``options`` (numbers or strings).

    Attributes:
        options: The values to choose from, non-empty.
    """

    options: tuple[Value, ...]

    def draw(self, rng: np.random.Generator, size: int) -> list[Value]:
        """``size`` samples.

        Args:
            rng: Generator to draw from.
            size: Number of samples.
        """
        return [self.options[int(i)] for i in rng.integers(0, len(self.options), size)]


Distribution = Uniform | LogUniform | IntegerRange | Choice


def _check_distribution(name: str, dist: object) -> None:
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
        _check_names(names)
        if len(set(names)) != len(names):
            raise InvalidInputError(f"a parameter is both drawn and fixed: {names}")
        for name, dist in distributions.items():
            _check_distribution(name, dist)
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise InvalidInputError(f"samples must be an integer >= 1, got {samples!r}")
        self._distributions = dict(distributions)
        self._fixed = {name: _plain(value, name) for name, value in (fixed or {}).items()}
        self.samples = int(samples)
        self.seed = _seed(seed)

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
