"""The source report's sliding robust study (Figs. 9, 14-23, Table 2).

Setup: the 3-DOF PUMA with the true centre-of-mass positions as the plant, the planar-COM
model as the controller's model, the shared joint trajectory
(:func:`~puma_control.report.setups.report_joint_trajectory`), 1 ms RK4 steps, a 1 kHz
controller, and a constant force on the end-effector along all three axes of the
end-effector frame (:class:`~puma_control.environment.wrench.AppliedWrench`, ``frame="ee"``).
The controller (:class:`~puma_control.controllers.sliding_robust.SlidingRobust`) uses the
report's ``Λ = 50 I`` [1/s] and ``η = 1`` [rad/s²], and a bound designed for forces up to
``d_max = 200`` N per axis (:class:`~puma_control.model.disturbance_bound.
EndEffectorForceBound` on the controller's model): constant (its maximum over the ranges of
joints 2 and 3) or state-varying.

- ``robust-bound``: the bound's surfaces F_j(q2, q3) (Fig. 9) and the constant F.
- ``robust-constant-250`` / ``robust-constant-150``: constant F under 250 N and 150 N
  (Figs. 14-17), plus, at 250 N, each joint held at the configuration where its bound is
  largest and pushed by the box vertex that attains it: the bound's edge.
- ``robust-varying-150``: state-varying F under 150 N (Figs. 18-20) and Table 2.
- ``ct-disturbed-150``: computed torque (Kp = 100, Kd = 20) under 150 N, measured against
  the constant-F design's layer (Figs. 21-22), and the three end-effector paths (Fig. 23).
- ``robust-sign-150``: ``sign(s)`` instead of ``sat(s/φ)``: chattering.

What the physics says, and where it departs from the report:

- Inside the layer ``K = λ φ``, so ``K sat(s/φ) = λ s``: ``ds/dt = -λ s + Δ`` whatever F is. A
  constant and a state-varying F give the same s (to round-off) as long as both stay inside;
  the state-varying F only draws a thinner layer, a sharper guarantee ``|e| <= φ/λ``. The
  report's Table 2 (state-varying RMS three to five times smaller) cannot come from this
  design; we report equal RMS values.
- The constant F is the worst case over all configurations and all vertices of the force
  box. Along the trajectory, the force (+d, +d, +d) in the end-effector frame causes at most
  about 80 % of F at 250 N (``peak_disturbance_over_bound_*``), so no joint leaves the layer
  at 250 N, unlike the report's joint 2. At the configuration and force direction that attain
  a joint's bound, 250 N does push that joint out and 150 N does not (the ``worst_case_*``
  metrics): the guarantee's edge is where the theory puts it.
- The model mismatch (true plant, planar model) is not in F; it is small against the force
  (computed torque's mismatched error is 0.4 mrad against 1.7 rad under 150 N).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from puma_control.analysis.boundary_layer import boundary_layer_statistics
from puma_control.analysis.figures import cartesian_path_figure, joint_tracking_figure, time_series_figure
from puma_control.analysis.sliding_figures import bound_surface_figure, joint_comparison_figure, sliding_surface_figure
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.sliding_robust import SlidingRobust
from puma_control.environment.wrench import AppliedWrench
from puma_control.model.disturbance_bound import EndEffectorForceBound, bound_on_grid, maximum_bound
from puma_control.report.registry import ScenarioRun, scenario
from puma_control.report.setups import desired_ee_path, joint_tracking_metrics, report_joint_trajectory, timed
from puma_control.report.studies.computed_torque import KD, KP
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant

LAM = 50.0  # [1/s], the report's
ETA = 1.0  # [rad/s^2], the report's
D_MAX = 200.0  # [N] per end-effector axis, the design's force bound
DT = 1e-3  # [s]
REPORT_BOUND = (254.0, 341.0, 1826.0)  # [rad/s^2], the report's constant F with its model
WORST_CASE_DURATION = 1.0  # [s]


@lru_cache(maxsize=4)
def _constant_bound(model_variant: str, d_max: float) -> tuple[tuple[float, ...], tuple[tuple[float, ...], ...]]:
    found = maximum_bound(EndEffectorForceBound(load_puma(model_variant), d_max))
    return tuple(found.values.tolist()), tuple(tuple(row) for row in found.maximisers.tolist())


def constant_bound(model_variant: str = "planar", d_max: float = D_MAX) -> tuple[np.ndarray, np.ndarray]:
    """The constant F [rad/s²] (nv,) of the 3-DOF PUMA variant and where each entry is
    attained, (nv, nq) [rad]; computed once per process."""
    values, maximisers = _constant_bound(model_variant, float(d_max))
    return np.array(values), np.array(maximisers)


def _force(magnitude: float) -> list[AppliedWrench]:
    return [AppliedWrench([magnitude] * 3, frame="ee", name="disturbance")]


def run_robust(
    force: float, *, bound: str = "constant", switching: str = "sat", quick: bool = False, plant_variant: str = "true"
):
    """Sliding robust control on the shared trajectory under ``force`` [N] along each
    end-effector axis.

    Args:
        force: Force per end-effector axis, in [N].
        bound: ``"constant"`` or ``"varying"`` F (designed for :data:`D_MAX`).
        switching: ``"sat"`` or ``"sign"``.
        plant_variant: ``"true"`` (the study's plant) or ``"planar"`` (the controller's model:
            the matched case the theory's guarantee is about).
        quick: Run only the first 2 s of the same trajectory (tests).

    Returns:
        ``(result, plant, wall_time)``.
    """
    duration = 2.0 if quick else 10.0
    reference = report_joint_trajectory()
    plant, model = load_puma(plant_variant), load_puma("planar")
    values = constant_bound()[0] if bound == "constant" else EndEffectorForceBound(model, D_MAX)
    controller = SlidingRobust(model, reference, values, lam=LAM, eta=ETA, switching=switching)
    q0 = reference.evaluate(0.0).position
    result, wall = timed(lambda: Simulator(plant, controller, dt=DT, environment=_force(force)).run(duration, q0=q0))
    return result, plant, wall


def run_ct_disturbed(force: float, *, quick: bool = False):
    """Computed torque (planar model) on the true plant under ``force`` [N] per
    end-effector axis. Returns ``(result, plant, wall_time)``."""
    duration = 2.0 if quick else 10.0
    reference = report_joint_trajectory()
    plant = load_puma("true")
    controller = ComputedTorque(load_puma("planar"), reference, kp=KP, kd=KD)
    q0 = reference.evaluate(0.0).position
    result, wall = timed(lambda: Simulator(plant, controller, dt=DT, environment=_force(force)).run(duration, q0=q0))
    return result, plant, wall


def sliding_variable(result, reference) -> np.ndarray:
    """``s = de + Λ e`` of any joint-space run (for computed torque, which has no s), in
    [rad/s], shape (N, nv)."""
    velocity = reference.sample(result.t).velocity
    return (result.v - velocity) + LAM * result.telemetry["q_error"]


def disturbance_peak(result, plant, force: float) -> np.ndarray:
    """Largest ``|H⁻¹ J_eeᵀ d|`` of the applied force ``d = (force, force, force)`` [N] along a
    run, with the plant's H and J: the disturbance the bound has to cover, in [rad/s²], (nv,)."""
    effect = EndEffectorForceBound(plant, 1.0)
    d = np.full(3, float(force))
    return np.max(np.abs([effect.matrix(q) @ d for q in result.q]), axis=0)


def layer_metrics(t: np.ndarray, s: np.ndarray, phi: np.ndarray, prefix: str = "") -> dict[str, float]:
    """Per joint: reaching time [s], time inside the layer after it [%], RMS of s [rad/s],
    largest ``|s| / φ`` after reaching, and the mean width φ [rad/s]."""
    stats = boundary_layer_statistics(t, s, phi)
    mean_phi = np.broadcast_to(phi, s.shape).mean(axis=0)
    metrics: dict[str, float] = {}
    for j in range(s.shape[1]):
        n = j + 1
        metrics[f"{prefix}reach_time_joint{n}_s"] = float(stats.reach_time[j])
        metrics[f"{prefix}in_layer_after_reaching_joint{n}_percent"] = float(100.0 * stats.in_layer_fraction[j])
        metrics[f"{prefix}rms_s_joint{n}_rad_per_s"] = float(stats.rms_s[j])
        metrics[f"{prefix}max_s_over_phi_joint{n}_ratio"] = float(stats.max_ratio[j])
        metrics[f"{prefix}mean_phi_joint{n}_rad_per_s"] = float(mean_phi[j])
    return metrics


def _layer_note(metrics: dict[str, float], what: str, prefix: str = "") -> str:
    inside = [metrics[f"{prefix}in_layer_after_reaching_joint{n}_percent"] for n in (1, 2, 3)]
    ratio = [metrics[f"{prefix}max_s_over_phi_joint{n}_ratio"] for n in (1, 2, 3)]
    left = [n for n, value in zip((1, 2, 3), inside, strict=True) if value < 100.0]
    status = "every joint stays inside its boundary layer" if not left else f"joint(s) {left} leave the layer"
    shown = ", ".join(f"{value:.1f}%" for value in inside)
    peaks = ", ".join(f"{value:.2f}" for value in ratio)
    return f"{what}: {status} (time inside after reaching: {shown}; max |s|/phi: {peaks})"


def _robust_study(
    name: str,
    force: float,
    bound: str,
    quick: bool,
    figure_numbers: tuple[str, ...],
    title: str,
    plant_variant: str = "true",
) -> tuple[ScenarioRun, dict]:
    result, plant, wall = run_robust(force, bound=bound, quick=quick, plant_variant=plant_variant)
    metrics = joint_tracking_metrics(result, plant)
    metrics.update(layer_metrics(result.t, result.telemetry["s"], result.telemetry["phi"]))
    values = constant_bound()[0]
    peak = disturbance_peak(result, plant, force)
    for j, value in enumerate(values, start=1):
        metrics[f"constant_bound_joint{j}_rad_per_s2"] = float(value)
        metrics[f"peak_disturbance_over_bound_joint{j}_ratio"] = float(peak[j - 1] / value)
    notes = [_layer_note(metrics, f"{bound} F, {force:g} N per end-effector axis")]
    base = name.replace("-", "_")
    stem_joints, stem_layer = (f"{number}_{base}" if number else base for number in figure_numbers[:2])

    def figures(run: ScenarioRun):
        main = run.results["main"]
        return {
            f"{stem_joints}_joints": joint_tracking_figure(main, f"{title}: measured and desired joint positions"),
            f"{stem_layer}_sliding": sliding_surface_figure(
                main.t, main.telemetry["s"], main.telemetry["phi"], f"{title}: s and the boundary layer"
            ),
        }

    return ScenarioRun(name, {"main": result}, metrics, notes, figures, wall), {"plant": plant}


def _worst_case_runs(force: float) -> tuple[dict[str, object], dict[str, float], float]:
    """Each joint held where its bound is largest, pushed by the box vertex that attains it,
    scaled to ``force`` [N]."""
    plant, model = load_puma("true"), load_puma("planar")
    values, maximisers = constant_bound()
    design = EndEffectorForceBound(model, D_MAX)
    results, metrics, wall = {}, {}, 0.0
    for j in range(model.nv):
        q_star = maximisers[j]
        vertex = design.worst_force(q_star, j) * (force / D_MAX)
        controller = SlidingRobust(model, Constant(q_star), values, lam=LAM, eta=ETA)
        environment = [AppliedWrench(vertex, frame="ee", name="disturbance")]
        simulator = Simulator(plant, controller, dt=DT, environment=environment)
        result, seconds = timed(lambda sim=simulator, q=q_star: sim.run(WORST_CASE_DURATION, q0=q))
        stats = boundary_layer_statistics(result.t, result.telemetry["s"], result.telemetry["phi"])
        metrics[f"worst_case_in_layer_joint{j + 1}_percent"] = float(100.0 * stats.in_layer_fraction[j])
        metrics[f"worst_case_max_s_over_phi_joint{j + 1}_ratio"] = float(stats.max_ratio[j])
        results[f"worst_case_joint{j + 1}"] = result
        wall += seconds
    return results, metrics, wall


@scenario(
    "robust-bound", "disturbance bound F(q2, q3) = |H^-1 J_ee^T| d_max for 200 N and the constant F (report Fig. 9)"
)
def robust_bound(quick: bool = False) -> ScenarioRun:
    """``quick`` uses a coarser grid for the figure; the constant F is the same."""
    model = load_puma("planar")
    design = EndEffectorForceBound(model, D_MAX)
    (values, maximisers), wall = timed(constant_bound)
    grid, grid_wall = timed(lambda: bound_on_grid(design, (1, 2), points=21 if quick else 61))
    rng = np.random.default_rng(0)
    change = 0.0
    for _ in range(20):
        q = rng.uniform(model.lower_position_limit, model.upper_position_limit)
        turned = q.copy()
        turned[0] = rng.uniform(model.lower_position_limit[0], model.upper_position_limit[0])
        change = max(change, float(np.max(np.abs(design(turned) - design(q)) / design(q))))
    true_values = maximum_bound(EndEffectorForceBound(load_puma("true"), D_MAX)).values
    metrics: dict[str, float] = {}
    for j in range(model.nv):
        n = j + 1
        metrics[f"constant_bound_joint{n}_rad_per_s2"] = float(values[j])
        metrics[f"constant_bound_true_model_joint{n}_rad_per_s2"] = float(true_values[j])
        metrics[f"report_bound_joint{n}_rad_per_s2"] = REPORT_BOUND[j]
        metrics[f"argmax_joint{n}_q2_deg"] = float(np.degrees(maximisers[j, 1]))
        metrics[f"argmax_joint{n}_q3_deg"] = float(np.degrees(maximisers[j, 2]))
    metrics["q1_relative_change_max_ratio"] = change
    ratios = np.array(REPORT_BOUND) / values
    notes = [
        "F = [" + ", ".join(f"{v:.1f}" for v in values) + "] rad/s^2 with the planar model (the controller's), "
        f"against the report's {list(REPORT_BOUND)}: ours is {ratios.min():.1f}-{ratios.max():.1f}x smaller; "
        "the method is the same, and F scales with H^-1 J^T, so the report's arm must have had less effective "
        "inertia (or a longer lever to its end-effector point) than Corke's consensus table with the wrist lumped "
        "on link 3; its Simscape data are not published",
        f"turning joint 1 changes F by at most {change:.1e} (relative): the end-effector-frame Jacobian and H do not "
        "depend on q1",
    ]

    def figures(run: ScenarioRun):
        return {
            "fig09_disturbance_bound_surfaces": bound_surface_figure(
                grid.axis_a, grid.axis_b, grid.values, "Disturbance bound F_j(q2, q3), 200 N per end-effector axis"
            )
        }

    return ScenarioRun("robust-bound", {}, metrics, notes, figures, wall + grid_wall)


@scenario(
    "robust-constant-250",
    "sliding robust, constant F, 250 N per end-effector axis: above the 200 N design (report Figs. 14-15)",
)
def robust_constant_250(quick: bool = False) -> ScenarioRun:
    run, _ = _robust_study(
        "robust-constant-250", 250.0, "constant", quick, ("fig14", "fig15"), "Sliding robust, constant F, 250 N"
    )
    results, metrics, wall = _worst_case_runs(250.0)
    run.results.update(results)
    run.metrics.update(metrics)
    run.wall_time += wall
    left = [j for j in (1, 2, 3) if metrics[f"worst_case_in_layer_joint{j}_percent"] < 100.0]
    peak = max(run.metrics[f"peak_disturbance_over_bound_joint{j}_ratio"] for j in (1, 2, 3))
    run.notes.append(
        "the report's joint 2 left the layer at 250 N; here the (+250, +250, +250) N force reaches at most "
        f"{peak:.2f} of the bound along the trajectory (the constant F is a worst case over all configurations "
        "and force directions)"
    )
    run.notes.append(
        f"at each joint's worst configuration and force direction, 250 N pushes joint(s) {left} out of the layer "
        "(max |s|/phi: "
        + ", ".join(f"{metrics[f'worst_case_max_s_over_phi_joint{j}_ratio']:.2f}" for j in (1, 2, 3))
        + ")"
    )
    maker = run.figure_maker

    def figures(scenario_run: ScenarioRun):
        out = maker(scenario_run)
        worst = scenario_run.results["worst_case_joint2"]
        out["robust_constant_250_worst_case_joint2_sliding"] = sliding_surface_figure(
            worst.t,
            worst.telemetry["s"],
            worst.telemetry["phi"],
            "Constant F, joint 2's worst case at 250 N: s and the boundary layer",
        )
        return out

    run.figure_maker = figures
    return run


@scenario(
    "robust-constant-150",
    "sliding robust, constant F, 150 N per end-effector axis: inside the design (report Figs. 16-17)",
)
def robust_constant_150(quick: bool = False) -> ScenarioRun:
    run, _ = _robust_study(
        "robust-constant-150", 150.0, "constant", quick, ("fig16", "fig17"), "Sliding robust, constant F, 150 N"
    )
    results, metrics, wall = _worst_case_runs(150.0)
    run.results.update(results)
    run.metrics.update(metrics)
    run.wall_time += wall
    run.notes.append(
        "at each joint's worst configuration and force direction, 150 N keeps every joint inside (max |s|/phi: "
        + ", ".join(f"{metrics[f'worst_case_max_s_over_phi_joint{j}_ratio']:.2f}" for j in (1, 2, 3))
        + ")"
    )
    return run


@scenario(
    "robust-matched-150",
    "sliding robust, constant F, 150 N, planar plant = model: the boundary-layer guarantee of the theory",
)
def robust_matched_150(quick: bool = False) -> ScenarioRun:
    run, _ = _robust_study(
        "robust-matched-150", 150.0, "constant", quick, ("", ""), "Sliding robust, matched models, 150 N", "planar"
    )
    run.notes.append("matched models and |d| <= d_max: the theory guarantees that s never leaves the layer once inside")
    return run


@scenario(
    "robust-varying-150",
    "sliding robust, state-varying F, 150 N per end-effector axis, and Table 2 (report Figs. 18-20)",
)
def robust_varying_150(quick: bool = False) -> ScenarioRun:
    run, _ = _robust_study(
        "robust-varying-150", 150.0, "varying", quick, ("fig18", "fig19"), "Sliding robust, state-varying F, 150 N"
    )
    constant, _, wall = run_robust(150.0, bound="constant", quick=quick)
    run.results["constant_F"] = constant
    run.wall_time += wall
    constant_metrics = layer_metrics(constant.t, constant.telemetry["s"], constant.telemetry["phi"], "constant_F_")
    run.metrics.update(constant_metrics)
    difference = 0.0
    for j in (1, 2, 3):
        varying_rms = run.metrics[f"rms_s_joint{j}_rad_per_s"]
        constant_rms = constant_metrics[f"constant_F_rms_s_joint{j}_rad_per_s"]
        run.metrics[f"table2_constant_rms_s_joint{j}_rad_per_s"] = constant_rms
        run.metrics[f"table2_varying_rms_s_joint{j}_rad_per_s"] = varying_rms
        difference = max(difference, abs(varying_rms - constant_rms) / constant_rms)
        run.metrics[f"phi_reduction_joint{j}_percent"] = float(
            100.0
            * (
                1.0
                - run.metrics[f"mean_phi_joint{j}_rad_per_s"]
                / constant_metrics[f"constant_F_mean_phi_joint{j}_rad_per_s"]
            )
        )
    run.metrics["table2_relative_difference_max_ratio"] = difference
    main = run.results["main"]
    after_reach = main.t >= run.metrics["reach_time_joint3_s"]
    phi3, s3 = main.telemetry["phi"][after_reach, 2], np.abs(main.telemetry["s"][after_reach, 2])
    # Report Fig. 20: at moments joint 3's layer is an order of magnitude wider than |s3|.
    run.metrics["phi_over_s_above_10_joint3_percent"] = float(100.0 * np.mean(phi3 > 10.0 * s3))
    thinner = ", ".join(f"{run.metrics[f'phi_reduction_joint{j}_percent']:.0f}%" for j in (1, 2, 3))
    run.notes.append(
        f"Table 2: RMS |s| with state-varying F equals constant F's to {difference:.1e} (relative), unlike the "
        "report's 3-5x reduction: both stay inside their layers, where K = lambda*phi makes "
        "ds/dt = -lambda*s + disturbance, independent of F; "
        f"the state-varying layer is thinner on average by {thinner} (a sharper guarantee, |e| <= phi/lambda)"
    )
    maker = run.figure_maker

    def figures(scenario_run: ScenarioRun):
        out = maker(scenario_run)
        main = scenario_run.results["main"]
        out["fig20_robust_varying_150_joint3_layer"] = sliding_surface_figure(
            main.t,
            main.telemetry["s"],
            main.telemetry["phi"],
            "State-varying F, joint 3: |s| and the layer width phi",
            joints=[2],
            log_scale=True,
        )
        return out

    run.figure_maker = figures
    return run


@scenario(
    "ct-disturbed-150",
    "computed torque under 150 N per end-effector axis, against the robust layer (report Figs. 21-23)",
)
def ct_disturbed_150(quick: bool = False) -> ScenarioRun:
    reference = report_joint_trajectory()
    ct, plant, wall = run_ct_disturbed(150.0, quick=quick)
    robust, _, robust_wall = run_robust(150.0, bound="constant", quick=quick)
    phi = (constant_bound()[0] + ETA) / LAM
    s = sliding_variable(ct, reference)
    metrics = joint_tracking_metrics(ct, plant)
    metrics.update(layer_metrics(ct.t, s, phi))
    robust_metrics = joint_tracking_metrics(robust, plant, "robust_")
    metrics.update({key: value for key, value in robust_metrics.items() if "rms" in key})
    notes = [
        _layer_note(metrics, "computed torque, 150 N, measured against the constant-F robust layer"),
        f"joint RMS error: computed torque {metrics['rms_error_joints_rad']:.3g} rad, "
        f"robust {metrics['robust_rms_error_joints_rad']:.3g} rad",
    ]
    low, high = plant.lower_position_limit, plant.upper_position_limit
    beyond = [j + 1 for j in range(plant.nq) if ct.q[:, j].min() < low[j] or ct.q[:, j].max() > high[j]]
    if beyond:
        notes.append(
            f"computed torque drives joint(s) {beyond} past their limits (q3 down to "
            f"{np.degrees(ct.q[:, 2].min()):.0f} deg against {np.degrees(low[2]):.0f} deg): the simulator does not "
            "enforce joint limits, a real arm would hit its stops"
        )

    def figures(run: ScenarioRun):
        main, other = run.results["main"], run.results["robust_constant_F"]
        desired = desired_ee_path(plant, main.telemetry["q_desired"])
        return {
            "fig21_ct_disturbed_150_joints": joint_tracking_figure(
                main, "Computed torque, 150 N: measured and desired joint positions"
            ),
            "fig22_ct_disturbed_150_sliding": sliding_surface_figure(
                main.t, s, phi, "Computed torque, 150 N: s and the robust design's layer"
            ),
            "fig23_disturbed_150_cartesian": cartesian_path_figure(
                desired,
                {"computed torque": main.ee_position, "sliding robust": other.ee_position},
                "End-effector paths under 150 N",
            ),
            "ct_disturbed_150_joint_comparison": joint_comparison_figure(
                main.t,
                main.telemetry["q_desired"],
                {"computed torque": main.q, "sliding robust": other.q},
                "Joint positions under 150 N",
            ),
        }

    return ScenarioRun(
        "ct-disturbed-150", {"main": ct, "robust_constant_F": robust}, metrics, notes, figures, wall + robust_wall
    )


@scenario("robust-sign-150", "sliding robust with sign(s) instead of sat(s/phi), 150 N: chattering at the control rate")
def robust_sign_150(quick: bool = False) -> ScenarioRun:
    sign, plant, wall = run_robust(150.0, switching="sign", quick=quick)
    sat, _, sat_wall = run_robust(150.0, switching="sat", quick=quick)
    metrics: dict[str, float] = {}
    for label, result in (("sign", sign), ("sat", sat)):
        tracking = joint_tracking_metrics(result, plant, f"{label}_")
        metrics[f"{label}_rms_error_joints_rad"] = tracking[f"{label}_rms_error_joints_rad"]
        duration = result.t[-1] - result.t[0]
        flips = np.count_nonzero(np.diff(np.sign(result.telemetry["s"]), axis=0), axis=0)
        steps = np.sqrt(np.mean(np.diff(result.tau, axis=0) ** 2, axis=0))
        for j in range(flips.shape[0]):
            metrics[f"{label}_s_sign_changes_joint{j + 1}_per_s"] = float(flips[j] / duration)
            metrics[f"{label}_rms_torque_step_joint{j + 1}_Nm"] = float(steps[j])
    notes = [
        "sign(s): s changes sign about "
        + ", ".join(f"{metrics[f'sign_s_sign_changes_joint{j}_per_s']:.0f}" for j in (1, 2, 3))
        + " times per second (the 1 kHz control rate allows at most 1000) and the torque jumps by "
        + ", ".join(f"{metrics[f'sign_rms_torque_step_joint{j}_Nm']:.0f}" for j in (1, 2, 3))
        + " N m RMS per step; sat(s/phi): "
        + ", ".join(f"{metrics[f'sat_rms_torque_step_joint{j}_Nm']:.2f}" for j in (1, 2, 3))
        + " N m",
        "the ideal sliding mode tracks more tightly "
        f"({metrics['sign_rms_error_joints_rad']:.2g} vs {metrics['sat_rms_error_joints_rad']:.2g} rad RMS) at the "
        "price of a torque no real drive train should be fed",
    ]

    def figures(run: ScenarioRun):
        chattering, smooth = run.results["main"], run.results["sat"]
        window = chattering.t <= chattering.t[0] + 0.2
        panels = [
            (f"tau{j + 1} [N m]", {"sign(s)": chattering.tau[window, j], "sat(s/phi)": smooth.tau[window, j]})
            for j in range(3)
        ]
        return {
            "robust_sign_150_torques": time_series_figure(
                chattering.t[window], panels, "Sign versus saturation: joint torques, first 0.2 s"
            ),
            "robust_sign_150_sliding": sliding_surface_figure(
                chattering.t, chattering.telemetry["s"], chattering.telemetry["phi"], "Sign switching: s and the layer"
            ),
        }

    return ScenarioRun("robust-sign-150", {"main": sign, "sat": sat}, metrics, notes, figures, wall + sat_wall)
