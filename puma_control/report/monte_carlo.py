"""Monte Carlo of the claims: how often each model-mismatch claim holds over plausible plants.

The source report's plant came from CAD; ours are two URDF variants that share their gravity
torques. A claim that depends on the mismatch between the controller's (planar-COM) model
and the plant is therefore evaluated again on ``N`` plants drawn around the true plant by
:func:`~puma_control.model.plant_sampling.sample_plant` (masses and rotational inertias
+-20 %, COM offsets +-2 cm per axis, which change the gravity torques), each with its own
seed. For each claim the table gives the fraction of plants for which it holds and its Wilson
95 % interval (:func:`~puma_control.sweeps.statistics.wilson_interval`).

The verdict on a plant is the registered claim's own ``check`` (the function that decides
PASS/FAIL in the reproduction's claims table), not a restatement of it. A
:class:`MonteCarloClaim` names the claim and gives ``measure(plant)``: the claim's study runs
with the drawn plant in place of the true plant, returning the fields of the study's typed
metrics that these runs give (``{study: {flat metric name: value}}``). The check then reads
them through :class:`SampledMetrics` exactly as it reads a reproduction's metrics; a field it
reads that the measurement does not give is a :class:`~puma_control.errors.ClaimError`
naming the field, never a value taken from elsewhere.

:func:`claims_point` is the sweep evaluation (one plant per point; it stores the measured
numbers as ``KEY:study:field`` columns); :func:`claim_fractions` runs the checks over a
finished table. A plant on which a run diverges is a ``diverged`` row and counts as "does not
hold" (the claim is about a working controller).
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from puma_control.errors import ClaimError, InvalidInputError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.model.plant_sampling import PlantSpread, sample_plant
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.typed_metrics import StudyMetrics, indexed_key
from puma_control.sweeps.statistics import wilson_interval
from puma_control.sweeps.table import SweepTable

Measured = dict[str, dict[str, float]]
"""Study name -> flat metric name -> value, measured on one plant."""
SEPARATOR = ":"
"""Between the claim key, the study and the metric in a sweep table's column name."""


@dataclass(frozen=True)
class MonteCarloClaim:
    """A registered claim evaluated over sampled plants.

    Attributes:
        key: The claim's key (``"C19"``); its check is the registered claim's.
        measure: ``measure(plant) -> {study: {flat metric name: value}}``: the claim's study
            runs on ``plant`` (as the study's true plant) and the metrics fields they give.
        claim_override: A claim to use instead of the registered one (tests of this module).
    """

    key: str
    measure: Callable[[PinocchioModel], Measured]
    claim_override: Claim | None = None

    @property
    def claim(self) -> Claim:
        """The claim whose ``check`` decides, from the study registry (or the override)."""
        if self.claim_override is not None:
            return self.claim_override
        from puma_control.report.registry import all_claims

        registered = {claim.key: claim for claim in all_claims()}
        if self.key not in registered:
            raise InvalidInputError(f"no registered claim {self.key!r}; the claims are {sorted(registered)}")
        return registered[self.key]


class _Fields:
    """Attribute access to the measured fields of one metrics class (and its methods)."""

    def __init__(self, kind: type[StudyMetrics], values: Mapping[str, float], prefix: str, where: str) -> None:
        self._kind, self._values, self._prefix, self._where = kind, values, prefix, where

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        fields = {item.name: item for item in dataclasses.fields(self._kind)}
        if name not in fields:
            attribute = getattr(self._kind, name)  # a method: bound to these fields
            return attribute.__get__(self) if callable(attribute) else attribute
        kind = typing.get_type_hints(self._kind)[name]
        if isinstance(kind, type) and issubclass(kind, StudyMetrics):
            prefix = self._prefix + fields[name].metadata.get("prefix", f"{name}_")
            return _Fields(kind, self._values, prefix, self._where)
        if typing.get_origin(kind) is tuple:
            items: list[float] = []
            while self._prefix + indexed_key(name, len(items) + 1) in self._values:
                items.append(self._values[self._prefix + indexed_key(name, len(items) + 1)])
            if items:
                return tuple(items)
        elif self._prefix + name in self._values:
            return self._values[self._prefix + name]
        raise ClaimError(
            f"{self._where} reads {self._kind.__name__}.{name} ({self._prefix + name}), which the Monte Carlo "
            "does not measure on the drawn plants; add it to the claim's measure"
        )


class SampledMetrics(Metrics):
    """The metrics a claim's check reads, measured on one drawn plant.

    Args:
        measured: Study name -> flat metric name -> value.
        key: The claim's key (named in errors).
    """

    def __init__(self, measured: Mapping[str, Mapping[str, float]], key: str) -> None:
        super().__init__({})
        self._measured, self._key = measured, key

    def get(self, study: str, kind: type[Any]) -> Any:
        """The fields of ``study`` measured on the plant, read like ``kind``'s attributes.

        Args:
            study: Study name.
            kind: The study's metrics class.

        Raises:
            ClaimError: The measurement has no numbers of ``study``.
        """
        if study not in self._measured:
            raise ClaimError(f"claim {self._key}'s check reads study {study!r}, which its Monte Carlo does not run")
        return _Fields(kind, self._measured[study], "", f"claim {self._key}'s check")


