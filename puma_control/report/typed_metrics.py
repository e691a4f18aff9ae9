"""Typed metrics of a study: a frozen dataclass whose fields are the study's figures of merit.

A study's metrics class derives from :class:`StudyMetrics` and is a frozen dataclass. Claims
read its fields as attributes, so a renamed field is an ``AttributeError`` (and a mypy
error), never a silently unevaluated claim. Units are in the field names (``_rad``, ``_m``,
``_mm``, ``_N``, ``_s``, ``_percent``, ``_ratio``, ``_kg``).

For the report's metric tables, ``metrics.json`` and dictionary-style reading
(``run.metrics["rms_error_joints_rad"]``), a metrics object is also a read-only mapping of
flat names to floats, built by these rules:

- a ``float`` field ``x`` is the key ``x``;
- a ``tuple[float, ...]`` field of per-joint, per-step or per-probe values has ``joint``,
  ``step`` or ``probe`` as one word of its name; element ``i`` (from 1) is the key with that
  word numbered (the last such word: ``joint_deviation_step_rad`` -> ``joint_deviation_step1_rad``): ``rms_error_joint_rad`` -> ``rms_error_joint1_rad``, ``rms_error_joint2_rad``,
  ... (an empty tuple has no keys);
- a nested metrics field ``ct`` prefixes its keys with ``ct_``; declared with
  :func:`inline` it adds no prefix.

:meth:`StudyMetrics.from_flat` inverts the flattening (metrics read back from JSON).
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Iterator, Mapping
from functools import cache
from typing import Any, TypeVar

from puma_control.errors import InvalidInputError

_INDEXED_WORDS = ("joint", "step", "probe")
_PREFIX = "prefix"

M = TypeVar("M", bound="StudyMetrics")


def inline() -> Any:
    """Declare a nested metrics field whose keys are not prefixed by the field's name."""
    return dataclasses.field(metadata={_PREFIX: ""})


def indexed_key(name: str, index: int) -> str:
    """The flat key of element ``index`` of a per-joint or per-step tuple field.

    Args:
        name: The field's name; one of its ``_``-separated words is ``joint``, ``step`` or ``probe``.
        index: Element number, from 1.

    Returns:
        ``name`` with the last such word numbered (``rms_error_joint_rad``, 2 -> ``rms_error_joint2_rad``).
    """
    words = name.split("_")
    for position in reversed(range(len(words))):
        if words[position] in _INDEXED_WORDS:
            words[position] = f"{words[position]}{index}"
            return "_".join(words)
    raise InvalidInputError(f"tuple metric {name!r} needs 'joint', 'step' or 'probe' as one word of its name")


@cache
def _field_types(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _is_metrics(kind: Any) -> bool:
    return isinstance(kind, type) and issubclass(kind, StudyMetrics)


def _is_tuple(kind: Any) -> bool:
    return typing.get_origin(kind) is tuple


@dataclasses.dataclass(frozen=True, kw_only=True)
class StudyMetrics(Mapping[str, float]):
    """Base of every study's typed metrics; a read-only mapping of flat names to floats."""

    def flat(self) -> dict[str, float]:
        """The metrics as flat ``name -> value`` pairs, in field order (see the module docs)."""
        out: dict[str, float] = {}
        types = _field_types(type(self))
        for item in dataclasses.fields(self):
            value = getattr(self, item.name)
            kind = types[item.name]
            if _is_metrics(kind):
                prefix = item.metadata.get(_PREFIX, f"{item.name}_")
                out.update({prefix + key: number for key, number in value.flat().items()})
            elif _is_tuple(kind):
                out.update({indexed_key(item.name, i): float(v) for i, v in enumerate(value, start=1)})
            else:
                out[item.name] = float(value)
        return out

    @classmethod
    def from_flat(cls: type[M], values: Mapping[str, float]) -> M:
        """Rebuild the metrics from their flat form (the inverse of :meth:`flat`).

        Args:
            values: Flat ``name -> value`` pairs, as :meth:`flat` writes them.

        Raises:
            InvalidInputError: A field's key is missing (it names the class and the key).
        """
        return _from_flat(cls, values, "")

    def __getitem__(self, key: str) -> float:
        return self.flat()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.flat())

    def __len__(self) -> int:
        return len(self.flat())


def _from_flat(cls: type[M], values: Mapping[str, float], prefix: str) -> M:
    kwargs: dict[str, Any] = {}
    types = _field_types(cls)
    for item in dataclasses.fields(cls):
        kind = types[item.name]
        if _is_metrics(kind):
            kwargs[item.name] = _from_flat(kind, values, prefix + item.metadata.get(_PREFIX, f"{item.name}_"))
            continue
        if _is_tuple(kind):
            keys: list[str] = []
            while prefix + indexed_key(item.name, len(keys) + 1) in values:
                keys.append(prefix + indexed_key(item.name, len(keys) + 1))
            kwargs[item.name] = tuple(float(values[key]) for key in keys)
            continue
        key = prefix + item.name
        if key not in values:
            raise InvalidInputError(f"{cls.__name__}: missing metric {key!r}")
        kwargs[item.name] = float(values[key])
    return cls(**kwargs)
