"""Monte Carlo of the claims: how often each model-mismatch claim holds over plausible plants.

The source report's plant came from CAD; ours are two URDF variants that share their gravity
torques. A claim that depends on the mismatch between the controller's (planar-COM) model
and the plant is therefore evaluated again on ``N`` plants drawn around the true plant by
:func:`~puma_control.model.plant_sampling.sample_plant` (masses and rotational inertias
+-20 %, COM offsets +-2 cm per axis, which change the gravity torques), each with its own
seed. For each claim the table gives the fraction of plants for which it holds and its Wilson
95 % interval (:func:`~puma_control.sweeps.statistics.wilson_interval`), beside the verdict on
the true plant.

A :class:`MonteCarloClaim` is a claim's key, statement and condition, and ``measure(plant)``:
the simulations the claim reads, run on that plant, returning the claim's numbers; ``holds``
decides from them. :func:`claims_point` is the sweep evaluation (one plant per point); a
plant on which a run diverges is a ``diverged`` row and counts as "does not hold" (the claim
is about a working controller).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from puma_control.errors import InvalidInputError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.plant_sampling import PlantSpread, sample_plant
from puma_control.sweeps.statistics import wilson_interval
from puma_control.sweeps.table import SweepTable


@dataclass(frozen=True)
class MonteCarloClaim:
    """A claim evaluated over sampled plants.

    Attributes:
        key: The claim's key (``"C19"``).
        statement: What the claim says.
        condition: The condition checked, in words or symbols (the claim's own).
        measure: ``measure(plant) -> {name: value}``: the claim's numbers on that plant
            (names prefixed with the key in the sweep table).
        holds: ``holds(numbers) -> bool``.
    """

    key: str
    statement: str
    condition: str
    measure: Callable[[PinocchioModel], dict[str, float]]
    holds: Callable[[Mapping[str, float]], bool]


@dataclass(frozen=True)
class ClaimFraction:
    """How often one claim held.

    Attributes:
        claim: The claim.
        held: Plants for which it held.
        plants: Plants evaluated (diverged runs included, as not holding).
        low: Lower end of the Wilson 95 % interval of the fraction.
        high: Upper end.
    """

    claim: MonteCarloClaim
    held: int
    plants: int
    low: float
    high: float

    @property
    def fraction(self) -> float:
        """``held / plants``."""
        return self.held / self.plants


def claims_point(values: Mapping[str, Any], seed: int, *, claims: Sequence[MonteCarloClaim]) -> dict[str, float]:
    """Evaluate every claim on the plant drawn with ``seed``.

    Args:
        values: ``mass_spread``, ``inertia_spread`` (relative) and ``com_offset`` [m]; a
            ``plant`` entry of ``-1`` means the nominal true plant instead of a draw.
        seed: The plant's seed.
        claims: The claims to evaluate.

    Returns:
        For each claim ``<key>_holds`` (1.0 or 0.0) and its numbers as ``<key>_<name>``.
    """
    from puma_control.robots.puma560 import load_puma

    nominal = load_puma("true")
    if values.get("plant", 0) == -1:
        plant = nominal
    else:
        spread = PlantSpread(
            mass=float(values.get("mass_spread", 0.2)),
            inertia=float(values.get("inertia_spread", 0.2)),
            com=float(values.get("com_offset", 0.02)),
        )
        plant = sample_plant(nominal, seed, spread)
    out: dict[str, float] = {}
    for claim in claims:
        numbers = claim.measure(plant)
        out.update({f"{claim.key}_{name}": float(value) for name, value in numbers.items()})
        out[f"{claim.key}_holds"] = 1.0 if claim.holds(numbers) else 0.0
    return out


def claim_fractions(
    table: SweepTable, claims: Sequence[MonteCarloClaim], confidence: float = 0.95
) -> list[ClaimFraction]:
    """The fraction of plants (rows) for which each claim held, with its Wilson interval.

    Args:
        table: A sweep table of :func:`claims_point` (one row per plant).
        claims: The claims it evaluated.
        confidence: Level of the interval.

    Raises:
        InvalidInputError: The table has no rows.
    """
    if not table.rows:
        raise InvalidInputError("the Monte Carlo table has no rows")
    fractions = []
    for claim in claims:
        held = sum(row.status == "ok" and row.metrics.get(f"{claim.key}_holds") == 1.0 for row in table.rows)
        low, high = wilson_interval(held, len(table.rows), confidence)
        fractions.append(ClaimFraction(claim, held, len(table.rows), low, high))
    return fractions


def markdown_table(
    fractions: Sequence[ClaimFraction], report_values: Mapping[str, tuple[str, str]] | None = None
) -> str:
    """The Monte Carlo section's table in Markdown.

    Args:
        fractions: From :func:`claim_fractions`.
        report_values: Claim key -> (where the report makes it, the report's value), from the
            claims table's :class:`~puma_control.report.claims.Claim` of the same key.
    """
    header = "| claim | where | report | statement | condition | holds on | fraction | 95 % interval (Wilson) |"
    lines = [header, "|---|---|---|---|---|---|---|---|"]
    for item in fractions:
        where, value = (report_values or {}).get(item.claim.key, ("", ""))
        lines.append(
            f"| {item.claim.key} | {where} | {value} | {item.claim.statement} | {item.claim.condition} | "
            f"{item.held}/{item.plants} | {item.fraction:.2f} | {item.low:.2f}-{item.high:.2f} |"
        )
    return "\n".join(lines)
