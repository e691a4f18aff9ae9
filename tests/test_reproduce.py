"""`puma-control reproduce --quick` end to end: claims table, figures, HTML."""

from __future__ import annotations

import re

import pytest

from puma_control.cli import main
from puma_control.report import STUDIES
from puma_control.report.report_claims import REPORT_CLAIMS


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    code = main(["reproduce", "--quick", "--out", str(out)])
    return code, out


def test_exit_code_is_zero_without_failing_guarantees(reproduction):
    code, _ = reproduction
    assert code == 0


def test_claims_table_lists_every_claim_with_a_status(reproduction):
    _, out = reproduction
    markdown = (out / "report.md").read_text()
    for claim in REPORT_CLAIMS:
        row = next(line for line in markdown.splitlines() if line.startswith(f"| {claim.key} |"))
        assert re.search(r"\| (PASS|FAIL|NOT EVALUATED)", row), row
        if claim.guaranteed:
            assert "PASS (guaranteed)" in row


def test_every_figure_is_written_and_embedded_in_the_html(reproduction):
    _, out = reproduction
    pngs = sorted((out / "figures").glob("*.png"))
    assert len(pngs) >= 3 * len(STUDIES) // 2
    page = (out / "report.html").read_text()
    assert page.count('src="data:image/png;base64,') == len(pngs)
    assert "http://" not in page and "https://" not in page  # opens without a server or network
    for png in pngs:
        assert f'id="{png.stem}"' in page


def test_every_study_saved_loadable_results(reproduction):
    from puma_control.simulation import SimulationResult

    _, out = reproduction
    metrics = {f.name.split("__")[0] for f in (out / "results").glob("*__metrics.json")}
    assert metrics == set(STUDIES)
    files = sorted((out / "results").glob("*.npz"))
    assert len({f.name.split("__")[0] for f in files}) >= len(STUDIES) - 1  # robust-bound simulates nothing
    for file in files[:3]:
        assert len(SimulationResult.load(file)) > 0


def test_a_failing_guaranteed_claim_makes_the_command_fail(tmp_path, monkeypatch, capsys):
    from puma_control.report import Claim, Verdict, reproduction

    failing = Claim(
        "X1", "test", "a guarantee that does not hold", "-", lambda m: Verdict("1", "0 < 0", False), guaranteed=True
    )
    monkeypatch.setattr(reproduction, "STUDIES", ("ct-matched",))
    monkeypatch.setattr(reproduction, "REPORT_CLAIMS", [failing])
    assert main(["reproduce", "--quick", "--jobs", "1", "--out", str(tmp_path)]) == 1
    assert "guaranteed claim(s) failed: X1" in capsys.readouterr().err


def test_claims_with_missing_metrics_are_not_evaluated():
    from puma_control.report import Metrics, evaluate_claims, failed_guarantees

    results = evaluate_claims(REPORT_CLAIMS, Metrics({}))
    assert {r.status for r in results} == {"not evaluated"}
    assert "did not run" in results[0].problem
    assert len(failed_guarantees(results)) == sum(c.guaranteed for c in REPORT_CLAIMS)
