"""The hybrid motion/force study (report Figs. 35-37) and the force-damping stability sweep.

Setup: :func:`~puma_control.report.studies.force_control.force_study_setup` (the parallel study's
start, spring wall and approach along +x). :class:`~puma_control.controllers.hybrid_force.HybridForceMotion`
with the report's constraint frame ``R = [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]``,
``S_p = diag(1, 1, 0)``, ``S_f = diag(0, 0, 1)`` (``Omega_f = diag(1, 0, 0)``: force along
world x, the wall's normal), ``K_p = 500 I``, ``K_d = 50 I``, ``K_f = 30 I``, a desired
contact force of 25 N into the wall, force control engaged once the measured normal force
reaches 1 N (released below 0.1 N). Planar controller model; true and planar plants.

- ``hybrid-force``: ``K_df`` = 0, 100, 1000 N s/m (Figs. 35 and 37), the normalised x-force and
  z-position errors (Fig. 36); also against the same wall without its ground damper, the
  lightly damped environment that reproduces the report's heavy oscillation.
- ``hybrid-kdf-sweep``: bisection on ``K_df`` for the value where the loop goes unstable,
  with simulated runs, beside the prediction of a linear two-mass model of the normal loop
  sampled at the control period.

The normal loop, linearised (:func:`normal_loop_matrices`): the flange's apparent mass
``m_x = 1 / (Hp^-1)_xx`` pushes, through the contact spring-damper ``(k, c)``, a wall body of
mass ``m_w`` on its ground spring-damper ``(k_g, b_g)``; the controller applies
``f_d + K_f (f_d - f) - K_df x'`` held over each control period ``T``, and the wall's
reaction ``-f`` acts continuously.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from puma_control.analysis.force_figures import force_tracking_figure, normalised_errors_figure, stability_sweep_figure
from puma_control.controllers.hybrid_force import HybridForceMotion
from puma_control.environment import SpringWall
from puma_control.errors import SimulationDivergedError
from puma_control.model.kinematics import position_inverse_kinematics
from puma_control.model.task_space import task_space_dynamics
from puma_control.report.registry import ScenarioRun, scenario
from puma_control.report.setups import timed
from puma_control.report.studies.force_control import DT, PUSH_DIRECTION, force_study_setup
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

ROTATION = ((0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
"""The report's constraint frame -> world rotation R (the frame's z axis is world -x, the
wall's outward normal)."""
POSITION_SELECTION = (1.0, 1.0, 0.0)
"""The report's S_p (constraint-frame axes)."""
FORCE_SELECTION = (0.0, 0.0, 1.0)
"""The report's S_f (constraint-frame axes)."""
GAINS = {"kp": 500.0, "kd": 50.0, "kf": 30.0}
"""The report's K_p [1/s^2], K_d [1/s], K_f [-] (times I)."""
DESIRED_FORCE = 25.0
"""Desired contact force into the wall, in [N]."""
KDF_VALUES = (0.0, 100.0, 1000.0)
"""Force damping K_df of the report's three runs, in [N s/m]."""
DURATION = 5.0
QUICK_DURATION = 3.0
REPORT_VALUES = {
    "steady_state_error_kdf100_N": 0.1215,
    "steady_state_error_kdf1000_N": 0.2363,
    "kdf_threshold_Ns_per_m": 1400.0,
}
"""The source report's numbers for this study."""

SWEEP_DURATION = 3.0
"""Length of each sweep run, in [s] (contact at ~0.85 s)."""
OSCILLATION_WINDOW = 0.25
"""Window of the oscillation measure, in [s]."""
OSCILLATION_FLOOR = 0.01
"""Oscillation measure [N] below which a run counts as settled."""
DECAY_REQUIRED = 0.8
"""A run is stable if its late oscillation is below ``DECAY_REQUIRED`` times the one 0.5 s
earlier (or below the floor)."""


