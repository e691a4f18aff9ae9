"""Typed study metrics: flat names by the documented rules, the exact inverse, and errors that
name the class and key; every registered study declares a metrics class and only claims
whose study exists."""

from __future__ import annotations

from dataclasses import FrozenInstanceError, dataclass

import pytest

from puma_control.errors import InvalidInputError
from puma_control.report.registry import all_claims, get_study, studies
from puma_control.report.typed_metrics import StudyMetrics, indexed_key, inline


@dataclass(frozen=True, kw_only=True)
class Inner(StudyMetrics):
    rms_error_joint_rad: tuple[float, ...]
    joint_deviation_end_step_rad: tuple[float, ...]
    peak_N: float


@dataclass(frozen=True, kw_only=True)
class Outer(StudyMetrics):
    main: Inner = inline()
    ct: Inner
    total_s: float


def example() -> Outer:
    return Outer(
        main=Inner(rms_error_joint_rad=(1.0, 2.0), joint_deviation_end_step_rad=(3.0,), peak_N=4.0),
        ct=Inner(rms_error_joint_rad=(5.0, 6.0, 7.0), joint_deviation_end_step_rad=(), peak_N=8.0),
        total_s=9.0,
    )


def test_flat_names_follow_the_rules():
    assert example().flat() == {
        "rms_error_joint1_rad": 1.0,
        "rms_error_joint2_rad": 2.0,
        "joint_deviation_end_step1_rad": 3.0,
        "peak_N": 4.0,
        "ct_rms_error_joint1_rad": 5.0,
        "ct_rms_error_joint2_rad": 6.0,
        "ct_rms_error_joint3_rad": 7.0,
        "ct_peak_N": 8.0,
        "total_s": 9.0,
    }


def test_metrics_are_a_read_only_mapping_and_frozen():
    metrics = example()
    assert metrics["ct_peak_N"] == 8.0 and len(metrics) == 9 and "total_s" in metrics
    with pytest.raises(KeyError):
        metrics["missing"]
    with pytest.raises(FrozenInstanceError):
        metrics.total_s = 1.0  # type: ignore[misc]


def test_from_flat_inverts_flat():
    metrics = example()
    assert Outer.from_flat(metrics.flat()) == metrics


def test_from_flat_names_a_missing_key():
    flat = example().flat()
    del flat["ct_peak_N"]
    with pytest.raises(InvalidInputError, match="Inner: missing metric 'ct_peak_N'"):
        Outer.from_flat(flat)


def test_indexed_key_needs_an_index_word():
    assert indexed_key("in_layer_after_reaching_joint_percent", 3) == "in_layer_after_reaching_joint3_percent"
    with pytest.raises(InvalidInputError, match="needs 'joint', 'step' or 'probe'"):
        indexed_key("rms_error_rad", 1)


def test_every_study_declares_its_metrics_and_its_claims_read_registered_studies():
    import puma_control.report.studies  # noqa: F401

    registered = studies()
    assert len(registered) == 18
    for study in registered.values():
        assert issubclass(study.metrics, StudyMetrics)
        assert study.setup and study.summary
    keys = [claim.key for claim in all_claims()]
    assert keys == sorted(set(keys)) and len(keys) == 35
    assert get_study("ct-matched") is registered["ct-matched"]


def test_a_study_returning_other_metrics_is_an_error(monkeypatch):
    from puma_control.report.registry import Study, StudyRun

    study = Study("x", "x", "x", lambda quick: StudyRun({}, example(), 0.0), Inner)
    with pytest.raises(InvalidInputError, match="returned Outer, not Inner"):
        study.run(quick=True)


def test_metrics_json_round_trips_through_the_typed_class(tmp_path):
    import json

    from puma_control.report.registry import ScenarioRun

    run = ScenarioRun("x", {}, example(), ["a note"], None, 1.0)
    run.save(tmp_path)
    saved = json.loads((tmp_path / "x__metrics.json").read_text())
    assert Outer.from_flat(saved["metrics"]) == example()
    assert saved["notes"] == ["a note"]


def test_a_nested_field_declared_inline_adds_no_prefix():
    # declared inside the test, so that inline() runs while the test does (mutation testing
    # reaches only code called by a test, not code run at import)
    @dataclass(frozen=True, kw_only=True)
    class Wrapper(StudyMetrics):
        inner: Inner = inline()
        named: Inner

    part = Inner(rms_error_joint_rad=(1.0,), joint_deviation_end_step_rad=(), peak_N=2.0)
    assert Wrapper(inner=part, named=part).flat() == {
        "rms_error_joint1_rad": 1.0,
        "peak_N": 2.0,
        "named_rms_error_joint1_rad": 1.0,
        "named_peak_N": 2.0,
    }
