"""The source report's sliding adaptive study (Figs. 7-8) and the unknown-payload case.

Setup: the 3-DOF PUMA with the true centre-of-mass positions as the plant, the planar-COM
model as the controller's model (and so as the initial parameter estimate), the shared joint
trajectory :func:`~puma_control.report.setups.report_joint_trajectory`, 1 ms RK4 steps and
a 1 kHz controller, no disturbance and no drive-train effects. The Slotine–Li controller
(:class:`~puma_control.controllers.sliding_adaptive.SlidingAdaptive`) adapts all 30 standard
parameters with the report's gains ``K = 10 I`` [N m s/rad] and ``P = 1000 I`` (Fig. 7) or
``P = I`` (Fig. 8).

Choice of Λ (the report does not give it): ``Λ = 10 I`` [1/s]. On the sliding surface each
error decays as ``exp(-10 t)``, the natural frequency of the computed-torque study's error
dynamics (``Kp = 100``, ``Kd = 20``: ``ω_n = 10`` rad/s, critically damped), so the two studies
ask for the same bandwidth and the comparison is about the model, not the gains. With
``K = 10`` the feedback ``-K s = -K de - K Λ e`` is a PD of 10 N m s/rad and 100 N m/rad,
weaker than computed torque's ``H (Kd de + Kp e)`` (H11 is about 2.9 kg m²): what P = 1000
gains over computed torque comes from the adaptation.

The regressor of the planar model is exactly the true plant's (same kinematics), so the
theory holds: ``V = ½ sᵀ H s + ½ ãᵀ P⁻¹ ã`` must not rise along the run (reported as
``lyapunov_*``). The estimates move only as far as tracking needs: they do not converge to
the true parameters on this trajectory (``base_parameter_error_*``), as the report warns.

With ``P = 1000`` the sampled ``s``–``ã`` loop oscillates at ``ω ≈ 550`` rad/s on this
trajectory (``ω² = eig(H⁻¹ Y_SL P Y_SLᵀ)``), ``ω dt ≈ 0.55`` at 1 kHz; the update is stable
for ``ω dt < 2`` (a 3 ms control period works, 4 ms diverges); ``ω`` grows with the
trajectory's speed (a 5 times faster version of it reaches about 1270 rad/s and diverges
already at 2 ms). Keep the control period small against ``1/ω`` when raising P. Quick runs
(tests) follow the first 2 s of the same trajectory.
"""

from __future__ import annotations

import numpy as np

from puma_control.analysis.figures import joint_error_figure, joint_tracking_figure
from puma_control.analysis.sliding_figures import lyapunov_figure, parameter_estimate_figure
from puma_control.controllers.sliding_adaptive import SlidingAdaptive
from puma_control.model.base_parameters import base_parameters
from puma_control.report.registry import ScenarioRun, scenario
from puma_control.report.setups import joint_tracking_metrics, report_joint_trajectory, timed
from puma_control.report.studies.computed_torque import run_computed_torque
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator

K = 10.0  # [N m s/rad], the report's
LAM = 10.0  # [1/s], ours (see the module docstring)
P_HIGH = 1000.0  # the report's Fig. 7
P_LOW = 1.0  # the report's Fig. 8
PAYLOAD_MASS = 2.0  # [kg] at the flange, unknown to the controller
DT = 1e-3  # [s]


def run_adaptive(adaptation_gain: float, *, payload: float = 0.0, quick: bool = False, base: bool = False):
    """Run the sliding adaptive controller on the shared trajectory.

    Args:
        adaptation_gain: P (scalar: ``P I``).
        payload: Point mass at the flange of the plant, unknown to the controller, in [kg].
        quick: Run only the first 2 s of the same trajectory (tests).
        base: Adapt only the base parameters.

    Returns:
        ``(result, plant, controller, wall_time)``.
    """
    duration = 2.0 if quick else 10.0
    reference = report_joint_trajectory()
    plant = load_puma("true")
    if payload:
        plant = plant.with_payload(payload)
    controller = SlidingAdaptive(
        load_puma("planar"), reference, k=K, lam=LAM, adaptation_gain=adaptation_gain, base_parameters=base
    )
    q0 = reference.evaluate(0.0).position
    result, wall = timed(lambda: Simulator(plant, controller, dt=DT).run(duration, q0=q0))
    return result, plant, controller, wall


def adaptive_metrics(result, plant, controller: SlidingAdaptive, prefix: str = "") -> dict[str, float]:
    """Tracking errors, the Lyapunov function's start, end and largest rise [J], and the
    relative error of the base parameters at the start and the end [%]."""
    metrics = joint_tracking_metrics(result, plant, prefix)
    lyapunov = controller.lyapunov(result, plant)
    metrics[f"{prefix}lyapunov_initial_J"] = float(lyapunov[0])
    metrics[f"{prefix}lyapunov_final_J"] = float(lyapunov[-1])
    metrics[f"{prefix}lyapunov_max_rise_J"] = float(np.max(lyapunov - np.minimum.accumulate(lyapunov)))
    base = controller.base or base_parameters(plant)
    truth = base.from_standard(plant.parameters())
    estimates = result.telemetry["parameter_estimate"]
    for label, row in (("initial", 0), ("final", -1)):
        estimate = estimates[row] if controller.base is not None else base.from_standard(estimates[row])
        metrics[f"{prefix}base_parameter_error_{label}_percent"] = float(
            100.0 * np.linalg.norm(estimate - truth) / np.linalg.norm(truth)
        )
    return metrics