def run_hybrid_force(
    plant_variant: str,
    kdf: float,
    *,
    ki: float = 0.0,
    duration: float = DURATION,
    control_period: float = DT,
    undamped_ground: bool = False,
) -> tuple[SimulationResult, float]:
    """One hybrid run (planar controller model).

    Args:
        plant_variant: ``"true"`` or ``"planar"`` plant.
        kdf: Force damping K_df, in [N s/m] (times I).
        ki: Integral force gain, in [1/s] (times I); 0 (off) in the report's runs.
        duration: Run length, in [s].
        control_period: Controller period, in [s] (a multiple of the 1 ms step).
        undamped_ground: Use the wall without its ground damper.

    Returns:
        ``(result, wall_time [s])``.

    Raises:
        SimulationDivergedError: The run diverged (its ``result`` holds what was computed).
    """
    setup = force_study_setup()
    controller = HybridForceMotion(
        load_puma("planar"),
        setup.reference,
        DESIRED_FORCE,
        force_direction=PUSH_DIRECTION,
        position_selection=POSITION_SELECTION,
        force_selection=FORCE_SELECTION,
        rotation=ROTATION,
        kdf=kdf,
        ki=ki,
        **GAINS,
    )
    simulator = Simulator(
        load_puma(plant_variant),
        controller,
        dt=DT,
        control_period=control_period,
        environment=[setup.wall(undamped_ground=undamped_ground)],
    )
    result, wall_time = timed(lambda: simulator.run(duration, q0=setup.q0))
    return result, wall_time


# ------------------------------------------------------------------------------ measures


def oscillation(t: np.ndarray, force: np.ndarray, end: float, window: float = OSCILLATION_WINDOW) -> float:
    """RMS of the sample-to-sample change of ``force`` [N] over ``(end - window, end]``: large
    for an oscillation at any frequency up to the sampling rate, small for a slow drift."""
    mask = (t[1:] > end - window) & (t[1:] <= end)
    return float(np.sqrt(np.mean(np.diff(force)[mask] ** 2)))


def decay_rate(t: np.ndarray, error: np.ndarray, start: float, end: float) -> float:
    """Decay rate [1/s] of an oscillating error: least-squares slope of ``-log|e|`` at its
    extrema in ``[start, end]`` (those above 1e-3 of the largest); NaN with fewer than 3."""
    mask = (t >= start) & (t <= end)
    tt, e = t[mask], error[mask]
    slope = np.diff(e)
    extrema = np.flatnonzero(np.sign(slope[1:]) != np.sign(slope[:-1])) + 1
    extrema = extrema[np.abs(e[extrema]) > 1e-3 * np.abs(e).max()] if extrema.size else extrema
    if extrema.size < 3:
        return float("nan")
    fit = np.polyfit(tt[extrema], np.log(np.abs(e[extrema])), 1)
    return float(-fit[0])


def error_phase_deg(force_error: np.ndarray, position_error: np.ndarray) -> float:
    """Phase of ``position_error`` relative to ``force_error`` at the force error's dominant
    frequency (uniform samples, means removed), in [deg], in (-180, 180]."""
    if force_error.size < 8:
        return float("nan")
    spectrum_force = np.fft.rfft(force_error - force_error.mean())
    spectrum_position = np.fft.rfft(position_error - position_error.mean())
    peak = 1 + int(np.argmax(np.abs(spectrum_force[1:])))
    return float(np.degrees(np.angle(spectrum_position[peak] / spectrum_force[peak])))


