"""What every claim's verdict shows, pinned, and the numbers it shows checked against the
metrics they display (issue 15: the claims group's surviving mutants changed only that text,
a scale factor of a displayed number or an edge the other tests did not reach).

The verdict texts (ours, condition, note and status) of every claim on a few synthetic metric
sets are pinned in ``tests/data/claim_verdicts.json``: a change of what the claims table shows
must be a deliberate edit of that file, made with ``python tests/test_mutation_claim_verdicts.py``
(it rewrites the file from the current checks; review its diff). The tests below it check
the displayed numbers against the metrics independently of the pin.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import sys
import typing
from pathlib import Path

import pytest

from puma_control.report.claims import Metrics
from puma_control.report.registry import all_claims, studies
from puma_control.report.typed_metrics import StudyMetrics

PINNED = Path(__file__).parent / "data" / "claim_verdicts.json"
CLAIMS = {claim.key: claim for claim in all_claims()}
KINDS = {name: study.metrics for name, study in studies().items()}
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0  # spreads the synthetic values over [0, 1) without repeats


def synthetic(cls: type, low: float, high: float, start: int = 0) -> tuple[StudyMetrics, int]:
    """An instance of a metrics class whose every number differs: the ``i``-th number (fields
    in declaration order, nested classes and tuples flattened) is ``low + (high - low) *
    frac(i * GOLDEN)``, rounded to 4 significant digits so the texts do not depend on the last
    bits of a product.

    Args:
        cls: The metrics class.
        low: Smallest value.
        high: Largest value.
        start: Index of the first number.

    Returns:
        The instance and the index after its last number.
    """
    hints = typing.get_type_hints(cls)
    values: dict[str, object] = {}
    index = start

    def number() -> float:
        nonlocal index
        index += 1
        return float(f"{low + (high - low) * math.modf(index * GOLDEN)[0]:.4g}")

    for item in dataclasses.fields(cls):
        kind = hints[item.name]
        if isinstance(kind, type) and issubclass(kind, StudyMetrics):
            values[item.name], index = synthetic(kind, low, high, index)
        elif typing.get_origin(kind) is tuple:
            values[item.name] = tuple(number() for _ in range(3))
        else:
            values[item.name] = number()
    return cls(**values), index


SETS = {
    # name: (low, high) of the synthetic numbers; small and large magnitudes reach different
    # branches (a fall below 1, ratios above and below the factors) and make a scale factor's
    # change visible in the displayed digits
    "fractions": (0.01, 0.99),
    "units": (0.5, 4.0),
    "large": (20.0, 2000.0),
    "tiny": (1e-6, 9e-6),  # numbers shown in exponent notation
    "nan": (math.nan, math.nan),  # a metric that could not be computed
}


def verdicts(low: float, high: float) -> dict[str, dict[str, object]]:
    """Every claim's verdict on one synthetic metric set, as plain data."""
    metrics = Metrics({name: synthetic(kind, low, high)[0] for name, kind in KINDS.items()})
    out = {}
    for key, claim in sorted(CLAIMS.items()):
        verdict = claim.check(metrics)
        out[key] = {
            "ours": verdict.ours,
            "condition": verdict.condition,
            "note": verdict.note,
            "passed": verdict.passed,
        }
    return out


def current() -> dict[str, dict[str, dict[str, object]]]:
    return {name: verdicts(*bounds) for name, bounds in SETS.items()}


@pytest.mark.parametrize("name", sorted(SETS))
def test_every_verdict_text_is_the_pinned_one(name):
    pinned = json.loads(PINNED.read_text())[name]
    assert set(pinned) == set(CLAIMS), "a claim was added or removed: regenerate the pin and review it"
    for key, shown in verdicts(*SETS[name]).items():
        assert shown == pinned[key], f"{key} on the {name!r} metrics shows something else than pinned"


def test_no_claim_passes_on_metrics_that_could_not_be_computed():
    assert not [key for key, shown in verdicts(*SETS["nan"]).items() if shown["passed"]]


# ----------------------------------------------------------------------------------------
# The displayed numbers against the metrics they display (independent of the pin)
# ----------------------------------------------------------------------------------------


def shown_numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)]


def all_studies(**changes: dict[str, object]) -> Metrics:
    """Synthetic metrics of every study (the 'units' set), with some fields replaced:
    ``changes[study] = {field or nested__field: value}``."""
    by_study = {name: synthetic(kind, *SETS["units"])[0] for name, kind in KINDS.items()}
    for study, fields in changes.items():
        flat, nested = {}, {}
        for key, value in fields.items():
            head, _, rest = key.partition("__")
            (nested.setdefault(head, {}).__setitem__(rest, value) if rest else flat.__setitem__(key, value))
        for head, inner in nested.items():
            flat[head] = dataclasses.replace(getattr(by_study[study], head), **inner)
        by_study[study] = dataclasses.replace(by_study[study], **flat)
    return Metrics(by_study)


