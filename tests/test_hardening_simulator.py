"""Catalogue: bad simulator settings and run arguments, and faults inside the loop (the
controller or the environment raising, a non-finite torque, divergence), which keep the rows
computed so far on the error's ``result``."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from test_hardening_catalogue import Case, case_ids, check_case

from puma_control import load_puma
from puma_control.controllers import ComputedTorque
from puma_control.environment import AppliedWrench
from puma_control.errors import (
    InvalidInputError,
    SimulationDivergedError,
    SimulationFailedError,
    SimulationInterruptedError,
)
from puma_control.simulation.plant_effects import JointFriction, MeasurementNoise, PlantEffects
from puma_control.simulation.simulator import Simulator
from puma_control.trajectories import Constant

DT = 1e-3


@lru_cache(maxsize=1)
def puma():
    return load_puma()


def controller(**gains):
    model = puma()
    return ComputedTorque(model, Constant(np.array([0.0, -0.5, 0.5])), **gains)


def simulator(**options):
    """An action that builds a simulator of the 3-DOF PUMA with ``options``."""
    options.setdefault("dt", DT)
    return lambda tmp_path: Simulator(puma(), options.pop("controller", None) or controller(), **options)


def effects(**fields):
    return simulator(effects=PlantEffects(**fields))


def friction(**changes):
    values = {"viscous": np.ones(3), "coulomb_positive": np.ones(3), "coulomb_negative": -np.ones(3), **changes}
    return effects(friction=JointFriction(**values))


def run(duration=0.05, q0=(0.0, -0.5, 0.5), *, sim=None, **arguments):
    """An action that runs ``duration`` from ``q0`` with a simulator from ``sim`` (options)."""

    def action(tmp_path):
        options = dict(sim or {})
        options.setdefault("dt", DT)
        made = Simulator(puma(), options.pop("controller", None) or controller(), **options)
        return made.run(duration, q0, **arguments)

    return action


class Failing:
    """A controller that holds zero torque, then raises (or returns ``bad``) from ``at`` on."""

    def __init__(self, at: float, bad: object = None, in_reset: bool = False) -> None:
        self.at, self.bad, self.in_reset = at, bad, in_reset

    def reset(self, t0, measurement):
        if self.in_reset:
            raise RuntimeError("cannot start")

    def update(self, t, measurement):
        if t >= self.at - 1e-12:
            if self.bad is None:
                raise ZeroDivisionError("gain schedule divided by zero")
            return self.bad
        return np.zeros(3)


class Interrupting(Failing):
    """A controller that holds zero torque, then raises ``KeyboardInterrupt`` (Ctrl-C) from ``at`` on."""

    def update(self, t, measurement):
        if t >= self.at - 1e-12:
            raise KeyboardInterrupt
        return np.zeros(3)


class NoJoints:
    """A robot model with no moving joint."""

    name, nq, nv, ee_frame = "rigid", 0, 0, "ee"
    lower_position_limit = upper_position_limit = velocity_limit = effort_limit = np.zeros(0)
    joint_names: tuple[str, ...] = ()
    frame_names = ("ee",)


def partial(rows: int, status: str):
    """Check that the error keeps ``rows`` rows with ``status`` and chains the cause."""

    def check(error):
        assert error.result is not None and len(error.result) == rows, len(error.result)
        assert error.result.metadata["status"] == status
        np.testing.assert_allclose(error.result.t, np.arange(rows) * DT, atol=1e-12)
        if status in ("failed", "interrupted"):
            assert error.__cause__ is not None

    return check


def raising_disturbance(t):
    if t > 0.0205:
        raise KeyError("profile table ends at 0.02 s")
    return np.zeros(3)


def wall(**options):
    """An action that builds a PenaltyWall 5 cm beside the PUMA's start with ``options`` changed."""

    def action(tmp_path):
        from puma_control.environment import PenaltyWall

        arguments = {"point": [0.5, 0.0, 0.5], "normal": [-1.0, 0.0, 0.0], "ee_mass": 13.42, **options}
        return PenaltyWall(**{k: v for k, v in arguments.items() if v is not None})

    return action