def hybrid_metrics(result: SimulationResult, prefix: str) -> dict[str, float]:
    """Contact and engagement times, number of engagements, the force's peak-to-peak over
    0.25-1.25 s after engagement, its decay rate, settling time (2 %), the steady-state error
    (mean over the last 0.5 s), and the largest z position error after engagement."""
    t = result.t
    force = result.contact_force @ PUSH_DIRECTION
    engaged = result.telemetry["engaged"] > 0.5
    contact = result.environment["spring_wall.in_contact"] > 0.5
    t_engage = float(t[np.argmax(engaged)]) if engaged.any() else float("nan")
    window = (t >= t_engage + 0.25) & (t <= t_engage + 1.25)
    error = DESIRED_FORCE - force
    outside = np.flatnonzero(np.abs(error) > 0.02 * DESIRED_FORCE)
    settled = float(t[outside[-1] + 1] - t_engage) if outside.size and outside[-1] + 1 < t.size else float("nan")
    after = t >= t_engage
    # Report Fig. 36: phase of the z position error z_d - z against the force error f_d - f
    # at the oscillation's dominant frequency, from 0.25 s after engagement on (180 degrees:
    # "out of phase").
    late = t >= t_engage + 0.25
    phase = error_phase_deg(error[late], -result.telemetry["p_error"][late, 2])
    return {
        f"{prefix}first_contact_s": float(t[np.argmax(contact)]) if contact.any() else float("nan"),
        f"{prefix}engaged_s": t_engage,
        f"{prefix}engagements_count": float(result.telemetry["engagements"][-1]),
        f"{prefix}force_peak_to_peak_N": float(np.ptp(force[window])),
        f"{prefix}force_decay_rate_per_s": decay_rate(t, error, t_engage + 0.3, t_engage + 2.0),
        f"{prefix}force_settling_time_s": settled,
        f"{prefix}steady_state_force_error_N": float(np.mean(error[t >= t[-1] - 0.5])),
        f"{prefix}z_position_error_peak_mm": float(1e3 * np.abs(result.telemetry["p_error"][after, 2]).max()),
        f"{prefix}force_z_error_phase_deg": phase,
    }


# ------------------------------------------------------------------------------ linear normal loop


def contact_mass(model_variant: str = "planar") -> float:
    """The flange's apparent mass along x, ``1 / (Hp^-1)_xx`` [kg], at the static pressing
    pose (flange ``DESIRED_FORCE (1/k + 1/k_g)`` inside the wall's rest surface)."""
    setup = force_study_setup()
    wall = setup.wall()
    model = load_puma(model_variant)
    depth = DESIRED_FORCE * (1.0 / wall.stiffness + 1.0 / wall.ground_stiffness)
    target = setup.reference.evaluate(setup.reference.t_end).position.copy()
    target[0] = setup.wall_point[0] + depth
    q = position_inverse_kinematics(model, target, setup.q0)
    inertia = task_space_dynamics(model, q, np.zeros(3)).inertia
    return float(1.0 / np.linalg.inv(inertia)[0, 0])


