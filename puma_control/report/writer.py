"""Write the reproduction report: Markdown (figures linked) and one self-contained HTML page
(figures embedded as base64 PNG, no server or network needed)."""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from puma_control.report.claims import ClaimResult
from puma_control.report.runner import StudyOutcome

_FIGURE_NUMBER = re.compile(r"^fig(\d+)")

REPORT_TITLE = "PUMA 560 model-based control: reproduction of the source report"
"""Title of the reproduction's report (``report.md`` starts with ``# `` and this)."""


@dataclass(frozen=True)
class Table:
    """A small table for the report: title, header row, body rows (strings)."""

    title: str
    header: Sequence[str]
    rows: Sequence[Sequence[str]]


def figure_label(stem: str) -> str:
    """``"fig07_adaptive"`` -> ``"Fig. 7"``; other stems are additional figures.

    Args:
        stem: A figure's file stem.
    """
    match = _FIGURE_NUMBER.match(stem)
    return f"Fig. {int(match.group(1))}" if match else "Additional"


def _figure_sort_key(stem: str) -> tuple[int, str]:
    match = _FIGURE_NUMBER.match(stem)
    return (int(match.group(1)) if match else 1000, stem)


def all_figures(outcomes: Sequence[StudyOutcome]) -> list[tuple[str, str, str]]:
    """Every figure as ``(stem, path, caption)``, in the report's order.

    Args:
        outcomes: The studies' outcomes.
    """
    figures = [(stem, path, caption) for o in outcomes for stem, (path, caption) in o.figures.items()]
    return sorted(figures, key=lambda item: _figure_sort_key(item[0]))


def claims_rows(results: Sequence[ClaimResult]) -> list[list[str]]:
    """The claims table's rows: key, where, claim, report, ours, condition, status, reason.

    Args:
        results: The evaluated claims.
    """
    rows = []
    for result in results:
        claim, verdict = result.claim, result.verdict
        status = result.status.upper() + (" (guaranteed)" if claim.guaranteed else "")
        if verdict is None:
            reason = result.problem
        else:
            parts = ([] if verdict.passed else [claim.deviation]) + ([verdict.note] if verdict.note else [])
            reason = "; ".join(part for part in parts if part)
        rows.append(
            [
                claim.key,
                claim.where,
                claim.statement,
                claim.report_value,
                verdict.ours if verdict else "-",
                verdict.condition if verdict else "-",
                status,
                reason,
            ]
        )
    return rows


CLAIMS_HEADER = ("#", "where", "claim", "report", "ours", "condition checked", "status", "reason for a deviation")


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A Markdown table (``|`` in cells escaped, newlines turned into spaces).

    Args:
        header: Column titles.
        rows: Cell texts, one sequence per row.
    """

    def cell(text: str) -> str:
        return str(text).replace("|", "\\|").replace("\n", " ")

    lines = ["| " + " | ".join(cell(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def write_markdown(
    path: Path,
    *,
    title: str,
    preamble: Sequence[str],
    claims: Sequence[ClaimResult],
    tables: Sequence[Table],
    outcomes: Sequence[StudyOutcome],
) -> Path:
    """The report as Markdown, figures linked relative to ``path``.

    Args:
        path: File to write.
        title: The report's title.
        preamble: Lines under the title.
        claims: The evaluated claims.
        tables: Extra tables.
        outcomes: The studies' outcomes (notes, metrics, figures).
    """
    parts = [
        f"# {title}",
        "",
        *preamble,
        "",
        "## Claims of the source report",
        "",
        markdown_table(CLAIMS_HEADER, claims_rows(claims)),
        "",
    ]
    for table in tables:
        parts += [f"## {table.title}", "", markdown_table(table.header, table.rows), ""]
    parts += ["## Studies", ""]
    for outcome in outcomes:
        parts.append(f"### {outcome.name}: {outcome.summary}")
        parts.append("")
        if outcome.error:
            parts += [f"**Failed:** {outcome.error}", ""]
            continue
        parts.append(f"Wall time {outcome.wall_time:.2f} s.")
        parts += [f"- {note}" for note in outcome.notes]
        parts += [
            "",
            markdown_table(("metric", "value"), [(k, f"{v:.6g}") for k, v in (outcome.metrics or {}).items()]),
            "",
        ]
    parts += ["## Figures", ""]
    for stem, figure_path, caption in all_figures(outcomes):
        relative = Path(figure_path).resolve().relative_to(path.parent.resolve())
        parts += [f"**{figure_label(stem)}: {caption}**", "", f"![{caption}]({relative.as_posix()})", ""]
    path.write_text("\n".join(parts))
    return path


_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 4px 8px; vertical-align: top; text-align: left; }
th { background: #f2f2f2; }
td.pass { background: #e6f4e6; } td.fail { background: #fbe3e3; } td.not { background: #fff4d6; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-weight: 600; margin-bottom: 0.3em; }
"""


def _html_table(header: Sequence[str], rows: Sequence[Sequence[str]], status_column: int | None = None) -> str:
    out = ["<table>", "<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"]
    for row in rows:
        cells = []
        for index, value in enumerate(row):
            css = ""
            if index == status_column:
                css = f' class="{str(value).split()[0].lower()}"'
            cells.append(f"<td{css}>{html.escape(str(value))}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def write_html(
    path: Path,
    *,
    title: str,
    preamble: Sequence[str],
    claims: Sequence[ClaimResult],
    tables: Sequence[Table],
    outcomes: Sequence[StudyOutcome],
) -> Path:
    """The report as one HTML file with every figure embedded.

    Args:
        path: File to write.
        title: The report's title.
        preamble: Lines under the title.
        claims: The evaluated claims.
        tables: Extra tables.
        outcomes: The studies' outcomes (notes, metrics, figures).
    """
    body = [f"<h1>{html.escape(title)}</h1>"]
    body += [f"<p>{html.escape(line)}</p>" for line in preamble if line]
    body += ["<h2>Claims of the source report</h2>", _html_table(CLAIMS_HEADER, claims_rows(claims), status_column=6)]
    for table in tables:
        body += [f"<h2>{html.escape(table.title)}</h2>", _html_table(table.header, table.rows)]
    body.append("<h2>Studies</h2>")
    for outcome in outcomes:
        body.append(f"<h3>{html.escape(outcome.name)}: {html.escape(outcome.summary)}</h3>")
        if outcome.error:
            body.append(f"<p><b>Failed:</b> {html.escape(outcome.error)}</p>")
            continue
        body.append(f"<p>Wall time {outcome.wall_time:.2f} s.</p>")
        if outcome.notes:
            body.append("<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in outcome.notes) + "</ul>")
        body.append(_html_table(("metric", "value"), [(k, f"{v:.6g}") for k, v in (outcome.metrics or {}).items()]))
    body.append("<h2>Figures</h2>")
    for stem, figure_path, caption in all_figures(outcomes):
        data = base64.b64encode(Path(figure_path).read_bytes()).decode("ascii")
        label = f"{figure_label(stem)}: {caption}"
        body.append(
            f'<figure id="{html.escape(stem)}"><figcaption>{html.escape(label)}</figcaption>'
            f'<img alt="{html.escape(caption)}" src="data:image/png;base64,{data}"></figure>'
        )
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head>\n<body>\n"
        + "\n".join(body)
        + "\n</body></html>\n"
    )
    path.write_text(page)
    return path
