"""Every claim's check on hand-made metrics on both sides of its condition: a check whose
condition is inverted, replaced by a constant or reads the wrong field fails here (issue 15's
surviving claim mutants)."""

from __future__ import annotations

import dataclasses
import re
import typing

import pytest

from puma_control.report.claims import Metrics
from puma_control.report.registry import all_claims, studies
from puma_control.report.typed_metrics import StudyMetrics

ONE = 1.0


def build(cls: type, **overrides):
    """An instance of a metrics class with every float 1.0 and every tuple (1, 1, 1),
    nested classes built alike; ``overrides`` replace top-level fields."""
    hints = typing.get_type_hints(cls)
    values = {}
    for item in dataclasses.fields(cls):
        kind = hints[item.name]
        if item.name in overrides:
            values[item.name] = overrides[item.name]
        elif isinstance(kind, type) and issubclass(kind, StudyMetrics):
            values[item.name] = build(kind)
        elif typing.get_origin(kind) is tuple:
            values[item.name] = (ONE, ONE, ONE)
        else:
            values[item.name] = ONE
    return cls(**values)


def with_(metrics, **changes):
    """``dataclasses.replace`` of a (nested) metrics object; ``a__b=x`` replaces ``a.b``."""
    nested: dict[str, dict] = {}
    flat = {}
    for key, value in changes.items():
        head, _, rest = key.partition("__")
        if rest:
            nested.setdefault(head, {})[rest] = value
        else:
            flat[key] = value
    for head, inner in nested.items():
        flat[head] = with_(getattr(metrics, head), **inner)
    return dataclasses.replace(metrics, **flat)


CLAIMS = {claim.key: claim for claim in all_claims()}
KINDS = {name: study.metrics for name, study in studies().items()}


def base(study: str, **changes):
    return with_(build(KINDS[study]), **changes)


def passed(key: str, **by_study) -> bool:
    return CLAIMS[key].check(Metrics(by_study)).passed


def test_every_claim_is_checked_here():
    tested = {match for name in globals() if name.startswith("test_c") for match in re.findall(r"_c(\d\d)", name)}
    assert {key[1:] for key in CLAIMS} == tested


def test_c01_perfect_tracking():
    assert passed("C01", **{"ct-matched": base("ct-matched", rms_error_joints_rad=1e-5)})
    assert not passed("C01", **{"ct-matched": base("ct-matched", rms_error_joints_rad=1e-3)})


def test_c02_joint_and_cartesian_parts():
    matched = base("ct-matched", rms_error_joints_rad=1e-5, max_error_cartesian_m=1e-5)
    both = base("ct-mismatched", rms_error_joints_rad=1e-3, max_error_cartesian_m=1e-3)
    joint_only = base("ct-mismatched", rms_error_joints_rad=1e-3, max_error_cartesian_m=5e-5)
    assert passed("C02", **{"ct-matched": matched, "ct-mismatched": both})
    assert not passed("C02", **{"ct-matched": matched, "ct-mismatched": joint_only})
    assert not passed("C02", **{"ct-matched": both, "ct-mismatched": matched})


def test_c03_adaptive_beats_computed_torque():
    good = base("adaptive-p1000", tracking__rms_error_joints_rad=1e-5, ct__rms_error_joints_rad=1e-4)
    bad = base("adaptive-p1000", tracking__rms_error_joints_rad=1e-3, ct__rms_error_joints_rad=1e-4)
    assert passed("C03", **{"adaptive-p1000": good})
    assert not passed("C03", **{"adaptive-p1000": bad})


def test_c04_fast_adaptation_beats_slow():
    fast = base("adaptive-p1000", tracking__rms_error_joints_rad=1e-5)
    assert passed(
        "C04", **{"adaptive-p1000": fast, "adaptive-p1": base("adaptive-p1", tracking__rms_error_joints_rad=1e-3)}
    )
    assert not passed(
        "C04", **{"adaptive-p1000": fast, "adaptive-p1": base("adaptive-p1", tracking__rms_error_joints_rad=1e-6)}
    )


def test_c05_lyapunov_function_does_not_rise():
    def run(initial, final, rise):
        return {
            "adaptive-p1000": base(
                "adaptive-p1000", lyapunov_initial_J=initial, lyapunov_final_J=final, lyapunov_max_rise_J=rise
            )
        }

    assert passed("C05", **run(1.0, 0.1, 0.005))
    assert not passed("C05", **run(1.0, 0.1, 0.02))  # rise above 1 % of the fall
    assert not passed("C05", **run(0.1, 1.0, 0.0))  # V grew


