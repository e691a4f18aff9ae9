"""Fixed-step closed-loop simulation and its results."""

from puma_control.simulation.integrators import INTEGRATORS, rk4_step, semi_implicit_euler_step
from puma_control.simulation.plant_effects import JointFriction, MeasurementNoise, PlantEffects
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.simulator import Simulator

__all__ = [
    "INTEGRATORS",
    "JointFriction",
    "MeasurementNoise",
    "PlantEffects",
    "SimulationResult",
    "Simulator",
    "rk4_step",
    "semi_implicit_euler_step",
]
