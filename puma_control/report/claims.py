"""The claims table: every quantitative and qualitative claim of the source report, checked
against the metrics of the runs that were just made.

A :class:`Claim` states what the report says and how to check it; its ``check`` function reads
only the metrics of this run (through :class:`Metrics`), so every "ours" value comes from the
run that wrote the table. A claim the theory guarantees is marked ``guaranteed``: if one of
those fails, something is wrong with the implementation, and ``puma-control reproduce`` exits
non-zero. Other claims may fail because our models are not the report's Simscape models; each
carries the one-line physical reason shown when it does.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from puma_control.errors import UnknownNameError


class Metrics:
    """Read access to the metrics of every study, with errors that name what is missing."""

    def __init__(self, by_study: Mapping[str, Mapping[str, float]]) -> None:
        self._by_study = by_study

    def __call__(self, study: str, metric: str) -> float:
        if study not in self._by_study:
            raise UnknownNameError(f"study {study!r} did not run or failed")
        values = self._by_study[study]
        if metric not in values:
            raise UnknownNameError(f"study {study!r} has no metric {metric!r}; it has {sorted(values)}")
        return float(values[metric])


@dataclass(frozen=True)
class Verdict:
    """The outcome of checking one claim.

    Attributes:
        ours: Our value(s), formatted for the table.
        condition: The condition that was checked, in words or symbols.
        passed: Whether it holds.
    """

    ours: str
    condition: str
    passed: bool


@dataclass(frozen=True)
class Claim:
    """One claim of the source report.

    Attributes:
        key: Short identifier (``"C01"``).
        where: Where the report makes it (``"Fig. 3"``).
        statement: What the report claims.
        report_value: The report's value or wording.
        check: Computes the verdict from this run's metrics.
        guaranteed: True if the theory guarantees it for our setup.
        deviation: One-line physical reason, shown when our run does not confirm it.
    """

    key: str
    where: str
    statement: str
    report_value: str
    check: Callable[[Metrics], Verdict]
    guaranteed: bool = False
    deviation: str = ""


@dataclass(frozen=True)
class ClaimResult:
    """A claim with its verdict (``verdict`` is None if it could not be evaluated)."""

    claim: Claim
    verdict: Verdict | None
    problem: str = ""

    @property
    def status(self) -> str:
        """``"pass"``, ``"fail"`` or ``"not evaluated"``."""
        if self.verdict is None:
            return "not evaluated"
        return "pass" if self.verdict.passed else "fail"


def evaluate_claims(claims: list[Claim], metrics: Metrics) -> list[ClaimResult]:
    """Check every claim; a claim whose metrics are missing is ``not evaluated``."""
    results = []
    for claim in claims:
        try:
            results.append(ClaimResult(claim, claim.check(metrics)))
        except (UnknownNameError, KeyError, ValueError) as exc:
            results.append(ClaimResult(claim, None, str(exc)))
    return results


def failed_guarantees(results: list[ClaimResult]) -> list[ClaimResult]:
    """The guaranteed claims that failed or could not be evaluated."""
    return [r for r in results if r.claim.guaranteed and r.status != "pass"]
