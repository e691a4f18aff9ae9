"""The README's claims table is the program's: same columns and claims as a run writes, each
claim's status at its pinned full-run value, and `--readme-table` rewrites exactly the part
between the markers."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from claims_pins import PINS

from puma_control.report.readme_table import END, START, claims_markdown, table_in, update_readme
from puma_control.report.registry import all_claims
from puma_control.report.writer import CLAIMS_HEADER

README = Path(__file__).resolve().parents[1] / "README.md"


def rows(table: str) -> list[list[str]]:
    """Cells of each row of a Markdown table (``\\|`` inside a cell kept)."""
    out = []
    for line in table.splitlines():
        cells = re.split(r"(?<!\\)\|", line.strip())[1:-1]
        out.append([cell.strip() for cell in cells])
    return out


def test_the_readme_table_has_the_columns_and_claims_a_run_writes():
    table = rows(table_in(README.read_text()))
    assert table[0] == list(CLAIMS_HEADER)
    assert all(set(cell) <= {"-"} for cell in table[1])
    body = table[2:]
    assert all(len(row) == len(CLAIMS_HEADER) for row in body)
    claims = {claim.key: claim for claim in all_claims()}
    assert [row[0] for row in body] == list(claims)
    for row in body:
        claim = claims[row[0]]
        assert row[1] == claim.where
        assert row[2] == claim.statement.replace("|", "\\|")
        assert row[3] == claim.report_value.replace("|", "\\|")


def test_the_readme_statuses_are_the_pinned_full_run_statuses():
    body = rows(table_in(README.read_text()))[2:]
    for row in body:
        status = row[6].split()[0].lower()
        assert status == PINS[row[0]][1], row
        guaranteed = "(guaranteed)" in row[6]
        assert guaranteed == next(c.guaranteed for c in all_claims() if c.key == row[0])


def test_update_rewrites_only_between_the_markers(tmp_path):
    from puma_control.report import Claim, Verdict
    from puma_control.report.claims import ClaimResult

    readme = tmp_path / "README.md"
    readme.write_text(f"# title\n\nbefore\n\n{START}\nold table\n{END}\n\nafter\n")
    result = ClaimResult(
        Claim("C99", "Fig. 1", "a | b", "x", lambda m: Verdict("1", "c", True)), Verdict("1", "c", True)
    )
    update_readme(readme, [result])
    text = readme.read_text()
    assert text.startswith("# title\n\nbefore\n\n") and text.endswith(f"{END}\n\nafter\n")
    assert table_in(text) == claims_markdown([result])
    assert "old table" not in text


def test_a_readme_without_markers_is_an_error(tmp_path):
    from puma_control.errors import ReportError

    readme = tmp_path / "README.md"
    readme.write_text("no table here\n")
    with pytest.raises(ReportError, match="no claims-table markers"):
        update_readme(readme, [])
