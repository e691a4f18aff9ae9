"""The typed metrics of ``parallel-force`` and its claims C25-C28."""

from __future__ import annotations

from dataclasses import dataclass

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined
from puma_control.report.typed_metrics import StudyMetrics

SETTLING_RANGE_S = (2.0, 3.0)
"""C25: "just over 2 s", in [s]."""
FORCE_ERROR_TOLERANCE_N = 0.1
"""C26: largest end-of-step force error in contact, in [N]."""
IN_CONTACT_STEPS = 2
"""C26: the steps whose desired force is not zero (25 N, 15 N); in the third the flange is off the wall."""
FILTER_OFFSET_MM = 0.1
"""C28: smallest filter position that counts as a correction, in [mm]."""
VANISHED_SHARE = 0.01
"""C28: the filter's speed and acceleration over the last 0.2 s of step 2 count as vanished
below this share of their peaks during the step."""


@dataclass(frozen=True, kw_only=True)
class ParallelRunMetrics(StudyMetrics):
    """One parallel run, per desired-force step (1: 25 N, 2: 15 N, 3: 0 N).

    Attributes:
        settling_time_step_s: Force settling time into the 2 % band, in [s].
        overshoot_step_percent: Force overshoot, in [%].
        force_error_end_step_N: Mean ``f_d - f`` over the last 0.2 s of the step, in [N].
        joint_deviation_end_step_rad: Mean ``|q - IK(p_d)|`` there, in [rad].
        in_contact_end_step_percent: Share of those samples in contact with the wall, in [%].
        flange_gap_to_wall_end_mm: Flange's distance outside the wall surface at the end, in [mm].
        reference_inside_wall_end_mm: How far ``p_d`` lies inside the wall at the end, in [mm].
        filter_position_end_step2_mm: Filter position ``p_f`` along the push at the end of step 2, in [mm].
        filter_speed_end_step2_mm_per_s: Largest ``|p_f'|`` over the last 0.2 s of step 2, in [mm/s].
        filter_speed_peak_step2_mm_per_s: Largest ``|p_f'|`` during step 2, in [mm/s].
        filter_acceleration_end_step2_mm_per_s2: Largest ``|p_f''|`` over its last 0.2 s, in [mm/s^2].
        filter_acceleration_peak_step2_mm_per_s2: Largest ``|p_f''|`` during step 2, in [mm/s^2].
    """

    settling_time_step_s: tuple[float, ...]
    overshoot_step_percent: tuple[float, ...]
    force_error_end_step_N: tuple[float, ...]
    joint_deviation_end_step_rad: tuple[float, ...]
    in_contact_end_step_percent: tuple[float, ...]
    flange_gap_to_wall_end_mm: float
    reference_inside_wall_end_mm: float
    filter_position_end_step2_mm: float
    filter_speed_end_step2_mm_per_s: float
    filter_speed_peak_step2_mm_per_s: float
    filter_acceleration_end_step2_mm_per_s2: float
    filter_acceleration_peak_step2_mm_per_s2: float


@dataclass(frozen=True, kw_only=True)
class ParallelMetrics(StudyMetrics):
    """The true-plant (``true_`` keys) and planar-plant (``planar_``) runs.

    Attributes:
        true: True-COM plant.
        planar: Planar-COM plant.
        environment_stiffness_N_per_m: Contact and ground springs in series, in [N/m].
    """

    true: ParallelRunMetrics
    planar: ParallelRunMetrics
    environment_stiffness_N_per_m: float


def check_settling(m: Metrics) -> Verdict:
    """C25: every step settles in 2-3 s.

    Args:
        m: This run's metrics.
    """
    times = m.get("parallel-force", ParallelMetrics).true.settling_time_step_s
    low, high = SETTLING_RANGE_S
    return Verdict(
        f"settling (2 % band) [{joined(times, '.3g')}] s",
        "every step between 2 and 3 s",
        all(low <= t <= high for t in times),
    )


