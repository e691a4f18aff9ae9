"""`puma-control reproduce --quick` end to end: every claim evaluated and at its pinned status,
figures, HTML, results; the output folder checked before any work; failures that name what
went wrong."""

from __future__ import annotations

import os
import re

import pytest
from claims_pins import PINS

from puma_control.cli import main
from puma_control.report import study_names
from puma_control.report.registry import all_claims


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    code = main(["reproduce", "--quick", "--out", str(out)])
    return code, out


def claim_statuses(markdown: str) -> dict[str, str]:
    """Claim key -> status (``pass``, ``fail``, ``not evaluated``) from a report's claims table."""
    statuses = {}
    for line in markdown.splitlines():
        match = re.match(r"\| (C\d\d) \|.*\| (PASS|FAIL|NOT EVALUATED)( \(guaranteed\))? \|", line)
        if match:
            statuses[match.group(1)] = match.group(2).lower()
    return statuses


def test_exit_code_is_zero_without_failing_guarantees(reproduction):
    code, _ = reproduction
    assert code == 0


def test_every_claim_is_evaluated_at_its_pinned_quick_status(reproduction):
    _, out = reproduction
    statuses = claim_statuses((out / "report.md").read_text())
    assert set(statuses) == {claim.key for claim in all_claims()} == set(PINS)
    assert "not evaluated" not in statuses.values()
    expected = {key: quick for key, (quick, _, _) in PINS.items()}
    assert statuses == expected


def test_guaranteed_claims_are_marked_and_pass(reproduction):
    _, out = reproduction
    markdown = (out / "report.md").read_text()
    for claim in all_claims():
        row = next(line for line in markdown.splitlines() if line.startswith(f"| {claim.key} |"))
        assert ("PASS (guaranteed)" in row) == claim.guaranteed, row


def test_every_figure_is_written_and_embedded_in_the_html(reproduction):
    _, out = reproduction
    pngs = sorted((out / "figures").glob("*.png"))
    assert len(pngs) >= 3 * len(study_names()) // 2
    page = (out / "report.html").read_text()
    assert page.count('src="data:image/png;base64,') == len(pngs)
    assert "http://" not in page and "https://" not in page  # opens without a server or network
    for png in pngs:
        assert f'id="{png.stem}"' in page


def test_every_study_saved_loadable_results_and_its_duration(reproduction):
    import json

    from puma_control.simulation import SimulationResult

    _, out = reproduction
    metrics = {f.name.split("__")[0] for f in (out / "results").glob("*__metrics.json")}
    assert metrics == set(study_names())
    files = sorted((out / "results").glob("*.npz"))
    assert len({f.name.split("__")[0] for f in files}) == len(study_names()) - 1  # robust-bound simulates nothing
    for file in files[:3]:
        assert len(SimulationResult.load(file)) > 0
    durations = json.loads((out / "durations.json").read_text())
    assert set(durations) == set(study_names()) and min(durations.values()) > 0
    timings = json.loads((out / "timings.json").read_text())
    assert set(timings["study_tasks_s"]) == set(study_names())
    for name, stages in timings["study_tasks_s"].items():
        assert set(stages) == {"run", "results", "figures"} and min(stages.values()) >= 0
        assert durations[name] == pytest.approx(sum(stages.values()), abs=2e-3)  # the whole task schedules
    assert set(timings["main_process_s"]) == {"prepare", "studies", "claims", "report"}


@pytest.mark.skipif(not os.environ.get("PUMA_FULL_REPRODUCTION"), reason="set PUMA_FULL_REPRODUCTION=1 (minutes)")
def test_full_reproduction_claims_are_at_their_pinned_status(tmp_path):
    assert main(["reproduce", "--out", str(tmp_path)]) == 0
    statuses = claim_statuses((tmp_path / "report.md").read_text())
    assert statuses == {key: full for key, (_, full, _) in PINS.items()}


def _one_study(monkeypatch, claims=None):
    from puma_control.report import reproduction

    monkeypatch.setattr(reproduction, "study_names", lambda: ("ct-matched",))
    if claims is not None:
        monkeypatch.setattr(reproduction, "all_claims", lambda: claims)