def test_c06_parameters_need_not_converge():
    assert passed("C06", **{"adaptive-p1000": base("adaptive-p1000", base_parameter_error_final_percent=5.0)})
    assert not passed("C06", **{"adaptive-p1000": base("adaptive-p1000", base_parameter_error_final_percent=0.5)})


def test_c07_adaptive_absorbs_the_payload():
    good = base("adaptive-payload", tracking__rms_error_joints_rad=1e-4, ct__rms_error_joints_rad=1e-2)
    bad = base("adaptive-payload", tracking__rms_error_joints_rad=1e-2, ct__rms_error_joints_rad=1e-4)
    assert passed("C07", **{"adaptive-payload": good})
    assert not passed("C07", **{"adaptive-payload": bad})


def test_c08_largest_component_and_the_deviation_shown_even_on_a_pass():
    report = (254.0, 341.0, 1826.0)
    ours = base(
        "robust-bound", constant_bound_joint_rad_per_s2=(77.7, 74.8, 352.2), report_bound_joint_rad_per_s2=report
    )
    verdict = CLAIMS["C08"].check(Metrics({"robust-bound": ours}))
    assert verdict.passed
    assert "3.3-5.2x ours" in verdict.note and "F1 > F2" in verdict.note
    close = base(
        "robust-bound", constant_bound_joint_rad_per_s2=(250.0, 340.0, 1800.0), report_bound_joint_rad_per_s2=report
    )
    assert CLAIMS["C08"].check(Metrics({"robust-bound": close})).note == ""
    wrong = base(
        "robust-bound", constant_bound_joint_rad_per_s2=(77.7, 400.0, 352.2), report_bound_joint_rad_per_s2=report
    )
    assert not passed("C08", **{"robust-bound": wrong})


def test_c09_bound_independent_of_q1():
    assert passed("C09", **{"robust-bound": base("robust-bound", q1_relative_change_max_ratio=1e-15)})
    assert not passed("C09", **{"robust-bound": base("robust-bound", q1_relative_change_max_ratio=1e-6)})


def layer(study: str, inside: tuple[float, ...]):
    return base(study, layer__in_layer_after_reaching_joint_percent=inside)


@pytest.mark.parametrize(("key", "study"), [("C10", "robust-constant-150"), ("C12", "robust-matched-150")])
def test_c10_c12_every_joint_inside(key, study):
    assert passed(key, **{study: layer(study, (100.0, 100.0, 100.0))})
    assert not passed(key, **{study: layer(study, (100.0, 99.9, 100.0))})


def test_c11_some_joint_leaves_at_250_n():
    study = "robust-constant-250"
    assert passed("C11", **{study: layer(study, (100.0, 90.0, 100.0))})
    assert not passed("C11", **{study: layer(study, (100.0, 100.0, 100.0))})


def test_c13_table2_varying_smaller():
    study = "robust-varying-150"
    good = base(
        study,
        table2_constant_rms_s_joint_rad_per_s=(0.8, 1.5, 1.0),
        table2_varying_rms_s_joint_rad_per_s=(0.3, 0.3, 0.3),
    )
    equal = base(
        study,
        table2_constant_rms_s_joint_rad_per_s=(0.8, 1.5, 1.0),
        table2_varying_rms_s_joint_rad_per_s=(0.8, 1.5, 1.0),
    )
    assert passed("C13", **{study: good})
    assert not passed("C13", **{study: equal})


def test_c14_thinner_layer():
    study = "robust-varying-150"
    assert passed("C14", **{study: base(study, phi_reduction_joint_percent=(30.0, 20.0, 9.0))})
    assert not passed("C14", **{study: base(study, phi_reduction_joint_percent=(30.0, 0.0, 9.0))})


def test_c15_order_of_magnitude_at_moments():
    study = "robust-varying-150"
    assert passed("C15", **{study: base(study, phi_over_s_above_10_joint3_percent=2.0)})
    assert not passed("C15", **{study: base(study, phi_over_s_above_10_joint3_percent=0.05)})


def test_c16_computed_torque_leaves_on_every_joint():
    study = "ct-disturbed-150"
    assert passed("C16", **{study: layer(study, (1.0, 18.0, 0.3))})
    assert not passed("C16", **{study: layer(study, (1.0, 100.0, 0.3))})


