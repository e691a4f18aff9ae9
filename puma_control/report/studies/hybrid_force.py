"""The hybrid motion/force study (report Figs. 35-37); the force-damping sweep is in
:mod:`~puma_control.report.studies.hybrid_sweep`, the linear normal loop in
:mod:`~puma_control.report.studies.hybrid_loop`, the metrics and claims in
:mod:`~puma_control.report.studies.hybrid_force_claims`.

Setup: :func:`~puma_control.report.studies.force_control.force_study_setup` (the parallel study's
start, spring wall and approach along +x). :class:`~puma_control.controllers.hybrid_force.HybridForceMotion`
with the report's constraint frame ``R = [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]``,
``S_p = diag(1, 1, 0)``, ``S_f = diag(0, 0, 1)`` (``Omega_f = diag(1, 0, 0)``: force along
world x, the wall's normal), ``K_p = 500 I``, ``K_d = 50 I``, ``K_f = 30 I``, a desired
contact force of 25 N into the wall, force control engaged once the measured normal force
reaches 1 N (released below 0.1 N). Planar controller model; true and planar plants;
``K_df`` = 0, 100, 1000 N s/m, also against the same wall without its ground damper.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from puma_control.analysis.force_figures import force_tracking_figure, normalised_errors_figure
from puma_control.analysis.signal_measures import decay_rate, phase_deg
from puma_control.controllers.hybrid_force import HybridForceMotion
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.prose import joined, render_notes
from puma_control.report.registry import Results, Study, StudyRun, register
from puma_control.report.setups import timed
from puma_control.report.studies.force_control import DT, PUSH_DIRECTION, ForceStudySetup, force_study_setup
from puma_control.report.studies.hybrid_force_claims import CLAIMS, HybridMetrics, HybridRunMetrics
from puma_control.report.studies.hybrid_loop import (
    DESIRED_FORCE,
    contact_mass,
    normal_loop_decay_rate,
    normal_loop_matrices,
    normal_loop_spectral_radius,
)
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

__all__ = ["DESIRED_FORCE", "normal_loop_decay_rate", "normal_loop_spectral_radius", "run_hybrid_force"]

ROTATION = ((0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
"""The report's constraint frame -> world rotation R (the frame's z axis is world -x, the
wall's outward normal)."""
POSITION_SELECTION = (1.0, 1.0, 0.0)
"""The report's S_p (constraint-frame axes)."""
FORCE_SELECTION = (0.0, 0.0, 1.0)
"""The report's S_f (constraint-frame axes)."""
GAINS = {"kp": 500.0, "kd": 50.0, "kf": 30.0}
"""The report's K_p [1/s^2], K_d [1/s], K_f [-] (times I)."""
KDF_VALUES = (0.0, 100.0, 1000.0)
"""Force damping K_df of the report's three runs, in [N s/m]."""
DURATION = 5.0
"""Length of a hybrid run, in [s]."""
QUICK_DURATION = 3.0
"""Length of a quick hybrid run, in [s]."""
REPORT_VALUES = {
    "steady_state_error_kdf100_N": 0.1215,
    "steady_state_error_kdf1000_N": 0.2363,
    "kdf_threshold_Ns_per_m": 1400.0,
}
"""The source report's numbers for this study."""


def run_hybrid_force(
    plant_variant: str | PinocchioModel,
    kdf: float,
    *,
    ki: float = 0.0,
    duration: float = DURATION,
    control_period: float = DT,
    undamped_ground: bool = False,
    model: PinocchioModel | None = None,
    setup: ForceStudySetup | None = None,
) -> tuple[SimulationResult, float]:
    """One hybrid run (planar controller model).

    Args:
        plant_variant: ``"true"`` or ``"planar"`` plant, or a plant model (the claims Monte
            Carlo's drawn plants).
        kdf: Force damping K_df, in [N s/m] (times I).
        ki: Integral force gain, in [1/s] (times I); 0 (off) in the report's runs.
        duration: Run length, in [s].
        control_period: Controller period, in [s] (a multiple of the 1 ms step).
        undamped_ground: Use the wall without its ground damper.
        model: The controller's model, if already loaded (default: a fresh planar PUMA).
        setup: :func:`force_study_setup`, if already made.

    Returns:
        ``(result, wall_time [s])``.

    Raises:
        SimulationDivergedError: The run diverged (its ``result`` holds what was computed).
    """
    setup = force_study_setup() if setup is None else setup
    controller = HybridForceMotion(
        load_puma("planar") if model is None else model,
        setup.reference,
        DESIRED_FORCE,
        force_direction=PUSH_DIRECTION,
        position_selection=POSITION_SELECTION,
        force_selection=FORCE_SELECTION,
        rotation=ROTATION,
        kdf=kdf,
        ki=ki,
        **GAINS,  # type: ignore[arg-type]
    )
    simulator = Simulator(
        load_puma(plant_variant) if isinstance(plant_variant, str) else plant_variant,
        controller,
        dt=DT,
        control_period=control_period,
        environment=[setup.wall(undamped_ground=undamped_ground)],
    )
    result, wall_time = timed(lambda: simulator.run(duration, q0=setup.q0))
    return result, wall_time


