"""Whole runs of the task-space controllers with their laws compiled (native/task_space*.cpp)
give the rows of ``Simulator(native=False)`` (the Python update and the Python step): the
impedance controller with an applied force step and without an environment, the parallel
and the hybrid controller against the force studies' spring wall (contact made, the filter,
the integral and the switch moving), on the 3-DOF PUMA (the report's true plant and planar
controller model), the 6-DOF PUMA and the Panda.

The tolerance: one update of the compiled law differs from the Python one by round-off
(``tests/test_native_task_space.py``: Eigen's factorisations against LAPACK's), and the
closed loop carries those differences along: over these runs the worst is 4e-15 of a
signal's scale without contact and 1.1e-13 against the wall (the contact force of tens of
newtons, through the wall's stiffness). RUN_ROUND_OFF leaves a factor of about 100 above that.
"""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_example_robot, load_puma
from puma_control.controllers import HybridForceMotion, ParallelForceMotion, TaskSpaceImpedance
from puma_control.environment import AppliedWrench, SpringWall, Step, Steps
from puma_control.simulation import Simulator, native
from puma_control.trajectories import Constant, MinimumJerk

pytestmark = pytest.mark.skipif(not native.native_available(), reason=native.native_status())

RUN_ROUND_OFF = 1e-11
"""Tolerance of a compiled run's signal to the Python run's, of the signal's scale (see the
module docstring): |compiled - Python| <= RUN_ROUND_OFF * max(1, max |Python|)."""
FORCE_START = np.radians([0.0, 65.0, -155.0])
"""The force studies' start (report/studies/force_control.py)."""
PUSH = np.array([1.0, 0.0, 0.0])
"""The direction the tool pushes into the wall."""


def _wall_setup(model):
    p0 = model.frame_position(FORCE_START)
    reference = MinimumJerk(p0, p0 + 0.1 * PUSH, 0.6)
    return reference, lambda: SpringWall(p0 + 0.03 * PUSH, -PUSH)


def _impedance_step(plant, model, q0, native):
    controller = TaskSpaceImpedance(model, Constant(model.frame_position(q0)), np.diag([100.0, 1000.0, 1000.0]), 50.0)
    push = AppliedWrench(Step(0.2, np.zeros(3), 20.0 * PUSH), name="step_force")
    return Simulator(plant, controller, environment=[push], native=native), 0.8


def _impedance_free(plant, model, q0, native):
    p0 = model.frame_position(q0)
    reference = MinimumJerk(p0, p0 + np.array([0.05, -0.03, 0.02]), 0.4)
    controller = TaskSpaceImpedance(model, reference, 400.0, 40.0)
    return Simulator(plant, controller, control_period=2e-3, native=native), 0.6


def _parallel(plant, model, q0, native):
    reference, wall = _wall_setup(model)
    controller = ParallelForceMotion(
        model, reference, Steps([0.5, 1.0], [25.0, 10.0]), force_direction=PUSH,
        inertia=20.0, damping=50.0, stiffness=500.0, filter_inertia=20.0, filter_damping=95.0,
    )  # fmt: skip
    return Simulator(plant, controller, environment=[wall()], native=native), 1.4


def _hybrid(plant, model, q0, native):
    reference, wall = _wall_setup(model)
    controller = HybridForceMotion(
        model, reference, 15.0, force_direction=PUSH,
        position_selection=(1.0, 1.0, 0.0), force_selection=(0.0, 0.0, 1.0),
        rotation=((0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
        kp=500.0, kd=50.0, kf=30.0, kdf=100.0, ki=2.0,
    )  # fmt: skip
    return Simulator(plant, controller, control_period=2e-3, environment=[wall()], native=native), 1.4


FINGERS = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
CASES = {
    "impedance step, puma 3-DOF": (_impedance_step, lambda: (load_puma("true"), load_puma("planar")), FORCE_START),
    "impedance, puma 6-DOF": (
        _impedance_free,
        lambda: (load_puma("true", wrist="free"),) * 2,
        np.array([0.2, 0.6, -2.4, 0.3, 0.5, -0.2]),
    ),
    "impedance, panda": (
        _impedance_free,
        lambda: (load_example_robot("panda", locked_joints=FINGERS),) * 2,
        np.array([0.1, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7]),
    ),
    "parallel, puma 3-DOF": (_parallel, lambda: (load_puma("true"), load_puma("planar")), FORCE_START),
    "hybrid, puma 3-DOF": (_hybrid, lambda: (load_puma("true"), load_puma("planar")), FORCE_START),
}


def _close(compiled, python, what):
    python = np.asarray(python, dtype=np.float64)
    finite = python[np.isfinite(python)]
    scale = max(1.0, float(np.abs(finite).max()) if finite.size else 1.0)
    np.testing.assert_allclose(compiled, python, rtol=0.0, atol=RUN_ROUND_OFF * scale, err_msg=what)


@pytest.mark.parametrize("case", list(CASES))
def test_a_compiled_run_gives_the_python_run(case):
    build, models, q0 = CASES[case]
    plant, model = models()
    runs, controllers, specs = {}, {}, []
    for label, wanted in (("compiled", True), ("python", False)):
        simulator, duration = build(plant, model, q0, wanted)
        controller = simulator.controller
        if wanted:  # note the compiled law the loop gets
            offer = controller.compiled_law
            controller.compiled_law = lambda kit, offer=offer: specs.append(offer(kit)) or specs[-1]
        runs[label], controllers[label] = simulator.run(duration, q0=q0), controller
    assert specs and specs[0] is not None  # the law ran compiled
    compiled, python = runs["compiled"], runs["python"]
    assert compiled.q.shape == python.q.shape
    for key in ("q", "v", "tau", "ee_position"):
        _close(getattr(compiled, key), getattr(python, key), key)
    assert sorted(compiled.telemetry) == sorted(python.telemetry)
    for key, values in python.telemetry.items():
        _close(compiled.telemetry[key], values, f"telemetry {key}")
    if python.contact_force is not None:
        _close(compiled.contact_force, python.contact_force, "contact force")
    final = controllers["compiled"].telemetry(), controllers["python"].telemetry()
    for key, value in final[1].items():
        _close(np.ravel(final[0][key]), np.ravel(value), f"final telemetry {key}")
    if case.startswith(("parallel", "hybrid")):  # the contact was made: the force loop worked
        assert np.max(python.contact_force @ PUSH) > 5.0
    if case.startswith("hybrid"):
        assert python.telemetry["engaged"].max() == 1.0
