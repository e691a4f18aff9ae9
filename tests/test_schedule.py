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
