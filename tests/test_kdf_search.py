"""The K_df sweep's search from the prediction outwards (``search_kdf_threshold``) gives
bisection's answer (``find_kdf_threshold``), bit for bit, wherever stability is monotone in
K_df, with its bracketing probes; checked on seeded random thresholds with a stand-in for the
simulated probe, and on one real case."""

from __future__ import annotations

import math

import numpy as np
import pytest

from puma_control.errors import InvalidInputError
from puma_control.report.studies import hybrid_stability
from puma_control.report.studies.hybrid_stability import (
    StabilityProbe,
    bisection_points,
    find_kdf_threshold,
    search_kdf_threshold,
)

THRESHOLDS = 200
"""Random thresholds per bracket."""
BRACKETS = ((11091.194085797872, 44364.77634319149, 1.05), (5e3, 6e4, 1.1), (1.0, 1e6, 1.01), (100.0, 104.0, 1.05))
"""(low, high, ratio): the full sweep's bracket around the 1 ms linear model, the quick one, a
wide one with 1 % steps and a bracket already narrower than its ratio."""


def _stand_in(threshold: float, calls: list[float]):
    def probe(plant, kdf, **options):
        calls.append(kdf)
        return StabilityProbe(kdf, kdf < threshold, 0.0, 0.0, False, 1.0, 0.0, None)

    return probe


def _both(monkeypatch, threshold, low, high, ratio):
    runs: dict[str, list[float]] = {"bisection": [], "search": []}
    monkeypatch.setattr(hybrid_stability, "probe_stability", _stand_in(threshold, runs["bisection"]))
    expected, bisection = find_kdf_threshold("true", low, high, ratio=ratio)
    monkeypatch.setattr(hybrid_stability, "probe_stability", _stand_in(threshold, runs["search"]))
    found, search = search_kdf_threshold("true", low, high, ratio=ratio)
    return (expected, bisection), (found, search), runs


def _bracket(probes):
    stable = [p.kdf for p in probes if p.stable]
    unstable = [p.kdf for p in probes if not p.stable]
    return (max(stable) if stable else None, min(unstable) if unstable else None)


@pytest.mark.parametrize("low, high, ratio", BRACKETS)
def test_points_are_the_values_bisection_probes(monkeypatch, low, high, ratio):
    points = bisection_points(low, high, ratio)
    assert points[0] == low and points[-1] == high
    assert all(b / a <= ratio for a, b in zip(points, points[1:], strict=False))
    assert all(b > a for a, b in zip(points, points[1:], strict=False))
    rng = np.random.default_rng(0)
    for threshold in np.exp(rng.uniform(math.log(low), math.log(high), 30)):
        _, _, runs = _both(monkeypatch, threshold, low, high, ratio)
        assert set(runs["bisection"]) <= set(points)  # the very floats, not near them
        assert set(runs["search"]) <= set(points)


@pytest.mark.parametrize("low, high, ratio", [(1e3, 1e4, 1.0), (1e3, 1e4, 0.5), (1e4, 1e3, 1.05), (0.0, 1e3, 1.05)])
def test_a_bracket_that_cannot_shrink_is_refused_before_any_run(monkeypatch, low, high, ratio):
    calls: list[float] = []
    monkeypatch.setattr(hybrid_stability, "probe_stability", _stand_in(1.0, calls))
    with pytest.raises(InvalidInputError, match="ratio > 1"):
        search_kdf_threshold("true", low, high, ratio=ratio)
    assert calls == []


@pytest.mark.parametrize("low, high, ratio", BRACKETS)
def test_search_gives_bisections_answer_and_bracketing_probes(monkeypatch, low, high, ratio):
    rng = np.random.default_rng(1)
    span = math.log(high / low)
    thresholds = np.exp(rng.uniform(math.log(low) - 0.2 * span, math.log(high) + 0.2 * span, THRESHOLDS))
    thresholds = [*thresholds, *bisection_points(low, high, ratio)[:5]]  # on a point itself, too
    for threshold in thresholds:
        (expected, bisection), (found, search), _ = _both(monkeypatch, threshold, low, high, ratio)
        if math.isnan(expected):
            assert math.isnan(found), threshold
            continue
        assert found == expected, threshold  # bit for bit
        assert _bracket(search) == _bracket(bisection), threshold
        assert len({p.kdf for p in search}) == len(search)  # never the same run twice


def test_a_threshold_near_the_prediction_takes_fewer_runs(monkeypatch):
    low, high, ratio = BRACKETS[0]
    points = bisection_points(low, high, ratio)
    middle = points.index(float(np.sqrt(low * high)))
    for offset in (-2, -1, 0, 1):  # the bracket just below or above the prediction
        threshold = math.sqrt(points[middle + offset] * points[middle + offset + 1])
        (_, bisection), (_, search), _ = _both(monkeypatch, threshold, low, high, ratio)
        assert len(search) <= 3 < len(bisection) == 7


def test_the_search_on_simulated_runs_matches_bisection():
    """The quick sweep's bracket with 10 % steps, on the real probes (2.5 s runs)."""
    low, high, ratio = 5e3, 6e4, 1.1
    expected, bisection = find_kdf_threshold("true", low, high, ratio=ratio, duration=2.5)
    found, search = search_kdf_threshold("true", low, high, ratio=ratio, duration=2.5)
    assert found == expected
    assert _bracket(search) == _bracket(bisection)
    for probe in search:
        twin = next((p for p in bisection if p.kdf == probe.kdf), None)
        if twin is not None:  # the same run, whether the models were loaded once or per run
            assert (twin.stable, twin.oscillation_late, twin.oscillation_earlier) == (
                probe.stable,
                probe.oscillation_late,
                probe.oscillation_earlier,
            )
            np.testing.assert_array_equal(twin.result.q, probe.result.q)