def two_walls_of_one_name(tmp_path):
    from puma_control.environment import Environment, PenaltyWall

    return Environment(
        [PenaltyWall([0.5, 0, 0.5], [-1, 0, 0], ee_mass=1.0), PenaltyWall([0, 0.5, 0.5], [0, -1, 0], ee_mass=1.0)]
    )


def start_outside_the_limits(tmp_path):
    return Simulator(puma(), controller(), dt=DT, joint_limits="error").run(0.01, [10.0, 0.0, 0.0])


CASES = [
    Case(
        "dt = 0", simulator(dt=0.0), InvalidInputError, "dt must be finite and > 0", remedy="pass a finite number > 0"
    ),
    Case(
        "negative dt",
        simulator(dt=-1e-3),
        InvalidInputError,
        "dt must be finite and > 0, got -0.001",
        remedy="pass a finite number > 0",
    ),
    Case(
        "NaN dt", simulator(dt=float("nan")), InvalidInputError, "dt must be finite", remedy="pass a finite number > 0"
    ),
    Case(
        "dt as text",
        simulator(dt="1ms"),
        InvalidInputError,
        "dt must be a number, got '1ms'",
        remedy="pass a plain number in SI units",
    ),
    Case(
        "control period not a multiple of dt",
        simulator(control_period=2.5e-3),
        InvalidInputError,
        "whole multiple of dt",
        remedy="pass a multiple of dt",
    ),
    Case(
        "negative control period",
        simulator(control_period=-1e-3),
        InvalidInputError,
        "control_period must be finite and > 0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "control period shorter than dt",
        simulator(control_period=5e-4),
        InvalidInputError,
        "whole multiple of dt",
        remedy="pass a multiple of dt",
    ),
    Case(
        "unknown integrator",
        simulator(integrator="euler"),
        InvalidInputError,
        "integrator is 'euler'",
        remedy="use one of ['rk4', 'semi_implicit_euler']",
    ),
    Case(
        "controller without update",
        simulator(controller=object()),
        InvalidInputError,
        "is not a controller",
        remedy="pass a controller of puma_control.controllers",
    ),
    Case(
        "negative max joint speed",
        simulator(max_joint_speed=-1.0),
        InvalidInputError,
        "max_joint_speed must be finite and > 0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "negative torque limit",
        effects(torque_limit=np.array([-1.0, 100.0, 100.0])),
        InvalidInputError,
        "torque_limit must be >= 0",
        remedy="pass magnitudes >= 0",
    ),
    Case(
        "torque limit of the wrong length",
        effects(torque_limit=np.ones(2)),
        InvalidInputError,
        "torque_limit must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "NaN torque limit",
        effects(torque_limit=np.array([np.nan, 1.0, 1.0])),
        InvalidInputError,
        "torque_limit contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "NaN position noise",
        effects(noise=MeasurementNoise(q_std=np.nan)),
        InvalidInputError,
        "noise.q_std is a standard deviation",
        remedy="pass a value >= 0",
    ),
    Case(
        "negative velocity noise",
        effects(noise=MeasurementNoise(v_std=-0.1)),
        InvalidInputError,
        "noise.v_std is a standard deviation",
        remedy="pass a value >= 0",
    ),
    Case(
        "infinite force noise",
        effects(noise=MeasurementNoise(force_std=np.inf)),
        InvalidInputError,
        "noise.force_std is a standard deviation",
        remedy="pass a value >= 0",
    ),
    Case(
        "noise of the wrong length",
        effects(noise=MeasurementNoise(q_std=np.ones(2))),
        InvalidInputError,
        "not a number or 3 numbers",
        remedy="pass a number or 3 numbers",
    ),
    Case(
        "noise as text",
        effects(noise=MeasurementNoise(q_std="small")),
        InvalidInputError,
        "noise.q_std is 'small'",
        remedy="pass a number or 3 numbers",
    ),
    Case(
        "negative noise seed",
        effects(noise=MeasurementNoise(seed=-1)),
        InvalidInputError,
        "noise.seed must be an integer >= 0",
        remedy="pass a whole number >= 0",
    ),
    Case(
        "fractional noise seed",
        effects(noise=MeasurementNoise(seed=1.5)),
        InvalidInputError,
        "noise.seed must be an integer",
        remedy="pass a whole number >= 0",
    ),
    Case(
        "negative viscous friction",
        friction(viscous=-np.ones(3)),
        InvalidInputError,
        "friction.viscous must be >= 0",
        remedy="pass values >= 0",
    ),
    Case(
        "positive negative-direction Coulomb friction",
        friction(coulomb_negative=np.ones(3)),
        InvalidInputError,
        "friction.coulomb_negative must be <= 0",
        remedy="pass values <= 0",
    ),
    Case(
        "friction of the wrong length",
        friction(viscous=np.ones(6)),
        InvalidInputError,
        "friction.viscous must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "zero friction smoothing",
        friction(smoothing=0.0),
        InvalidInputError,
        "friction.smoothing must be finite and > 0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "negative control delay",
        effects(control_delay=-1),
        InvalidInputError,
        "control_delay must be a whole number",
        remedy="pass 0, 1, 2, ...",
    ),
    Case(
        "fractional control delay",
        effects(control_delay=1.5),
        InvalidInputError,
        "control_delay must be a whole number",
        remedy="pass 0, 1, 2, ...",
    ),
    Case(
        "duration = 0",
        run(0.0),
        InvalidInputError,
        "duration must be finite and > 0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "NaN duration",
        run(float("nan")),
        InvalidInputError,
        "duration must be finite",
        remedy="pass a finite number > 0",
    ),
    Case(
        "dt that does not divide the duration (0.3 s into 1 s)",
        run(1.0, sim={"dt": 0.3}),
        InvalidInputError,
        "not a whole number of steps dt = 0.3 s",
        remedy="pass duration=0.9 or 1.2, or a dt that divides it",
    ),
    Case(
        "dt longer than the duration",
        run(0.01, sim={"dt": 0.05}),
        InvalidInputError,
        "longer than the duration",
        remedy="lower dt or lengthen the run",
    ),
    Case(
        "dt = 1e-12 over 1 s (terabytes of rows)",
        run(1.0, sim={"dt": 1e-12}),
        InvalidInputError,
        "more than the limit of 1e+07",
        remedy="raise dt or shorten the run",
    ),
    Case(
        "q0 of the wrong length",
        run(q0=np.zeros(6)),
        InvalidInputError,
        "q0 must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "NaN in q0",
        run(q0=[0.0, np.nan, 0.0]),
        InvalidInputError,
        "q0 contains NaN or inf at index [1]",
        remedy="pass finite values",
    ),
    Case(
        "complex q0",
        run(q0=np.array([0.0, 0.1j, 0.0])),
        InvalidInputError,
        "q0 has complex values",
        remedy="pass the real part explicitly",
    ),
    Case(
        "infinite v0",
        run(v0=[np.inf, 0.0, 0.0]),
        InvalidInputError,
        "v0 contains NaN or inf",
        remedy="pass finite values",
    ),
    Case("NaN start time", run(t0=float("nan")), InvalidInputError, "t0 must be finite", remedy="pass a finite number"),
    Case(
        "plant without a moving joint",
        lambda p: Simulator(NoJoints(), controller()).run(0.01, np.zeros(0)),
        InvalidInputError,
        "has no moving joint",
        remedy="pass a model with at least one revolute or prismatic joint that is not locked",
    ),
    Case(
        "controller raising in update mid-run",
        run(sim={"controller": Failing(0.01)}),
        SimulationFailedError,
        "ZeroDivisionError: gain schedule divided by zero",
        partial(10, "failed"),
        remedy="fix what raised it",
    ),
    Case(
        "wall without damping or ee_mass",
        wall(ee_mass=None),
        InvalidInputError,
        "PenaltyWall needs its damping",
        remedy="pass ee_mass=puma_control.controllers.gains.apparent_mass(model, q0, normal), or",
    ),
    Case(
        "wall with a zero normal",
        wall(normal=[0.0, 0.0, 0.0]),
        InvalidInputError,
        "normal must be a non-zero vector",
        remedy="give the direction pointing toward the robot",
    ),
    Case(
        "wall with a NaN point",
        wall(point=[0.5, np.nan, 0.5]),
        InvalidInputError,
        "point contains NaN or inf",
        remedy="pass finite values",
    ),
    Case(
        "wall with a negative stiffness",
        wall(stiffness=-1e4),
        InvalidInputError,
        "stiffness must be finite and > 0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "wall with a negative damping",
        wall(damping=-5.0),
        InvalidInputError,
        "damping must be finite and >= 0",
        remedy="pass a finite number >= 0",
    ),
    Case(
        "wall named with a dot",
        wall(name="walls.left"),
        InvalidInputError,
        "name must be a non-empty string without '.'",
        remedy="pass a name such as 'wall'",
    ),
    Case(
        "two environment elements of one name",
        two_walls_of_one_name,
        InvalidInputError,
        "names must be unique",
        remedy="rename one (name=...)",
    ),
    Case(
        "applied wrench in an unknown frame",
        lambda p: AppliedWrench([1.0, 0.0, 0.0], frame="tool"),
        InvalidInputError,
        "frame is 'tool'",
        remedy="use one of ('world', 'ee')",
    ),
    Case(
        "applied wrench profile returning 4 numbers mid-run",
        run(sim={"environment": [AppliedWrench(lambda t: np.zeros(4) if t > 0.0105 else np.zeros(3), name="push")]}),
        SimulationFailedError,
        "the wrench profile must return a force (3,) or a wrench (6,)",
        partial(11, "failed"),
        remedy="fix what raised it",
    ),
    Case(
        "unknown joint-limit mode",
        simulator(joint_limits="clamp"),
        InvalidInputError,
        "joint-limit mode is 'clamp'",
        remedy="use one of ('error', 'warn', 'spring')",
    ),
    Case(
        "start outside the joint limits",
        start_outside_the_limits,
        InvalidInputError,
        "q0 is outside the joint limits",
        remedy="start inside them, or pass joint_limits=JointLimits(plant, allow_start_outside=True) to",
    ),
    Case(
        "Ctrl-C (KeyboardInterrupt) in the controller mid-run",
        run(sim={"controller": Interrupting(0.02)}),
        SimulationInterruptedError,
        "the run was interrupted (Ctrl-C) at t = 0.02 s",
        partial(20, "interrupted"),
        remedy="save them with error.result.save(path), or run again to finish",
    ),
    Case(
        "controller raising in reset",
        run(sim={"controller": Failing(1.0, in_reset=True)}),
        SimulationFailedError,
        "RuntimeError: cannot start",
        partial(0, "failed"),
        remedy="fix what raised it",
    ),
    Case(
        "controller returning the wrong shape mid-run",
        run(sim={"controller": Failing(0.005, bad=np.zeros(2))}),
        SimulationFailedError,
        "returned shape (2,), expected (3,)",
        partial(5, "failed"),
        remedy="fix what raised it",
    ),
    Case(
        "controller returning text",
        run(sim={"controller": Failing(0.005, bad="push")}),
        SimulationFailedError,
        "ValueError",
        partial(5, "failed"),
        remedy="fix what raised it",
    ),
    Case(
        "controller returning NaN mid-run",
        run(sim={"controller": Failing(0.007, bad=np.full(3, np.nan))}),
        SimulationDivergedError,
        "non-finite torque",
        partial(7, "diverged"),
        remedy="check the controller's gains and its inputs at that time",
    ),
    Case(
        "environment element raising mid-run",
        run(sim={"environment": [AppliedWrench(raising_disturbance)]}),
        SimulationFailedError,
        "KeyError",
        partial(21, "failed"),
        remedy="fix what raised it",
    ),
    Case(
        "gains that make the loop diverge",
        run(0.5, sim={"controller": controller(kp=1e9, kd=1e6), "dt": 1e-2}),
        SimulationDivergedError,
        "diverged at t =",
        remedy="lower the gains or the step",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_simulation(case, tmp_path):
    check_case(case, tmp_path)
