"""Scheduling from the durations the last reproduction recorded, with a neutral fallback."""

from __future__ import annotations

import math

from puma_control.report.schedule import DURATIONS_FILE, longest_first, read_durations, record_durations


def test_recorded_durations_round_trip_and_order_longest_first(tmp_path):
    record_durations(tmp_path, {"a": 1.0, "b": 30.0, "c": math.nan, "d": 5.0})
    durations = read_durations(tmp_path)
    assert durations == {"a": 1.0, "b": 30.0, "d": 5.0}
    assert longest_first(["a", "b", "c", "d", "e"], durations) == ["b", "d", "a", "c", "e"]


def test_without_a_readable_record_the_order_is_the_registrys(tmp_path):
    assert read_durations(tmp_path) == {}
    (tmp_path / DURATIONS_FILE).write_text("{not json")
    assert read_durations(tmp_path) == {}
    (tmp_path / DURATIONS_FILE).write_text('{"a": -1, "b": "slow", "c": 2}')
    assert read_durations(tmp_path) == {"c": 2.0}
    assert longest_first(["x", "y"], {}) == ["x", "y"]


def test_a_study_without_a_record_is_placed_by_its_typical_duration():
    typical = {"slow": 30.0, "fast": 1.0}
    assert longest_first(["fast", "new", "slow"], {}, typical) == ["slow", "fast", "new"]
    # a record wins over the typical duration
    assert longest_first(["fast", "new", "slow"], {"fast": 50.0}, typical) == ["fast", "slow", "new"]


def test_every_study_of_the_report_has_a_typical_duration():
    from puma_control.report import study_names
    from puma_control.report.schedule import TYPICAL_TASK_SECONDS

    assert set(study_names()) <= set(TYPICAL_TASK_SECONDS)
    assert longest_first(study_names(), {})[0] == max(TYPICAL_TASK_SECONDS, key=TYPICAL_TASK_SECONDS.get)


def test_timings_record_the_main_stages_and_each_study_task(tmp_path):
    import json

    from puma_control.report.schedule import TIMINGS_FILE, record_timings

    stages = {"prepare": 0.1, "studies": 5.0, "claims": 0.2, "report": 0.3}
    record_timings(tmp_path, stages, {"a": {"run": 1.0, "results": 0.5, "figures": 2.0}, "b": {"run": 3.0}})
    record = json.loads((tmp_path / TIMINGS_FILE).read_text())
    assert record["main_process_s"] == stages
    assert record["study_tasks_total_s"] == {"run": 4.0, "results": 0.5, "figures": 2.0}
    assert record["study_tasks_s"]["a"] == {"run": 1.0, "results": 0.5, "figures": 2.0}
