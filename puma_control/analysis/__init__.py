"""Analysis of simulation results: tracking-error and step-response metrics.

See :mod:`puma_control.analysis.metrics` for the conventions (time arrays, signal shapes,
time-weighted averages, error sign).
"""

from puma_control.analysis.metrics import (
    StepResponseMetrics,
    TrackingErrors,
    max_abs,
    rms,
    steady_state_error,
    step_response,
    tracking_errors,
)

__all__ = [
    "StepResponseMetrics",
    "TrackingErrors",
    "max_abs",
    "rms",
    "steady_state_error",
    "step_response",
    "tracking_errors",
]
