"""Run a sweep: evaluate every point of a design on a backend, resumably, with progress.

An *evaluation* is a picklable callable ``evaluation(values, seed) -> {metric: value}``:
``values`` maps parameter names to the point's values, ``seed`` is the point's seed (use it
for every random draw, so that the same design gives the same table wherever it runs), and it
returns finite or NaN floats named with their units (``rms_error_rad``).

A run that raises :class:`~puma_control.errors.SimulationDivergedError` becomes a row with
status ``diverged`` (and the metric ``diverged_at_s``); any other package error
(:class:`~puma_control.errors.PumaControlError`) a row with status ``error`` and its message.
Other exceptions are bugs: they stop the sweep (the finished rows stay in the checkpoint).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from tqdm import tqdm

from puma_control.errors import InvalidInputError, PumaControlError, SimulationDivergedError
from puma_control.sweeps.backends import Backend, SerialBackend
from puma_control.sweeps.checkpoint import Checkpoint
from puma_control.sweeps.design import Design, Point
from puma_control.sweeps.table import Row, SweepTable

Evaluation = Callable[[dict[str, Any], int], Mapping[str, float]]
"""``evaluation(values, seed) -> {metric: value}``."""


def evaluation_name(evaluation: Callable[..., Any]) -> str:
    """``module:qualname`` of an evaluation (of the wrapped function for a partial, with its
    keyword arguments).

    Args:
        evaluation: The evaluation callable.
    """
    inner = getattr(evaluation, "func", evaluation)
    name = f"{getattr(inner, '__module__', '?')}:{getattr(inner, '__qualname__', type(inner).__name__)}"
    keywords = getattr(evaluation, "keywords", None)
    if keywords:
        name += "(" + ", ".join(f"{k}={v!r}" for k, v in sorted(keywords.items())) + ")"
    return name


def evaluate_point(evaluation: Evaluation, point: Point) -> Row:
    """Evaluate one point; package errors become ``diverged`` or ``error`` rows.

    Args:
        evaluation: ``evaluation(values, seed) -> {metric: value}``.
        point: The point.
    """
    started = time.perf_counter()
    try:
        metrics = {str(name): float(value) for name, value in evaluation(dict(point.values), point.seed).items()}
    except SimulationDivergedError as exc:
        return Row(point, "diverged", {"diverged_at_s": float(exc.time)}, str(exc), time.perf_counter() - started)
    except PumaControlError as exc:
        return Row(point, "error", {}, f"{type(exc).__name__}: {exc}", time.perf_counter() - started)
    return Row(point, "ok", metrics, "", time.perf_counter() - started)


def run_sweep(
    evaluation: Evaluation,
    design: Design,
    *,
    backend: Backend | None = None,
    checkpoint: str | Path | None = None,
    progress: bool = True,
    description: str = "sweep",
) -> SweepTable:
    """Evaluate every point of ``design`` and return the table in design order.

    Args:
        evaluation: Picklable ``evaluation(values, seed) -> {metric: value}``.
        design: The points (:class:`~puma_control.sweeps.design.Grid`,
            :class:`~puma_control.sweeps.design.RandomDesign`, ...).
        backend: Where to run (default :class:`SerialBackend`).
        checkpoint: JSON-lines file of finished rows; points already in it are not evaluated
            again, and every new row is appended as soon as it finishes.
        progress: Show a tqdm progress bar on standard error.
        description: Label of the progress bar.

    Raises:
        InvalidInputError: An empty design, or a checkpoint of another sweep.
    """
    backend = backend or SerialBackend()
    points = design.points()
    if not points:
        raise InvalidInputError("the design has no points")
    ids = [point.id for point in points]
    if len(set(ids)) != len(ids):
        raise InvalidInputError("the design repeats a point (same values and seed); remove the duplicates")
    header = {"evaluation": evaluation_name(evaluation), "design": design.describe()}
    store = None if checkpoint is None else Checkpoint(checkpoint, header)
    done = {} if store is None else store.load()
    rows = {point.id: done[point.id] for point in points if point.id in done}
    todo = [point for point in points if point.id not in rows]
    started = time.perf_counter()
    bar = tqdm(total=len(points), initial=len(rows), desc=description, disable=not progress, unit="point")
    if store is not None:
        store.open()
    try:
        for row in backend.map_unordered(evaluate_point, [(evaluation, point) for point in todo]):
            rows[row.point.id] = row
            if store is not None:
                store.append(row)
            bar.update(1)
            if row.status != "ok":
                bar.set_postfix_str(f"{sum(r.status != 'ok' for r in rows.values())} not ok")
    finally:
        bar.close()
        if store is not None:
            store.close()
    wall = time.perf_counter() - started
    computed = sum(row.wall_time for row in rows.values() if row.point.id not in done)
    metadata = {
        **header,
        "backend": backend.describe(),
        "points": len(points),
        "resumed_points": len(done.keys() & set(ids)),
        "computed_points": len(todo),
        "wall_time_s": wall,
        "evaluation_time_s": computed if math.isfinite(computed) else None,
    }
    from puma_control import __version__

    metadata["puma_control_version"] = __version__
    return SweepTable(design.parameters, rows.values(), metadata)