PEAK_TO_PEAK_WINDOW_S = (0.25, 1.25)
"""Window after engagement of the force's peak-to-peak, in [s]."""
STEADY_WINDOW_S = 0.5
"""Final window of the steady-state force error, in [s]."""


def hybrid_metrics(result: SimulationResult) -> HybridRunMetrics:
    """Contact and engagement times, engagements, the force's peak-to-peak 0.25-1.25 s after
    engagement, its decay rate, settling time (2 %), steady-state error (last 0.5 s), the
    largest z error after engagement and the z/force error phase.

    Args:
        result: A hybrid run.
    """
    t = result.t
    force = result.contact_force @ PUSH_DIRECTION
    engaged = result.telemetry["engaged"] > 0.5
    contact = result.environment["spring_wall.in_contact"] > 0.5
    t_engage = float(t[np.argmax(engaged)]) if engaged.any() else float("nan")
    start, end = PEAK_TO_PEAK_WINDOW_S
    window = (t >= t_engage + start) & (t <= t_engage + end)
    error = DESIRED_FORCE - force
    outside = np.flatnonzero(np.abs(error) > 0.02 * DESIRED_FORCE)
    settled = float(t[outside[-1] + 1] - t_engage) if outside.size and outside[-1] + 1 < t.size else float("nan")
    late = t >= t_engage + start
    after_engagement = t >= t_engage
    # A run that never engages has NaN figures after engagement, not a reduction of nothing.
    z_error = np.abs(result.telemetry["p_error"][after_engagement, 2])
    return HybridRunMetrics(
        first_contact_s=float(t[np.argmax(contact)]) if contact.any() else float("nan"),
        engaged_s=t_engage,
        engagements_count=float(result.telemetry["engagements"][-1]),
        force_peak_to_peak_N=float(np.ptp(force[window])) if window.any() else float("nan"),
        force_decay_rate_per_s=decay_rate(t, error, t_engage + 0.3, t_engage + 2.0),
        force_settling_time_s=settled,
        steady_state_force_error_N=float(np.mean(error[t >= t[-1] - STEADY_WINDOW_S])),
        z_position_error_peak_mm=float(1e3 * z_error.max()) if z_error.size else float("nan"),
        # Report Fig. 36: z_d - z against f_d - f (180 degrees: "out of phase").
        force_z_error_phase_deg=phase_deg(error[late], -result.telemetry["p_error"][late, 2]),
    )


def simulate(quick: bool) -> StudyRun:
    """``hybrid-force``: nine runs.

    Args:
        quick: 3 s runs instead of 5 s.
    """
    duration = QUICK_DURATION if quick else DURATION
    runs: dict[str, tuple[SimulationResult, float]] = {}
    for kdf in KDF_VALUES:
        for variant in ("true", "planar"):
            runs[f"{variant}_kdf{kdf:g}"] = run_hybrid_force(variant, kdf, duration=duration)
        runs[f"true_kdf{kdf:g}_undamped_ground"] = run_hybrid_force(
            "true", kdf, duration=duration, undamped_ground=True
        )
    results = {label: result for label, (result, _) in runs.items()}
    mass = contact_mass()
    setup = force_study_setup()
    walls = {"": setup.wall(), "_undamped_ground": setup.wall(undamped_ground=True)}
    a, b, gain = normal_loop_matrices(mass, GAINS["kf"], 0.0, walls[""])
    eigenvalues = np.linalg.eigvals(a + np.outer(b, gain))
    oscillatory = eigenvalues[np.abs(eigenvalues.imag) > 1e-9]
    rates: dict[str, Any] = {
        f"linear_model_decay_rate_kdf{kdf:g}{suffix}_per_s": normal_loop_decay_rate(mass, GAINS["kf"], kdf, wall)
        for kdf in KDF_VALUES
        for suffix, wall in walls.items()
    }
    fields: dict[str, Any] = {label: hybrid_metrics(result) for label, result in results.items()}
    metrics = HybridMetrics(
        **fields,
        **rates,
        contact_apparent_mass_kg=mass,
        linear_model_slowest_mode_kdf0_rad_per_s=float(np.abs(oscillatory[np.argmax(oscillatory.real)].imag)),
    )
    return StudyRun(results, metrics, sum(w for _, w in runs.values()))