def test_a_failing_guaranteed_claim_makes_the_command_fail(tmp_path, monkeypatch, capsys):
    from puma_control.report import Claim, Verdict

    failing = Claim(
        "X1", "test", "a guarantee that does not hold", "-", lambda m: Verdict("1", "0 < 0", False), guaranteed=True
    )
    _one_study(monkeypatch, [failing])
    assert main(["reproduce", "--quick", "--jobs", "1", "--out", str(tmp_path)]) == 1
    assert "guaranteed claim(s) failed: X1" in capsys.readouterr().err


def test_a_claim_not_evaluated_makes_the_command_fail(tmp_path, monkeypatch, capsys):
    _one_study(monkeypatch)  # every other study's claims cannot be evaluated
    assert main(["reproduce", "--quick", "--jobs", "1", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "claim(s) not evaluated: C02" in err
    assert "NOT EVALUATED" in (tmp_path / "report.md").read_text()


def test_claims_whose_study_did_not_run_are_not_evaluated():
    from puma_control.report import Metrics, evaluate_claims, failed_guarantees

    results = evaluate_claims(all_claims(), Metrics({}))
    assert {r.status for r in results} == {"not evaluated"}
    assert "did not run" in results[0].problem
    assert len(failed_guarantees(results)) == sum(c.guaranteed for c in all_claims())


def test_an_exception_inside_a_claim_names_the_claim():
    from puma_control.errors import ClaimError
    from puma_control.report import Claim, Metrics, evaluate_claims

    def broken(m):
        return {}["missing"]

    with pytest.raises(ClaimError, match=r"claim X2 .*KeyError"):
        evaluate_claims([Claim("X2", "test", "a claim with a bug", "-", broken)], Metrics({}))


def test_an_output_path_that_is_a_file_is_refused_before_any_work(tmp_path, capsys):
    target = tmp_path / "a_file"
    target.write_text("mine")
    assert main(["reproduce", "--quick", "--out", str(target)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is a file" in err
    assert target.read_text() == "mine"


def test_a_folder_that_cannot_be_written_is_refused(tmp_path, monkeypatch, capsys):
    from puma_control.report import output_folder

    monkeypatch.setattr(output_folder.os, "access", lambda path, mode: False)  # root may write anywhere
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 2
    assert "not writable" in capsys.readouterr().err


def test_a_folder_with_a_users_files_is_refused_and_left_alone(tmp_path, capsys):
    (tmp_path / "report.md").write_text("my own notes")
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 2
    assert "did not write" in capsys.readouterr().err
    assert (tmp_path / "report.md").read_text() == "my own notes"


def test_an_earlier_reproduction_is_replaced_without_stale_results(tmp_path, monkeypatch):
    from puma_control.report.output_folder import MARKER

    (tmp_path / MARKER).write_text("")
    (tmp_path / "results").mkdir()
    stale = tmp_path / "results" / "old-study__main.npz"
    stale.write_bytes(b"")
    (tmp_path / "durations.json").write_text('{"ct-matched": 1.5}')
    _one_study(monkeypatch, [])
    assert main(["reproduce", "--quick", "--jobs", "1", "--out", str(tmp_path)]) == 0
    assert not stale.exists()
    assert (tmp_path / "results" / "ct-matched__main.npz").exists()


def test_two_runs_into_one_folder_at_once_are_refused(tmp_path, capsys):
    from puma_control.report.output_folder import LOCK

    (tmp_path / LOCK).write_text(str(os.getppid()))  # a live process holds the folder
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 2
    assert "another reproduction" in capsys.readouterr().err


def test_a_lock_left_by_a_dead_process_is_taken_over(tmp_path, monkeypatch):
    from puma_control.report.output_folder import LOCK

    (tmp_path / LOCK).write_text("999999999")
    _one_study(monkeypatch, [])
    assert main(["reproduce", "--quick", "--jobs", "1", "--out", str(tmp_path)]) == 0
    assert not (tmp_path / LOCK).exists()


@pytest.mark.parametrize("jobs", ["0", "-5"])
def test_jobs_below_one_are_refused(tmp_path, capsys, jobs):
    assert main(["reproduce", "--quick", "--jobs", jobs, "--out", str(tmp_path / "out")]) == 2
    assert "--jobs must be a positive number" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
