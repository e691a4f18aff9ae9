"""The Monte Carlo of the claims: aggregation over plants, and verdicts that are the
registered claims' own checks on the numbers of the claims' study runs on a drawn plant."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from puma_control.errors import ClaimError, InvalidInputError
from puma_control.model.plant_sampling import sample_plant
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.monte_carlo import (
    MonteCarloClaim,
    claim_fractions,
    claim_verdict,
    claims_point,
    markdown_table,
    measured_numbers,
)
from puma_control.report.studies import claims_monte_carlo, impedance_wall
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.robots.puma560 import load_puma
from puma_control.sweeps import Grid, RandomDesign, run_sweep
from puma_control.sweeps.design import Point
from puma_control.sweeps.runner import evaluate_point
from puma_control.sweeps.table import SweepTable

NOMINAL_MASS = float(load_puma("true").body_masses.sum())
C19_SEED = 5
"""A drawn plant whose unmodelled gravity pushes the flange 10 mm further than F/K."""


@dataclass(frozen=True, kw_only=True)
class MassMetrics(StudyMetrics):
    """Test metrics: the plant's total mass [kg] and a nested copy."""

    total_mass_kg: float


def check_heavier(m: Metrics) -> Verdict:
    """The test claim's check: the plant is heavier than nominal.

    Args:
        m: The metrics.
    """
    mass = m.get("mass", MassMetrics).total_mass_kg
    return Verdict(f"{mass:.2f} kg", "total mass > nominal", mass > NOMINAL_MASS)


def _heavier(plant) -> dict[str, dict[str, float]]:
    return {"mass": {"total_mass_kg": float(plant.body_masses.sum())}}


HEAVIER = MonteCarloClaim("X1", _heavier, Claim("X1", "Fig. 0", "heavier", "1 kg", check_heavier))


def _heavier_point(values, seed):
    return claims_point(values, seed, claims=(HEAVIER,))


def test_fractions_count_the_plants_the_check_passes_on_with_a_wilson_interval():
    table = run_sweep(_heavier_point, RandomDesign({}, samples=60, seed=3, fixed={"com_offset": 0.02}), progress=False)
    (fraction,) = claim_fractions(table, (HEAVIER,))
    masses = table.column("X1:mass:total_mass_kg")
    assert fraction.plants == 60 and fraction.held == int((masses > NOMINAL_MASS).sum())
    assert fraction.low < 0.5 < fraction.high  # uniform mass factors: heavier half of the time
    assert 0.0 < fraction.low < fraction.fraction < fraction.high < 1.0
    assert fraction.condition == "total mass > nominal"
    assert "| X1 | Fig. 0 | 1 kg | heavier | total mass > nominal |" in markdown_table([fraction])
    # The nominal plant (plant = -1) is not a draw.
    nominal = claims_point({"plant": -1}, 0, claims=(HEAVIER,))
    assert nominal["X1:mass:total_mass_kg"] == pytest.approx(NOMINAL_MASS)
    assert not claim_verdict(HEAVIER, measured_numbers(nominal, "X1")).passed


def test_rows_that_did_not_finish_count_as_not_holding():
    table = run_sweep(_heavier_point, Grid({"com_offset": [0.02, -1.0]}), progress=False)
    assert [row.status for row in table.rows] == ["ok", "error"]
    (fraction,) = claim_fractions(table, (HEAVIER,))
    assert fraction.plants == 2 and fraction.held <= 1
    with pytest.raises(InvalidInputError):
        claim_fractions(SweepTable((), []), (HEAVIER,))


def test_a_check_reading_a_field_the_monte_carlo_does_not_measure_is_an_error_naming_it():
    def reads_more(m: Metrics) -> Verdict:
        run = m.get("impedance-wall", impedance_wall.WallMetrics)
        return Verdict("", "", run.displacement_along_push_true_mm > run.z_displacement_payload_mm)

    claim = MonteCarloClaim("X2", claims_monte_carlo._c19, Claim("X2", "-", "-", "-", reads_more))
    measured = {"impedance-wall": {"displacement_along_push_true_mm": 200.0}}
    with pytest.raises(ClaimError, match="z_displacement_payload_mm"):
        claim_verdict(claim, measured)
    with pytest.raises(ClaimError, match="'hybrid-force'"):
        claim_verdict(MonteCarloClaim("C33", claims_monte_carlo._c33), measured)


def _c19_point(values, seed):
    c19 = next(claim for claim in claims_monte_carlo.MISMATCH_CLAIMS if claim.key == "C19")
    return claims_point(values, seed, claims=(c19,))


def test_the_verdict_is_the_registered_check_so_changing_the_check_changes_it(monkeypatch):
    """One drawn plant, evaluated both ways: with C19's check as registered, and with the
    check's tolerance changed (as the claims' mutation testing would)."""
    c19 = next(claim for claim in claims_monte_carlo.MISMATCH_CLAIMS if claim.key == "C19")
    assert c19.claim.check is impedance_wall.check_true
    row = evaluate_point(_c19_point, Point.make(0, {}, C19_SEED))
    table = SweepTable((), [row])
    displacement = row.metrics["C19:impedance-wall:displacement_along_push_true_mm"]
    # The plant's unmodelled gravity pushes the flange further than F/K: not "short of" it.
    assert displacement - impedance_wall.DISPLACEMENT_EXPECTED_MM > 1.0
    assert [f.held for f in claim_fractions(table, (c19,))] == [0]
    monkeypatch.setattr(impedance_wall, "DISPLACEMENT_TOLERANCE_MM", -20.0)
    assert [f.held for f in claim_fractions(table, (c19,))] == [1]
    assert claim_verdict(c19, measured_numbers(row.metrics, "C19")).passed


