"""Short closed-loop runs of every controller family, stored once as reference numbers.

``tests/data/golden_runs.npz`` holds what these runs gave before the simulator and the
controllers were reworked for speed; ``tests/test_golden_runs.py`` checks that today's code
gives the same numbers. Regenerate only when a change of the numerics is intended:

    PYTHONPATH=. python tests/golden_runs.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from puma_control import load_puma
from puma_control.controllers import ComputedTorque, SlidingAdaptive, SlidingRobust
from puma_control.controllers.report_settings import joint_space_controllers, task_space_controllers
from puma_control.environment import SpringWall
from puma_control.model.disturbance_bound import EndEffectorForceBound
from puma_control.report.setups import report_joint_trajectory
from puma_control.simulation import Simulator
from puma_control.simulation.plant_effects import JointFriction, MeasurementNoise, PlantEffects
from puma_control.trajectories import MinimumJerk

GOLDEN_FILE = Path(__file__).parent / "data" / "golden_runs.npz"
DURATION = 0.3
"""Simulated time of each run, in [s]."""
FORCE_START = np.radians([0.0, 65.0, -155.0])


def _joint_runs():
    plant, model = load_puma("true"), load_puma("planar")
    reference = report_joint_trajectory()
    q0 = reference.evaluate(0.0).position + np.array([0.02, -0.01, 0.03])
    friction = JointFriction(np.full(3, 0.5), np.full(3, 1.0), np.full(3, -1.0), smoothing=1e-2)
    make = joint_space_controllers(model, reference)
    yield "ct_rk4", Simulator(plant, make["computed_torque"]()), q0
    yield (
        "ct_euler_noise_friction",
        Simulator(
            plant,
            ComputedTorque(model, reference, kp=[100.0, 80.0, 120.0], kd=20.0),
            integrator="semi_implicit_euler",
            control_period=2e-3,
            effects=PlantEffects(
                friction=friction,
                torque_limit=np.array([50.0, 50.0, 20.0]),
                noise=MeasurementNoise(1e-4, 1e-3, seed=3),
                control_delay=1,
            ),
        ),
        q0,
    )
    yield "adaptive_base", Simulator(plant, make["sliding_adaptive (base parameters)"]()), q0
    yield "adaptive_three_call", Simulator(plant, SlidingAdaptive(model, reference, regressor="three-call")), q0
    yield "robust_constant", Simulator(plant, make["sliding_robust (constant F)"]()), q0
    bound = EndEffectorForceBound(model, 200.0)
    yield (
        "robust_varying_matrices_desired",
        Simulator(plant, SlidingRobust(model, reference, bound, dynamics="matrices", bound_at="desired")),
        q0,
    )
    yield "robust_sign", Simulator(plant, SlidingRobust(model, reference, bound, switching="sign")), q0
    wide = load_puma("true", wrist="free")
    six = MinimumJerk(np.zeros(6), np.array([0.3, -0.2, 0.4, 0.5, -0.3, 0.2]), 1.0)
    yield "ct_6dof", Simulator(wide, ComputedTorque(load_puma("planar", wrist="free"), six)), np.zeros(6)


def _task_runs():
    plant, model = load_puma("true"), load_puma("planar")
    p0 = model.frame_position(FORCE_START)
    push = np.array([1.0, 0.0, 0.0])
    reference = MinimumJerk(p0, p0 + 0.08 * push, 0.3)

    def wall():
        return [SpringWall(p0 + 0.01 * push, -push)]

    make = task_space_controllers(model, reference, push, kf=3.0, kdf=100.0, ki=5.0)
    for name, controller in (
        ("impedance_wall", "impedance"),
        ("parallel_wall", "parallel_force"),
        ("hybrid_wall", "hybrid_force"),
    ):
        yield name, Simulator(plant, make[controller](), environment=wall())


def golden_runs():
    """``name -> SimulationResult`` of every reference run."""
    runs = {name: simulator.run(DURATION, q0=q0) for name, simulator, q0 in _joint_runs()}
    runs.update({name: simulator.run(DURATION, q0=FORCE_START) for name, simulator in _task_runs()})
    return runs


def flatten(runs) -> dict[str, np.ndarray]:
    """``"run/array" -> values`` of every recorded array of ``runs``."""
    return {f"{name}/{key}": value for name, result in runs.items() for key, value in result.to_dict().items()}


if __name__ == "__main__":
    GOLDEN_FILE.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(GOLDEN_FILE, **flatten(golden_runs()))
    print(f"wrote {GOLDEN_FILE}")
