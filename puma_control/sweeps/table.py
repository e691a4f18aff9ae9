"""The result table of a sweep: one row per point, written as CSV with a JSON sidecar.

Columns, in order: ``index``, ``point_id``, ``seed``, the parameters, ``status`` (``ok``,
``diverged`` for a :class:`~puma_control.errors.SimulationDivergedError`, ``error`` for any
other package error), ``message`` (the error's text, empty when ``ok``) and the metrics in
sorted order (empty cells where a row has no value). Floats are written with ``repr`` so that
reading the CSV back gives the same bits. The sidecar ``<stem>.json`` holds the parameter
types, the design, the evaluation's name, the backend and the wall time.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.sweeps.design import Point, Value

STATUSES = ("ok", "diverged", "error")
"""What a row's ``status`` can be."""

_TYPES: dict[str, Callable[[str], Value]] = {
    "float": float,
    "int": int,
    "bool": lambda text: text == "True",
    "str": str,
}


@dataclass(frozen=True)
class Row:
    """The outcome of one point.

    Attributes:
        point: The point evaluated.
        status: ``"ok"``, ``"diverged"`` or ``"error"``.
        metrics: Metric name -> value (units in the name); empty unless ``ok`` (a diverged run
            may carry ``diverged_at_s``).
        message: The error message, empty when ``ok``.
        wall_time: Wall time of the evaluation, in [s] (kept in the checkpoint, not in the
            table, so that tables from different machines compare equal).
    """

    point: Point
    status: str
    metrics: dict[str, float] = field(default_factory=dict)
    message: str = ""
    wall_time: float = float("nan")

    def to_json(self) -> dict[str, Any]:
        """A JSON-compatible dict (non-finite floats as the strings ``"nan"``, ``"inf"``)."""
        return {
            "id": self.point.id,
            "index": self.point.index,
            "seed": self.point.seed,
            "values": self.point.values,
            "status": self.status,
            "message": self.message,
            "metrics": {k: _encode(v) for k, v in self.metrics.items()},
            "wall_time_s": _encode(self.wall_time),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Row:
        """The row that :meth:`to_json` wrote.

        Args:
            data: A dict from :meth:`to_json`.
        """
        point = Point(index=int(data["index"]), values=dict(data["values"]), seed=int(data["seed"]), id=str(data["id"]))
        return cls(
            point=point,
            status=str(data["status"]),
            metrics={k: float(v) for k, v in data["metrics"].items()},
            message=str(data["message"]),
            wall_time=float(data["wall_time_s"]),
        )


def _encode(value: float) -> float | str:
    number = float(value)
    return number if math.isfinite(number) else repr(number)


def _cell(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


class SweepTable:
    """Rows of a sweep in design order, with the metadata that describes them.

    Args:
        parameters: Parameter names, in column order.
        rows: The rows (any order; they are sorted by point index).
        metadata: JSON-compatible description (design, evaluation, backend, wall time).
    """

    def __init__(
        self, parameters: Iterable[str], rows: Iterable[Row], metadata: Mapping[str, Any] | None = None
    ) -> None:
        self.parameters = tuple(parameters)
        self.rows = sorted(rows, key=lambda row: row.point.index)
        self.metadata = dict(metadata or {})

    @property
    def metric_names(self) -> tuple[str, ...]:
        """Every metric that some row has, sorted."""
        return tuple(sorted({name for row in self.rows for name in row.metrics}))

    @property
    def columns(self) -> tuple[str, ...]:
        """The CSV header."""
        return ("index", "point_id", "seed", *self.parameters, "status", "message", *self.metric_names)

    def records(self) -> list[tuple[Value | None, ...]]:
        """One tuple per row, in :attr:`columns` order (a metric that a row lacks is None);
        what two runs of the same design must agree on exactly."""
        metrics = self.metric_names
        return [
            (
                row.point.index,
                row.point.id,
                row.point.seed,
                *(row.point.values[name] for name in self.parameters),
                row.status,
                row.message,
                *(row.metrics.get(name) for name in metrics),
            )
            for row in self.rows
        ]

    def column(self, name: str) -> np.ndarray:
        """A parameter or metric as an array over the rows (NaN where a row has no metric).

        Args:
            name: Column name.
        """
        if name in self.parameters:
            return np.array([row.point.values[name] for row in self.rows])
        if name in ("index", "seed"):
            return np.array([getattr(row.point, name) for row in self.rows])
        if name == "status":
            return np.array([row.status for row in self.rows])
        if name in self.metric_names:
            return np.array([row.metrics.get(name, np.nan) for row in self.rows], dtype=float)
        raise InvalidInputError(f"the table has no column {name!r}; it has {list(self.columns)}")

    def count(self, status: str) -> int:
        """Number of rows with this status.

        Args:
            status: One of :data:`STATUSES`.
        """
        return sum(row.status == status for row in self.rows)

    def write(self, path: str | Path) -> tuple[Path, Path]:
        """Write ``path`` (CSV) and ``path`` with suffix ``.json`` (metadata); returns both.

        Args:
            path: CSV file to write; its folder is created.
        """
        csv_path = Path(path)
        csv_path.parent.mkdir(parents=True, exist_ok=True)
        with csv_path.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(self.columns)
            for record in self.records():
                writer.writerow([_cell(value) for value in record])
        types = {
            name: type(self.rows[0].point.values[name]).__name__ if self.rows else "float" for name in self.parameters
        }
        meta = {**self.metadata, "parameters": list(self.parameters), "parameter_types": types}
        meta["metrics"] = list(self.metric_names)
        meta["counts"] = {status: self.count(status) for status in STATUSES}
        json_path = csv_path.with_suffix(".json")
        json_path.write_text(json.dumps(meta, indent=2, sort_keys=True))
        return csv_path, json_path

    @classmethod
    def read(cls, path: str | Path) -> SweepTable:
        """Read a table that :meth:`write` wrote (CSV and its JSON sidecar).

        Args:
            path: The CSV file.
        """
        csv_path = Path(path)
        json_path = csv_path.with_suffix(".json")
        for file in (csv_path, json_path):
            if not file.is_file():
                raise InvalidInputError(f"{file} does not exist; give the CSV that `puma-control sweep` wrote")
        meta = json.loads(json_path.read_text())
        parameters, types, metrics = meta["parameters"], meta["parameter_types"], meta["metrics"]
        rows = []
        with csv_path.open(newline="") as handle:
            for record in csv.DictReader(handle):
                values = {name: _TYPES[types[name]](record[name]) for name in parameters}
                row_metrics = {name: float(record[name]) for name in metrics if record[name] != ""}
                point = Point(
                    index=int(record["index"]), values=values, seed=int(record["seed"]), id=record["point_id"]
                )
                rows.append(Row(point, record["status"], row_metrics, record["message"]))
        return cls(parameters, rows, meta)