def check(key: str, **changes: dict[str, object]):
    return CLAIMS[key].check(all_studies(**changes))


def test_c02_and_c17_show_metres_as_millimetres():
    verdict = check(
        "C02",
        **{
            "ct-matched": {"rms_error_joints_rad": 2e-4, "max_error_cartesian_m": 4e-4},
            "ct-mismatched": {"rms_error_joints_rad": 3e-3, "max_error_cartesian_m": 0.0375},
        },
    )
    assert "max Cartesian error 37.50 mm (94x matched)" in verdict.ours
    assert "RMS 3.00e-03 rad (15x matched)" in verdict.ours
    assert verdict.note.startswith("the path is off by 37.50 mm at most: poor only against the matched case")
    verdict = check(
        "C17",
        **{"ct-disturbed-150": {"tracking__rms_error_cartesian_m": 0.0625, "robust__rms_error_cartesian_m": 0.0125}},
    )
    assert verdict.ours == "RMS Cartesian error robust 12.5 mm, computed torque 62.5 mm"


def test_c03_shows_how_many_times_smaller_the_adaptive_error_is():
    verdict = check(
        "C03", **{"adaptive-p1000": {"tracking__rms_error_joints_rad": 0.002, "ct__rms_error_joints_rad": 0.05}}
    )
    assert verdict.ours == "RMS 2.00e-03 rad vs computed torque 5.00e-02 rad (25.0x)"


@pytest.mark.parametrize(
    ("initial", "final", "rise", "share", "passes"),
    [
        (10.0, 0.0, 0.05, "0.5 % of the fall", True),  # a fall of 10 J: 1 % of it is 0.1 J
        (10.0, 0.0, 0.5, "5 % of the fall", False),
        (0.75, 0.25, 0.001, "0.2 % of the fall", True),  # a fall below 1 J still has its share shown
        (1.0, 1.0, 0.0, "V did not fall", False),
    ],
)
def test_c05_rise_as_a_share_of_the_fall(initial, final, rise, share, passes):
    verdict = check(
        "C05",
        **{"adaptive-p1000": {"lyapunov_initial_J": initial, "lyapunov_final_J": final, "lyapunov_max_rise_J": rise}},
    )
    assert verdict.ours.endswith(f"({share})")
    assert verdict.passed is passes


def test_c28_shows_the_rates_as_shares_of_their_peaks():
    verdict = check(
        "C28",
        **{
            "parallel-force": {
                "true__filter_position_end_step2_mm": -13.5,
                "true__filter_speed_end_step2_mm_per_s": 0.25,
                "true__filter_speed_peak_step2_mm_per_s": 80.0,
                "true__filter_acceleration_end_step2_mm_per_s2": 0.5,
                "true__filter_acceleration_peak_step2_mm_per_s2": 160.0,
            }
        },
    )
    assert "position -13.50 mm; |velocity| 0.25 mm/s (0.31 % of its peak)" in verdict.ours
    assert "|acceleration| 0.5 mm/s^2 (0.31 % of its peak)" in verdict.ours
    assert verdict.passed


def test_c32_shows_the_engagement_delay_in_milliseconds():
    verdict = check(
        "C32",
        **{
            "hybrid-force": {
                "true_kdf0__first_contact_s": 0.5,
                "true_kdf0__engaged_s": 2.5,
                "true_kdf0__engagements_count": 1.0,
            }
        },
    )
    assert "(2000 ms later), 1 engagement(s)" in verdict.ours
    assert not verdict.passed


def test_c15_shows_the_longest_stretch_in_milliseconds():
    verdict = check(
        "C15",
        **{
            "robust-varying-150": {
                "phi_over_s_above_10_joint3_percent": 0.25,
                "phi_over_s_above_10_joint3_longest_s": 1.5,
            }
        },
    )
    assert verdict.ours == "phi3 > 10 |s3| during 0.25 % of the time after reaching (longest stretch 1500 ms)"


# ----------------------------------------------------------------------------------------
# Edges and shapes the checks must not blur
# ----------------------------------------------------------------------------------------


def around_the_edge(reference: float, tolerance: float) -> tuple[float, float]:
    """The last double above ``reference`` whose distance to it is below ``tolerance`` and the
    first one beyond: the tolerance's edge to the last bit (no double lies exactly on it for
    the report's values, so ``<`` and ``<=`` cannot differ there; see mutation_equivalent.md)."""
    x = reference + tolerance
    while abs(x - reference) >= tolerance:
        x = math.nextafter(x, -math.inf)
    inside = x
    while abs(x - reference) <= tolerance:
        x = math.nextafter(x, math.inf)
    return inside, x


