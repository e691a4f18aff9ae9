"""``robust-varying-150``: sliding robust control with the state-varying bound F(q) under
150 N per end-effector axis, against the constant F (report Figs. 18-20, Table 2), with
claims C13-C15."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.analysis.signal_measures import longest_interval, time_fraction_above
from puma_control.analysis.sliding_figures import sliding_surface_figure
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.studies.robust import SETUP, LayerMetrics, RobustRunMetrics, layer_metrics, robust_run
from puma_control.report.studies.robust_constant import layer_values, robust_figures

WIDER_FACTOR = 10.0
"""Fig. 20: "an order of magnitude": φ3 > 10 |s3|."""
AT_MOMENTS_PERCENT = 1.0
"""C15: the share of the time after reaching, in [%], that "at moments" asks for (a zero
crossing of s3 alone gives a few samples, far less)."""
TABLE2_MARGIN = 0.99
"""C13: state-varying RMS below this share of the constant-F RMS counts as smaller."""
REPORT_TABLE2_FACTOR = "3-5x"
"""The report's Table 2: constant over state-varying RMS |s|, joint by joint."""


@dataclass(frozen=True, kw_only=True)
class RobustVaryingMetrics(RobustRunMetrics):
    """The state-varying run (keys without prefix) and the constant-F run.

    Attributes:
        constant_F: Boundary-layer statistics of the constant-F run (``constant_F_`` keys).
        table2_constant_rms_s_joint_rad_per_s: Table 2, constant F: RMS of s, in [rad/s].
        table2_varying_rms_s_joint_rad_per_s: Table 2, state-varying F.
        phi_reduction_joint_percent: How much thinner the mean state-varying layer is, in [%].
        table2_relative_difference_max_ratio: Largest relative difference of the two RMS.
        phi_over_s_above_10_joint3_percent: Share of the time after joint 3 reaches its layer
            with ``φ3 > 10 |s3|``, in [%] (time-weighted).
        phi_over_s_above_10_joint3_longest_s: Longest such interval, in [s].
    """

    constant_F: LayerMetrics
    table2_constant_rms_s_joint_rad_per_s: tuple[float, ...]
    table2_varying_rms_s_joint_rad_per_s: tuple[float, ...]
    phi_reduction_joint_percent: tuple[float, ...]
    table2_relative_difference_max_ratio: float
    phi_over_s_above_10_joint3_percent: float
    phi_over_s_above_10_joint3_longest_s: float


def wider_than_s(t: np.ndarray, s: np.ndarray, phi: np.ndarray, reach_time: float) -> tuple[float, float]:
    """Share of the time [%] after ``reach_time`` with ``φ > 10 |s|``, and its longest interval [s].

    Args:
        t: Sample times, in [s], (N,).
        s: One joint's sliding variable, in [rad/s], (N,).
        phi: Its layer width, in [rad/s], (N,).
        reach_time: When the joint reached its layer, in [s].
    """
    after = t >= reach_time
    mask = phi[after] > WIDER_FACTOR * np.abs(s[after])
    return 100.0 * time_fraction_above(t[after], mask), longest_interval(t[after], mask)


def simulate(quick: bool) -> StudyRun:
    """``robust-varying-150``.

    Args:
        quick: Shortened runs.
    """
    main, varying, wall = robust_run(150.0, "varying", quick)
    constant, _, constant_wall = robust_run(150.0, "constant", quick)
    constant_layer = layer_metrics(constant.t, constant.telemetry["s"], constant.telemetry["phi"])
    v_rms, c_rms = varying.layer.rms_s_joint_rad_per_s, constant_layer.rms_s_joint_rad_per_s
    reduction = [
        100.0 * (1.0 - v / c)
        for v, c in zip(varying.layer.mean_phi_joint_rad_per_s, constant_layer.mean_phi_joint_rad_per_s, strict=True)
    ]
    share, longest = wider_than_s(
        main.t, main.telemetry["s"][:, 2], main.telemetry["phi"][:, 2], varying.layer.reach_time_joint_s[2]
    )
    metrics = RobustVaryingMetrics(
        **varying.__dict__,
        constant_F=constant_layer,
        table2_constant_rms_s_joint_rad_per_s=c_rms,
        table2_varying_rms_s_joint_rad_per_s=v_rms,
        phi_reduction_joint_percent=tuple(reduction),
        table2_relative_difference_max_ratio=max(abs(v - c) / c for v, c in zip(v_rms, c_rms, strict=True)),
        phi_over_s_above_10_joint3_percent=share,
        phi_over_s_above_10_joint3_longest_s=longest,
    )
    return StudyRun({"main": main, "constant_F": constant}, metrics, wall + constant_wall)


