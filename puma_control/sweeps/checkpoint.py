"""Append-only JSON-lines checkpoint of a sweep, keyed by point id, for resuming.

The first line is a header naming the evaluation (and the design that started the file);
every later line is one finished :class:`~puma_control.sweeps.table.Row` (:meth:`Row.to_json`),
written and flushed as soon as the point finishes. A sweep that is interrupted (Ctrl-C, a
killed job, a lost node) and started again with the same checkpoint reads the finished rows
and evaluates only the others. A point's id is a hash of its values and seed, so a larger
design of the same evaluation (more samples, a finer grid) reuses every point it shares with
the rows already in the file; a checkpoint of another evaluation is refused. A last line cut short by the interruption is dropped (and cut off the file) before
new rows are appended.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import IO, Any

from puma_control.errors import InvalidInputError
from puma_control.sweeps.table import Row

FORMAT = "puma-control sweep checkpoint v1"
"""The header's ``format`` entry."""


class Checkpoint:
    """A checkpoint file for one sweep.

    Args:
        path: The ``.jsonl`` file (created with its folder if missing).
        header: What describes the sweep: ``evaluation`` (which a file that exists must
            share) and ``design``.
    """

    def __init__(self, path: str | Path, header: dict[str, Any]) -> None:
        self.path = Path(path)
        self.header = {"format": FORMAT, **header}
        self._handle: IO[str] | None = None

    def load(self) -> dict[str, Row]:
        """The finished rows, point id -> row (empty if the file does not exist yet).

        Raises:
            InvalidInputError: The file belongs to another sweep or is not a checkpoint.
        """
        if not self.path.exists():
            return {}
        text = self.path.read_text()
        complete = text[: text.rfind("\n") + 1]  # drop a line cut short by an interruption
        if len(complete) != len(text):
            with self.path.open("r+") as handle:
                handle.truncate(len(complete.encode()))
        lines = complete.splitlines()
        if not lines:
            return {}
        try:
            header = json.loads(lines[0])
        except json.JSONDecodeError:
            header = None
        if not isinstance(header, dict) or {k: header.get(k) for k in ("format", "evaluation")} != {
            "format": FORMAT,
            "evaluation": self.header.get("evaluation"),
        }:
            raise InvalidInputError(
                f"{self.path} is the checkpoint of another evaluation (or not a checkpoint); "
                "give a new --checkpoint path or delete the file to start over"
            )
        rows = [Row.from_json(json.loads(line)) for line in lines[1:]]
        return {row.point.id: row for row in rows}

    def open(self) -> None:
        """Open the file for appending (writing the header if it is new)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fresh = not self.path.exists() or self.path.stat().st_size == 0
        self._handle = self.path.open("a")
        if fresh:
            self._write(self.header)

    def append(self, row: Row) -> None:
        """Record one finished row (flushed to disk at once).

        Args:
            row: The finished row.
        """
        if self._handle is None:
            raise InvalidInputError("open the checkpoint before appending to it")
        self._write(row.to_json())

    def _write(self, data: dict[str, Any]) -> None:
        assert self._handle is not None
        self._handle.write(json.dumps(data, sort_keys=True) + "\n")
        self._handle.flush()
        os.fsync(self._handle.fileno())

    def close(self) -> None:
        """Close the file."""
        if self._handle is not None:
            self._handle.close()
            self._handle = None
