"""Claims C03-C07 of the sliding adaptive studies, read from their typed metrics."""

from __future__ import annotations

from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.studies.adaptive import AdaptiveComparisonMetrics, AdaptiveMetrics

LYAPUNOV_RISE_SHARE = 0.01
"""C05: the largest rise of V allowed, as a share of its fall (the 1 kHz sampling's error)."""
CONVERGED_PERCENT = 1.0
"""C06: a base-parameter error below this, in [%], would count as converged."""


def check_adaptive_beats_ct(m: Metrics) -> Verdict:
    """C03: P = 1000 tracks better than computed torque on the same plant.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-p1000", AdaptiveComparisonMetrics)
    adaptive, ct = run.tracking.rms_error_joints_rad, run.ct.rms_error_joints_rad
    return Verdict(
        f"RMS {adaptive:.2e} rad vs computed torque {ct:.2e} rad ({ct / adaptive:.1f}x)",
        "adaptive RMS < computed-torque RMS",
        adaptive < ct,
    )


def check_p1000_beats_p1(m: Metrics) -> Verdict:
    """C04: P = 1000 tracks better than P = I.

    Args:
        m: This run's metrics.
    """
    fast = m.get("adaptive-p1000", AdaptiveComparisonMetrics).tracking.rms_error_joints_rad
    slow = m.get("adaptive-p1", AdaptiveMetrics).tracking.rms_error_joints_rad
    return Verdict(
        f"RMS {fast:.2e} rad (P = 1000) vs {slow:.2e} rad (P = 1)", "RMS(P = 1000) < RMS(P = 1)", fast < slow
    )


def check_lyapunov(m: Metrics) -> Verdict:
    """C05: V falls, and its largest rise is below 1 % of the fall.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-p1000", AdaptiveComparisonMetrics)
    fall, rise = run.lyapunov_initial_J - run.lyapunov_final_J, run.lyapunov_max_rise_J
    share = f"{100 * rise / fall:.2g} % of the fall" if fall > 0 else "V did not fall"
    return Verdict(
        f"V fell by {fall:.3g} J; largest rise {rise:.2g} J ({share})",
        "largest rise < 1 % of the fall (the 1 kHz sampling's error; continuous time: dV/dt = -s'Ks <= 0)",
        fall > 0 and rise < LYAPUNOV_RISE_SHARE * fall,
    )


def check_parameters_not_converged(m: Metrics) -> Verdict:
    """C06: the base-parameter estimates end away from the truth.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-p1000", AdaptiveComparisonMetrics)
    start, end = run.base_parameter_error_initial_percent, run.base_parameter_error_final_percent
    return Verdict(
        f"base-parameter error {start:.1f} % -> {end:.1f} %",
        "final error > 1 % (estimates need not converge)",
        end > CONVERGED_PERCENT,
    )


def check_adaptive_payload(m: Metrics) -> Verdict:
    """C07: with an unknown payload, adaptive control tracks better than computed torque.

    Args:
        m: This run's metrics.
    """
    run = m.get("adaptive-payload", AdaptiveMetrics)
    adaptive, ct = run.tracking.rms_error_joints_rad, run.ct.rms_error_joints_rad
    return Verdict(
        f"RMS {adaptive:.2e} rad vs computed torque {ct:.2e} rad", "adaptive RMS < computed-torque RMS", adaptive < ct
    )


CLAIMS_P1000 = (
    Claim(
        "C03",
        "Fig. 7",
        "Sliding adaptive control (K = 10, P = 1000) tracks almost perfectly on the mismatched plant, better than "
        "computed torque",
        "joint positions coincide with the desired ones",
        check_adaptive_beats_ct,
    ),
    Claim(
        "C05",
        "Lyapunov proof",
        "V = 1/2 s'Hs + 1/2 a~'P^-1 a~ does not increase (true plant, planar initial estimate, exact regressor "
        "structure)",
        "dV/dt = -K s^2 <= 0",
        check_lyapunov,
        guaranteed=True,
    ),
    Claim(
        "C06",
        "Sliding adaptive",
        "Parameter estimates need not converge to the true values (no persistent excitation)",
        "no guarantee of convergence",
        check_parameters_not_converged,
    ),
)
C04 = Claim(
    "C04",
    "Fig. 8",
    "With P = I the parameters adapt too slowly: tracking is poor compared with P = 1000",
    "poor tracking with P = 1",
    check_p1000_beats_p1,
)
C07 = Claim(
    "C07",
    "(added)",
    "Adaptive control absorbs an unknown 2 kg payload that computed torque cannot",
    "-",
    check_adaptive_payload,
)