def test_c17_robust_path_closer():
    study = "ct-disturbed-150"
    good = base(study, tracking__rms_error_cartesian_m=0.6, robust__rms_error_cartesian_m=0.03)
    bad = base(study, tracking__rms_error_cartesian_m=0.03, robust__rms_error_cartesian_m=0.6)
    assert passed("C17", **{study: good})
    assert not passed("C17", **{study: bad})


def wall(**changes):
    return {"impedance-wall": base("impedance-wall", displacement_expected_mm=200.0, **changes)}


def test_c18_c19_displacement():
    assert passed("C18", **wall(displacement_along_push_planar_mm=200.3))
    assert not passed("C18", **wall(displacement_along_push_planar_mm=198.5))
    assert passed("C19", **wall(displacement_along_push_true_mm=196.5))
    assert not passed("C19", **wall(displacement_along_push_true_mm=199.5))


def test_c20_sag():
    assert passed("C20", **wall(z_displacement_payload_mm=-19.6, z_sag_expected_payload_mm=-19.62))
    assert not passed("C20", **wall(z_displacement_payload_mm=-18.0, z_sag_expected_payload_mm=-19.62))


def step(**changes):
    return {"impedance-step": base("impedance-step", **changes)}


def test_c21_input_check_and_the_reports_arithmetic():
    assert passed("C21", **step(damping_ratio_scalar=0.6829, overshoot_scalar_prediction_percent=5.13))
    assert not passed("C21", **step(damping_ratio_scalar=0.6829, overshoot_scalar_prediction_percent=5.30))
    assert not passed("C21", **step(damping_ratio_scalar=0.70, overshoot_scalar_prediction_percent=5.13))


def test_c22_c23_c24_overshoots():
    assert passed("C22", **step(overshoot_planar_20N_percent=5.0, overshoot_scalar_prediction_percent=5.3))
    assert not passed("C22", **step(overshoot_planar_20N_percent=0.8, overshoot_scalar_prediction_percent=5.3))
    assert passed("C23", **step(overshoot_true_20N_percent=9.5, overshoot_planar_20N_percent=5.0))
    assert not passed("C23", **step(overshoot_true_20N_percent=5.5, overshoot_planar_20N_percent=5.0))
    check = {"overshoot_linear_coupled_check_pose_percent": 1.17}
    assert passed("C24", **step(overshoot_linear_check_pose_planar_2N_percent=1.19, **check))
    assert not passed("C24", **step(overshoot_linear_check_pose_planar_2N_percent=1.8, **check))


def parallel(**changes):
    return {"parallel-force": base("parallel-force", **{f"true__{k}": v for k, v in changes.items()})}


def test_c25_settling():
    assert passed("C25", **parallel(settling_time_step_s=(2.1, 2.2, 2.05)))
    assert not passed("C25", **parallel(settling_time_step_s=(2.1, 1.3, 2.05)))


def test_c26_zero_error_in_the_steps_in_contact():
    contact = {"in_contact_end_step_percent": (100.0, 100.0, 0.0)}
    assert passed("C26", **parallel(force_error_end_step_N=(0.03, -0.01, 5.0), **contact))
    assert not passed("C26", **parallel(force_error_end_step_N=(0.03, -0.2, 0.0), **contact))
    lost = {"in_contact_end_step_percent": (100.0, 50.0, 0.0)}
    assert not passed("C26", **parallel(force_error_end_step_N=(0.03, -0.01, 0.0), **lost))


def test_c27_force_priority():
    good = {"flange_gap_to_wall_end_mm": 10.0, "reference_inside_wall_end_mm": 30.0}
    assert passed("C27", **parallel(joint_deviation_end_step_rad=(0.01, 0.07, 0.2), **good))
    assert not passed("C27", **parallel(joint_deviation_end_step_rad=(0.01, 0.3, 0.2), **good))
    touching = {"flange_gap_to_wall_end_mm": -1.0, "reference_inside_wall_end_mm": 30.0}
    assert not passed("C27", **parallel(joint_deviation_end_step_rad=(0.01, 0.07, 0.2), **touching))