def claim_verdict(claim: MonteCarloClaim, measured: Mapping[str, Mapping[str, float]]) -> Verdict:
    """The registered check's verdict on the numbers of one plant.

    Args:
        claim: The claim.
        measured: Its numbers on that plant (``measure``'s output, or :func:`measured_numbers`).
    """
    return claim.claim.check(SampledMetrics(measured, claim.key))


def measured_numbers(metrics: Mapping[str, float], key: str) -> Measured:
    """A sweep row's numbers of claim ``key``, back in ``{study: {name: value}}`` form.

    Args:
        metrics: The row's metrics (columns ``KEY:study:name``).
        key: The claim's key.
    """
    out: Measured = {}
    for column, value in metrics.items():
        parts = column.split(SEPARATOR, 2)
        if len(parts) == 3 and parts[0] == key:
            out.setdefault(parts[1], {})[parts[2]] = float(value)
    return out


def draw_plant(values: Mapping[str, Any], seed: int) -> PinocchioModel:
    """The plant of one Monte Carlo point.

    Args:
        values: ``mass_spread``, ``inertia_spread`` (relative) and ``com_offset`` [m]; a
            ``plant`` entry of ``-1`` means the nominal true plant instead of a draw.
        seed: The plant's seed.
    """
    from puma_control.robots.puma560 import load_puma

    nominal = load_puma("true")
    if values.get("plant", 0) == -1:
        return nominal
    spread = PlantSpread(
        mass=float(values.get("mass_spread", 0.2)),
        inertia=float(values.get("inertia_spread", 0.2)),
        com=float(values.get("com_offset", 0.02)),
    )
    return sample_plant(nominal, seed, spread)


def claims_point(values: Mapping[str, Any], seed: int, *, claims: Sequence[MonteCarloClaim]) -> dict[str, float]:
    """Measure every claim's numbers on the plant drawn with ``seed`` (see :func:`draw_plant`).

    Args:
        values: The plant spread (see :func:`draw_plant`).
        seed: The plant's seed.
        claims: The claims to measure.

    Returns:
        ``KEY:study:name -> value`` for every claim (its verdict comes from
        :func:`claim_fractions`, through the claim's check).
    """
    plant = draw_plant(values, seed)
    out: dict[str, float] = {}
    for claim in claims:
        for study, numbers in claim.measure(plant).items():
            out.update({SEPARATOR.join((claim.key, study, name)): float(v) for name, v in numbers.items()})
    return out


@dataclass(frozen=True)
class ClaimFraction:
    """How often one claim held.

    Attributes:
        claim: The claim.
        held: Plants for which its check passed.
        plants: Plants evaluated (diverged runs included, as not holding).
        low: Lower end of the Wilson interval of the fraction.
        high: Upper end.
        condition: The condition its check states.
    """

    claim: MonteCarloClaim
    held: int
    plants: int
    low: float
    high: float
    condition: str = ""

    @property
    def fraction(self) -> float:
        """``held / plants``."""
        return self.held / self.plants


def claim_fractions(
    table: SweepTable, claims: Sequence[MonteCarloClaim], confidence: float = 0.95
) -> list[ClaimFraction]:
    """For each claim, the plants (rows) on which its registered check passes, with the
    fraction's Wilson interval.

    Args:
        table: A sweep table of :func:`claims_point` (one row per plant).
        claims: The claims it measured.
        confidence: Level of the interval, in (0, 1).

    Raises:
        InvalidInputError: The table has no rows.
        ClaimError: A check reads a number the table does not hold.
    """
    if not table.rows:
        raise InvalidInputError("the Monte Carlo table has no rows")
    fractions = []
    for claim in claims:
        verdicts = [
            claim_verdict(claim, measured_numbers(row.metrics, claim.key)) for row in table.rows if row.status == "ok"
        ]
        held = sum(verdict.passed for verdict in verdicts)
        low, high = wilson_interval(held, len(table.rows), confidence)
        condition = verdicts[0].condition if verdicts else ""
        fractions.append(ClaimFraction(claim, held, len(table.rows), low, high, condition))
    return fractions


def markdown_table(fractions: Sequence[ClaimFraction]) -> str:
    """The Monte Carlo section's table in Markdown (statement, where and report value from
    the registered claim, the condition from its check).

    Args:
        fractions: From :func:`claim_fractions`.
    """
    header = "| claim | where | report | statement | condition (the claim's check) | holds on | fraction | 95 % interval (Wilson) |"
    lines = [header, "|---|---|---|---|---|---|---|---|"]
    for item in fractions:
        claim = item.claim.claim
        lines.append(
            f"| {claim.key} | {claim.where} | {claim.report_value} | {claim.statement} | "
            f"{item.condition.replace('|', chr(92) + '|')} | {item.held}/{item.plants} | {item.fraction:.2f} | "
            f"{item.low:.2f}-{item.high:.2f} |"
        )
    return "\n".join(lines)
