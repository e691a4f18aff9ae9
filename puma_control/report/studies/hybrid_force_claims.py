"""The typed metrics of ``hybrid-force`` and its claims C29-C33 and C35."""

from __future__ import annotations

from dataclasses import dataclass

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.defaults import DT
from puma_control.report.prose import joined
from puma_control.report.studies.parallel_force_claims import ParallelMetrics
from puma_control.report.typed_metrics import StudyMetrics

HEAVY_PEAK_TO_PEAK_N = 2.0
"""C29: peak-to-peak force that counts as heavy oscillation, in [N] (8 % of the 25 N target)."""
OUT_OF_PHASE_DEG = 150.0
"""C30: smallest |phase| that counts as "nearly 180 degrees out of phase", in [deg]."""
NONZERO_ERROR_N = 0.05
"""C33: smallest steady-state force error that counts as "not driven to zero", in [N]."""
KDF_RANGE = (1000.0, 2000.0)
"""C34: the range around the report's ~1400 N s/m."""
ENGAGEMENT_DELAY_S = DT
"""C32: "at contact": force control engages within one control period of the first contact, in [s]."""


@dataclass(frozen=True, kw_only=True)
class HybridRunMetrics(StudyMetrics):
    """One hybrid run.

    Attributes:
        first_contact_s: Time of the first contact, in [s].
        engaged_s: Time force control first engaged, in [s].
        engagements_count: How often force control engaged.
        force_peak_to_peak_N: Peak-to-peak contact force 0.25-1.25 s after engagement, in [N].
        force_decay_rate_per_s: Decay rate of the force error's extrema 0.3-2 s after it, in [1/s].
        force_settling_time_s: Time after engagement into the 2 % band for good, in [s].
        steady_state_force_error_N: Mean ``f_d - f`` over the last 0.5 s, in [N].
        z_position_error_peak_mm: Largest ``|z_d - z|`` after engagement, in [mm].
        force_z_error_phase_deg: Phase of ``z_d - z`` against ``f_d - f`` at the force error's
            dominant frequency, from 0.25 s after engagement, in [deg].
    """

    first_contact_s: float
    engaged_s: float
    engagements_count: float
    force_peak_to_peak_N: float
    force_decay_rate_per_s: float
    force_settling_time_s: float
    steady_state_force_error_N: float
    z_position_error_peak_mm: float
    force_z_error_phase_deg: float


@dataclass(frozen=True, kw_only=True)
class HybridMetrics(StudyMetrics):
    """The nine hybrid runs (K_df = 0, 100, 1000 N s/m; true plant, planar plant, and the true
    plant against the wall without its ground damper) and the linear model's numbers.

    Attributes:
        true_kdf0: True plant, K_df = 0.
        planar_kdf0: Planar plant, K_df = 0.
        true_kdf0_undamped_ground: True plant, K_df = 0, wall without ground damper.
        true_kdf100: True plant, K_df = 100.
        planar_kdf100: Planar plant, K_df = 100.
        true_kdf100_undamped_ground: True plant, K_df = 100, no ground damper.
        true_kdf1000: True plant, K_df = 1000.
        planar_kdf1000: Planar plant, K_df = 1000.
        true_kdf1000_undamped_ground: True plant, K_df = 1000, no ground damper.
        contact_apparent_mass_kg: The flange's apparent mass along x at the pressing pose, in [kg].
        linear_model_decay_rate_kdf0_per_s: Linear model's slowest decay rate, K_df = 0, in [1/s].
        linear_model_decay_rate_kdf100_per_s: The same, K_df = 100.
        linear_model_decay_rate_kdf1000_per_s: The same, K_df = 1000.
        linear_model_decay_rate_kdf0_undamped_ground_per_s: K_df = 0, no ground damper.
        linear_model_decay_rate_kdf100_undamped_ground_per_s: K_df = 100, no ground damper.
        linear_model_decay_rate_kdf1000_undamped_ground_per_s: K_df = 1000, no ground damper.
        linear_model_slowest_mode_kdf0_rad_per_s: Frequency of the least damped oscillatory
            mode at K_df = 0, in [rad/s].
    """

    true_kdf0: HybridRunMetrics
    planar_kdf0: HybridRunMetrics
    true_kdf0_undamped_ground: HybridRunMetrics
    true_kdf100: HybridRunMetrics
    planar_kdf100: HybridRunMetrics
    true_kdf100_undamped_ground: HybridRunMetrics
    true_kdf1000: HybridRunMetrics
    planar_kdf1000: HybridRunMetrics
    true_kdf1000_undamped_ground: HybridRunMetrics
    contact_apparent_mass_kg: float
    linear_model_decay_rate_kdf0_per_s: float
    linear_model_decay_rate_kdf100_per_s: float
    linear_model_decay_rate_kdf1000_per_s: float
    linear_model_decay_rate_kdf0_undamped_ground_per_s: float
    linear_model_decay_rate_kdf100_undamped_ground_per_s: float
    linear_model_decay_rate_kdf1000_undamped_ground_per_s: float
    linear_model_slowest_mode_kdf0_rad_per_s: float

    def runs(self, kind: str) -> tuple[HybridRunMetrics, HybridRunMetrics, HybridRunMetrics]:
        """The runs of one kind for K_df = 0, 100, 1000.

        Args:
            kind: ``"true"``, ``"planar"`` or ``"undamped"`` (true plant, no ground damper).
        """
        if kind == "true":
            return self.true_kdf0, self.true_kdf100, self.true_kdf1000
        if kind == "planar":
            return self.planar_kdf0, self.planar_kdf100, self.planar_kdf1000
        return self.true_kdf0_undamped_ground, self.true_kdf100_undamped_ground, self.true_kdf1000_undamped_ground