def test_c19_displacement_is_exact_on_the_true_plant_and_moves_with_gravity_errors():
    # The true and planar PUMA share their gravity torques: at rest the flange gives way by F/K.
    nominal = claims_monte_carlo.wall_values("true")
    assert nominal["displacement_along_push_true_mm"] == pytest.approx(200.0, abs=0.05)
    assert nominal["displacement_expected_mm"] == pytest.approx(200.0)
    # A drawn plant has other gravity torques: the static balance moves by more than 1 mm.
    drawn = claims_monte_carlo.wall_values(sample_plant(load_puma("true"), C19_SEED))
    assert abs(drawn["displacement_along_push_true_mm"] - 200.0) > 1.0


def test_every_monte_carlo_claim_is_a_registered_claim_the_theory_does_not_guarantee():
    from puma_control.report.registry import all_claims

    registered = {claim.key: claim for claim in all_claims()}
    for claim in claims_monte_carlo.MISMATCH_CLAIMS:
        assert claim.claim is registered[claim.key]
        assert not registered[claim.key].guaranteed


def test_reproduce_monte_carlo_adds_the_section_and_resumes(tmp_path, monkeypatch, capsys):
    """``reproduce --monte-carlo 1`` (one study, to keep it short): the section is in the
    report, the files in OUT/monte_carlo/, and a second run resumes the plant."""
    import json

    from puma_control.cli import main
    from puma_control.report import reproduction
    from puma_control.report.studies import computed_torque

    monkeypatch.setattr(reproduction, "study_names", lambda: ("ct-matched",))
    monkeypatch.setattr(reproduction, "all_claims", lambda: [computed_torque.C01])
    arguments = ["reproduce", "--quick", "--jobs", "1", "--monte-carlo", "1", "--out", str(tmp_path)]
    assert main(arguments) == 0
    report = (tmp_path / "report.md").read_text()
    assert "## Monte Carlo of the model-mismatch claims over 1 plants" in report
    for key in ("C02", "C19", "C23", "C33"):
        assert f"| {key} |" in report.split("## Monte Carlo")[1]
    folder = tmp_path / "monte_carlo"
    assert {"claims-monte-carlo.csv", "claims-monte-carlo.json", "claims-monte-carlo.md"} <= {
        path.name for path in folder.iterdir()
    }
    assert main(arguments) == 0  # the folder survives the second reproduction, and its plant is read back
    metadata = json.loads((folder / "claims-monte-carlo.json").read_text())
    assert metadata["resumed_points"] == 1 and metadata["computed_points"] == 0
    assert "Monte Carlo of the model-mismatch claims over 1 plants" in (tmp_path / "report.html").read_text()


@pytest.mark.parametrize("samples", [-1, True])
def test_a_bad_monte_carlo_count_is_refused_before_any_work(tmp_path, samples):
    from puma_control.report import reproduce

    with pytest.raises(InvalidInputError, match="monte_carlo"):
        reproduce(tmp_path / "out", monte_carlo=samples)
    assert not (tmp_path / "out").exists()


def test_a_readme_section_is_replaced_between_its_markers_and_missing_markers_stop_the_sweep(tmp_path, capsys):
    from puma_control.cli import main
    from puma_control.errors import ReportError
    from puma_control.report.monte_carlo_section import markers, update_readme_section

    start, end = markers("claims-monte-carlo")
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{start}\nold table\n{end}\n\ntail\n")
    update_readme_section(readme, "claims-monte-carlo", "| new | table |")
    assert readme.read_text() == f"# x\n\n{start}\n| new | table |\n{end}\n\ntail\n"
    bare = tmp_path / "BARE.md"
    bare.write_text("# no markers\n")
    with pytest.raises(ReportError, match="markers"):
        update_readme_section(bare, "claims-monte-carlo", "x")
    out = tmp_path / "sweep"
    assert main(["sweep", "claims-monte-carlo", "--samples", "1", "--out", str(out), "--readme", str(bare)]) != 0
    assert "markers" in capsys.readouterr().err and not out.exists()  # refused before any plant ran


def test_the_readme_table_is_the_summary_of_the_published_run():
    """README's Monte Carlo table is what the claims' checks say of the committed run's table
    (docs/results/claims-monte-carlo.csv), so no number in it is typed by hand."""
    from pathlib import Path

    from puma_control.report.monte_carlo_section import markers

    root = Path(__file__).resolve().parents[1]
    table = SweepTable.read(root / "docs" / "results" / "claims-monte-carlo.csv")
    assert len(table.rows) > 0
    text = (root / "README.md").read_text(encoding="utf-8")
    start, end = markers("claims-monte-carlo")
    section = text[text.index(start) + len(start) : text.index(end)].strip("\n")
    assert section == claims_monte_carlo.monte_carlo_summary(table)
