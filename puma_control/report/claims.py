"""Claims of the source report, checked against the typed metrics of the runs just made.

A :class:`Claim` states what the report says and how to check it; its ``check`` reads only
the metrics of this run through :class:`Metrics`, as typed fields
(``m.get("ct-matched", JointTrackingMetrics).rms_error_joints_rad``), so every "ours" value
comes from the run that wrote the table and a renamed metric is an error, not a silent skip.

A claim the theory guarantees is marked ``guaranteed``: if one fails, something is wrong with
the implementation. Other claims may fail because our models are not the report's Simscape
models; each carries the one-line physical reason shown when it does.

A claim whose study did not run is "not evaluated", and that counts as a failure of the
reproduction. Any other exception raised inside a check propagates as a
:class:`~puma_control.errors.ClaimError` that names the claim.

How to add a claim: write ``check(m: Metrics) -> Verdict`` in the study's claims module,
reading fields of the study's metrics class, and add a :class:`Claim` to the study's
``claims``; then pin its expected status in ``tests/claims_pins.py``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

from puma_control.errors import ClaimError, InvalidInputError, StudyNotRunError
from puma_control.report.typed_metrics import StudyMetrics

M = TypeVar("M", bound=StudyMetrics)


class Metrics:
    """Typed read access to the metrics of every study that ran.

    Args:
        by_study: Study name -> its typed metrics.
    """

    def __init__(self, by_study: Mapping[str, StudyMetrics]) -> None:
        self._by_study = dict(by_study)

    def get(self, study: str, kind: type[M]) -> M:
        """The metrics of ``study``, checked to be of class ``kind``.

        Args:
            study: Study name.
            kind: The study's metrics class.

        Raises:
            StudyNotRunError: The study did not run or failed.
            InvalidInputError: Its metrics are of another class.
        """
        if study not in self._by_study:
            raise StudyNotRunError(f"study {study!r} did not run or failed")
        metrics = self._by_study[study]
        if not isinstance(metrics, kind):
            raise InvalidInputError(f"study {study!r} has {type(metrics).__name__} metrics, not {kind.__name__}")
        return metrics


@dataclass(frozen=True)
class Verdict:
    """The outcome of checking one claim.

    Attributes:
        ours: Our value(s), formatted for the table.
        condition: The condition that was checked, in words or symbols.
        passed: Whether it holds.
        note: Shown even when the claim passes: where our number deviates from the report's
            by more than the stated factor, that deviation and its reason.
    """

    ours: str
    condition: str
    passed: bool
    note: str = ""


@dataclass(frozen=True)
class Claim:
    """One claim of the source report.

    Attributes:
        key: Short identifier (``"C01"``).
        where: Where the report makes it (``"Fig. 3"``).
        statement: What the report claims (or, for a check of inputs or a property true by
            construction, what is checked, named as such).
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
    """A claim with its verdict (``verdict`` is None if its study did not run).

    Attributes:
        claim: The claim.
        verdict: Its verdict, or None.
        problem: Why it was not evaluated.
    """

    claim: Claim
    verdict: Verdict | None
    problem: str = ""

    @property
    def status(self) -> str:
        """``"pass"``, ``"fail"`` or ``"not evaluated"``."""
        if self.verdict is None:
            return "not evaluated"
        return "pass" if self.verdict.passed else "fail"


def evaluate_claims(claims: Sequence[Claim], metrics: Metrics) -> list[ClaimResult]:
    """Check every claim.

    Args:
        claims: The claims.
        metrics: The metrics of the studies that ran.

    Returns:
        One result per claim; a claim whose study did not run is ``not evaluated``.

    Raises:
        ClaimError: A check raised anything else; the message names the claim.
    """
    results = []
    for claim in claims:
        try:
            results.append(ClaimResult(claim, claim.check(metrics)))
        except StudyNotRunError as exc:
            results.append(ClaimResult(claim, None, str(exc)))
        except Exception as exc:
            raise ClaimError(f"claim {claim.key} ({claim.statement}) raised {type(exc).__name__}: {exc}") from exc
    return results


def failed_guarantees(results: Sequence[ClaimResult]) -> list[ClaimResult]:
    """The guaranteed claims that failed or could not be evaluated.

    Args:
        results: Evaluated claims.
    """
    return [r for r in results if r.claim.guaranteed and r.status != "pass"]


def unevaluated(results: Sequence[ClaimResult]) -> list[ClaimResult]:
    """The claims that could not be evaluated (each one is a failure of the reproduction).

    Args:
        results: Evaluated claims.
    """
    return [r for r in results if r.verdict is None]
