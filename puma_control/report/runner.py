"""Run every study of the source report, in parallel worker processes, and collect what each
wrote: results (``.npz``), figures (``.png``), metrics and notes.

Workers return plain dicts (metrics, notes, file names, captions), never figures or results,
so nothing unpicklable crosses the process boundary.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

EXPECTED_SECONDS = {
    "hybrid-kdf-sweep": 18.0,
    "hybrid-force": 9.0,
    "impedance-wall": 8.0,
    "parallel-force": 6.0,
    "impedance-step": 6.0,
    "robust-varying-150": 5.5,
}
"""Rough single-core run times of the longest studies, in [s], to schedule them first."""


@dataclass
class StudyOutcome:
    """What one scenario produced.

    Attributes:
        name: Scenario name.
        summary: The scenario's one-line summary.
        metrics: Its metrics.
        notes: Its notes.
        wall_time: Wall-clock time of the run alone, in [s].
        results: Paths of the saved results.
        figures: Figure file stem -> (path, caption).
        error: The error message if the scenario failed, else None.
    """

    name: str
    summary: str
    metrics: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    wall_time: float = float("nan")
    results: list[str] = field(default_factory=list)
    figures: dict[str, tuple[str, str]] = field(default_factory=dict)
    error: str | None = None


def run_study(name: str, quick: bool, out_dir: str) -> StudyOutcome:
    """Run one scenario and save its results into ``out_dir/results`` and its figures into
    ``out_dir/figures``. Safe to call in a worker process."""
    from puma_control.report.studies import get_scenario

    entry = get_scenario(name)
    outcome = StudyOutcome(name=name, summary=entry.summary)
    try:
        run = entry.run(quick=quick)
    except Exception as exc:  # a failing study is reported in the table, not a crash
        outcome.error = f"{type(exc).__name__}: {exc}"
        return outcome
    out = Path(out_dir)
    outcome.metrics, outcome.notes, outcome.wall_time = run.metrics, run.notes, run.wall_time
    outcome.results = [str(p) for p in run.save(out / "results", figures=False)]
    figure_dir = out / "figures"
    figure_dir.mkdir(parents=True, exist_ok=True)
    for stem, figure in run.figures().items():
        path = figure_dir / f"{stem}.png"
        figure.savefig(path, dpi=100)
        caption = figure._suptitle.get_text() if figure._suptitle is not None else stem
        outcome.figures[stem] = (str(path), caption)
    return outcome


def progress_line(done: int, total: int, outcome: StudyOutcome, width: int = 20) -> str:
    """``[ 3/17] ######-------------- ct-mismatched   0.95 s``"""
    filled = round(width * done / total)
    status = f"{outcome.wall_time:6.2f} s" if outcome.error is None else "FAILED: " + outcome.error
    return f"[{done:2d}/{total}] {'#' * filled}{'-' * (width - filled)} {outcome.name:28s} {status}"


def run_studies(
    names: Sequence[str],
    out_dir: str | Path,
    *,
    quick: bool = False,
    jobs: int | None = None,
    report: Callable[[str], None] = lambda line: print(line, file=sys.stderr, flush=True),
) -> list[StudyOutcome]:
    """Run the named scenarios, ``jobs`` at a time (default: one per core), printing a
    progress line as each finishes. Returns the outcomes in the order of ``names``."""
    jobs = max(1, min(len(names), jobs or os.cpu_count() or 1))
    outcomes: dict[str, StudyOutcome] = {}
    started = time.perf_counter()
    if jobs == 1:
        for name in names:
            outcomes[name] = run_study(name, quick, str(out_dir))
            report(progress_line(len(outcomes), len(names), outcomes[name]))
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            # Longest first, so that the workers finish close together.
            ordered = sorted(names, key=lambda name: -EXPECTED_SECONDS.get(name, 1.0))
            futures = {pool.submit(run_study, name, quick, str(out_dir)): name for name in ordered}
            for future in as_completed(futures):
                outcome = future.result()
                outcomes[outcome.name] = outcome
                report(progress_line(len(outcomes), len(names), outcome))
    report(f"all studies: {time.perf_counter() - started:.1f} s wall time on {jobs} process(es)")
    return [outcomes[name] for name in names]
