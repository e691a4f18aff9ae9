"""The Monte Carlo of the model-mismatch claims: each one's study runs on a drawn plant.

The claims whose verdict depends on how the plant differs from the controller's planar-COM
model. Each ``measure`` runs the claim's study (its quick runs, as ``reproduce --quick`` does)
with the drawn plant in the place of the study's true plant and returns the fields of the
study's metrics those runs give; the verdict is the registered claim's check on them
(:mod:`puma_control.report.monte_carlo`):

- C02 (``ct-mismatched`` against ``ct-matched``): computed torque on the first 2 s of the
  joint trajectory, the RMS joint error and the largest Cartesian error;
- C19 (``impedance-wall``): the moving wall ramped to 20 N over 0.5-2.5 s, 6 s in all;
- C23 (``impedance-step``): the 20 N step at 0.5 s, 3.5 s in all;
- C33 (``hybrid-force``): K_df = 100 and 1000 N s/m, 3 s runs.

The planar-plant runs the checks compare against (C02's matched run, C23's planar step) do
not depend on the draw; they run once per process.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from matplotlib.figure import Figure

from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.monte_carlo import Measured, MonteCarloClaim
from puma_control.report.setups import joint_tracking
from puma_control.report.studies import computed_torque, hybrid_force, impedance, impedance_step, impedance_wall

STEP_FORCE = impedance.WALL_FORCE
"""C23's step, in [N] (the study's 20 N step)."""
KDF_VALUES = (100.0, 1000.0)
"""C33's force damping values, in [N s/m]."""


def computed_torque_tracking(plant: PinocchioModel | str) -> dict[str, float]:
    """The flat :class:`~puma_control.report.setups.JointTrackingMetrics` of the computed-torque
    study's quick run on ``plant`` (errors in [rad] and [m]).

    Args:
        plant: The simulated robot, or ``"planar"`` / ``"true"``.
    """
    result, model, _ = computed_torque.run_computed_torque(plant, quick=True)
    return dict(joint_tracking(result, model).flat())


@cache
def _matched_tracking() -> dict[str, float]:
    return computed_torque_tracking("planar")


def wall_values(plant: PinocchioModel | str) -> dict[str, float]:
    """The ``impedance-wall`` fields of the quick wall run on ``plant`` as the true plant
    (displacements in [mm], force in [N]).

    Args:
        plant: The simulated robot, or ``"planar"`` / ``"true"``.
    """
    result, _ = impedance.run_impedance_wall(plant, quick=True)
    return {
        "displacement_expected_mm": impedance_wall.DISPLACEMENT_EXPECTED_MM,
        **impedance_wall.wall_run_values("true", result),
    }


def step_values(plant: PinocchioModel | str, label: str) -> dict[str, float]:
    """The ``impedance-step`` fields of the quick 20 N step run on ``plant``, labelled ``label``
    (overshoot in [%], peak time in [s], Hp_xx at the peak in [kg]).

    Args:
        plant: The simulated robot, or ``"planar"`` / ``"true"``.
        label: ``"true_20N"`` or ``"planar_20N"``.
    """
    result, _ = impedance.run_impedance_step(plant, STEP_FORCE, quick=True)
    return impedance_step.step_run_values(label, result)


@cache
def _planar_step() -> dict[str, float]:
    return step_values("planar", "planar_20N")


def hybrid_values(plant: PinocchioModel | str) -> dict[str, float]:
    """The ``hybrid-force`` fields of the quick K_df = 100 and 1000 runs on ``plant`` as the
    true plant (``true_kdf100_*``, ``true_kdf1000_*``: the runs' HybridRunMetrics).

    Args:
        plant: The simulated robot, or ``"planar"`` / ``"true"``.
    """
    out: dict[str, float] = {}
    for kdf in KDF_VALUES:
        result, _ = hybrid_force.run_hybrid_force(plant, kdf, duration=hybrid_force.QUICK_DURATION)
        out.update({f"true_kdf{kdf:g}_{k}": v for k, v in hybrid_force.hybrid_metrics(result).flat().items()})
    return out


def _c02(plant: PinocchioModel) -> Measured:
    return {"ct-matched": _matched_tracking(), "ct-mismatched": computed_torque_tracking(plant)}


