"""``puma-control reproduce``: every study of the source report, its figures, and the claims
table, written as Markdown and as one self-contained HTML page."""

from puma_control.report.claims import Claim, ClaimResult, Metrics, Verdict, evaluate_claims, failed_guarantees
from puma_control.report.reproduction import Reproduction, reproduce, study_names


def __getattr__(name: str) -> object:
    """``STUDIES``: the registered studies' names, in the report's order (read at first use).

    Args:
        name: The attribute asked for.
    """
    if name == "STUDIES":
        return study_names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
    "study_names",
]
