"""The source report's claims, each with the check that our runs are held to.

Every check reads this run's metrics only; thresholds are stated in the condition column.
"""

from __future__ import annotations

from puma_control.errors import UnknownNameError
from puma_control.report.claims import Claim, Metrics, Verdict
from puma_control.report.writer import Table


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
        "C01",
        "Fig. 3",
        "Computed torque with the planar model on the planar plant tracks perfectly",
        "perfect tracking",
        _ct_perfect,
        guaranteed=True,
    ),
    Claim(
        "C02",
        "Figs. 4-5",
        "With the true-COM plant, computed torque fails to track accurately (joints and Cartesian path)",
        "visibly poor tracking",
        _ct_mismatch,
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
    return Verdict(
        f"RMS {adaptive:.2e} rad vs computed torque {ct:.2e} rad ({ct / adaptive:.1f}x)",
        "adaptive RMS < computed-torque RMS",
        adaptive < ct,
    )


def _p1000_beats_p1(m: Metrics) -> Verdict:
    fast, slow = m("adaptive-p1000", "rms_error_joints_rad"), m("adaptive-p1", "rms_error_joints_rad")
    return Verdict(
        f"RMS {fast:.2e} rad (P = 1000) vs {slow:.2e} rad (P = 1)", "RMS(P = 1000) < RMS(P = 1)", fast < slow
    )


def _lyapunov(m: Metrics) -> Verdict:
    fall = m("adaptive-p1000", "lyapunov_initial_J") - m("adaptive-p1000", "lyapunov_final_J")
    rise = m("adaptive-p1000", "lyapunov_max_rise_J")
    return Verdict(
        f"V fell by {fall:.3g} J; largest rise {rise:.2g} J ({100 * rise / fall:.2g} % of the fall)",
        "largest rise < 1 % of the fall (the 1 kHz sampling's error; continuous time: dV/dt = -s'Ks <= 0)",
        fall > 0 and rise < 0.01 * fall,
    )


def _parameters_not_converged(m: Metrics) -> Verdict:
    start, end = (
        m("adaptive-p1000", "base_parameter_error_initial_percent"),
        m("adaptive-p1000", "base_parameter_error_final_percent"),
    )
    return Verdict(
        f"base-parameter error {start:.1f} % -> {end:.1f} %",
        "final error > 1 % (estimates need not converge)",
        end > 1.0,
    )


def _adaptive_payload(m: Metrics) -> Verdict:
    adaptive, ct = m("adaptive-payload", "rms_error_joints_rad"), m("adaptive-payload", "ct_rms_error_joints_rad")
    return Verdict(
        f"RMS {adaptive:.2e} rad vs computed torque {ct:.2e} rad", "adaptive RMS < computed-torque RMS", adaptive < ct
    )


def _constant_bound(m: Metrics) -> Verdict:
    ours = _per_joint(m, "robust-bound", "constant_bound_joint{j}_rad_per_s2")
    return Verdict(
        f"F = {_fmt(ours, 4)} rad/s^2", "F3 is the largest component, as in the report", ours[2] > max(ours[:2])
    )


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
        all(v < 0.99 * c for v, c in zip(varying, constant, strict=False)),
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
    return Verdict(
        f"RMS Cartesian error robust {1e3 * robust:.1f} mm, computed torque {1e3 * ct:.1f} mm",
        "robust < computed torque",
        robust < ct,
    )


SLIDING_CLAIMS = [
    Claim(
        "C03",
        "Fig. 7",
        "Sliding adaptive control (K = 10, P = 1000) tracks almost perfectly on the mismatched plant, better than computed torque",
        "joint positions coincide with the desired ones",
        _adaptive_beats_ct,
    ),
    Claim(
        "C04",
        "Fig. 8",
        "With P = I the parameters adapt too slowly: tracking is poor compared with P = 1000",
        "poor tracking with P = 1",
        _p1000_beats_p1,
    ),
    Claim(
        "C05",
        "Lyapunov proof",
        "V = 1/2 s'Hs + 1/2 a~'P^-1 a~ does not increase (true plant, planar initial estimate, exact regressor structure)",
        "dV/dt = -K s^2 <= 0",
        _lyapunov,
        guaranteed=True,
    ),
    Claim(
        "C06",
        "Sliding adaptive",
        "Parameter estimates need not converge to the true values (no persistent excitation)",
        "no guarantee of convergence",
        _parameters_not_converged,
    ),
    Claim(
        "C07",
        "(added)",
        "Adaptive control absorbs an unknown 2 kg payload that computed torque cannot",
        "-",
        _adaptive_payload,
    ),
    Claim(
        "C08",
        "Fig. 9",
        "Constant disturbance bound F for 200 N per end-effector axis (max over q2, q3 within limits)",
        "F = [254, 341, 1826]",
        _constant_bound,
        deviation="F scales with H^-1 J^T; our arm (Corke's consensus table) has more effective inertia than the report's Simscape model",
    ),
    Claim(
        "C09",
        "Fig. 9",
        "F depends on q2 and q3 only: q1 does not change it (end-effector-frame forces)",
        "F is a function of q2, q3",
        _bound_q1,
        guaranteed=True,
    ),
    Claim(
        "C10",
        "Figs. 16-17",
        "Under 150 N per axis (inside the 200 N design) every joint stays within its boundary layer",
        "all joints inside",
        _in_layer("robust-constant-150"),
    ),
    Claim(
        "C11",
        "Figs. 14-15",
        "Under 250 N per axis (above the design) at least one joint leaves its boundary layer",
        "joint 2 leaves the layer",
        _leaves_layer_250,
        deviation="F is the worst case over all configurations and force directions; along this path 250 N stays under it (the worst-case runs do leave)",
    ),
    Claim(
        "C12",
        "(theory)",
        "Matched models, disturbance inside the bound: once inside, s never leaves the boundary layer",
        "guaranteed by the sliding condition",
        _in_layer("robust-matched-150"),
        guaranteed=True,
    ),
    Claim(
        "C13",
        "Table 2",
        "A state-varying F gives a smaller RMS distance to the sliding surface than a constant F, on every joint",
        "0.78/1.46/0.96 vs 0.26/0.30/0.27",
        _table2,
        deviation="with K = F + eta - dphi/dt, K = lambda*phi, so inside the layer ds/dt = -lambda*s + d whatever F is: s is the same",
    ),
    Claim(
        "C14",
        "Figs. 18-19",
        "A state-varying F gives a thinner boundary layer (a tighter error guarantee |e| <= phi/lambda)",
        "smaller region of convergence",
        _thinner_layer,
    ),
    Claim(
        "C15",
        "Fig. 20",
        "Joint 3's state-varying layer is at moments an order of magnitude wider than |s3|",
        "order of magnitude at moments",
        _fig20,
    ),
    Claim(
        "C16",
        "Figs. 21-22",
        "Computed torque under 150 N leaves the robust boundary layer on all three joints",
        "all joints outside",
        _ct_leaves,
    ),
    Claim(
        "C17",
        "Fig. 23",
        "Under 150 N the robust controller's Cartesian path is closer to the desired one than computed torque's",
        "robust path closer",
        _robust_path_better,
    ),
]


def _displacement_planar(m: Metrics) -> Verdict:
    d = m("impedance-wall", "displacement_along_push_planar_mm")
    return Verdict(f"{d:.2f} mm", "|d - F/K| < 1 mm, F/K = 200 mm", abs(d - 200.0) < 1.0)


def _displacement_true(m: Metrics) -> Verdict:
    d = m("impedance-wall", "displacement_along_push_true_mm")
    return Verdict(f"{d:.2f} mm", "short of 200 mm by more than 1 mm (report: 3.5 mm)", 200.0 - d > 1.0)


def _payload_sag(m: Metrics) -> Verdict:
    sag, expected = m("impedance-wall", "z_displacement_payload_mm"), m("impedance-wall", "z_sag_expected_payload_mm")
    x = m("impedance-wall", "displacement_along_push_payload_mm")
    return Verdict(
        f"x {x:.2f} mm, z {sag:.2f} mm (m g / K_zz = {expected:.2f} mm)",
        "|z - m g/K_zz| < 0.5 mm",
        abs(sag - expected) < 0.5,
    )


def _prediction(m: Metrics) -> Verdict:
    hp, zeta, overshoot = (
        m("impedance-step", "hp_xx_start_kg"),
        m("impedance-step", "damping_ratio_scalar"),
        m("impedance-step", "overshoot_scalar_prediction_percent"),
    )
    return Verdict(
        f"Hp_xx {hp:.2f} kg, zeta {zeta:.4f}, predicted overshoot {overshoot:.2f} %",
        "|zeta - 0.6829| < 0.005 at Hp_xx = 13.42 kg",
        abs(zeta - 0.6829) < 0.005,
    )


def _overshoot_planar(m: Metrics) -> Verdict:
    simulated, predicted = (
        m("impedance-step", "overshoot_planar_20N_percent"),
        m("impedance-step", "overshoot_scalar_prediction_percent"),
    )
    start, peak = m("impedance-step", "hp_xx_start_kg"), m("impedance-step", "hp_xx_at_peak_planar_20N_kg")
    return Verdict(
        f"{simulated:.2f} % simulated vs {predicted:.2f} % predicted; Hp_xx {start:.2f} kg at the start, {peak:.2f} kg at the peak",
        "within 1 percentage point of the prediction",
        abs(simulated - predicted) < 1.0,
    )


def _overshoot_true(m: Metrics) -> Verdict:
    true, planar = (
        m("impedance-step", "overshoot_true_20N_percent"),
        m("impedance-step", "overshoot_planar_20N_percent"),
    )
    return Verdict(
        f"true {true:.2f} % vs planar {planar:.2f} %",
        "true exceeds planar by more than 1 percentage point",
        true > planar + 1.0,
    )


def _linear_closed_loop(m: Metrics) -> Verdict:
    simulated, linear = (
        m("impedance-step", "overshoot_linear_check_pose_planar_2N_percent"),
        m("impedance-step", "overshoot_linear_coupled_check_pose_percent"),
    )
    return Verdict(
        f"{simulated:.3f} % simulated vs {linear:.3f} % linear",
        "within 0.5 percentage point (2 N step, Hp flat along x)",
        abs(simulated - linear) < 0.5,
    )


def _settling(m: Metrics) -> Verdict:
    times = [m("parallel-force", f"true_settling_time_step{j}_s") for j in JOINTS]
    return Verdict(
        f"settling (2 % band) {_fmt(times)} s", "every step between 2 and 3 s", all(2.0 <= t <= 3.0 for t in times)
    )


def _zero_force_error(m: Metrics) -> Verdict:
    errors = [m("parallel-force", f"true_force_error_end_step{j}_N") for j in JOINTS]
    return Verdict(
        f"force error at the end of each step {_fmt(errors, 2)} N",
        "|error| < 0.1 N: measured contact force = desired",
        max(abs(e) for e in errors) < 0.1,
    )


def _force_priority(m: Metrics) -> Verdict:
    gap, inside = (
        m("parallel-force", "true_flange_gap_to_wall_end_mm"),
        m("parallel-force", "true_reference_inside_wall_end_mm"),
    )
    deviation = [m("parallel-force", f"true_joint_deviation_end_step{j}_rad") for j in JOINTS]
    return Verdict(
        f"flange {gap:.1f} mm off the wall, reference {inside:.1f} mm inside; joint deviation at step ends {_fmt(deviation)} rad",
        "flange off the wall and the last deviation the largest",
        gap > 0 and inside > 0 and deviation[2] == max(deviation),
    )


def _filter_offset(m: Metrics) -> Verdict:
    offset = m("parallel-force", "true_filter_position_end_step2_mm")
    return Verdict(
        f"filter position at the end of the 2nd step {offset:.2f} mm",
        "|p_f| > 0.1 mm while its rates vanish",
        abs(offset) > 0.1,
    )


def _heavy_oscillation(m: Metrics) -> Verdict:
    damped, undamped = (
        m("hybrid-force", "true_kdf0_force_peak_to_peak_N"),
        m("hybrid-force", "true_kdf0_undamped_ground_force_peak_to_peak_N"),
    )
    return Verdict(
        f"peak-to-peak force 0.25-1.25 s after contact: {damped:.2f} N (wall with ground damper), {undamped:.2f} N (without)",
        "> 2 N (8 % of the 25 N target)",
        damped > 2.0,
    )


def _damping_helps(m: Metrics) -> Verdict:
    values = [m("hybrid-force", f"true_kdf{k}_force_peak_to_peak_N") for k in (0, 100, 1000)]
    return Verdict(
        f"peak-to-peak for K_df = 0, 100, 1000: {_fmt(values)} N",
        "decreasing with K_df",
        values[0] > values[1] > values[2],
    )


def _engages_once(m: Metrics) -> Verdict:
    first, engaged, count = (
        m("hybrid-force", f"true_kdf0_{key}") for key in ("first_contact_s", "engaged_s", "engagements_count")
    )
    return Verdict(
        f"contact at {first:.3f} s, force control from {engaged:.3f} s, {count:.0f} engagement(s)",
        "engaged at contact, once",
        engaged >= first and count == 1,
    )


def _steady_state_error(m: Metrics) -> Verdict:
    errors = [m("hybrid-force", f"true_kdf{k}_steady_state_force_error_N") for k in (100, 1000)]
    return Verdict(
        f"{_fmt(errors, 2)} N for K_df = 100, 1000", "non-zero: |error| > 0.05 N", min(abs(e) for e in errors) > 0.05
    )


def _kdf_threshold(m: Metrics) -> Verdict:
    threshold, linear = (
        m("hybrid-kdf-sweep", "kdf_threshold_true_1ms_Ns_per_m"),
        m("hybrid-kdf-sweep", "kdf_threshold_linear_model_1ms_Ns_per_m"),
    )
    return Verdict(
        f"{threshold:.0f} N s/m (linear sampled model {linear:.0f})",
        "between 1000 and 2000 N s/m",
        1000.0 <= threshold <= 2000.0,
    )


def _out_of_phase(m: Metrics) -> Verdict:
    phase = m("hybrid-force", "true_kdf0_undamped_ground_force_z_error_phase_deg")
    return Verdict(f"z error vs force error: {phase:.0f} deg", "|phase| > 150 deg", abs(phase) > 150.0)


def _hybrid_faster(m: Metrics) -> Verdict:
    hybrid, parallel = (
        m("hybrid-force", "true_kdf100_force_settling_time_s"),
        m("parallel-force", "true_settling_time_step1_s"),
    )
    return Verdict(
        f"hybrid (K_df = 100) settles in {hybrid:.2f} s, parallel in {parallel:.2f} s",
        "hybrid faster",
        hybrid < parallel,
    )


TASK_SPACE_CLAIMS = [
    Claim(
        "C18",
        "Fig. 26",
        "Impedance control, planar plant: the 20 N wall displaces the flange by F/K = 200 mm",
        "200 mm",
        _displacement_planar,
        guaranteed=True,
    ),
    Claim(
        "C19",
        "Fig. 25",
        "Impedance control, true plant: the displacement falls short of 200 mm",
        "196.5 mm",
        _displacement_true,
        deviation="at rest only static terms act, and the planar and true PUMA have identical gravity torques: exactly F/K",
    ),
    Claim("C20", "(added)", "An unknown 2 kg payload at the flange sags the flange by m g / K_zz", "-", _payload_sag),
    Claim(
        "C21",
        "Fig. 27",
        "The second-order prediction from Hp_xx(q0) = 13.42 kg: zeta = 0.6829, overshoot 5.13 %",
        "zeta 0.6829, 5.13 %",
        _prediction,
    ),
    Claim(
        "C22",
        "Fig. 27",
        "Planar plant, 20 N step: the overshoot is close to the prediction",
        "4.98 %",
        _overshoot_planar,
        deviation="Hp_xx falls along the 0.2 m path from our start pose (see ours), so the local damping ratio rises",
    ),
    Claim(
        "C23",
        "Fig. 27",
        "True plant, 20 N step: a larger overshoot than the planar plant's",
        "9.48 %",
        _overshoot_true,
        deviation="our two variants differ only in the lateral (joint-1) inertia; a step along x at q1 = 0 barely moves joint 1",
    ),
    Claim(
        "C24",
        "(theory)",
        "Matched models, small step where Hp is flat: the closed loop is Hp p'' + D p' + K p = f",
        "the impedance the controller promises",
        _linear_closed_loop,
        guaranteed=True,
    ),
    Claim(
        "C25",
        "Fig. 30",
        "Parallel control: force settling just over 2 s for every transient",
        "just over 2 s",
        _settling,
        deviation="for a stiff environment the force settles at the filter's rate K_V/(2 K_A), in about 8 K_A/K_V; the report's wall was softer",
    ),
    Claim(
        "C26",
        "Fig. 30",
        "Parallel control drives the force error to zero (integral action of the filter); the measured force equals the desired one",
        "zero steady-state error",
        _zero_force_error,
        guaranteed=True,
    ),
    Claim(
        "C27",
        "Fig. 31",
        "Force has priority: after the force reference drops to 0 the flange leaves the wall although the position reference lies inside it; joint errors are largest then",
        "largest joint error after 10 s",
        _force_priority,
    ),
    Claim(
        "C28",
        "Fig. 32",
        "The filter's acceleration and velocity vanish while its position stays at a non-zero correction",
        "non-zero position offset",
        _filter_offset,
    ),
    Claim(
        "C29",
        "Fig. 35",
        "Hybrid control without force damping oscillates heavily",
        "heavy oscillation",
        _heavy_oscillation,
        deviation="the wall's ground damper damps the flange-wall mode; without it the oscillation is heavy (see ours)",
    ),
    Claim(
        "C30",
        "Fig. 36",
        "The z-position and x-force errors are nearly 180 degrees out of phase",
        "~180 deg",
        _out_of_phase,
        deviation="z answers the coupled force command through its own PD loop, whose natural frequency is close to the oscillation's: about a quarter period of lag",
    ),
    Claim(
        "C31",
        "Fig. 37",
        "Force damping reduces the oscillation, K_df = 1000 more than 100",
        "better with larger K_df",
        _damping_helps,
    ),
    Claim(
        "C32",
        "Hybrid",
        "Force control engages only once in contact",
        "engaged in contact only",
        _engages_once,
        guaranteed=True,
    ),
    Claim(
        "C33",
        "Hybrid",
        "Without an integral term the hybrid force error is not driven to zero",
        "0.1215 N / 0.2363 N",
        _steady_state_error,
        deviation="Gp is exact here (the variants share their gravity torques), so u_f = f at rest gives f = f_d; an unmodelled normal force F_u leaves F_u/(1+K_f)",
    ),
    Claim(
        "C34",
        "Hybrid",
        "K_df can be raised to about 1400 before the oscillation grows unbounded",
        "~1400",
        _kdf_threshold,
        deviation="the continuous loop is stable for any K_df; the limit is the sampled velocity feedback (about 2 m_x/T at 1 kHz)",
    ),
    Claim(
        "C35",
        "Conclusion",
        "Hybrid control responds faster than parallel control",
        "faster, with overshoot",
        _hybrid_faster,
    ),
]

REPORT_CLAIMS: list[Claim] = [*CT_CLAIMS, *SLIDING_CLAIMS, *TASK_SPACE_CLAIMS]
"""Every claim, in the report's order."""


def _table2_analogue(m: Metrics) -> Table:
    constant = _per_joint(m, "robust-varying-150", "table2_constant_rms_s_joint{j}_rad_per_s")
    varying = _per_joint(m, "robust-varying-150", "table2_varying_rms_s_joint{j}_rad_per_s")
    report = ((0.7808, 0.2562), (1.4635, 0.3003), (0.9608, 0.2737))
    rows = [
        [str(j), f"{c:.4f}", f"{v:.4f}", f"{r[0]:.4f}", f"{r[1]:.4f}"]
        for j, c, v, r in zip(JOINTS, constant, varying, report, strict=False)
    ]
    header = ("joint", "constant F (ours)", "state-varying F (ours)", "constant F (report)", "state-varying F (report)")
    return Table("Table 2: RMS distance from the sliding surface [rad/s], 150 N", header, rows)


def _tracking_table(m: Metrics) -> Table:
    runs = (
        ("computed torque", "ct-mismatched"),
        ("sliding adaptive, P = 1000", "adaptive-p1000"),
        ("sliding adaptive, P = 1", "adaptive-p1"),
        ("sliding robust (constant F), 150 N disturbance", "robust-constant-150"),
        ("computed torque, 150 N disturbance", "ct-disturbed-150"),
    )
    rows = [[label, f"{m(study, 'rms_error_joints_rad'):.3e}"] for label, study in runs]
    return Table(
        "Joint tracking, true plant and planar model: RMS joint error [rad]", ("controller", "RMS error [rad]"), rows
    )


def report_tables(m: Metrics) -> list[Table]:
    """The report's Table 2 analogue and the joint-space tracking comparison, from this run;
    a table whose study failed is left out."""
    tables = []
    for make in (_table2_analogue, _tracking_table):
        try:
            tables.append(make(m))
        except UnknownNameError:
            continue
    return tables
