"""Ctrl-C inside ``Simulator.run`` keeps what was finished.

The run raises :class:`~puma_control.errors.SimulationInterruptedError`, a ``KeyboardInterrupt``
(so ``except Exception`` does not swallow it) whose ``__cause__`` is the interrupt and whose
``result`` holds every row finished before, marked ``"interrupted"``. The kept rows must be
exactly the rows of an uninterrupted run (whatever the loop's implementation), with and
without an environment, and a real SIGINT to a process running a simulation must give them
too.
"""

from __future__ import annotations

import json
import os
import pickle
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers import ComputedTorque
from puma_control.environment import AppliedWrench
from puma_control.errors import (
    JointLimitError,
    PumaControlError,
    SimulationDivergedError,
    SimulationFailedError,
    SimulationInterruptedError,
)
from puma_control.simulation import Simulator
from puma_control.simulation.native import native_available
from puma_control.simulation.result import SimulationResult
from puma_control.trajectories import Constant, MinimumJerk

DT = 1e-3
INTERRUPT_AT = 0.5
"""Simulation time of the step whose controller update raises ``KeyboardInterrupt``, in [s]."""

EXIT_WITHIN = 20.0
"""Longest wall time a simulating process may take to exit after SIGINT, in [s] (a hang guard)."""

Q0 = np.array([0.0, -0.5, 0.5])


class InterruptAt:
    """Computed torque along a minimum-jerk move whose update raises ``KeyboardInterrupt``
    from ``at`` [s] on (what Ctrl-C does at that moment)."""

    def __init__(self, model, at: float | None) -> None:
        reference = MinimumJerk(Q0, np.array([0.4, -0.2, 0.9]), 1.0)
        self.inner, self.at = ComputedTorque(model, reference, kp=100.0, kd=20.0), at
        self.telemetry = self.inner.telemetry

    def reset(self, t0, measurement):
        self.inner.reset(t0, measurement)

    def update(self, t, measurement):
        if self.at is not None and t >= self.at - 1e-12:
            raise KeyboardInterrupt
        return self.inner.update(t, measurement)


def simulate(at: float | None, environment, native: bool | None = False):
    plant = load_puma()
    simulator = Simulator(plant, InterruptAt(plant, at), dt=DT, environment=environment, native=native)
    return simulator.run(1.0, Q0)


COMPILED = pytest.mark.skipif(not native_available(), reason="the compiled plant step is not installed")

CASES = [
    pytest.param("no environment", False, id="no environment, Python step"),
    pytest.param("no environment", True, id="no environment, compiled step", marks=COMPILED),
    pytest.param("a disturbance", False, id="a disturbance, Python step"),
]
"""Environment and loop implementation (:mod:`puma_control.simulation.native`): each must keep the rows."""


ENVIRONMENTS = {
    "no environment": lambda: None,
    "a disturbance": lambda: [AppliedWrench(lambda t: np.array([2.0, 0.0, -1.0]) * np.sin(5.0 * t), name="push")],
}


@pytest.mark.parametrize(("environment", "native"), CASES)
def test_a_keyboard_interrupt_at_half_a_second_keeps_the_rows_before_it(environment, native):
    full = simulate(None, ENVIRONMENTS[environment](), native)
    try:  # a bare KeyboardInterrupt (the rows lost) must fail this test, not stop the session
        simulate(INTERRUPT_AT, ENVIRONMENTS[environment](), native)
    except KeyboardInterrupt as interrupt:
        error = interrupt
    else:
        pytest.fail("the interrupted run returned")
    assert type(error) is SimulationInterruptedError, type(error) and not isinstance(
        error, Exception | PumaControlError
    )
    assert isinstance(error.__cause__, KeyboardInterrupt)
    assert error.time == pytest.approx(INTERRUPT_AT)
    assert error.problem.startswith("the run was interrupted (Ctrl-C) at t = 0.5 s")
    assert error.remedy.startswith("save them with error.result.save(path)")
    kept = error.result
    rows = round(INTERRUPT_AT / DT)  # rows 0 .. 499; the interrupted step's row is not kept
    assert len(kept) == rows
    assert kept.metadata["status"] == "interrupted" and not kept.completed
    assert kept.metadata["failed_at"] == pytest.approx(INTERRUPT_AT)
    for name, array in kept.to_dict().items():
        np.testing.assert_array_equal(array, full.to_dict()[name][:rows], err_msg=name)
    assert set(kept.to_dict()) == set(full.to_dict())


