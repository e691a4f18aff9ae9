"""The source report's claims, each with the check that our runs are held to.

Every check reads this run's metrics only; thresholds are stated in the condition column.
"""

from __future__ import annotations

from puma_control.errors import UnknownNameError
from puma_control.reproduce.claims import Claim, Metrics, Verdict
from puma_control.reproduce.report import Table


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

JOINTS = (1, 2, 3)


def _per_joint(m: Metrics, study: str, pattern: str) -> list[float]:
    return [m(study, pattern.format(j=j)) for j in JOINTS]


def _fmt(values: list[float], digits: int = 3) -> str:
    return "[" + ", ".join(f"{v:.{digits}g}" for v in values) + "]"


def _adaptive_beats_ct(m: Metrics) -> Verdict:
    adaptive, ct = m("adaptive-p1000", "rms_error_joints_rad"), m("adaptive-p1000", "ct_rms_error_joints_rad")
    return Verdict(f"RMS {adaptive:.2e} rad vs computed torque {ct:.2e} rad ({ct / adaptive:.1f}x)", "adaptive RMS < computed-torque RMS", adaptive < ct)


def _p1000_beats_p1(m: Metrics) -> Verdict:
    fast, slow = m("adaptive-p1000", "rms_error_joints_rad"), m("adaptive-p1", "rms_error_joints_rad")
    return Verdict(f"RMS {fast:.2e} rad (P = 1000) vs {slow:.2e} rad (P = 1)", "RMS(P = 1000) < RMS(P = 1)", fast < slow)


def _lyapunov(m: Metrics) -> Verdict:
    fall = m("adaptive-p1000", "lyapunov_initial_J") - m("adaptive-p1000", "lyapunov_final_J")
    rise = m("adaptive-p1000", "lyapunov_max_rise_J")
    return Verdict(
        f"V fell by {fall:.3g} J; largest rise {rise:.2g} J ({100 * rise / fall:.2g} % of the fall)",
        "largest rise < 1 % of the fall (the 1 kHz sampling's error; continuous time: dV/dt = -s'Ks <= 0)",
        fall > 0 and rise < 0.01 * fall,
    )


def _parameters_not_converged(m: Metrics) -> Verdict:
    start, end = m("adaptive-p1000", "base_parameter_error_initial_percent"), m("adaptive-p1000", "base_parameter_error_final_percent")
    return Verdict(f"base-parameter error {start:.1f} % -> {end:.1f} %", "final error > 1 % (estimates need not converge)", end > 1.0)


def _adaptive_payload(m: Metrics) -> Verdict:
    adaptive, ct = m("adaptive-payload", "rms_error_joints_rad"), m("adaptive-payload", "ct_rms_error_joints_rad")
    return Verdict(f"RMS {adaptive:.2e} rad vs computed torque {ct:.2e} rad", "adaptive RMS < computed-torque RMS", adaptive < ct)


def _constant_bound(m: Metrics) -> Verdict:
    ours = _per_joint(m, "robust-bound", "constant_bound_joint{j}_rad_per_s2")
    return Verdict(f"F = {_fmt(ours, 4)} rad/s^2", "F3 is the largest component, as in the report", ours[2] > max(ours[:2]))


def _bound_q1(m: Metrics) -> Verdict:
    change = m("robust-bound", "q1_relative_change_max_ratio")
    return Verdict(f"largest relative change over q1: {change:.1e}", "< 1e-9", change < 1e-9)


def _in_layer(study: str):
    def check(m: Metrics) -> Verdict:
        inside = _per_joint(m, study, "in_layer_after_reaching_joint{j}_percent")
        return Verdict(f"time inside after reaching: {_fmt(inside, 4)} %", "100 % on every joint", min(inside) >= 100.0)

    return check


def _leaves_layer_250(m: Metrics) -> Verdict:
    inside = _per_joint(m, "robust-constant-250", "in_layer_after_reaching_joint{j}_percent")
    worst = _per_joint(m, "robust-constant-250", "worst_case_max_s_over_phi_joint{j}_ratio")
    return Verdict(
        f"along the trajectory: {_fmt(inside, 4)} % inside; at each joint's worst configuration and force: max |s|/phi = {_fmt(worst)}",
        "some joint below 100 % along the trajectory",
        min(inside) < 100.0,
    )


def _table2(m: Metrics) -> Verdict:
    constant = _per_joint(m, "robust-varying-150", "table2_constant_rms_s_joint{j}_rad_per_s")
    varying = _per_joint(m, "robust-varying-150", "table2_varying_rms_s_joint{j}_rad_per_s")
    return Verdict(
        f"RMS s constant F {_fmt(constant)}, varying F {_fmt(varying)} rad/s",
        "varying < constant on every joint (by more than 1 %)",
        all(v < 0.99 * c for v, c in zip(varying, constant)),
    )


def _thinner_layer(m: Metrics) -> Verdict:
    thinner = _per_joint(m, "robust-varying-150", "phi_reduction_joint{j}_percent")
    return Verdict(f"mean layer width smaller by {_fmt(thinner)} %", "> 0 on every joint", min(thinner) > 0.0)


def _fig20(m: Metrics) -> Verdict:
    share = m("robust-varying-150", "phi_over_s_above_10_joint3_percent")
    return Verdict(f"phi3 > 10 |s3| during {share:.2g} % of the time", "> 0 % (it happens at moments)", share > 0.0)


def _ct_leaves(m: Metrics) -> Verdict:
    inside = _per_joint(m, "ct-disturbed-150", "in_layer_after_reaching_joint{j}_percent")
    return Verdict(f"time inside the robust layer: {_fmt(inside)} %", "below 100 % on every joint", max(inside) < 100.0)