def test_c28_filter_position_held_while_its_rates_vanish():
    rates = {
        "filter_speed_peak_step2_mm_per_s": 40.0,
        "filter_acceleration_peak_step2_mm_per_s2": 500.0,
        "filter_acceleration_end_step2_mm_per_s2": 0.3,
    }
    assert passed("C28", **parallel(filter_position_end_step2_mm=-13.5, filter_speed_end_step2_mm_per_s=0.1, **rates))
    assert not passed(
        "C28", **parallel(filter_position_end_step2_mm=-13.5, filter_speed_end_step2_mm_per_s=2.0, **rates)
    )
    assert not passed(
        "C28", **parallel(filter_position_end_step2_mm=0.01, filter_speed_end_step2_mm_per_s=0.1, **rates)
    )


def hybrid(**changes):
    return {"hybrid-force": base("hybrid-force", **changes)}


def test_c29_heavy_oscillation():
    assert passed("C29", **hybrid(true_kdf0__force_peak_to_peak_N=5.8))
    assert not passed("C29", **hybrid(true_kdf0__force_peak_to_peak_N=1.0))


def test_c30_out_of_phase():
    assert passed("C30", **hybrid(true_kdf0_undamped_ground__force_z_error_phase_deg=-170.0))
    assert not passed("C30", **hybrid(true_kdf0_undamped_ground__force_z_error_phase_deg=-99.0))


def test_c31_damping_helps():
    ordered = {"true_kdf0__force_peak_to_peak_N": 5.8, "true_kdf100__force_peak_to_peak_N": 4.2}
    assert passed("C31", **hybrid(true_kdf1000__force_peak_to_peak_N=0.35, **ordered))
    assert not passed("C31", **hybrid(true_kdf1000__force_peak_to_peak_N=4.5, **ordered))


def test_c32_engages_within_one_control_period_once():
    def run(contact, engaged, count):
        return hybrid(
            true_kdf0__first_contact_s=contact, true_kdf0__engaged_s=engaged, true_kdf0__engagements_count=count
        )

    assert passed("C32", **run(0.852, 0.852, 1.0))
    assert passed("C32", **run(0.852, 0.853, 1.0))
    assert not passed("C32", **run(0.852, 0.9, 1.0))  # later engagement
    assert not passed("C32", **run(0.852, 0.851, 1.0))  # before contact
    assert not passed("C32", **run(0.852, 0.852, 2.0))


def test_c33_nonzero_steady_state_error():
    assert passed(
        "C33", **hybrid(true_kdf100__steady_state_force_error_N=0.12, true_kdf1000__steady_state_force_error_N=-0.24)
    )
    assert not passed(
        "C33", **hybrid(true_kdf100__steady_state_force_error_N=0.12, true_kdf1000__steady_state_force_error_N=1e-9)
    )


def test_c34_kdf_threshold_near_1400():
    sweep = "hybrid-kdf-sweep"
    assert passed("C34", **{sweep: base(sweep, kdf_threshold_true_1ms_Ns_per_m=1400.0)})
    assert not passed("C34", **{sweep: base(sweep, kdf_threshold_true_1ms_Ns_per_m=20787.0)})


def test_c35_hybrid_faster_than_parallel():
    par = parallel(settling_time_step_s=(1.67, 1.3, 0.3))
    assert passed("C35", **hybrid(true_kdf100__force_settling_time_s=0.62), **par)
    assert not passed("C35", **hybrid(true_kdf100__force_settling_time_s=2.0), **par)


@pytest.mark.parametrize("key", sorted(CLAIMS))
def test_every_verdict_shows_our_value_and_its_condition_as_text(key):
    verdict = CLAIMS[key].check(Metrics({name: build(kind) for name, kind in KINDS.items()}))
    assert isinstance(verdict.ours, str) and verdict.ours.strip()
    assert isinstance(verdict.condition, str) and verdict.condition.strip()
    assert isinstance(verdict.note, str)
    assert isinstance(verdict.passed, bool)


# ----------------------------------------------------------------------------------------
# Conditions at their edges: a strict "<" or ">" in the report's statement does not hold at
# equality (values chosen exactly representable, so the edge is the edge)
# ----------------------------------------------------------------------------------------


def test_c01_at_the_edge():
    from puma_control.report.studies.computed_torque import PERFECT_RMS_RAD

    assert not passed("C01", **{"ct-matched": base("ct-matched", rms_error_joints_rad=PERFECT_RMS_RAD)})