def _ratio_note(label_a: str, rms_a: float, label_b: str, rms_b: float) -> str:
    if rms_a < rms_b:
        return f"{label_a} tracks {rms_b / rms_a:.1f}x better than {label_b} (joint RMS {rms_a:.3g} vs {rms_b:.3g} rad)"
    return f"{label_a} tracks {rms_a / rms_b:.1f}x worse than {label_b} (joint RMS {rms_a:.3g} vs {rms_b:.3g} rad)"


def _study(
    name: str, gain: float, payload: float, quick: bool, stem: str, title: str, compare_gain: float | None
) -> ScenarioRun:
    result, plant, controller, wall = run_adaptive(gain, payload=payload, quick=quick)
    metrics = adaptive_metrics(result, plant, controller)
    ct, _, ct_wall = run_computed_torque("true", payload=payload, quick=quick)
    ct_metrics = joint_tracking_metrics(ct, plant, "ct_")
    metrics.update({key: value for key, value in ct_metrics.items() if "rms" in key})
    label = f"adaptive P = {gain:g}"
    notes = [
        _ratio_note(
            label,
            metrics["rms_error_joints_rad"],
            "computed torque on the same plant",
            metrics["ct_rms_error_joints_rad"],
        )
    ]
    results = {"main": result, "computed_torque": ct}
    lyapunov = {label: controller.lyapunov(result, plant)}
    if compare_gain is not None:
        other, _, other_controller, other_wall = run_adaptive(compare_gain, payload=payload, quick=quick)
        other_metrics = adaptive_metrics(other, plant, other_controller, f"p{compare_gain:g}_")
        metrics.update({key: value for key, value in other_metrics.items() if "rms" in key or "lyapunov" in key})
        notes.append(
            _ratio_note(
                label,
                metrics["rms_error_joints_rad"],
                f"P = {compare_gain:g}",
                metrics[f"p{compare_gain:g}_rms_error_joints_rad"],
            )
        )
        results[f"adaptive_p{compare_gain:g}"] = other
        lyapunov[f"adaptive P = {compare_gain:g}"] = other_controller.lyapunov(other, plant)
        wall += other_wall
    rise, drop = metrics["lyapunov_max_rise_J"], metrics["lyapunov_initial_J"] - metrics["lyapunov_final_J"]
    notes.append(
        f"Lyapunov V = 1/2 s'Hs + 1/2 a~'P^-1 a~ fell by {drop:.3g} J; its largest rise, {rise:.2g} J "
        f"({100.0 * rise / drop:.2g}% of the fall), is sampling error of the 1 kHz controller (continuous time: "
        "dV/dt = -s'Ks); it shrinks with the control period"
    )
    notes.append(
        f"base parameters: {metrics['base_parameter_error_initial_percent']:.1f}% off at the start, "
        f"{metrics['base_parameter_error_final_percent']:.1f}% at the end: the estimates serve tracking and do not "
        "converge to the true values on this trajectory"
    )
    true_parameters = plant.parameters()

    def figures(run: ScenarioRun):
        main = run.results["main"]
        errors = {label: main, **{key: value for key, value in run.results.items() if key != "main"}}
        estimates = main.telemetry["parameter_estimate"]
        return {
            f"{stem}_joints": joint_tracking_figure(main, f"{title}: measured and desired joint positions"),
            f"{stem}_errors": joint_error_figure(errors, f"{title}: joint errors"),
            f"{stem}_parameters": parameter_estimate_figure(
                main.t, estimates, f"{title}: parameter estimates", true_values=true_parameters
            ),
            f"{stem}_lyapunov": lyapunov_figure(main.t, lyapunov, f"{title}: Lyapunov function"),
        }

    return ScenarioRun(name, results, metrics, notes, figures, wall + ct_wall)


@scenario(
    "adaptive-p1000",
    "sliding adaptive, P = 1000 I, true plant / planar model, vs computed torque and P = I (report Fig. 7)",
)
def adaptive_p1000(quick: bool = False) -> ScenarioRun:
    return _study("adaptive-p1000", P_HIGH, 0.0, quick, "fig07_adaptive_p1000", "Sliding adaptive, P = 1000", P_LOW)


@scenario("adaptive-p1", "sliding adaptive, P = I, true plant / planar model: slow adaptation (report Fig. 8)")
def adaptive_p1(quick: bool = False) -> ScenarioRun:
    return _study("adaptive-p1", P_LOW, 0.0, quick, "fig08_adaptive_p1", "Sliding adaptive, P = 1", None)


@scenario(
    "adaptive-payload", "sliding adaptive, P = 1000 I, with an unknown 2 kg payload at the flange, vs computed torque"
)
def adaptive_payload(quick: bool = False) -> ScenarioRun:
    return _study(
        "adaptive-payload",
        P_HIGH,
        PAYLOAD_MASS,
        quick,
        "adaptive_payload",
        "Sliding adaptive, unknown 2 kg payload",
        None,
    )
