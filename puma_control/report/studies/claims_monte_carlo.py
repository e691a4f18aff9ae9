"""The Monte Carlo of the model-mismatch claims: each one's runs on a given plant.

The claims whose verdict depends on how the plant differs from the controller's planar-COM
model, with the condition each is held to in the claims table:

- C02, computed torque fails to track on the mismatched plant: RMS joint error > 10 x the
  matched (planar plant) RMS; the computed-torque study's trajectory and gains, 2 s runs.
- C19, impedance: the 20 N wall's displacement falls short of ``F / K_xx = 200`` mm by more
  than 1 mm; the impedance study's moving wall (shortened ramp: 0.5-2.5 s, 6 s in all).
- C23, impedance: the plant's 20 N step overshoots the planar plant's by more than 1
  percentage point (shortened step run: step at 0.5 s, 3.5 s in all).
- C33, hybrid force control: the steady-state force error (mean over the last 0.5 s) is
  non-zero, ``|e| > 0.05`` N, for K_df = 100 and 1000 (shortened 3 s runs).

Each ``measure`` runs the study's controller, reference and environment unchanged, with only
the plant replaced; the planar-plant references (C02's matched RMS, C23's planar overshoot)
are computed once per process.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from matplotlib.figure import Figure

from puma_control.analysis.metrics import step_response
from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.controllers.hybrid_force import HybridForceMotion
from puma_control.environment import AppliedWrench, PrescribedForceWall, Ramp, Step
from puma_control.model.protocol import RobotModel
from puma_control.report.monte_carlo import MonteCarloClaim
from puma_control.report.setups import joint_tracking_metrics, report_joint_trajectory
from puma_control.report.studies import computed_torque, force_control, hybrid_force, impedance
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator

CT_DURATION = 2.0
"""Computed-torque run length, in [s] (the study's quick run)."""
HYBRID_DURATION = 3.0
"""Hybrid run length, in [s] (the study's quick run)."""


def computed_torque_rms(plant: RobotModel) -> float:
    """RMS joint error [rad] of the computed-torque study's controller on ``plant``.

    Args:
        plant: The simulated robot.
    """
    reference = report_joint_trajectory()
    controller = ComputedTorque(load_puma("planar"), reference, kp=computed_torque.KP, kd=computed_torque.KD)
    result = Simulator(plant, controller, dt=computed_torque.DT).run(CT_DURATION, q0=reference.evaluate(0.0).position)
    return joint_tracking_metrics(result, plant)["rms_error_joints_rad"]


@cache
def matched_rms() -> float:
    """C02's reference: the RMS joint error on the planar plant, in [rad]."""
    return computed_torque_rms(load_puma("planar"))


def _impedance_controller(q0: np.ndarray):
    model = load_puma("planar")
    return impedance._controller(model, q0), model


def wall_displacement_mm(plant: RobotModel) -> float:
    """The impedance study's wall run on ``plant``: the flange's final displacement along the
    push, in [mm] (mean over the last 0.5 s).

    Args:
        plant: The simulated robot.
    """
    q0 = impedance.report_start_configuration()
    controller, model = _impedance_controller(q0)
    wall = PrescribedForceWall(
        model.frame_position(q0), impedance.PUSH_DIRECTION, Ramp(0.5, 2.5, 0.0, impedance.WALL_FORCE)
    )
    result = Simulator(plant, controller, dt=impedance.DT, environment=[wall]).run(6.0, q0=q0)
    tail = result.t >= result.t[-1] - 0.5
    return float(1e3 * (result.ee_position[tail].mean(axis=0) - result.ee_position[0]) @ impedance.PUSH_DIRECTION)


def step_overshoot_percent(plant: RobotModel) -> float:
    """The impedance study's 20 N step (shortened) on ``plant``: percent overshoot of the
    displacement along the push.

    Args:
        plant: The simulated robot.
    """
    q0 = impedance.report_start_configuration()
    controller, _ = _impedance_controller(q0)
    force = impedance.WALL_FORCE
    disturbance = AppliedWrench(Step(0.5, np.zeros(3), force * impedance.PUSH_DIRECTION), name="step_force")
    result = Simulator(plant, controller, dt=impedance.DT, environment=[disturbance]).run(3.5, q0=q0)
    x = (result.ee_position - result.ee_position[0]) @ impedance.PUSH_DIRECTION
    return float(
        step_response(result.t, x, t_step=0.5, y_initial=0.0, y_final=force / impedance.STIFFNESS[0]).overshoot
    )


@cache
def planar_overshoot_percent() -> float:
    """C23's reference: the planar plant's 20 N step overshoot, in [%]."""
    return step_overshoot_percent(load_puma("planar"))


def hybrid_steady_state_error_N(plant: RobotModel, kdf: float) -> float:
    """The hybrid study's run (shortened) on ``plant`` with force damping ``kdf``: the mean
    force error ``f_d - f`` over the last 0.5 s, in [N].

    Args:
        plant: The simulated robot.
        kdf: Force damping K_df, in [N s/m].
    """
    setup = force_control.force_study_setup()
    controller = HybridForceMotion(
        load_puma("planar"),
        setup.reference,
        hybrid_force.DESIRED_FORCE,
        force_direction=force_control.PUSH_DIRECTION,
        position_selection=hybrid_force.POSITION_SELECTION,
        force_selection=hybrid_force.FORCE_SELECTION,
        rotation=hybrid_force.ROTATION,
        kdf=kdf,
        kp=hybrid_force.GAINS["kp"],
        kd=hybrid_force.GAINS["kd"],
        kf=hybrid_force.GAINS["kf"],
    )
    simulator = Simulator(plant, controller, dt=force_control.DT, environment=[setup.wall()])
    result = simulator.run(HYBRID_DURATION, q0=setup.q0)
    error = hybrid_force.DESIRED_FORCE - result.contact_force @ force_control.PUSH_DIRECTION
    return float(np.mean(error[result.t >= result.t[-1] - 0.5]))


def _c02(plant: RobotModel) -> dict[str, float]:
    return {"rms_error_rad": computed_torque_rms(plant), "matched_rms_error_rad": matched_rms()}


def _c23(plant: RobotModel) -> dict[str, float]:
    return {"overshoot_percent": step_overshoot_percent(plant), "planar_overshoot_percent": planar_overshoot_percent()}


def _c33(plant: RobotModel) -> dict[str, float]:
    return {f"error_kdf{k:g}_N": hybrid_steady_state_error_N(plant, k) for k in (100.0, 1000.0)}


MISMATCH_CLAIMS = (
    MonteCarloClaim(
        "C02",
        "Computed torque with the planar model fails to track the mismatched plant accurately",
        "RMS > 10 x matched RMS",
        _c02,
        lambda n: n["rms_error_rad"] > 10.0 * n["matched_rms_error_rad"],
    ),
    MonteCarloClaim(
        "C19",
        "Impedance control: the wall's displacement falls short of F/K = 200 mm",
        "200 mm - d > 1 mm",
        lambda plant: {"displacement_mm": wall_displacement_mm(plant)},
        lambda n: 200.0 - n["displacement_mm"] > 1.0,
    ),
    MonteCarloClaim(
        "C23",
        "Impedance control, 20 N step: the plant overshoots more than the planar plant",
        "overshoot > planar + 1 point",
        _c23,
        lambda n: n["overshoot_percent"] > n["planar_overshoot_percent"] + 1.0,
    ),
    MonteCarloClaim(
        "C33",
        "Hybrid control without an integral term leaves a steady-state force error",
        "|error| > 0.05 N at K_df = 100 and 1000",
        _c33,
        lambda n: min(abs(n["error_kdf100_N"]), abs(n["error_kdf1000_N"])) > 0.05,
    ),
)
"""The claims of the Monte Carlo, in the report's order."""


DEFAULTS = {"mass_spread": 0.2, "inertia_spread": 0.2, "com_offset": 0.02, "plant": 0}
"""Parameters of :func:`mismatch_claims_point`: relative mass and inertia spreads, COM
offset half-width [m]; ``plant = -1`` evaluates the nominal true plant instead of a draw."""


def mismatch_claims_point(values, seed: int) -> dict[str, float]:
    """Evaluate :data:`MISMATCH_CLAIMS` on the plant drawn with ``seed`` (the sweep target).

    Args:
        values: Any of :data:`DEFAULTS`' names -> value.
        seed: The plant's seed.
    """
    from puma_control.errors import InvalidInputError
    from puma_control.report.monte_carlo import claims_point

    unknown = sorted(set(values) - set(DEFAULTS))
    if unknown:
        raise InvalidInputError(f"unknown parameters {unknown}; the claims Monte Carlo takes {sorted(DEFAULTS)}")
    return claims_point({**DEFAULTS, **values}, seed, claims=MISMATCH_CLAIMS)


def monte_carlo_figures(table) -> dict[str, Figure]:
    """``{"claims_monte_carlo": ...}``: each claim's fraction of plants with its Wilson 95 %
    interval.

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable` of :func:`mismatch_claims_point`.
    """
    from puma_control.report.monte_carlo import claim_fractions

    fractions = claim_fractions(table, MISMATCH_CLAIMS)
    figure = Figure(figsize=(7.0, 3.8), layout="constrained")
    axes = figure.add_subplot()
    positions = np.arange(len(fractions))
    values = np.array([f.fraction for f in fractions])
    errors = np.array([[f.fraction - f.low for f in fractions], [f.high - f.fraction for f in fractions]])
    axes.bar(positions, values, yerr=errors, capsize=4, color="tab:blue")
    axes.set_xticks(positions, [f"{f.claim.key}\n{f.held}/{f.plants}" for f in fractions])
    axes.set_ylim(0.0, 1.05)
    axes.set_ylabel("fraction of plants where it holds")
    axes.grid(True, axis="y", alpha=0.3)
    figure.suptitle(f"Model-mismatch claims over {len(table.rows)} plants around the true PUMA (Wilson 95 %)")
    return {"claims_monte_carlo": figure}


def monte_carlo_summary(table) -> str:
    """The Monte Carlo table in Markdown: for each claim the plants where it holds, the
    fraction and its Wilson 95 % interval.

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable` of :func:`mismatch_claims_point`.
    """
    from puma_control.report.monte_carlo import claim_fractions, markdown_table
    from puma_control.report.registry import all_claims

    spread = {
        name: table.rows[0].point.values.get(name, DEFAULTS[name])
        for name in ("mass_spread", "inertia_spread", "com_offset")
    }
    head = (
        f"Model-mismatch claims over {len(table.rows)} plants drawn around the true PUMA (masses +-{100 * spread['mass_spread']:g} %, "
        f"inertias +-{100 * spread['inertia_spread']:g} %, COM offsets +-{100 * spread['com_offset']:g} cm; "
        f"{table.count('diverged')} diverged, {table.count('error')} failed, counted as not holding):"
    )
    registered = {claim.key: (claim.where, claim.report_value) for claim in all_claims()}
    return head + "\n\n" + markdown_table(claim_fractions(table, MISMATCH_CLAIMS), registered)