def _robust_path_better(m: Metrics) -> Verdict:
    ct, robust = m("ct-disturbed-150", "rms_error_cartesian_m"), m("ct-disturbed-150", "robust_rms_error_cartesian_m")
    return Verdict(f"RMS Cartesian error robust {1e3 * robust:.1f} mm, computed torque {1e3 * ct:.1f} mm", "robust < computed torque", robust < ct)


SLIDING_CLAIMS = [
    Claim("C03", "Fig. 7", "Sliding adaptive control (K = 10, P = 1000) tracks almost perfectly on the mismatched plant, better than computed torque",
          "joint positions coincide with the desired ones", _adaptive_beats_ct),
    Claim("C04", "Fig. 8", "With P = I the parameters adapt too slowly: tracking is poor compared with P = 1000",
          "poor tracking with P = 1", _p1000_beats_p1),
    Claim("C05", "Lyapunov proof", "V = 1/2 s'Hs + 1/2 a~'P^-1 a~ does not increase (true plant, planar initial estimate, exact regressor structure)",
          "dV/dt = -K s^2 <= 0", _lyapunov, guaranteed=True),
    Claim("C06", "Sliding adaptive", "Parameter estimates need not converge to the true values (no persistent excitation)",
          "no guarantee of convergence", _parameters_not_converged),
    Claim("C07", "(added)", "Adaptive control absorbs an unknown 2 kg payload that computed torque cannot",
          "-", _adaptive_payload),
    Claim("C08", "Fig. 9", "Constant disturbance bound F for 200 N per end-effector axis (max over q2, q3 within limits)",
          "F = [254, 341, 1826]", _constant_bound,
          deviation="F scales with H^-1 J^T; our arm (Corke's consensus table) has more effective inertia than the report's Simscape model"),
    Claim("C09", "Fig. 9", "F depends on q2 and q3 only: q1 does not change it (end-effector-frame forces)",
          "F is a function of q2, q3", _bound_q1, guaranteed=True),
    Claim("C10", "Figs. 16-17", "Under 150 N per axis (inside the 200 N design) every joint stays within its boundary layer",
          "all joints inside", _in_layer("robust-constant-150")),
    Claim("C11", "Figs. 14-15", "Under 250 N per axis (above the design) at least one joint leaves its boundary layer",
          "joint 2 leaves the layer", _leaves_layer_250,
          deviation="F is the worst case over all configurations and force directions; along this path 250 N stays under it (the worst-case runs do leave)"),
    Claim("C12", "(theory)", "Matched models, disturbance inside the bound: once inside, s never leaves the boundary layer",
          "guaranteed by the sliding condition", _in_layer("robust-matched-150"), guaranteed=True),
    Claim("C13", "Table 2", "A state-varying F gives a smaller RMS distance to the sliding surface than a constant F, on every joint",
          "0.78/1.46/0.96 vs 0.26/0.30/0.27", _table2,
          deviation="with K = F + eta - dphi/dt, K = lambda*phi, so inside the layer ds/dt = -lambda*s + d whatever F is: s is the same"),
    Claim("C14", "Figs. 18-19", "A state-varying F gives a thinner boundary layer (a tighter error guarantee |e| <= phi/lambda)",
          "smaller region of convergence", _thinner_layer),
    Claim("C15", "Fig. 20", "Joint 3's state-varying layer is at moments an order of magnitude wider than |s3|",
          "order of magnitude at moments", _fig20),
    Claim("C16", "Figs. 21-22", "Computed torque under 150 N leaves the robust boundary layer on all three joints",
          "all joints outside", _ct_leaves),
    Claim("C17", "Fig. 23", "Under 150 N the robust controller's Cartesian path is closer to the desired one than computed torque's",
          "robust path closer", _robust_path_better),
]

REPORT_CLAIMS: list[Claim] = [*CT_CLAIMS, *SLIDING_CLAIMS]
"""Every claim, in the report's order."""


def report_tables(m: Metrics) -> list[Table]:
    """The report's Table 2 analogue and the joint-space tracking comparison, from this run."""
    tables = []
    try:
        constant = _per_joint(m, "robust-varying-150", "table2_constant_rms_s_joint{j}_rad_per_s")
        varying = _per_joint(m, "robust-varying-150", "table2_varying_rms_s_joint{j}_rad_per_s")
        report = ((0.7808, 0.2562), (1.4635, 0.3003), (0.9608, 0.2737))
        rows = [[str(j), f"{c:.4f}", f"{v:.4f}", f"{r[0]:.4f}", f"{r[1]:.4f}"] for j, c, v, r in zip(JOINTS, constant, varying, report)]
        tables.append(Table("Table 2: RMS distance from the sliding surface [rad/s], 150 N", ("joint", "constant F (ours)", "state-varying F (ours)", "constant F (report)", "state-varying F (report)"), rows))
    except UnknownNameError:  # a study failed: its table is left out
        pass
    try:
        rows = [
            ["computed torque", f"{m('ct-mismatched', 'rms_error_joints_rad'):.3e}"],
            ["sliding adaptive, P = 1000", f"{m('adaptive-p1000', 'rms_error_joints_rad'):.3e}"],
            ["sliding adaptive, P = 1", f"{m('adaptive-p1', 'rms_error_joints_rad'):.3e}"],
            ["sliding robust (constant F), 150 N disturbance", f"{m('robust-constant-150', 'rms_error_joints_rad'):.3e}"],
            ["computed torque, 150 N disturbance", f"{m('ct-disturbed-150', 'rms_error_joints_rad'):.3e}"],
        ]
        tables.append(Table("Joint tracking, true plant and planar model: RMS joint error [rad]", ("controller", "RMS error [rad]"), rows))
    except UnknownNameError:  # a study failed: its table is left out
        pass
    return tables