def test_c21_tolerances_hold_to_the_last_bit():
    from puma_control.report.studies.impedance_step_claims import (
        OVERSHOOT_TOLERANCE,
        REPORT_VALUES,
        ZETA_TOLERANCE,
    )

    zeta, overshoot = REPORT_VALUES["damping_ratio"], REPORT_VALUES["overshoot_predicted_percent"]

    def passes(z: float, o: float) -> bool:
        step = {"damping_ratio_scalar": z, "overshoot_scalar_prediction_percent": o}
        return check("C21", **{"impedance-step": step}).passed

    zeta_inside, zeta_beyond = around_the_edge(zeta, ZETA_TOLERANCE)
    overshoot_inside, overshoot_beyond = around_the_edge(overshoot, OVERSHOOT_TOLERANCE)
    # next to each other: no double lies exactly on either edge
    assert (math.nextafter(zeta_inside, math.inf), math.nextafter(overshoot_inside, math.inf)) == (
        zeta_beyond,
        overshoot_beyond,
    )
    assert passes(zeta, overshoot) and passes(zeta_inside, overshoot_inside)
    assert not passes(zeta_beyond, overshoot)
    assert not passes(zeta, overshoot_beyond)
    assert (ZETA_TOLERANCE, OVERSHOOT_TOLERANCE) == (0.005, 0.1)  # "|zeta - 0.68| < 0.005", "within 0.1 point"


def test_c27_a_gap_or_a_depth_below_one_millimetre_still_counts():
    changes = {
        "true__flange_gap_to_wall_end_mm": 0.5,
        "true__reference_inside_wall_end_mm": 0.5,
        "true__joint_deviation_end_step_rad": (0.1, 0.2, 0.3),
    }
    assert check("C27", **{"parallel-force": changes}).passed


def test_c14_a_reduction_below_one_percent_still_counts():
    thinner = {"phi_reduction_joint_percent": (0.5, 0.25, 0.75)}
    assert check("C14", **{"robust-varying-150": thinner}).passed
    assert not check("C14", **{"robust-varying-150": {"phi_reduction_joint_percent": (0.5, 0.0, 0.75)}}).passed


def test_c13_a_table_with_a_missing_joint_is_an_error_not_a_verdict():
    table = {
        "table2_constant_rms_s_joint_rad_per_s": (1.0, 1.0, 1.0),
        "table2_varying_rms_s_joint_rad_per_s": (0.5, 0.5),
    }
    with pytest.raises(ValueError, match="zip"):
        check("C13", **{"robust-varying-150": table})


def test_c08_equal_f1_and_f2_are_named_equal():
    """Ours F1 = F2 where the report has F1 > F2: the note names our order as equal."""
    bound = {
        "constant_bound_joint_rad_per_s2": (100.0, 100.0, 400.0),
        "report_bound_joint_rad_per_s2": (60.0, 50.0, 390.0),
    }
    assert check("C08", **{"robust-bound": bound}).note == "ours has F1 = F2, the report the opposite"


def test_hybrid_runs_of_each_kind():
    from puma_control.report.studies.hybrid_force_claims import HybridMetrics

    metrics = synthetic(HybridMetrics, 0.5, 4.0)[0]
    expected = {
        "true": ("true_kdf0", "true_kdf100", "true_kdf1000"),
        "planar": ("planar_kdf0", "planar_kdf100", "planar_kdf1000"),
        "undamped": ("true_kdf0_undamped_ground", "true_kdf100_undamped_ground", "true_kdf1000_undamped_ground"),
    }
    for kind, names in expected.items():
        runs = metrics.runs(kind)
        assert all(run is getattr(metrics, name) for run, name in zip(runs, names, strict=True)), kind


def test_inline_fields_add_no_prefix_to_the_flat_keys():
    from puma_control.report.studies.adaptive import AdaptiveComparisonMetrics

    flat = synthetic(AdaptiveComparisonMetrics, 0.5, 4.0)[0].flat()
    assert "rms_error_joints_rad" in flat and "tracking_rms_error_joints_rad" not in flat
    assert "ct_rms_error_joints_rad" in flat  # a field that is not inline keeps its name as a prefix


if __name__ == "__main__":  # rewrite the pin from the current checks
    PINNED.write_text(json.dumps(current(), indent=1, sort_keys=True) + "\n")
    sys.stdout.write(f"wrote {PINNED}\n")
