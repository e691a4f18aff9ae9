"""Run the whole reproduction: every registered study, their claims, the tables and the
report files."""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from puma_control.errors import InvalidInputError
from puma_control.report.claims import ClaimResult, Metrics, evaluate_claims, failed_guarantees, unevaluated
from puma_control.report.monte_carlo_section import FOLDER as MONTE_CARLO_FOLDER
from puma_control.report.monte_carlo_section import monte_carlo_table, run_claims_monte_carlo
from puma_control.report.output_folder import FolderLock, clear_previous_reproduction, prepare_output_folder
from puma_control.report.registry import all_claims
from puma_control.report.report_tables import report_tables
from puma_control.report.runner import StudyOutcome, check_jobs, run_studies
from puma_control.report.schedule import longest_first, read_durations, record_durations, record_timings
from puma_control.report.studies import studies
from puma_control.report.writer import REPORT_TITLE, Table, write_html, write_markdown


def study_names(beyond: bool = False) -> tuple[str, ...]:
    """The studies the reproduction runs: every registered study of the source report, in the
    report's order (and with ``beyond`` the studies beyond it, after them).

    Args:
        beyond: Also the studies beyond the source report.
    """
    return tuple(studies(beyond=beyond))


@dataclass
class Reproduction:
    """What :func:`reproduce` made.

    Attributes:
        outcomes: One per study that finished.
        claims: The claims with their verdicts.
        tables: Extra tables (the report's Table 2 analogue, ...).
        markdown: Path of the Markdown report.
        html: Path of the HTML report.
        wall_time: Total wall time, in [s].
        interrupted: Stopped by Ctrl-C; the report is marked incomplete.
    """

    outcomes: list[StudyOutcome]
    claims: list[ClaimResult]
    tables: list[Table]
    markdown: Path
    html: Path
    wall_time: float
    interrupted: bool = False

    @property
    def failed_guarantees(self) -> list[ClaimResult]:
        """Guaranteed claims that failed (the reproduction's exit code is non-zero if any)."""
        return failed_guarantees(self.claims)

    @property
    def unevaluated(self) -> list[ClaimResult]:
        """Claims that could not be evaluated (a failure of the reproduction)."""
        return unevaluated(self.claims)

    @property
    def failed_studies(self) -> list[StudyOutcome]:
        """Studies that raised."""
        return [o for o in self.outcomes if o.error]


def reproduce(
    out_dir: str | Path = "reproduction",
    *,
    quick: bool = False,
    jobs: int | None = None,
    report: Callable[[str], None] | None = None,
    beyond: bool = False,
    monte_carlo: int = 0,
) -> Reproduction:
    """Run every study and write ``report.md`` and ``report.html`` into ``out_dir`` (with
    ``figures/``, ``results/`` and ``durations.json`` beside them).

    The folder is checked before any study runs (see :mod:`~puma_control.report.
    output_folder`) and locked for the run. On Ctrl-C the workers are stopped and a report
    marked incomplete is written from the studies that finished.

    Args:
        out_dir: Output folder.
        quick: Shortened runs (for tests); claims are still evaluated.
        jobs: Worker processes (default: one per core).
        report: Where progress lines go (default: standard error).
        beyond: Also run the studies beyond the source report (maps, identification, ...)
            and evaluate their claims.
        monte_carlo: Number of drawn plants of the claims Monte Carlo (0: none); it runs
            after the studies, resumably, in ``OUT/monte_carlo/``, and adds its section
            (:mod:`~puma_control.report.monte_carlo_section`).

    Raises:
        ReportError: The output folder is a file, not writable, holds other content, or
            another reproduction writes into it.
        InvalidInputError: ``jobs`` is not a positive integer.
    """
    from puma_control import __version__

    check_jobs(jobs)
    if isinstance(monte_carlo, bool) or not isinstance(monte_carlo, int) or monte_carlo < 0:
        raise InvalidInputError(f"monte_carlo is a number of plants >= 0, got {monte_carlo!r}")
    started = time.perf_counter()
    out = prepare_output_folder(out_dir)
    names = study_names(beyond=True) if beyond else study_names()
    with FolderLock(out):
        previous = read_durations(out)
        clear_previous_reproduction(out)
        kwargs = {} if report is None else {"report": report}
        prepared = time.perf_counter()
        run = run_studies(names, out, quick=quick, jobs=jobs, order=longest_first(names, previous), **kwargs)
        outcomes = run.outcomes
        record_durations(out, {**previous, **{o.name: o.task_time for o in outcomes if o.error is None}})
        studied = time.perf_counter()
        metrics = Metrics({o.name: o.metrics for o in outcomes if o.error is None and o.metrics is not None})
        claims = evaluate_claims(all_claims(studies(beyond=True)) if beyond else all_claims(), metrics)
        tables = report_tables(metrics)
        if monte_carlo and not run.interrupted:
            table = run_claims_monte_carlo(monte_carlo, out / MONTE_CARLO_FOLDER, jobs=jobs, progress=report is None)
            tables.append(monte_carlo_table(table))
        evaluated = time.perf_counter()
        wall_time = evaluated - started
        passed = sum(c.status == "pass" for c in claims)
        preamble = [
            f"puma-control {__version__}, Python {platform.python_version()}, {platform.machine()}; "
            f"{'quick (shortened) runs' if quick else 'full runs'}; total wall time {wall_time:.1f} s.",
            f"{passed} of {len(claims)} claims confirmed; guaranteed claims failing: {len(failed_guarantees(claims))}; "
            f"not evaluated: {len(unevaluated(claims))}.",
            "Every 'ours' value comes from the runs that wrote this page.",
        ]
        if run.interrupted:
            preamble.insert(
                0,
                f"**INCOMPLETE: interrupted (Ctrl-C) after {len(outcomes)} of {len(names)} studies; claims of the "
                "studies that did not finish are not evaluated.**",
            )
        common: dict[str, Any] = {
            "title": REPORT_TITLE,
            "preamble": preamble,
            "claims": claims,
            "tables": tables,
            "outcomes": outcomes,
        }
        markdown = write_markdown(out / "report.md", **common)
        page = write_html(out / "report.html", **common)
        stages = {
            "prepare": prepared - started,
            "studies": run.wall_time,
            "claims": evaluated - studied,
            "report": time.perf_counter() - evaluated,
        }
        record_timings(out, stages, {o.name: o.stages for o in outcomes if o.error is None})
    return Reproduction(
        outcomes, claims, tables, markdown, page, time.perf_counter() - started, interrupted=run.interrupted
    )
