"""``puma-control reproduce``: every study of the source report, its figures, and the claims
table, written as Markdown and as one self-contained HTML page."""

from puma_control.report.claims import Claim, ClaimResult, Metrics, Verdict, evaluate_claims, failed_guarantees
from puma_control.report.reproduction import STUDIES, Reproduction, reproduce

__all__ = [
    "STUDIES",
    "Claim",
    "ClaimResult",
    "Metrics",
    "Reproduction",
    "Verdict",
    "evaluate_claims",
    "failed_guarantees",
    "reproduce",
]
