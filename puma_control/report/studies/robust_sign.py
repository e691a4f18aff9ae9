"""``robust-sign-150``: sliding robust control with ``sign(s)`` instead of ``sat(s/φ)`` under
150 N per end-effector axis: chattering at the control rate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.figures import time_series_figure
from puma_control.analysis.sliding_figures import sliding_surface_figure
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import joint_tracking
from puma_control.report.studies.robust import SETUP, run_robust
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.simulation.result import SimulationResult

TORQUE_WINDOW = 0.2
"""Length of the torque figure's window from the start, in [s]."""


@dataclass(frozen=True, kw_only=True)
class SwitchingMetrics(StudyMetrics):
    """One switching law's run.

    Attributes:
        rms_error_joints_rad: RMS joint error, in [rad].
        s_sign_changes_joint_per_s: Sign changes of s per second.
        rms_torque_step_joint_Nm: RMS change of the torque from one step to the next, in [N m].
    """

    rms_error_joints_rad: float
    s_sign_changes_joint_per_s: tuple[float, ...]
    rms_torque_step_joint_Nm: tuple[float, ...]


@dataclass(frozen=True, kw_only=True)
class SignMetrics(StudyMetrics):
    """``sign(s)`` (``sign_`` keys) against ``sat(s/φ)`` (``sat_`` keys).

    Attributes:
        sign: The sign(s) run.
        sat: The sat(s/φ) run.
    """

    sign: SwitchingMetrics
    sat: SwitchingMetrics


def switching_metrics(result: SimulationResult, rms_error: float) -> SwitchingMetrics:
    """Chattering measures of a run.

    Args:
        result: The run (telemetry ``s``).
        rms_error: Its RMS joint error, in [rad].
    """
    duration = result.t[-1] - result.t[0]
    flips = np.count_nonzero(np.diff(np.sign(result.telemetry["s"]), axis=0), axis=0)
    steps = np.sqrt(np.mean(np.diff(result.tau, axis=0) ** 2, axis=0))
    return SwitchingMetrics(
        rms_error_joints_rad=rms_error,
        s_sign_changes_joint_per_s=tuple(float(f / duration) for f in flips),
        rms_torque_step_joint_Nm=tuple(float(v) for v in steps),
    )


def simulate(quick: bool) -> StudyRun:
    """``robust-sign-150``.

    Args:
        quick: Shortened runs.
    """
    sign, plant, wall = run_robust(150.0, switching="sign", quick=quick)
    sat, _, sat_wall = run_robust(150.0, switching="sat", quick=quick)
    metrics = SignMetrics(
        sign=switching_metrics(sign, joint_tracking(sign, plant).rms_error_joints_rad),
        sat=switching_metrics(sat, joint_tracking(sat, plant).rms_error_joints_rad),
    )
    return StudyRun({"main": sign, "sat": sat}, metrics, wall + sat_wall)


def figures(results: Results, metrics: SignMetrics) -> dict[str, object]:
    """Torques of both laws over the first 0.2 s, and s with the layer under sign(s).

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    chattering, smooth = results["main"], results["sat"]
    window = chattering.t <= chattering.t[0] + TORQUE_WINDOW
    panels = [
        (f"tau{j + 1} [N m]", {"sign(s)": chattering.tau[window, j], "sat(s/phi)": smooth.tau[window, j]})
        for j in range(chattering.tau.shape[1])
    ]
    return {
        "robust_sign_150_torques": time_series_figure(
            chattering.t[window], panels, "Sign versus saturation: joint torques, first 0.2 s"
        ),
        "robust_sign_150_sliding": sliding_surface_figure(
            chattering.t, chattering.telemetry["s"], chattering.telemetry["phi"], "Sign switching: s and the layer"
        ),
    }


def notes(metrics: SignMetrics) -> list[str]:
    """Notes of ``robust-sign-150``.

    Args:
        metrics: Its metrics.
    """
    values = {
        "flips": joined(metrics.sign.s_sign_changes_joint_per_s, ".0f"),
        "sign_steps": joined(metrics.sign.rms_torque_step_joint_Nm, ".0f"),
        "sat_steps": joined(metrics.sat.rms_torque_step_joint_Nm, ".2f"),
        "sign_rms": f"{metrics.sign.rms_error_joints_rad:.2g}",
        "sat_rms": f"{metrics.sat.rms_error_joints_rad:.2g}",
    }
    return render_notes("robust", values, sections=["sign"])


register(
    Study(
        "robust-sign-150",
        "sliding robust with sign(s) instead of sat(s/phi), 150 N: chattering at the control rate",
        SETUP + "; constant F, 150 N; sign(s) against sat(s/phi)",
        simulate,
        SignMetrics,
        figures,
        notes,
        order=1300,
    )
)
