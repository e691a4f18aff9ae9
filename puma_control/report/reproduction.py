"""Run the whole reproduction: studies, claims, tables, report files."""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from puma_control.report.claims import ClaimResult, Metrics, evaluate_claims, failed_guarantees
from puma_control.report.report_claims import REPORT_CLAIMS, report_tables
from puma_control.report.runner import StudyOutcome, run_studies
from puma_control.report.writer import Table, write_html, write_markdown

STUDIES = (
    "ct-matched",
    "ct-mismatched",
    "ct-payload",
    "adaptive-p1000",
    "adaptive-p1",
    "adaptive-payload",
    "robust-bound",
    "robust-constant-150",
    "robust-constant-250",
    "robust-matched-150",
    "robust-varying-150",
    "ct-disturbed-150",
    "robust-sign-150",
    "impedance-wall",
    "impedance-step",
    "parallel-force",
    "hybrid-force",
    "hybrid-kdf-sweep",
)
"""The scenarios the reproduction runs, in the report's order."""


@dataclass
class Reproduction:
    """What :func:`reproduce` made.

    Attributes:
        outcomes: One per study.
        claims: The claims with their verdicts.
        tables: Extra tables (the report's Table 2 analogue, ...).
        markdown: Path of the Markdown report.
        html: Path of the HTML report.
        wall_time: Total wall time, in [s].
    """

    outcomes: list[StudyOutcome]
    claims: list[ClaimResult]
    tables: list[Table]
    markdown: Path
    html: Path
    wall_time: float

    @property
    def failed_guarantees(self) -> list[ClaimResult]:
        """Guaranteed claims that failed (the reproduction's exit code is non-zero if any)."""
        return failed_guarantees(self.claims)

    @property
    def failed_studies(self) -> list[StudyOutcome]:
        return [o for o in self.outcomes if o.error]


def reproduce(
    out_dir: str | Path = "reproduction",
    *,
    quick: bool = False,
    jobs: int | None = None,
    report: Callable[[str], None] | None = None,
) -> Reproduction:
    """Run every study and write ``report.md`` and ``report.html`` into ``out_dir`` (with
    ``figures/`` and ``results/`` beside them).

    Args:
        out_dir: Output folder.
        quick: Shortened runs (for tests); claims are still evaluated.
        jobs: Worker processes (default: one per core).
        report: Where progress lines go (default: standard error).
    """
    from puma_control import __version__

    started = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    kwargs = {} if report is None else {"report": report}
    outcomes = run_studies(STUDIES, out, quick=quick, jobs=jobs, **kwargs)
    metrics = Metrics({o.name: o.metrics for o in outcomes if o.error is None})
    claims = evaluate_claims(REPORT_CLAIMS, metrics)
    tables = report_tables(metrics)
    wall_time = time.perf_counter() - started
    passed = sum(c.status == "pass" for c in claims)
    preamble = [
        f"puma-control {__version__}, Python {platform.python_version()}, {platform.machine()}; "
        f"{'quick (shortened) runs' if quick else 'full runs'}; total wall time {wall_time:.1f} s.",
        f"{passed} of {len(claims)} claims confirmed; guaranteed claims failing: {len(failed_guarantees(claims))}.",
        "Every 'ours' value comes from the runs that wrote this page.",
    ]
    common = {
        "title": "PUMA 560 model-based control: reproduction of the source report",
        "preamble": preamble,
        "claims": claims,
        "tables": tables,
        "outcomes": outcomes,
    }
    markdown = write_markdown(out / "report.md", **common)
    page = write_html(out / "report.html", **common)
    return Reproduction(outcomes, claims, tables, markdown, page, time.perf_counter() - started)