def check_heavy_oscillation(m: Metrics) -> Verdict:
    """C29: without force damping the force oscillates by more than 2 N peak to peak.

    Args:
        m: This run's metrics.
    """
    run = m.get("hybrid-force", HybridMetrics)
    damped, undamped = run.true_kdf0.force_peak_to_peak_N, run.true_kdf0_undamped_ground.force_peak_to_peak_N
    return Verdict(
        f"peak-to-peak force 0.25-1.25 s after contact: {damped:.2f} N (wall with ground damper), {undamped:.2f} N "
        "(without)",
        "> 2 N (8 % of the 25 N target)",
        damped > HEAVY_PEAK_TO_PEAK_N,
    )


def check_damping_helps(m: Metrics) -> Verdict:
    """C31: the oscillation decreases with K_df.

    Args:
        m: This run's metrics.
    """
    values = [r.force_peak_to_peak_N for r in m.get("hybrid-force", HybridMetrics).runs("true")]
    return Verdict(
        f"peak-to-peak for K_df = 0, 100, 1000: [{joined(values, '.3g')}] N",
        "decreasing with K_df",
        values[0] > values[1] > values[2],
    )


def check_engages_at_contact(m: Metrics) -> Verdict:
    """C32: force control engages within one control period of the first contact, once.

    Args:
        m: This run's metrics.
    """
    run = m.get("hybrid-force", HybridMetrics).true_kdf0
    delay = run.engaged_s - run.first_contact_s
    return Verdict(
        f"contact at {run.first_contact_s:.3f} s, force control from {run.engaged_s:.3f} s "
        f"({1e3 * delay:.0f} ms later), {run.engagements_count:.0f} engagement(s)",
        "engaged within one control period (1 ms) of the first contact, and once",
        0.0 <= delay <= ENGAGEMENT_DELAY_S + 1e-9 and run.engagements_count == 1,
    )


def check_steady_state_error(m: Metrics) -> Verdict:
    """C33: with K_df = 100 and 1000 the force error does not vanish.

    Args:
        m: This run's metrics.
    """
    run = m.get("hybrid-force", HybridMetrics)
    errors = [run.true_kdf100.steady_state_force_error_N, run.true_kdf1000.steady_state_force_error_N]
    return Verdict(
        f"[{joined(errors, '.2g')}] N for K_df = 100, 1000",
        "non-zero: |error| > 0.05 N",
        min(abs(e) for e in errors) > NONZERO_ERROR_N,
    )


def check_out_of_phase(m: Metrics) -> Verdict:
    """C30: the z-position and x-force errors are nearly 180 degrees out of phase.

    Args:
        m: This run's metrics.
    """
    phase = m.get("hybrid-force", HybridMetrics).true_kdf0_undamped_ground.force_z_error_phase_deg
    return Verdict(f"z error vs force error: {phase:.0f} deg", "|phase| > 150 deg", abs(phase) > OUT_OF_PHASE_DEG)


def check_hybrid_faster(m: Metrics) -> Verdict:
    """C35: hybrid (K_df = 100) settles faster than parallel's first step.

    Args:
        m: This run's metrics.
    """
    hybrid = m.get("hybrid-force", HybridMetrics).true_kdf100.force_settling_time_s
    parallel = m.get("parallel-force", ParallelMetrics).true.settling_time_step_s[0]
    return Verdict(
        f"hybrid (K_df = 100) settles in {hybrid:.2f} s, parallel in {parallel:.2f} s",
        "hybrid faster",
        hybrid < parallel,
    )


CLAIMS = (
    Claim(
        "C29",
        "Fig. 35",
        "Hybrid control without force damping oscillates heavily",
        "heavy oscillation",
        check_heavy_oscillation,
        deviation="the wall's ground damper damps the flange-wall mode; without it the oscillation is heavy (see ours)",
    ),
    Claim(
        "C30",
        "Fig. 36",
        "The z-position and x-force errors are nearly 180 degrees out of phase",
        "~180 deg",
        check_out_of_phase,
        deviation="z answers the coupled force command through its own PD loop, whose natural frequency is close to "
        "the oscillation's: about a quarter period of lag",
    ),
    Claim(
        "C31",
        "Fig. 37",
        "Force damping reduces the oscillation, K_df = 1000 more than 100",
        "better with larger K_df",
        check_damping_helps,
    ),
    Claim(
        "C32",
        "Hybrid",
        "Force control engages only once in contact: within one control period of the first contact",
        "engaged in contact only",
        check_engages_at_contact,
        guaranteed=True,
    ),
    Claim(
        "C33",
        "Hybrid",
        "Without an integral term the hybrid force error is not driven to zero",
        "0.1215 N / 0.2363 N",
        check_steady_state_error,
        deviation="Gp is exact here (the variants share their gravity torques), so u_f = f at rest gives f = f_d; an "
        "unmodelled normal force F_u leaves F_u/(1+K_f)",
    ),
    Claim(
        "C35",
        "Conclusion",
        "Hybrid control responds faster than parallel control",
        "faster, with overshoot",
        check_hybrid_faster,
    ),
)
