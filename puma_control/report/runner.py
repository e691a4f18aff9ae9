"""Run studies of the source report, in parallel worker processes, and collect what each
wrote: results (``.npz``), figures (``.png``), metrics and notes.

Workers return :class:`StudyOutcome` objects (typed metrics, notes, file names, captions),
never figures or results. They ignore SIGINT: on Ctrl-C (to the process group or to the main
process alone) the main process terminates the workers at once (``multiprocessing.Pool.
terminate``), and :func:`run_studies` returns what finished, marked ``interrupted``.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from puma_control.analysis.figures_png import save_png
from puma_control.errors import InvalidInputError
from puma_control.report.typed_metrics import StudyMetrics

POLL_INTERVAL = 0.1
"""How often the main process looks at the workers, in [s] (bounds the Ctrl-C latency)."""


@dataclass
class StudyOutcome:
    """What one study produced.

    Attributes:
        name: Study name.
        summary: The study's one-line summary.
        metrics: Its typed metrics (None if it failed).
        notes: Its notes.
        wall_time: Wall-clock time of the run alone, in [s].
        results: Paths of the saved results.
        figures: Figure file stem -> (path, caption).
        error: The error message if the study failed, else None.
        stages: Wall-clock time of each stage of the study's task, in [s]: ``run`` (the
            simulations and the metrics), ``results`` (writing the ``.npz`` and metrics
            files) and ``figures`` (drawing and writing the PNG files).
    """

    name: str
    summary: str
    metrics: StudyMetrics | None = None
    notes: list[str] = field(default_factory=list)
    wall_time: float = float("nan")
    results: list[str] = field(default_factory=list)
    figures: dict[str, tuple[str, str]] = field(default_factory=dict)
    error: str | None = None
    stages: dict[str, float] = field(default_factory=dict)

    @property
    def task_time(self) -> float:
        """Wall-clock time of the whole task (run, results and figures), in [s]; NaN for a
        study that failed."""
        return sum(self.stages.values()) if self.error is None and self.stages else float("nan")


@dataclass
class StudiesRun:
    """The outcomes of :func:`run_studies`.

    Attributes:
        outcomes: One per study that finished, in the order of the names asked for.
        interrupted: The run was stopped by Ctrl-C before every study finished.
        wall_time: Wall time of all studies, in [s].
    """

    outcomes: list[StudyOutcome]
    interrupted: bool
    wall_time: float


def run_study(name: str, quick: bool, out_dir: str) -> StudyOutcome:
    """Run one study and save its results into ``out_dir/results`` and its figures into
    ``out_dir/figures``. Safe to call in a worker process.

    The results are written without compression (``SimulationResult.save(compress=False)``):
    deflating them took more time than most studies' simulations.

    Args:
        name: Study name.
        quick: Shortened runs.
        out_dir: The reproduction's output folder.
    """
    from puma_control.report.studies import get_study

    entry = get_study(name)
    outcome = StudyOutcome(name=name, summary=entry.summary)
    started = time.perf_counter()
    try:
        run = entry.run(quick=quick)
    except Exception as exc:  # a failing study is reported in the table, not a crash
        outcome.error = f"{type(exc).__name__}: {exc}"
        return outcome
    out = Path(out_dir)
    outcome.metrics, outcome.notes, outcome.wall_time = run.metrics, run.notes, run.wall_time
    saving = time.perf_counter()
    outcome.results = [str(p) for p in run.save(out / "results", figures=False, compress=False)]
    drawing = time.perf_counter()
    figure_dir = out / "figures"
    figure_dir.mkdir(parents=True, exist_ok=True)
    for stem, figure in run.figures().items():
        path = figure_dir / f"{stem}.png"
        save_png(figure, path, dpi=100)
        title = figure.get_suptitle()
        outcome.figures[stem] = (str(path), title or stem)
    finished = time.perf_counter()
    outcome.stages = {"run": saving - started, "results": drawing - saving, "figures": finished - drawing}
    return outcome


def progress_line(done: int, total: int, outcome: StudyOutcome, width: int = 20) -> str:
    """``[ 3/17] ######-------------- ct-mismatched   0.95 s``

    Args:
        done: Studies finished so far.
        total: Studies in the run.
        outcome: The study that just finished.
        width: Width of the bar, in characters.
    """
    filled = round(width * done / total)
    status = f"{outcome.wall_time:6.2f} s" if outcome.error is None else "FAILED: " + outcome.error
    return f"[{done:2d}/{total}] {'#' * filled}{'-' * (width - filled)} {outcome.name:28s} {status}"


def _ignore_interrupt() -> None:
    """Worker initialiser: Ctrl-C is the main process's to handle."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def check_jobs(jobs: int | None) -> None:
    """Reject a worker count that is not a positive integer (None: one per core).

    Args:
        jobs: Worker processes asked for.

    Raises:
        InvalidInputError: ``jobs`` is zero, negative or not an integer.
    """
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise InvalidInputError(f"--jobs must be a positive number of worker processes, got {jobs!r}")


def run_studies(
    names: Sequence[str],
    out_dir: str | Path,
    *,
    quick: bool = False,
    jobs: int | None = None,
    order: Sequence[str] | None = None,
    report: Callable[[str], None] = lambda line: print(line, file=sys.stderr, flush=True),
) -> StudiesRun:
    """Run the named studies, ``jobs`` at a time, printing a progress line as each finishes.

    Args:
        names: Study names, in the report's order (the order of the outcomes).
        out_dir: The output folder.
        quick: Shortened runs.
        jobs: Worker processes (default: one per core; 1 runs in this process).
        order: The order to start them in (default: ``names``), e.g. longest first.
        report: Where progress lines go (default: standard error).

    Returns:
        The outcomes of the studies that finished; ``interrupted`` after Ctrl-C.
    """
    check_jobs(jobs)
    jobs = max(1, min(len(names), jobs or os.cpu_count() or 1))
    start_order = list(order) if order is not None else list(names)
    outcomes: dict[str, StudyOutcome] = {}
    started = time.perf_counter()
    interrupted = False
    try:
        if jobs == 1:
            for name in start_order:
                outcomes[name] = run_study(name, quick, str(out_dir))
                report(progress_line(len(outcomes), len(names), outcomes[name]))
        else:
            _run_in_pool(
                start_order,
                quick,
                str(out_dir),
                jobs,
                outcomes,
                lambda o: report(progress_line(len(outcomes), len(names), o)),
            )
    except KeyboardInterrupt:
        interrupted = True
        report(f"interrupted: {len(outcomes)} of {len(names)} studies finished")
    wall = time.perf_counter() - started
    report(f"all studies: {wall:.1f} s wall time on {jobs} process(es)")
    return StudiesRun([outcomes[name] for name in names if name in outcomes], interrupted, wall)


def _run_in_pool(
    names: Sequence[str],
    quick: bool,
    out_dir: str,
    jobs: int,
    outcomes: dict[str, StudyOutcome],
    finished: Callable[[StudyOutcome], None],
) -> None:
    """Run ``names`` in a pool of ``jobs`` workers, filling ``outcomes`` as they finish; on
    KeyboardInterrupt the workers are terminated before it propagates."""
    pool = multiprocessing.Pool(processes=jobs, initializer=_ignore_interrupt)
    try:
        pending = {name: pool.apply_async(run_study, (name, quick, out_dir)) for name in names}
        while pending:
            for name, handle in list(pending.items()):
                if handle.ready():
                    outcomes[name] = handle.get()
                    del pending[name]
                    finished(outcomes[name])
            if pending:
                next(iter(pending.values())).wait(POLL_INTERVAL)
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