def figures(results: Results, metrics: HybridMetrics) -> dict[str, object]:
    """Report Figs. 35-37 and Fig. 37 against the wall without its ground damper.

    Args:
        results: The study's results.
        metrics: Its metrics (unused).
    """
    return {
        "fig35_hybrid_force_tracking": force_tracking_figure(
            {
                "K_df = 0, true plant": results["true_kdf0"],
                "K_df = 0, wall without ground damper": results["true_kdf0_undamped_ground"],
            },
            "Hybrid motion/force control, no force damping: x-axis force tracking",
        ),
        "fig36_hybrid_normalised_errors": normalised_errors_figure(
            results["true_kdf0_undamped_ground"], "Hybrid control, K_df = 0: normalised x-force and z-position errors"
        ),
        "fig37_hybrid_force_damping": force_tracking_figure(
            {f"K_df = {k:g}": results[f"true_kdf{k:g}"] for k in KDF_VALUES},
            "Hybrid control with force damping: x-axis force",
        ),
        "fig37b_hybrid_force_damping_undamped_ground": force_tracking_figure(
            {f"K_df = {k:g}": results[f"true_kdf{k:g}_undamped_ground"] for k in KDF_VALUES},
            "Hybrid control with force damping, wall without ground damper: x-axis force",
        ),
    }


def notes(metrics: HybridMetrics) -> list[str]:
    """Notes of ``hybrid-force``.

    Args:
        metrics: Its metrics.
    """
    m, kf = metrics, GAINS["kf"]
    true, undamped = m.runs("true"), m.runs("undamped")
    linear = (
        m.linear_model_decay_rate_kdf0_per_s,
        m.linear_model_decay_rate_kdf100_per_s,
        m.linear_model_decay_rate_kdf1000_per_s,
    )
    wall = force_study_setup().wall()
    values = {
        "engaged": f"{m.true_kdf0.engaged_s:.3f}",
        "contact": f"{m.true_kdf0.first_contact_s:.3f}",
        "engagements": f"{m.true_kdf0.engagements_count:.0f}",
        "peak_to_peak": joined([r.force_peak_to_peak_N for r in true], ".2f"),
        "rates": ", ".join(
            f"{r.force_decay_rate_per_s:.2f} ({rate:.2f})" for r, rate in zip(true, linear, strict=True)
        ),
        "mass": f"{m.contact_apparent_mass_kg:.1f}",
        "wall_mass": f"{wall.mass:g}",
        "stiffening": f"{1 + kf:g}",
        "mode": f"{m.linear_model_slowest_mode_kdf0_rad_per_s:.0f}",
        "ground_damping": f"{wall.ground_damping:g}",
        "peak_to_peak_undamped": joined([r.force_peak_to_peak_N for r in undamped], ".2f"),
        "z_peak": f"{m.true_kdf0.z_position_error_peak_mm:.1f}",
        "errors": joined([r.steady_state_force_error_N for r in true], ".2g"),
        "errors_undamped": joined([r.steady_state_force_error_N for r in undamped], ".2g"),
        "report_100": f"{REPORT_VALUES['steady_state_error_kdf100_N']:g}",
        "report_1000": f"{REPORT_VALUES['steady_state_error_kdf1000_N']:g}",
        "report_force": f"{REPORT_VALUES['steady_state_error_kdf100_N'] * (1 + kf):.1f}",
        "desired": f"{DESIRED_FORCE:g}",
        "window_start": f"{PEAK_TO_PEAK_WINDOW_S[0]:g}",
        "window_end": f"{PEAK_TO_PEAK_WINDOW_S[1]:g}",
        "tail": f"{STEADY_WINDOW_S:g}",
    }
    return render_notes("hybrid_force", values)


register(
    Study(
        "hybrid-force",
        "hybrid motion/force control, K_df = 0, 100, 1000: oscillation and steady-state error (report Figs. 35-37)",
        "3-DOF PUMA 560, true-COM and planar-COM plants; hybrid motion/force control with the planar-COM model, the "
        "report's constraint frame and selections, K_p = 500 I, K_d = 50 I, K_f = 30 I, 25 N into the parallel "
        "study's spring wall (also without its ground damper); K_df = 0, 100, 1000 N s/m; 5 s runs",
        simulate,
        HybridMetrics,
        figures,
        notes,
        CLAIMS,
        order=1700,
    )
)
