"""Sweep target: computed torque on a plant drawn around the true PUMA, for gain, control
period and plant-spread sweeps.

The controller uses the planar-COM model and ``Kp``, ``Kd`` (scalars, the same on every
joint), the plant is :func:`~puma_control.model.plant_sampling.sample_plant` of the true-COM
PUMA with the point's seed (the nominal true plant when every spread is zero), plus an
optional unknown payload at the flange. It follows the joint-space studies' trajectory
(:func:`~puma_control.report.setups.report_joint_trajectory`) for ``duration`` seconds with
1 ms RK4 steps. A control period too long for the gains (roughly ``Kd T > 2``) makes the
sampled loop unstable: the run diverges and the sweep marks the row.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from puma_control.controllers.computed_torque import ComputedTorque
from puma_control.model.plant_sampling import PlantSpread, sample_plant
from puma_control.report.setups import joint_tracking_metrics, report_joint_trajectory
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator

DEFAULTS: dict[str, Any] = {
    "kp": 100.0,
    "kd": 20.0,
    "control_period": 1e-3,
    "duration": 2.0,
    "mass_spread": 0.0,
    "inertia_spread": 0.0,
    "com_offset": 0.0,
    "payload": 0.0,
}
"""Parameters of :func:`computed_torque_point` and their defaults: gains in [1/s^2] and
[1/s], control period and duration in [s], spreads relative, COM offset in [m], payload in
[kg]."""


def computed_torque_point(values: Mapping[str, Any], seed: int) -> dict[str, float]:
    """Run computed torque at one sweep point and return its tracking metrics.

    Args:
        values: Any of :data:`DEFAULTS`' names -> value; missing ones take the default.
        seed: Seed of the plant draw.

    Returns:
        RMS and maximum joint errors [rad], Cartesian errors [m] (see
        :func:`~puma_control.report.setups.joint_tracking_metrics`).

    Raises:
        SimulationDivergedError: The closed loop diverged.
        InvalidInputError: An unknown parameter name or a bad value.
    """
    from puma_control.errors import InvalidInputError

    unknown = sorted(set(values) - set(DEFAULTS))
    if unknown:
        raise InvalidInputError(f"unknown parameters {unknown}; computed-torque sweeps take {sorted(DEFAULTS)}")
    p = {**DEFAULTS, **values}
    plant = load_puma("true")
    spread = PlantSpread(mass=p["mass_spread"], inertia=p["inertia_spread"], com=p["com_offset"])
    if spread != PlantSpread(0.0, 0.0, 0.0):
        plant = sample_plant(plant, seed, spread)
    if p["payload"]:
        plant = plant.with_payload(p["payload"])
    reference = report_joint_trajectory()
    controller = ComputedTorque(load_puma("planar"), reference, kp=p["kp"], kd=p["kd"])
    dt = 1e-3
    simulator = Simulator(plant, controller, dt=dt, control_period=p["control_period"])
    result = simulator.run(p["duration"], q0=reference.evaluate(0.0).position)
    return joint_tracking_metrics(result, plant)