def test_c18_c19_c20_at_the_edges():
    # expected 200 mm; |d - F/K| = 1 mm exactly is not "< 1 mm", short by 1 mm is not "more than"
    assert not passed("C18", **wall(displacement_along_push_planar_mm=201.0))
    assert not passed("C18", **wall(displacement_along_push_planar_mm=199.0))
    assert not passed("C19", **wall(displacement_along_push_true_mm=199.0))
    assert not passed("C20", **wall(z_displacement_payload_mm=-19.5, z_sag_expected_payload_mm=-20.0))


def bound(ours, report):
    return {
        "robust-bound": base("robust-bound", constant_bound_joint_rad_per_s2=ours, report_bound_joint_rad_per_s2=report)
    }


def c08_note(ours, report) -> str:
    return CLAIMS["C08"].check(Metrics(bound(ours, report))).note


def test_c08_factor_and_order_deviations_at_their_edges():
    # the report's F exactly 2x or 0.5x ours is not "more than 2x"
    assert c08_note((100.0, 50.0, 400.0), (200.0, 100.0, 800.0)) == ""
    assert c08_note((100.0, 50.0, 400.0), (50.0, 25.0, 200.0)) == ""
    assert c08_note((100.0, 50.0, 400.0), (80.0, 40.0, 320.0)) == ""  # 0.8x: close
    factor = c08_note((100.0, 50.0, 400.0), (250.0, 125.0, 1000.0))
    assert factor == (
        "deviation: the report's F is 2.5-2.5x ours (more than 2x): F scales with H^-1 J^T, and the report's "
        "Simscape arm had less effective inertia than Corke's table"
    )
    # order of F1 and F2: ours F2 > F1 where the report has F1 > F2, both named
    assert c08_note((50.0, 100.0, 400.0), (60.0, 50.0, 390.0)) == "ours has F2 > F1, the report the opposite"
    assert c08_note((100.0, 50.0, 400.0), (50.0, 60.0, 390.0)) == "ours has F1 > F2, the report the opposite"
    # equal F1 and F2 on either side are not "F1 > F2"
    assert c08_note((50.0, 100.0, 400.0), (60.0, 60.0, 390.0)) == ""
    assert c08_note((100.0, 100.0, 400.0), (50.0, 60.0, 390.0)) == ""
    # both deviations, separated
    both = c08_note((50.0, 100.0, 400.0), (300.0, 200.0, 1000.0))
    assert both.endswith("Corke's table; ours has F2 > F1, the report the opposite")
    # F3 equal to F1 is not "the largest"
    assert not passed("C08", **bound((400.0, 100.0, 400.0), (254.0, 341.0, 1826.0)))


def test_c08_a_report_value_per_joint_or_an_error():
    with pytest.raises(ValueError):
        CLAIMS["C08"].check(Metrics(bound((100.0, 50.0, 400.0), (254.0, 341.0))))


def ct_pair(joint: tuple[float, float], cartesian: tuple[float, float]):
    """ct-matched and ct-mismatched with the given (matched, mismatched) RMS joint and max Cartesian errors."""
    return {
        "ct-matched": base("ct-matched", rms_error_joints_rad=joint[0], max_error_cartesian_m=cartesian[0]),
        "ct-mismatched": base("ct-mismatched", rms_error_joints_rad=joint[1], max_error_cartesian_m=cartesian[1]),
    }


def adaptive(**changes):
    return {"adaptive-p1000": base("adaptive-p1000", **changes)}


def varying(**changes):
    return {"robust-varying-150": base("robust-varying-150", **changes)}


