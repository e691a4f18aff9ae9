"""The source report's claims, each with the check that our runs are held to.

Every check reads this run's metrics only; thresholds are stated in the condition column.
"""

from __future__ import annotations

from puma_control.reproduce.claims import Claim, Metrics, Verdict


def _ct_perfect(m: Metrics) -> Verdict:
    rms = m("ct-matched", "rms_error_joints_rad")
    return Verdict(f"RMS joint error {rms:.2e} rad", "RMS < 1e-4 rad (the zero-order hold's residual)", rms < 1e-4)


def _ct_mismatch(m: Metrics) -> Verdict:
    matched, mismatched = m("ct-matched", "rms_error_joints_rad"), m("ct-mismatched", "rms_error_joints_rad")
    cartesian = m("ct-mismatched", "max_error_cartesian_m")
    return Verdict(
        f"RMS {mismatched:.2e} rad ({mismatched / matched:.0f}x matched); max Cartesian error {1e3 * cartesian:.2f} mm",
        "mismatched RMS > 10x matched RMS",
        mismatched > 10 * matched,
    )


CT_CLAIMS = [
    Claim(
        "C01", "Fig. 3", "Computed torque with the planar model on the planar plant tracks perfectly",
        "perfect tracking", _ct_perfect, guaranteed=True,
    ),
    Claim(
        "C02", "Figs. 4-5", "With the true-COM plant, computed torque fails to track accurately (joints and Cartesian path)",
        "visibly poor tracking", _ct_mismatch,
        deviation="our planar and true models differ only in two lateral COM offsets, which change H but not g",
    ),
]

REPORT_CLAIMS: list[Claim] = [*CT_CLAIMS]
"""Every claim, in the report's order."""


def report_tables(m: Metrics) -> list:
    """Extra tables of the report computed from this run (none for the studies so far)."""
    return []
