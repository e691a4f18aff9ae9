"""Claim evaluation: a study that did not run leaves its claims "not evaluated" (a failure of
the reproduction), any other exception in a check is an error naming the claim, and metrics
are read with their class checked."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from puma_control.errors import ClaimError, InvalidInputError, StudyNotRunError
from puma_control.report.claims import (
    Claim,
    ClaimResult,
    Metrics,
    Verdict,
    evaluate_claims,
    failed_guarantees,
    unevaluated,
)
from puma_control.report.typed_metrics import StudyMetrics


@dataclass(frozen=True, kw_only=True)
class _Error(StudyMetrics):
    error_m: float


@dataclass(frozen=True, kw_only=True)
class _Other(StudyMetrics):
    error_m: float


def _small(m: Metrics) -> Verdict:
    value = m.get("run", _Error).error_m
    return Verdict(f"{value:g} m", "< 1 m", value < 1.0)


def _broken(m: Metrics) -> Verdict:
    return Verdict("", "", 1 / 0 > 0)  # a coding error in a claim


def _claim(key: str, check, guaranteed: bool = False) -> Claim:
    return Claim(key, "Fig. 1", f"statement of {key}", "-", check, guaranteed=guaranteed)


def test_metrics_are_read_by_study_and_class():
    metrics = Metrics({"run": _Error(error_m=0.5)})
    assert metrics.get("run", _Error).error_m == 0.5
    with pytest.raises(StudyNotRunError, match="study 'walk' did not run"):
        metrics.get("walk", _Error)
    with pytest.raises(InvalidInputError, match="study 'run' has _Error metrics, not _Other"):
        metrics.get("run", _Other)


def test_statuses_guarantees_and_unevaluated_claims():
    claims = [_claim("C01", _small, guaranteed=True), _claim("C02", _small), _claim("C03", _small, True)]
    passing = evaluate_claims(claims, Metrics({"run": _Error(error_m=0.5)}))
    assert [r.status for r in passing] == ["pass", "pass", "pass"]
    assert passing[0].verdict == Verdict("0.5 m", "< 1 m", True)
    assert failed_guarantees(passing) == [] and unevaluated(passing) == []

    failing = evaluate_claims(claims, Metrics({"run": _Error(error_m=2.0)}))
    assert [r.status for r in failing] == ["fail", "fail", "fail"]
    assert [r.claim.key for r in failed_guarantees(failing)] == ["C01", "C03"]
    assert unevaluated(failing) == []

    missing = evaluate_claims(claims, Metrics({}))
    assert [r.status for r in missing] == ["not evaluated"] * 3
    assert missing[1].verdict is None and "study 'run' did not run" in missing[1].problem
    assert [r.claim.key for r in unevaluated(missing)] == ["C01", "C02", "C03"]
    # a guaranteed claim that could not be evaluated is not a passed guarantee either
    assert [r.claim.key for r in failed_guarantees(missing)] == ["C01", "C03"]


def test_a_claim_that_raises_is_an_error_naming_it():
    claims = [_claim("C01", _small), _claim("C07", _broken)]
    with pytest.raises(
        ClaimError, match=r"claim C07 \(statement of C07\) raised ZeroDivisionError: division by zero"
    ) as info:
        evaluate_claims(claims, Metrics({"run": _Error(error_m=0.5)}))
    assert isinstance(info.value.__cause__, ZeroDivisionError)


def test_a_result_without_a_verdict_is_not_evaluated():
    result = ClaimResult(_claim("C09", _small), None, "no run")
    assert result.status == "not evaluated" and result.problem == "no run"
    assert ClaimResult(_claim("C09", _small), Verdict("", "", False)).problem == ""
    assert Verdict("1", "x", True).note == ""
    assert _claim("C09", _small).deviation == "" and not _claim("C09", _small).guaranteed