def figures(results: Results, metrics: RobustVaryingMetrics) -> dict[str, object]:
    """Report Figs. 18-20.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    stems = ("fig18_robust_varying_150_joints", "fig19_robust_varying_150_sliding")
    out = robust_figures(results, stems, "Sliding robust, state-varying F, 150 N")
    main = results["main"]
    out["fig20_robust_varying_150_joint3_layer"] = sliding_surface_figure(
        main.t,
        main.telemetry["s"],
        main.telemetry["phi"],
        "State-varying F, joint 3: |s| and the layer width phi",
        joints=[2],
        log_scale=True,
    )
    return out


def notes(metrics: RobustVaryingMetrics) -> list[str]:
    """Notes of ``robust-varying-150``.

    Args:
        metrics: Its metrics.
    """
    values = layer_values(metrics, "varying F, 150 N per end-effector axis")
    values.update(
        difference=f"{metrics.table2_relative_difference_max_ratio:.1e}",
        report_factor=REPORT_TABLE2_FACTOR,
        thinner=joined(metrics.phi_reduction_joint_percent, ".0f", "%"),
    )
    return render_notes("robust", values, sections=["layer", "table 2"])


def check_table2(m: Metrics) -> Verdict:
    """C13: the state-varying RMS |s| is smaller on every joint.

    Args:
        m: This run's metrics.
    """
    run = m.get("robust-varying-150", RobustVaryingMetrics)
    constant, varying = run.table2_constant_rms_s_joint_rad_per_s, run.table2_varying_rms_s_joint_rad_per_s
    return Verdict(
        f"RMS s constant F [{joined(constant, '.3g')}], varying F [{joined(varying, '.3g')}] rad/s",
        "varying < constant on every joint (by more than 1 %)",
        all(v < TABLE2_MARGIN * c for v, c in zip(varying, constant, strict=True)),
    )


def check_thinner(m: Metrics) -> Verdict:
    """C14: the state-varying layer is thinner on every joint (true by construction).

    Args:
        m: This run's metrics.
    """
    thinner = m.get("robust-varying-150", RobustVaryingMetrics).phi_reduction_joint_percent
    return Verdict(
        f"mean layer width smaller by [{joined(thinner, '.3g')}] %",
        "> 0 on every joint (by construction F(q) <= max F = the constant F; this checks that F(q) is used)",
        min(thinner) > 0.0,
    )


def check_fig20(m: Metrics) -> Verdict:
    """C15: φ3 > 10 |s3| during at least 1 % of the time after reaching.

    Args:
        m: This run's metrics.
    """
    run = m.get("robust-varying-150", RobustVaryingMetrics)
    share, longest = run.phi_over_s_above_10_joint3_percent, run.phi_over_s_above_10_joint3_longest_s
    return Verdict(
        f"phi3 > 10 |s3| during {share:.2g} % of the time after reaching (longest stretch {1e3 * longest:.0f} ms)",
        ">= 1 % of the time after reaching (more than s3's zero crossings)",
        share >= AT_MOMENTS_PERCENT,
    )


CLAIMS = (
    Claim(
        "C13",
        "Table 2",
        "A state-varying F gives a smaller RMS distance to the sliding surface than a constant F, on every joint",
        "0.78/1.46/0.96 vs 0.26/0.30/0.27",
        check_table2,
        deviation="with K = F + eta - dphi/dt, K = lambda*phi, so inside the layer ds/dt = -lambda*s + d whatever F "
        "is: s is the same",
    ),
    Claim(
        "C14",
        "Figs. 18-19",
        "A state-varying F gives a thinner boundary layer (a tighter error guarantee |e| <= phi/lambda); true by "
        "construction, since the constant F is the maximum of F(q)",
        "smaller region of convergence",
        check_thinner,
    ),
    Claim(
        "C15",
        "Fig. 20",
        "Joint 3's state-varying layer is at moments an order of magnitude wider than |s3|",
        "order of magnitude at moments",
        check_fig20,
        deviation="inside the layer |s3| ~ |d3|/lambda and phi3 = (F3 + eta)/lambda, so phi3/|s3| ~ (F3 + eta)/|d3|: "
        "ten only where joint 3's disturbance is a tenth of its bound, here only as d3 and s3 cross zero",
    ),
)

register(
    Study(
        "robust-varying-150",
        "sliding robust, state-varying F, 150 N per end-effector axis, and Table 2 (report Figs. 18-20)",
        SETUP + "; state-varying F(q), 150 N; and the constant F for Table 2",
        simulate,
        RobustVaryingMetrics,
        figures,
        notes,
        CLAIMS,
        order=1100,
    )
)
