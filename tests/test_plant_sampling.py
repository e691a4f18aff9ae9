"""Plants drawn around the true PUMA: the spreads hold, bodies stay physical, g changes."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control.errors import InvalidInputError
from puma_control.model.plant_sampling import PlantSpread, sample_plant
from puma_control.robots.puma560 import load_puma


@pytest.fixture(scope="module")
def nominal():
    return load_puma("true")


def test_draws_stay_within_the_spread_and_bodies_stay_physical(nominal):
    spread = PlantSpread(mass=0.2, inertia=0.2, com=0.02)
    mass_ratios, com_offsets = [], []
    for seed in range(40):
        plant = sample_plant(nominal, seed, spread)
        moving = nominal.body_masses > 0
        mass_ratios.append(plant.body_masses[moving] / nominal.body_masses[moving])
        com_offsets.append((plant.body_coms - nominal.body_coms)[moving])
        for old, new, factor in zip(
            nominal.pinocchio_model.inertias[1:],
            plant.pinocchio_model.inertias[1:],
            plant.metadata["plant_sample"]["inertia_factors"],
            strict=True,
        ):
            np.testing.assert_allclose(new.inertia, factor * old.inertia, atol=1e-14)
            eigenvalues = np.linalg.eigvalsh(new.inertia)
            assert eigenvalues.min() >= -1e-14
    ratios, offsets = np.array(mass_ratios), np.array(com_offsets)
    assert 0.8 <= ratios.min() < 0.85 and 1.15 < ratios.max() <= 1.2
    assert 0.015 < np.abs(offsets).max() <= 0.02


def test_a_massless_body_keeps_zero_mass_and_com(nominal):
    parameters = nominal.parameters()
    parameters[:4] = 0.0  # body 1 without mass (as in the published PUMA table)
    massless = nominal.with_parameters(parameters)
    plant = sample_plant(massless, 1)
    assert plant.body_masses[0] == 0.0 and np.array_equal(plant.body_coms[0], np.zeros(3))
    factor = plant.metadata["plant_sample"]["inertia_factors"][0]
    np.testing.assert_allclose(
        plant.pinocchio_model.inertias[1].inertia, factor * massless.pinocchio_model.inertias[1].inertia, atol=1e-15
    )


def test_same_seed_same_plant_and_gravity_changes(nominal):
    first, again, other = sample_plant(nominal, 5), sample_plant(nominal, 5), sample_plant(nominal, 6)
    np.testing.assert_array_equal(first.parameters(), again.parameters())
    assert not np.array_equal(first.parameters(), other.parameters())
    rng = np.random.default_rng(0)
    q = rng.uniform(-1.0, 1.0, (20, 3))
    change = max(np.abs(first.gravity(x) - nominal.gravity(x)).max() for x in q)
    assert change > 0.5  # [N m]; the planar/true variants differ by 0 here
    # The regressor identity holds with the sampled parameters (the model is consistent).
    v, a = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(
        first.regressor(q[0], v, a) @ first.parameters(), first.inverse_dynamics(q[0], v, a), atol=1e-10
    )


@pytest.mark.parametrize("bad", [dict(mass=1.0), dict(inertia=-0.1), dict(com=float("nan"))])
def test_bad_spreads_raise(bad):
    with pytest.raises(InvalidInputError):
        PlantSpread(**bad)


def test_bad_seed_raises(nominal):
    with pytest.raises(InvalidInputError, match="seed"):
        sample_plant(nominal, -3)
