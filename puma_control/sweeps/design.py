"""Sweep designs: which points of a named parameter space to evaluate.

A design is an ordered, finite list of :class:`Point` s. Each point has

- ``index``: its position in the design (the row order of the table);
- ``values``: parameter name -> value (float, int, bool or str);
- ``seed``: an integer seed for whatever randomness the evaluation needs (a perturbed plant,
  sensor noise), derived from the design's seed and the index with
  ``numpy.random.SeedSequence``, so it does not depend on where or in which order the point
  runs;
- ``id``: a short hash of ``values`` and ``seed``, the key of the resume checkpoint.

:class:`Grid` is the Cartesian product of value lists; :class:`~puma_control.sweeps.random_design.RandomDesign`
(in :mod:`puma_control.sweeps.random_design`) draws seeded samples from per-parameter
distributions.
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
        clean = {name: plain_value(value, name) for name, value in values.items()}
        return cls(index=index, values=clean, seed=int(seed), id=point_id(clean, seed))


def plain_value(value: object, name: str) -> Value:
    """``value`` as a plain Python scalar that survives CSV and JSON unchanged.

    Args:
        value: A parameter value (Python or NumPy scalar, or a string).
        name: The parameter's name, for error messages.
    """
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


def check_parameter_names(names: Sequence[str]) -> None:
    """Refuse parameter names that are not Python identifiers (they name table columns).

    Args:
        names: The parameter names.
    """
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
        check_parameter_names(list(axes))
        self._axes: dict[str, list[Value]] = {}
        for name, values in axes.items():
            listed = [plain_value(v, name) for v in np.atleast_1d(np.asarray(values, dtype=object)).tolist()]
            if not listed:
                raise InvalidInputError(f"grid axis {name!r} has no values; give at least one")
            self._axes[name] = listed
        self.seed = check_seed(seed)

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


def check_seed(seed: object) -> int:
    """``seed`` as an ``int`` >= 0 (a design's seed).

    Args:
        seed: The seed given.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or int(seed) < 0:
        raise InvalidInputError(f"seed must be an integer >= 0, got {seed!r}")
    return int(seed)