EDGES = [
    # (claim, metrics, passes): each condition at equality, exactly representable
    ("C02", ct_pair((0.125, 1.25), (0.25, 5.0)), False),  # joint ratio exactly 10: not "> 10x"
    ("C02", ct_pair((0.125, 2.5), (0.25, 2.5)), False),  # Cartesian ratio exactly 10
    ("C02", ct_pair((0.125, 2.5), (0.25, 5.0)), True),
    ("C03", adaptive(tracking__rms_error_joints_rad=0.5, ct__rms_error_joints_rad=0.5), False),
    (
        "C04",
        {
            **adaptive(tracking__rms_error_joints_rad=0.5),
            "adaptive-p1": base("adaptive-p1", tracking__rms_error_joints_rad=0.5),
        },
        False,
    ),
    ("C05", adaptive(lyapunov_initial_J=1.0, lyapunov_final_J=0.0, lyapunov_max_rise_J=0.01), False),
    ("C05", adaptive(lyapunov_initial_J=1.0, lyapunov_final_J=0.0, lyapunov_max_rise_J=0.0), True),
    ("C06", adaptive(base_parameter_error_final_percent=1.0), False),
    (
        "C07",
        {
            "adaptive-payload": base(
                "adaptive-payload", tracking__rms_error_joints_rad=0.5, ct__rms_error_joints_rad=0.5
            )
        },
        False,
    ),
    ("C09", {"robust-bound": base("robust-bound", q1_relative_change_max_ratio=1e-9)}, False),
    (
        "C13",
        varying(
            table2_constant_rms_s_joint_rad_per_s=(1.0, 1.0, 1.0), table2_varying_rms_s_joint_rad_per_s=(0.5, 0.99, 0.5)
        ),
        False,
    ),
    (
        "C13",
        varying(
            table2_constant_rms_s_joint_rad_per_s=(1.0, 1.0, 1.0), table2_varying_rms_s_joint_rad_per_s=(0.5, 0.98, 0.5)
        ),
        True,
    ),
    ("C15", varying(phi_over_s_above_10_joint3_percent=1.0), True),  # ">= 1 %"
    ("C16", {"ct-disturbed-150": layer("ct-disturbed-150", (50.0, 100.0, 50.0))}, False),
    (
        "C17",
        {
            "ct-disturbed-150": base(
                "ct-disturbed-150", tracking__rms_error_cartesian_m=0.5, robust__rms_error_cartesian_m=0.5
            )
        },
        False,
    ),
    ("C22", step(overshoot_planar_20N_percent=6.0, overshoot_scalar_prediction_percent=5.0), False),
    ("C22", step(overshoot_planar_20N_percent=4.0, overshoot_scalar_prediction_percent=5.0), False),
    ("C23", step(overshoot_true_20N_percent=7.0, overshoot_planar_20N_percent=6.0), False),
    (
        "C24",
        step(overshoot_linear_check_pose_planar_2N_percent=1.5, overshoot_linear_coupled_check_pose_percent=1.0),
        False,
    ),
    (
        "C24",
        step(overshoot_linear_check_pose_planar_2N_percent=0.5, overshoot_linear_coupled_check_pose_percent=1.0),
        False,
    ),
    ("C25", parallel(settling_time_step_s=(2.0, 3.0, 2.5)), True),  # "between 2 and 3 s", ends included
    ("C25", parallel(settling_time_step_s=(2.0, 3.0, 3.25)), False),
    ("C26", parallel(force_error_end_step_N=(0.1, 0.0, 5.0), in_contact_end_step_percent=(100.0, 100.0, 0.0)), False),
    ("C26", parallel(force_error_end_step_N=(0.0, -0.1, 5.0), in_contact_end_step_percent=(100.0, 100.0, 0.0)), False),
    (
        "C27",
        parallel(
            flange_gap_to_wall_end_mm=0.0,
            reference_inside_wall_end_mm=30.0,
            joint_deviation_end_step_rad=(0.1, 0.1, 0.2),
        ),
        False,
    ),
    (
        "C27",
        parallel(
            flange_gap_to_wall_end_mm=10.0,
            reference_inside_wall_end_mm=0.0,
            joint_deviation_end_step_rad=(0.1, 0.1, 0.2),
        ),
        False,
    ),
    (
        "C27",
        parallel(
            flange_gap_to_wall_end_mm=10.0,
            reference_inside_wall_end_mm=30.0,
            joint_deviation_end_step_rad=(0.1, 0.2, 0.2),
        ),
        True,
    ),
    ("C29", hybrid(true_kdf0__force_peak_to_peak_N=2.0), False),
    ("C30", hybrid(true_kdf0_undamped_ground__force_z_error_phase_deg=150.0), False),
    ("C30", hybrid(true_kdf0_undamped_ground__force_z_error_phase_deg=160.0), True),
    (
        "C31",
        hybrid(
            true_kdf0__force_peak_to_peak_N=5.0,
            true_kdf100__force_peak_to_peak_N=5.0,
            true_kdf1000__force_peak_to_peak_N=1.0,
        ),
        False,
    ),
    (
        "C31",
        hybrid(
            true_kdf0__force_peak_to_peak_N=5.0,
            true_kdf100__force_peak_to_peak_N=1.0,
            true_kdf1000__force_peak_to_peak_N=1.0,
        ),
        False,
    ),
    ("C33", hybrid(true_kdf100__steady_state_force_error_N=0.05, true_kdf1000__steady_state_force_error_N=1.0), False),
    ("C33", hybrid(true_kdf100__steady_state_force_error_N=1.0, true_kdf1000__steady_state_force_error_N=-0.05), False),
    ("C34", {"hybrid-kdf-sweep": base("hybrid-kdf-sweep", kdf_threshold_true_1ms_Ns_per_m=1000.0)}, True),
    ("C34", {"hybrid-kdf-sweep": base("hybrid-kdf-sweep", kdf_threshold_true_1ms_Ns_per_m=2000.0)}, True),
    ("C34", {"hybrid-kdf-sweep": base("hybrid-kdf-sweep", kdf_threshold_true_1ms_Ns_per_m=999.0)}, False),
    (
        "C35",
        {**hybrid(true_kdf100__force_settling_time_s=1.5), **parallel(settling_time_step_s=(1.5, 1.0, 1.0))},
        False,
    ),
    (
        "C35",
        {**hybrid(true_kdf100__force_settling_time_s=1.25), **parallel(settling_time_step_s=(1.5, 1.0, 1.0))},
        True,
    ),
]


