"""The Monte Carlo of the claims: aggregation over plants and the claims' runs on a plant."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.errors import InvalidInputError
from puma_control.model.plant_sampling import sample_plant
from puma_control.report.monte_carlo import MonteCarloClaim, claim_fractions, claims_point, markdown_table
from puma_control.report.studies.claims_monte_carlo import wall_displacement_mm
from puma_control.robots.puma560 import load_puma
from puma_control.sweeps import Grid, RandomDesign, run_sweep
from puma_control.sweeps.table import SweepTable

NOMINAL_MASS = float(load_puma("true").body_masses.sum())


def _heavier(plant) -> dict[str, float]:
    return {"mass_kg": float(plant.body_masses.sum())}


HEAVIER = MonteCarloClaim(
    "X1", "the plant is heavier than nominal", "total mass > nominal", _heavier, lambda n: n["mass_kg"] > NOMINAL_MASS
)


def _heavier_point(values, seed):
    return claims_point(values, seed, claims=(HEAVIER,))


def test_fractions_count_the_plants_and_give_a_wilson_interval():
    table = run_sweep(_heavier_point, RandomDesign({}, samples=60, seed=3, fixed={"com_offset": 0.02}), progress=False)
    (fraction,) = claim_fractions(table, (HEAVIER,))
    masses = table.column("X1_mass_kg")
    assert fraction.plants == 60 and fraction.held == int((masses > NOMINAL_MASS).sum())
    assert fraction.low < 0.5 < fraction.high  # uniform mass factors: heavier half of the time
    assert 0.0 < fraction.low < fraction.fraction < fraction.high < 1.0
    assert "| X1 | Fig. 0 | 1 kg |" in markdown_table([fraction], {"X1": ("Fig. 0", "1 kg")})
    # The nominal plant (plant = -1) is not a draw.
    nominal = claims_point({"plant": -1}, 0, claims=(HEAVIER,))
    assert nominal["X1_mass_kg"] == pytest.approx(NOMINAL_MASS) and nominal["X1_holds"] == 0.0


def test_rows_that_did_not_finish_count_as_not_holding():
    table = run_sweep(_heavier_point, Grid({"com_offset": [0.02, -1.0]}), progress=False)
    assert [row.status for row in table.rows] == ["ok", "error"]
    (fraction,) = claim_fractions(table, (HEAVIER,))
    assert fraction.plants == 2 and fraction.held <= 1
    with pytest.raises(InvalidInputError):
        claim_fractions(SweepTable((), []), (HEAVIER,))


def test_c19_displacement_is_exact_on_the_true_plant_and_moves_with_gravity_errors():
    # The true and planar PUMA share their gravity torques: at rest the flange gives way by F/K.
    assert wall_displacement_mm(load_puma("true")) == pytest.approx(200.0, abs=0.05)
    # A drawn plant has other gravity torques: the static balance moves by more than 1 mm.
    plant = sample_plant(load_puma("true"), 5)
    assert abs(wall_displacement_mm(plant) - 200.0) > 1.0
    assert np.isfinite(plant.parameters()).all()


def test_every_monte_carlo_claim_is_a_claim_of_the_claims_table():
    from puma_control.report.registry import all_claims
    from puma_control.report.studies.claims_monte_carlo import MISMATCH_CLAIMS

    registered = {claim.key: claim for claim in all_claims()}
    for claim in MISMATCH_CLAIMS:
        assert claim.key in registered
        # Not guaranteed by the theory: these are the claims that depend on the plant.
        assert not registered[claim.key].guaranteed