def test_except_exception_does_not_swallow_the_interrupt():
    stopped_by = None
    try:
        try:
            simulate(0.01, None)
        except Exception:  # what a sweep's or a study's failure handler catches
            stopped_by = "except Exception"
    except KeyboardInterrupt as interrupt:
        stopped_by = type(interrupt).__name__
    assert stopped_by == "SimulationInterruptedError"


CHILD = textwrap.dedent(
    """
    import signal
    import sys
    import numpy as np
    from puma_control import load_puma
    from puma_control.controllers import ComputedTorque
    from puma_control.errors import SimulationInterruptedError
    from puma_control.simulation import Simulator
    from puma_control.trajectories import Constant

    # Started from a background job, this process inherits SIGINT ignored; Ctrl-C is what it tests.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    plant = load_puma()
    q0 = np.array([0.0, -0.5, 0.5])
    simulator = Simulator(plant, ComputedTorque(plant, Constant(q0 + 0.2)), dt=1e-3)

    def progress(done, duration):
        if done > 0:
            print("running", flush=True)  # the parent sends SIGINT once it reads this

    try:
        simulator.run(200.0, q0, progress=progress)
    except SimulationInterruptedError as error:
        error.result.save(sys.argv[1])
        print(f"kept {len(error.result)} rows up to t = {error.time}", flush=True)
        sys.exit(130)
    sys.exit(0)
    """
)


def test_sigint_to_a_simulating_process_saves_the_finished_rows(tmp_path):
    saved = tmp_path / "interrupted.npz"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(saved)],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])},
    )
    assert child.stdout is not None
    try:
        assert child.stdout.readline().strip() == "running"  # 2 s of the 200 s are simulated
        sent = time.perf_counter()
        child.send_signal(signal.SIGINT)
        code = child.wait(timeout=EXIT_WITHIN)
        exit_seconds = time.perf_counter() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    output = child.stdout.read()
    child.stdout.close()
    assert code == 130, output
    assert exit_seconds < EXIT_WITHIN
    kept = SimulationResult.load(saved)
    assert kept.metadata["status"] == "interrupted"
    assert 2001 <= len(kept) < 200_001, len(kept)
    assert f"kept {len(kept)} rows" in output
    np.testing.assert_allclose(np.diff(kept.t), DT, rtol=1e-9)
    # The kept rows are those of a run that stops there on purpose.
    plant = load_puma()
    q0 = np.array([0.0, -0.5, 0.5])
    short = Simulator(plant, ComputedTorque(plant, Constant(q0 + 0.2)), dt=DT).run(1.0, q0)
    for name in ("t", "q", "v", "tau", "ee_position"):
        np.testing.assert_array_equal(getattr(kept, name)[: len(short)], getattr(short, name), err_msg=name)


@pytest.mark.parametrize(
    "error_class", [SimulationInterruptedError, SimulationFailedError, SimulationDivergedError, JointLimitError]
)
def test_errors_with_a_partial_result_survive_pickling(error_class):
    """A process pool (the report's studies, a sweep's points) pickles a worker's exception to
    the parent; these errors take keyword arguments, which plain exception pickling drops."""
    try:
        simulate(0.01, None)
    except SimulationInterruptedError as interrupt:
        kept = interrupt.result
    error = error_class("the run stopped at t = 0.01 s; fix what raised it", time=0.01, result=kept)
    again = pickle.loads(pickle.dumps(error))
    assert type(again) is error_class and str(again) == str(error) and again.time == 0.01
    assert again.remedy == "fix what raised it"
    for name, array in kept.to_dict().items():
        np.testing.assert_array_equal(again.result.to_dict()[name], array)
    assert json.dumps(again.result.metadata, sort_keys=True) == json.dumps(
        kept.metadata, sort_keys=True
    )  # NaN wall_time
