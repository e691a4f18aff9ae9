"""The README's claims table, written by the program from a reproduction's claims.

The table sits between :data:`START` and :data:`END` (HTML comments, invisible on the
rendered page) in ``README.md``; ``puma-control reproduce --readme-table README.md`` replaces
what lies between them with the table of the run it just made, in the same format as the
claims table of ``report.md``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from puma_control.errors import ReportError
from puma_control.report.claims import ClaimResult
from puma_control.report.writer import CLAIMS_HEADER, claims_rows, markdown_table

START = "<!-- claims-table:start (written by `puma-control reproduce --readme-table README.md`) -->"
"""Marker line before the README's claims table."""
END = "<!-- claims-table:end -->"
"""Marker line after it."""


def claims_markdown(results: Sequence[ClaimResult]) -> str:
    """The claims table as Markdown.

    Args:
        results: The evaluated claims.
    """
    return markdown_table(CLAIMS_HEADER, claims_rows(results))


def table_in(text: str) -> str:
    """The claims table between the markers of a README's text.

    Args:
        text: The README.

    Raises:
        ReportError: The markers are missing or out of order.
    """
    start, end = text.find(START), text.find(END)
    if start < 0 or end < start:
        raise ReportError(f"the README has no claims-table markers; add the lines {START!r} and {END!r}")
    return text[start + len(START) : end].strip("\n")


def update_readme(path: str | Path, results: Sequence[ClaimResult]) -> Path:
    """Replace the claims table between the markers of the README at ``path``.

    Args:
        path: The README (Markdown).
        results: The evaluated claims.

    Raises:
        ReportError: The README cannot be read or has no markers.
    """
    readme = Path(path)
    try:
        text = readme.read_text(encoding="utf-8")
    except OSError as exc:
        raise ReportError(f"cannot read {readme}: {exc.strerror}") from None
    table_in(text)  # checks the markers
    start, end = text.index(START) + len(START), text.index(END)
    readme.write_text(text[:start] + "\n" + claims_markdown(results) + "\n" + text[end:], encoding="utf-8")
    return readme
