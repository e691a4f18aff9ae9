"""Closed-loop runs of the sliding controllers with their compiled laws equal the runs of
``Simulator(native=False)`` (Python update, Python step): the rows, the telemetry, the
interaction columns and the controller's final state (boundary layer, estimate), with and
without the report's end-effector force, on the 3-DOF PUMA (the studies' true plant and planar
model), the 6-DOF PUMA and the Panda."""

from __future__ import annotations

import numpy as np
import pytest
from same_runs import SAME_NUMBERS, assert_close, assert_same_runs

from puma_control import load_example_robot, load_puma
from puma_control.controllers import SlidingAdaptive, SlidingRobust
from puma_control.environment import AppliedWrench
from puma_control.model.disturbance_bound import EndEffectorForceBound
from puma_control.report.setups import report_joint_trajectory
from puma_control.simulation import Simulator, native
from puma_control.simulation.compiled_law import compiled_law
from puma_control.trajectories import MinimumJerk

# SAME_NUMBERS is here relative to each column's largest entry (absolute below 1): the laws'
# dot products and the bound's LU solve sum in another order than NumPy's BLAS and LAPACK
# (see tests/test_native_sliding_laws.py).
SENSITIVE_RUNS = {("puma 6-DOF", "adaptive, base parameters"): 1e-11}
"""Runs that amplify round-off: one ulp more in q0 moves the Python run itself by about 1e-12
of its velocities' scale (the stiff coupled wrist; test below), so the compiled run, whose
dot products round differently, is held to this tolerance instead."""
DURATION = 0.3
"""Simulated time of each run, in [s]."""

needs_native = pytest.mark.skipif(not native.native_available(), reason=native.native_status())


def _setups():
    """(plant, controller's model, reference, q0, adaptive gains) of each robot: the report's
    on the 3-DOF PUMA; on the others a K proportional to H(q0) (their light wrists need a
    small K for the 1 kHz loop, and coupled joints a coupled K) and a small P."""
    fingers = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    study, report_gains = report_joint_trajectory(), {"k": 10.0, "lam": 10.0, "adaptation_gain": 1000.0}
    out = {
        "puma 3-DOF": (load_puma("true"), load_puma("planar"), study, study.evaluate(0.0).position + 0.02, report_gains)
    }
    for name, plant in (("puma 6-DOF", load_puma("true", wrist="free")),
                        ("panda 7-DOF", load_example_robot("panda", locked_joints=fingers))):  # fmt: skip
        middle = 0.5 * (np.asarray(plant.lower_position_limit) + np.asarray(plant.upper_position_limit))
        gains = {"k": 30.0 * plant.mass_matrix(middle), "lam": 10.0, "adaptation_gain": 0.01}
        out[name] = (plant, plant, MinimumJerk(middle, middle + 0.3, DURATION), middle + 0.01, gains)
    return out


SETUPS = _setups()

CONTROLLERS = {
    "robust, constant F": lambda model, ref, _: SlidingRobust(model, ref, np.linspace(80.0, 350.0, model.nv)),
    "robust, varying F": lambda model, ref, _: SlidingRobust(model, ref, EndEffectorForceBound(model, 200.0)),
    "robust, varying F, matrices, at the desired state": lambda model, ref, _: SlidingRobust(
        model, ref, EndEffectorForceBound(model, 200.0), dynamics="matrices", bound_at="desired"
    ),
    "robust, sign": lambda model, ref, _: SlidingRobust(
        model, ref, EndEffectorForceBound(model, 200.0), switching="sign"
    ),
    "adaptive, all parameters": lambda model, ref, gains: SlidingAdaptive(model, ref, **gains),
    "adaptive, base parameters": lambda model, ref, gains: SlidingAdaptive(model, ref, **gains, base_parameters=True),
}


def _close(actual, expected, what, tolerance=SAME_NUMBERS):
    assert_close(actual, expected, what, tolerance)


def _assert_same_runs(python_result, native_result, what, tolerance=SAME_NUMBERS):
    assert_same_runs(python_result, native_result, what, tolerance)


class _NoPythonUpdate:
    """Stands in for a controller's update in the compiled run: calling it fails the test."""

    def __call__(self, t, measurement):
        raise AssertionError(f"the compiled run called the Python update at t = {t}")


def _runs(name, controller, force, **options):
    plant, model, reference, q0, gains = SETUPS[name]
    make = CONTROLLERS[controller]
    environment = [AppliedWrench([force] * 3, frame="ee", name="disturbance")] if force else None
    python = Simulator(plant, make(model, reference, gains), environment=environment, native=False, **options)
    compiled = Simulator(plant, make(model, reference, gains), environment=environment, **options)
    compiled.controller.prepare(np.zeros(1))
    assert compiled.uses_native_step and compiled_law(compiled) is not None, "the law must run compiled here"
    compiled.controller.update = _NoPythonUpdate()
    results = python.run(DURATION, q0), compiled.run(DURATION, q0)
    del compiled.controller.update
    return python.controller, compiled.controller, results


@needs_native
@pytest.mark.parametrize("force", [0.0, 20.0], ids=["free", "end-effector force"])
@pytest.mark.parametrize("controller", sorted(CONTROLLERS))
@pytest.mark.parametrize("name", sorted(SETUPS))
def test_compiled_sliding_run_equals_the_python_run(name, controller, force):
    python, compiled, (expected, actual) = _runs(name, controller, force)
    what, tolerance = f"{name}, {controller}, {force} N", SENSITIVE_RUNS.get((name, controller), SAME_NUMBERS)
    _assert_same_runs(expected, actual, what, tolerance)
    for key, value in python.telemetry().items():
        _close(compiled.telemetry()[key], value, f"{what}: final {key}", tolerance)
    for state in ("_phi", "_estimate"):
        if hasattr(python, state):
            _close(getattr(compiled, state), getattr(python, state), f"{what}: final {state}", tolerance)
    assert compiled._t_prev == python._t_prev


@needs_native
@pytest.mark.parametrize("integrator", ["rk4", "semi_implicit_euler"])
def test_compiled_sliding_runs_at_a_slower_control_rate_and_either_integrator(integrator):
    for controller in ("robust, varying F", "adaptive, base parameters"):
        options = {"integrator": integrator, "control_period": 2e-3}
        python, compiled, (expected, actual) = _runs("puma 3-DOF", controller, 20.0, **options)
        _assert_same_runs(expected, actual, f"{controller}, {integrator}")
        _close(compiled.telemetry()["s"], python.telemetry()["s"], f"{controller}, {integrator}: final s")


@pytest.mark.parametrize("name, controller", sorted(SENSITIVE_RUNS))
def test_a_sensitive_run_moves_by_round_off_in_python_alone(name, controller):
    """Why :data:`SENSITIVE_RUNS` are held to a looser tolerance: the Python run itself, from
    a q0 one ulp away, differs by more than 1e-13 of its velocities' scale."""
    plant, model, reference, q0, gains = SETUPS[name]
    environment = [AppliedWrench([20.0] * 3, frame="ee", name="disturbance")]
    runs = [
        Simulator(plant, CONTROLLERS[controller](model, reference, gains), environment=environment, native=False).run(
            DURATION, start
        )
        for start in (q0, np.nextafter(q0, np.inf))
    ]
    moved = np.abs(runs[1].v - runs[0].v).max() / np.abs(runs[0].v).max()
    assert 1e-13 < moved < SENSITIVE_RUNS[(name, controller)]