def _c19(plant: PinocchioModel) -> Measured:
    return {"impedance-wall": wall_values(plant)}


def _c23(plant: PinocchioModel) -> Measured:
    return {"impedance-step": {**_planar_step(), **step_values(plant, "true_20N")}}


def _c33(plant: PinocchioModel) -> Measured:
    return {"hybrid-force": hybrid_values(plant)}


MISMATCH_CLAIMS = (
    MonteCarloClaim("C02", _c02),
    MonteCarloClaim("C19", _c19),
    MonteCarloClaim("C23", _c23),
    MonteCarloClaim("C33", _c33),
)
"""The claims of the Monte Carlo, in the report's order."""


DEFAULTS = {"mass_spread": 0.2, "inertia_spread": 0.2, "com_offset": 0.02, "plant": 0}
"""Parameters of :func:`mismatch_claims_measurements`: relative mass and inertia spreads, COM
offset half-width [m]; ``plant = -1`` evaluates the nominal true plant instead of a draw."""


def mismatch_claims_measurements(values, seed: int) -> dict[str, float]:
    """Measure :data:`MISMATCH_CLAIMS`' numbers on the plant drawn with ``seed`` (the sweep target).

    Args:
        values: Any of :data:`DEFAULTS`' names -> value.
        seed: The plant's seed.
    """
    from puma_control.errors import InvalidInputError
    from puma_control.report.monte_carlo import claims_point

    unknown = sorted(set(values) - set(DEFAULTS))
    if unknown:
        raise InvalidInputError(f"unknown parameters {unknown}; the claims Monte Carlo takes {sorted(DEFAULTS)}")
    return claims_point({**DEFAULTS, **values}, seed, claims=MISMATCH_CLAIMS)


def monte_carlo_figures(table) -> dict[str, Figure]:
    """``{"claims_monte_carlo": ...}``: each claim's fraction of plants with its Wilson 95 %
    interval.

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable` of :func:`mismatch_claims_measurements`.
    """
    from puma_control.report.monte_carlo import claim_fractions

    fractions = claim_fractions(table, MISMATCH_CLAIMS)
    figure = Figure(figsize=(7.0, 3.8), layout="constrained")
    axes = figure.add_subplot()
    positions = np.arange(len(fractions))
    values = np.array([f.fraction for f in fractions])
    # The Wilson interval holds the fraction; clip the rounding of its ends (1 - 1e-16 at 1).
    errors = np.clip([[f.fraction - f.low for f in fractions], [f.high - f.fraction for f in fractions]], 0.0, None)
    axes.bar(positions, values, yerr=errors, capsize=4, color="tab:blue")
    axes.set_xticks(positions, [f"{f.claim.key}\n{f.held}/{f.plants}" for f in fractions])
    axes.set_ylim(0.0, 1.05)
    axes.set_ylabel("fraction of plants where it holds")
    axes.grid(True, axis="y", alpha=0.3)
    figure.suptitle(f"Model-mismatch claims over {len(table.rows)} plants around the true PUMA (Wilson 95 %)")
    return {"claims_monte_carlo": figure}


def monte_carlo_summary(table) -> str:
    """The Monte Carlo table in Markdown: for each claim the plants where its check passes,
    the fraction and its Wilson 95 % interval.

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable` of :func:`mismatch_claims_measurements`.
    """
    from puma_control.report.monte_carlo import claim_fractions, markdown_table

    spread = {
        name: table.rows[0].point.values.get(name, DEFAULTS[name])
        for name in ("mass_spread", "inertia_spread", "com_offset")
    }
    head = (
        f"Model-mismatch claims over {len(table.rows)} plants drawn around the true PUMA (masses +-{100 * spread['mass_spread']:g} %, "
        f"inertias +-{100 * spread['inertia_spread']:g} %, COM offsets +-{100 * spread['com_offset']:g} cm; "
        f"{table.count('diverged')} diverged, {table.count('error')} failed, counted as not holding), each decided by "
        "the claim's own check on its study's quick runs with the drawn plant as the true plant:"
    )
    return head + "\n\n" + markdown_table(claim_fractions(table, MISMATCH_CLAIMS))