def normal_loop_matrices(
    mass: float, kf: float, kdf: float, wall: SpringWall
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The linearised normal loop in contact, state ``[x, x', w, w']`` (flange and wall
    surface positions along the push, [m], [m/s]).

    Returns:
        ``(A_plant, B, K)``: ``state' = A_plant state + B u`` with ``u`` the controller's
        force [N], and the feedback ``u = K state`` (plus constants) of
        ``u = f_d + K_f (f_d - f) - K_df x'``; ``A_plant + B K`` is the continuous closed loop.
    """
    k, c = wall.stiffness, wall.damping
    contact = np.array([k, c, -k, -c])  # f = k (x - w) + c (x' - w')
    a = np.zeros((4, 4))
    a[0, 1] = a[2, 3] = 1.0
    a[1] = -contact / mass
    a[3] = (contact - np.array([0.0, 0.0, wall.ground_stiffness, wall.ground_damping])) / wall.mass
    b = np.array([0.0, 1.0 / mass, 0.0, 0.0])
    gain = -(kf * contact + np.array([0.0, kdf, 0.0, 0.0]))
    return a, b, gain


def normal_loop_decay_rate(mass: float, kf: float, kdf: float, wall: SpringWall) -> float:
    """Decay rate [1/s] of the least damped mode of the continuous normal loop."""
    a, b, gain = normal_loop_matrices(mass, kf, kdf, wall)
    return float(-np.linalg.eigvals(a + np.outer(b, gain)).real.max())


def normal_loop_spectral_radius(mass: float, kf: float, kdf: float, wall: SpringWall, period: float) -> float:
    """Spectral radius of the normal loop with the controller's force held over ``period``
    [s] (exact zero-order-hold discretisation): above 1 the sampled loop is unstable."""
    a, b, gain = normal_loop_matrices(mass, kf, kdf, wall)
    block = np.zeros((5, 5))
    block[:4, :4] = a
    block[:4, 4] = b
    exponential = expm(block * period)
    closed = exponential[:4, :4] + np.outer(exponential[:4, 4], gain)
    return float(np.abs(np.linalg.eigvals(closed)).max())


def normal_loop_threshold(
    mass: float, kf: float, wall: SpringWall, period: float, low: float = 1.0, high: float = 1e6
) -> float:
    """The K_df [N s/m] above which the sampled linear normal loop is unstable (bisection in
    log K_df to 0.1 %); NaN if it is stable or unstable over the whole bracket."""
    if (
        normal_loop_spectral_radius(mass, kf, low, wall, period) >= 1
        or normal_loop_spectral_radius(mass, kf, high, wall, period) < 1
    ):
        return float("nan")
    while high / low > 1.001:
        middle = float(np.sqrt(low * high))
        if normal_loop_spectral_radius(mass, kf, middle, wall, period) < 1:
            low = middle
        else:
            high = middle
    return float(np.sqrt(low * high))


# ------------------------------------------------------------------------------ hybrid-force


def _hybrid_figures(run: ScenarioRun):
    results = run.results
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


@scenario(
    "hybrid-force",
    "hybrid motion/force control, K_df = 0, 100, 1000: oscillation and steady-state error (report Figs. 35-37)",
)
def hybrid_force(quick: bool = False) -> ScenarioRun:
    duration = QUICK_DURATION if quick else DURATION
    runs: dict[str, tuple[SimulationResult, float]] = {}
    for kdf in KDF_VALUES:
        for variant in ("true", "planar"):
            runs[f"{variant}_kdf{kdf:g}"] = run_hybrid_force(variant, kdf, duration=duration)
        runs[f"true_kdf{kdf:g}_undamped_ground"] = run_hybrid_force(
            "true", kdf, duration=duration, undamped_ground=True
        )
    results = {label: result for label, (result, _) in runs.items()}
    metrics: dict[str, float] = {}
    for label, result in results.items():
        metrics.update(hybrid_metrics(result, f"{label}_"))
    mass = contact_mass()
    setup = force_study_setup()
    wall, undamped = setup.wall(), setup.wall(undamped_ground=True)
    metrics["contact_apparent_mass_kg"] = mass
    for kdf in KDF_VALUES:
        metrics[f"linear_model_decay_rate_kdf{kdf:g}_per_s"] = normal_loop_decay_rate(mass, GAINS["kf"], kdf, wall)
        metrics[f"linear_model_decay_rate_kdf{kdf:g}_undamped_ground_per_s"] = normal_loop_decay_rate(
            mass, GAINS["kf"], kdf, undamped
        )
    a, b, gain = normal_loop_matrices(mass, GAINS["kf"], 0.0, wall)
    eigenvalues = np.linalg.eigvals(a + np.outer(b, gain))
    oscillatory = eigenvalues[np.abs(eigenvalues.imag) > 1e-9]
    metrics["linear_model_slowest_mode_kdf0_rad_per_s"] = float(np.abs(oscillatory[np.argmax(oscillatory.real)].imag))
    m = metrics
    kf = float(np.atleast_1d(GAINS["kf"]).ravel()[0])

    def listed(key: str, digits: str = ".2f") -> str:
        return ", ".join(format(m[key.format(k=f"{k:g}")], digits) for k in KDF_VALUES)

    rates = ", ".join(
        f"{m[f'true_kdf{k:g}_force_decay_rate_per_s']:.2f} ({m[f'linear_model_decay_rate_kdf{k:g}_per_s']:.2f})"
        for k in KDF_VALUES
    )
    notes = [
        f"force control engages at the first contact ({m['true_kdf0_engaged_s']:.3f} s, contact "
        f"{m['true_kdf0_first_contact_s']:.3f} s) and stays engaged "
        f"({m['true_kdf0_engagements_count']:.0f} engagement)",
        "force damping reduces the oscillation: peak-to-peak force 0.25-1.25 s after contact for K_df = 0, 100, "
        f"1000: {listed('true_kdf{k}_force_peak_to_peak_N')} N; decay rate measured (linear two-mass model): "
        f"{rates} 1/s",
        f"the oscillation is the flange (apparent mass {mass:.1f} kg) and the {wall.mass:g} kg wall on its ground "
        f"spring, stiffened by the force feedback (1 + K_f = {1 + kf:g}): a "
        f"{m['linear_model_slowest_mode_kdf0_rad_per_s']:.0f} rad/s mode (linear model) damped only by the wall's "
        f"ground damper ({wall.ground_damping:g} N s/m; the contact damper acts on a faster mode); without that "
        "damper it barely decays, the report's 'heavy oscillation' (Fig. 35): peak-to-peak "
        f"{listed('true_kdf{k}_undamped_ground_force_peak_to_peak_N')} N for K_df = 0, 100, 1000",
        "the z position error swings against the force error (Fig. 36): u_f is a force added without Hp, so "
        "(Hp^-1)_zx turns the force loop's impact command (K_f times the impact force) into z acceleration (Hp's x-z coupling grows as the "
        f"flange moves out), which the z motion loop fights: peak z error {m['true_kdf0_z_position_error_peak_mm']:.1f}"
        " mm",
        "steady-state force error (mean over the last 0.5 s) for K_df = 0, 100, 1000: "
        f"{listed('true_kdf{k}_steady_state_force_error_N', '.2g')} N; wall without ground damper "
        f"{listed('true_kdf{k}_undamped_ground_steady_state_force_error_N', '.2g')} N (report: 0.1215 N at 100, "
        "0.2363 N at 1000)",
        "at rest u_f = f, i.e. f_d + K_f (f_d - f) = f, so f = f_d whenever the model's static terms are right, and "
        "here Gp is exact (the two PUMA variants share their gravity torques); an unmodelled static normal force F_u "
        f"leaves F_u / (1 + K_f) (the report's {REPORT_VALUES['steady_state_error_kdf100_N']:g} N needs "
        f"{REPORT_VALUES['steady_state_error_kdf100_N'] * (1 + kf):.1f} N, e.g. a gravity-model error), which the optional integral term "
        "K_i removes; a mean over a window that still oscillates is not zero either (the undamped wall at K_df = 0)",
        "sign check: f is the force the tool applies to the wall and f_d = +25 N pushes into it, so K_f (f_d - f) "
        "is negative feedback on the contact force; read with the report's f as the force on the flange (-f) it "
        "would be positive feedback and could not balance",
    ]
    wall_time = sum(w for _, w in runs.values())
    return ScenarioRun("hybrid-force", results, metrics, notes, _hybrid_figures, wall_time)


# ------------------------------------------------------------------------------ hybrid-kdf-sweep


@dataclass(frozen=True)
class StabilityProbe:
    """One simulated run of the K_df sweep.

    Attributes:
        kdf: Force damping, in [N s/m].
        stable: The verdict (see :func:`probe_stability`).
        oscillation_late: Oscillation measure over the last 0.25 s, in [N].
        oscillation_earlier: The same 0.5 s earlier, in [N].
        diverged: The simulation diverged (``SimulationDivergedError``).
        engagements: How often force control engaged (contact lost and regained).
        wall_time: Wall-clock time of the run, in [s].
        result: The run (up to the divergence if it diverged).
    """

    kdf: float
    stable: bool
    oscillation_late: float
    oscillation_earlier: float
    diverged: bool
    engagements: float
    wall_time: float
    result: SimulationResult | None = None


def probe_stability(
    plant_variant: str, kdf: float, *, control_period: float = DT, duration: float = SWEEP_DURATION
) -> StabilityProbe:
    """Run the hybrid study with ``kdf`` and judge stability: unstable if the run diverges or
    the force oscillation (:func:`oscillation`) over the last 0.25 s is neither below
    ``OSCILLATION_FLOOR`` nor below ``DECAY_REQUIRED`` times the one 0.5 s earlier (a
    sustained or growing oscillation; a contact lost and regained keeps it up)."""
    started = time.perf_counter()
    try:
        result, wall_time = run_hybrid_force(plant_variant, kdf, duration=duration, control_period=control_period)
    except SimulationDivergedError as error:
        engagements = float(error.result.telemetry["engagements"][-1]) if error.result is not None else float("nan")
        return StabilityProbe(
            kdf, False, float("inf"), float("nan"), True, engagements, time.perf_counter() - started, error.result
        )
    force = result.contact_force @ PUSH_DIRECTION
    late = oscillation(result.t, force, duration)
    earlier = oscillation(result.t, force, duration - 0.5)
    stable = late <= OSCILLATION_FLOOR or late <= DECAY_REQUIRED * earlier
    return StabilityProbe(
        kdf, bool(stable), late, earlier, False, float(result.telemetry["engagements"][-1]), wall_time, result
    )


def find_kdf_threshold(
    plant_variant: str,
    low: float,
    high: float,
    *,
    ratio: float,
    control_period: float = DT,
    duration: float = SWEEP_DURATION,
) -> tuple[float, list[StabilityProbe]]:
    """Bisection (in log K_df) between a stable ``low`` and an unstable ``high`` [N s/m]
    until ``high / low <= ratio``; returns the geometric mean and every probe (NaN if the
    bracket is not stable-unstable)."""
    probes = [
        probe_stability(plant_variant, value, control_period=control_period, duration=duration) for value in (low, high)
    ]
    if not probes[0].stable or probes[1].stable:
        return float("nan"), probes
    while high / low > ratio:
        middle = float(np.sqrt(low * high))
        probe = probe_stability(plant_variant, middle, control_period=control_period, duration=duration)
        probes.append(probe)
        if probe.stable:
            low = middle
        else:
            high = middle
    return float(np.sqrt(low * high)), probes


def _sweep_figure_maker(sweeps: dict[str, list[StabilityProbe]]):
    def make(run: ScenarioRun):
        data = {
            label: (
                np.array([p.kdf for p in probes]),
                np.array([p.oscillation_late for p in probes]),
                np.array([p.stable for p in probes]),
            )
            for label, probes in sweeps.items()
        }
        thresholds = {label: run.metrics[f"kdf_threshold_{label}_Ns_per_m"] for label in sweeps}
        return {
            "hybrid_kdf_sweep_stability": stability_sweep_figure(
                data, "Hybrid control: force oscillation over the last 0.25 s against K_df", thresholds=thresholds
            )
        }

    return make


@scenario(
    "hybrid-kdf-sweep",
    "hybrid motion/force control: the force damping K_df at which the loop goes unstable (report: ~1400)",
)
def hybrid_kdf_sweep(quick: bool = False) -> ScenarioRun:
    if quick:
        cases = {"true_1ms": ("true", DT)}
        bracket, ratio, duration = (5e3, 6e4), 1.1, 2.5
    else:
        cases = {"true_1ms": ("true", DT), "planar_1ms": ("planar", DT), "true_2ms": ("true", 2 * DT)}
        bracket, ratio, duration = None, 1.05, SWEEP_DURATION
    mass = contact_mass()
    wall = force_study_setup().wall()
    metrics: dict[str, float] = {"contact_apparent_mass_kg": mass}
    sweeps: dict[str, list[StabilityProbe]] = {}
    for label, (variant, period) in cases.items():
        # Full runs search a factor 2 either side of the linear model's threshold; both ends
        # are simulated, so a wrong guess shows as NaN rather than a wrong threshold.
        linear = normal_loop_threshold(mass, GAINS["kf"], wall, period)
        low, high = bracket if bracket is not None else (0.5 * linear, 2.0 * linear)
        threshold, probes = find_kdf_threshold(
            variant, low, high, ratio=ratio, control_period=period, duration=duration
        )
        sweeps[label] = probes
        metrics[f"kdf_threshold_{label}_Ns_per_m"] = threshold
        metrics[f"sweep_runs_{label}_count"] = float(len(probes))
        ms = f"{1e3 * period:g}ms"
        metrics[f"kdf_threshold_linear_model_{ms}_Ns_per_m"] = linear
        metrics[f"sampled_damping_limit_2m_over_T_{ms}_Ns_per_m"] = 2.0 * mass / period
    found = metrics["kdf_threshold_true_1ms_Ns_per_m"]
    m = metrics
    notes = [
        f"report: K_df ~ {REPORT_VALUES['kdf_threshold_Ns_per_m']:g} before the oscillation grows; ours (true "
        f"plant, 1 kHz control, bisection to {100 * (ratio - 1):g} %): {found:.0f} N s/m; linear sampled two-mass "
        f"model: {m['kdf_threshold_linear_model_1ms_Ns_per_m']:.0f} N s/m",
        "the continuous-time loop is stable for any K_df >= 0 (more damping); the limit is the sampled velocity "
        "feedback: K_df x' held over a control period T on the apparent mass m_x loses stability near "
        f"K_df T / m_x ~ 2 (2 m_x / T = {m['sampled_damping_limit_2m_over_T_1ms_Ns_per_m']:.0f} N s/m at 1 ms), "
        "lowered by the force loop's own sampled dynamics; above it the force chatters at up to 500 Hz and the "
        "flange loses and regains contact",
        "so the threshold is set by the control rate (full runs repeat the sweep at a 2 ms period), not by the "
        "report's position/force competition; the "
        "report's ~1400 must come from parts of its Simulink model that we do not have (contact law, solver, "
        "velocity signal): with its gains and this wall there is no instability anywhere near 1400",
        "criterion: unstable if the run diverges or the RMS sample-to-sample force change over the last "
        f"{OSCILLATION_WINDOW} s exceeds {OSCILLATION_FLOOR} N and {DECAY_REQUIRED} x its value 0.5 s earlier",
    ]
    if not quick:
        notes.append(
            f"planar plant: {metrics['kdf_threshold_planar_1ms_Ns_per_m']:.0f} N s/m; 2 ms control period: "
            f"{metrics['kdf_threshold_true_2ms_Ns_per_m']:.0f} N s/m (linear model "
            f"{metrics['kdf_threshold_linear_model_2ms_Ns_per_m']:.0f})"
        )
    results = {}
    for label, probes in sweeps.items():  # keep the runs that bracket each threshold
        stable = [p for p in probes if p.stable and p.result is not None]
        unstable = [p for p in probes if not p.stable and p.result is not None]
        if stable:
            results[f"{label}_last_stable"] = max(stable, key=lambda p: p.kdf).result
        if unstable:
            results[f"{label}_first_unstable"] = min(unstable, key=lambda p: p.kdf).result
    wall_time = sum(p.wall_time for probes in sweeps.values() for p in probes)
    return ScenarioRun("hybrid-kdf-sweep", results, metrics, notes, _sweep_figure_maker(sweeps), wall_time)