def check_zero_force_error(m: Metrics) -> Verdict:
    """C26: in the steps in contact (25 N, 15 N) the force error ends below 0.1 N, in contact.

    Args:
        m: This run's metrics.
    """
    run = m.get("parallel-force", ParallelMetrics).true
    errors = run.force_error_end_step_N[:IN_CONTACT_STEPS]
    contact = run.in_contact_end_step_percent[:IN_CONTACT_STEPS]
    return Verdict(
        f"force error at the end of the 25 N and 15 N steps [{joined(errors, '.2g')}] N, in contact "
        f"[{joined(contact, '.0f')}] % of the time",
        "|error| < 0.1 N in both steps in contact (the 0 N step, flange off the wall, is left out)",
        max(abs(e) for e in errors) < FORCE_ERROR_TOLERANCE_N and min(contact) >= 100.0,
    )


def check_force_priority(m: Metrics) -> Verdict:
    """C27: after the release the flange is off the wall though p_d is inside; the last
    joint deviation is the largest.

    Args:
        m: This run's metrics.
    """
    run = m.get("parallel-force", ParallelMetrics).true
    gap, inside, deviation = (
        run.flange_gap_to_wall_end_mm,
        run.reference_inside_wall_end_mm,
        run.joint_deviation_end_step_rad,
    )
    return Verdict(
        f"flange {gap:.1f} mm off the wall, reference {inside:.1f} mm inside; joint deviation at step ends "
        f"[{joined(deviation, '.3g')}] rad",
        "flange off the wall and the last deviation the largest",
        gap > 0 and inside > 0 and deviation[-1] == max(deviation),
    )


def check_filter(m: Metrics) -> Verdict:
    """C28: at the end of step 2 the filter holds a non-zero position while its speed and
    acceleration have fallen below 1 % of their peaks in the step.

    Args:
        m: This run's metrics.
    """
    run = m.get("parallel-force", ParallelMetrics).true
    offset = run.filter_position_end_step2_mm
    speed = run.filter_speed_end_step2_mm_per_s / run.filter_speed_peak_step2_mm_per_s
    acceleration = run.filter_acceleration_end_step2_mm_per_s2 / run.filter_acceleration_peak_step2_mm_per_s2
    return Verdict(
        f"end of the 2nd step: position {offset:.2f} mm; |velocity| {run.filter_speed_end_step2_mm_per_s:.2g} mm/s "
        f"({100 * speed:.2g} % of its peak), |acceleration| {run.filter_acceleration_end_step2_mm_per_s2:.2g} "
        f"mm/s^2 ({100 * acceleration:.2g} % of its peak) over the last 0.2 s",
        "|p_f| > 0.1 mm while |p_f'| and |p_f''| are below 1 % of their peaks in the step",
        abs(offset) > FILTER_OFFSET_MM and speed < VANISHED_SHARE and acceleration < VANISHED_SHARE,
    )


CLAIMS = (
    Claim(
        "C25",
        "Fig. 30",
        "Parallel control: force settling just over 2 s for every transient",
        "just over 2 s",
        check_settling,
        deviation="for a stiff environment the force settles at the filter's rate K_V/(2 K_A), in about 8 K_A/K_V; "
        "the report's wall was softer",
    ),
    Claim(
        "C26",
        "Fig. 30",
        "Parallel control drives the force error to zero (integral action of the filter) in the steps in contact; "
        "the measured force equals the desired one",
        "zero steady-state error",
        check_zero_force_error,
        guaranteed=True,
    ),
    Claim(
        "C27",
        "Fig. 31",
        "Force has priority: after the force reference drops to 0 the flange leaves the wall although the position "
        "reference lies inside it; joint errors are largest then",
        "largest joint error after 10 s",
        check_force_priority,
    ),
    Claim(
        "C28",
        "Fig. 32",
        "The filter's acceleration and velocity vanish while its position stays at a non-zero correction",
        "non-zero position offset",
        check_filter,
    ),
)