@pytest.mark.parametrize(("key", "metrics", "passes"), EDGES, ids=[f"{key}-{i}" for i, (key, _, _) in enumerate(EDGES)])
def test_conditions_at_their_edges(key, metrics, passes):
    assert passed(key, **metrics) is passes


def test_c28_rates_and_offset_at_their_edges():
    rates = {"filter_speed_peak_step2_mm_per_s": 100.0, "filter_acceleration_peak_step2_mm_per_s2": 100.0}
    held = {"filter_position_end_step2_mm": -13.5, "filter_acceleration_end_step2_mm_per_s2": 0.5, **rates}
    assert not passed("C28", **parallel(filter_speed_end_step2_mm_per_s=1.0, **held))  # exactly 1 % of the peak
    assert passed("C28", **parallel(filter_speed_end_step2_mm_per_s=0.5, **held))
    speed = {"filter_position_end_step2_mm": -13.5, "filter_speed_end_step2_mm_per_s": 0.5, **rates}
    assert not passed("C28", **parallel(filter_acceleration_end_step2_mm_per_s2=1.0, **speed))
    small = {"filter_speed_end_step2_mm_per_s": 0.5, "filter_acceleration_end_step2_mm_per_s2": 0.5, **rates}
    assert not passed("C28", **parallel(filter_position_end_step2_mm=0.1, **small))  # not "> 0.1 mm"
    assert passed("C28", **parallel(filter_position_end_step2_mm=0.125, **small))


def test_c32_engagement_exactly_one_control_period_after_contact():
    from puma_control.report.studies.hybrid_force_claims import ENGAGEMENT_DELAY_S

    run = hybrid(
        true_kdf0__first_contact_s=0.5, true_kdf0__engaged_s=0.5 + ENGAGEMENT_DELAY_S, true_kdf0__engagements_count=1.0
    )
    assert passed("C32", **run)
    late = hybrid(
        true_kdf0__first_contact_s=0.5,
        true_kdf0__engaged_s=0.5 + 2 * ENGAGEMENT_DELAY_S,
        true_kdf0__engagements_count=1.0,
    )
    assert not passed("C32", **late)
    never = hybrid(true_kdf0__first_contact_s=0.5, true_kdf0__engaged_s=0.5, true_kdf0__engagements_count=0.0)
    assert not passed("C32", **never)


def test_c02_shows_how_far_off_the_path_is_in_millimetres():
    verdict = CLAIMS["C02"].check(Metrics(ct_pair((1e-5, 1e-3), (1e-5, 0.05))))
    assert "max Cartesian error 50.00 mm (5000x matched)" in verdict.ours
    assert verdict.note.startswith("the path is off by 50.00 mm at most")


def test_c15_shows_the_longest_stretch_in_milliseconds():
    verdict = CLAIMS["C15"].check(
        Metrics(varying(phi_over_s_above_10_joint3_percent=2.0, phi_over_s_above_10_joint3_longest_s=2.0))
    )
    assert "during 2 % of the time after reaching (longest stretch 2000 ms)" in verdict.ours
