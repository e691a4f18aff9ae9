"""Catalogue: bad gains, references and measurements given to the controllers."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from test_hardening_catalogue import Case, case_ids, check_case

from puma_control import load_puma
from puma_control.controllers import (
    ComputedTorque,
    HybridForceMotion,
    Measurement,
    ParallelForceMotion,
    SlidingAdaptive,
    SlidingRobust,
    TaskSpaceImpedance,
)
from puma_control.errors import GainError, InvalidInputError, UnknownNameError
from puma_control.trajectories import Constant

Q = np.array([0.0, -0.5, 0.5])
Z = np.zeros(3)


@lru_cache(maxsize=1)
def puma():
    return load_puma()


def joint_reference():
    return Constant(Q)


def task_reference():
    return Constant(puma().frame_position(Q))


def computed_torque(**options):
    return lambda tmp_path: ComputedTorque(puma(), options.pop("reference", joint_reference()), **options)


def adaptive(**options):
    return lambda tmp_path: SlidingAdaptive(puma(), joint_reference(), **options)


def robust(bound=5.0, **options):
    return lambda tmp_path: SlidingRobust(puma(), joint_reference(), bound, **options)


def impedance(stiffness=500.0, damping=50.0, **options):
    return lambda tmp_path: TaskSpaceImpedance(
        puma(), options.pop("reference", task_reference()), stiffness, damping, **options
    )


PARALLEL = {
    "force_direction": [1.0, 0.0, 0.0],
    "inertia": 5.0,
    "damping": 200.0,
    "stiffness": 1000.0,
    "filter_inertia": 1.0,
    "filter_damping": 10.0,
}


def parallel(**changes):
    options = {**PARALLEL, **changes}
    return lambda tmp_path: ParallelForceMotion(puma(), task_reference(), 10.0, **options)


HYBRID = {"position_selection": [0, 1, 1], "force_selection": [1, 0, 0], "kp": 400.0, "kd": 40.0, "kf": 1.0}


def hybrid(**changes):
    options = {**HYBRID, **changes}
    return lambda tmp_path: HybridForceMotion(
        puma(), task_reference(), 10.0, force_direction=[1.0, 0.0, 0.0], **options
    )


def update(build, q=Q, v=Z, contact_force=None, t=0.0):
    """An action that builds a controller, resets it at a good state, then updates it with
    the measurement ``(q, v, contact_force)``."""

    def action(tmp_path):
        controller = build(tmp_path)
        force = None if contact_force is None else np.zeros(3)
        controller.reset(0.0, Measurement(0.0, Q, Z, force))
        return controller.update(t, Measurement(t, q, v, contact_force))

    return action


NAN_Q = np.array([0.0, np.nan, 0.0])

CASES = [
    Case(
        "negative kp",
        computed_torque(kp=-100.0),
        GainError,
        "kp must be positive definite",
        remedy="use positive gains",
    ),
    Case("NaN kp", computed_torque(kp=np.nan), GainError, "kp contains NaN or inf", remedy="pass finite values"),
    Case(
        "kp of the wrong length",
        computed_torque(kp=[1.0, 2.0]),
        GainError,
        "kp must be a scalar, a vector of 3 or a 3x3 matrix",
        remedy="pass a scalar, a vector of 3 or a 3x3 matrix",
    ),
    Case(
        "non-symmetric kp matrix",
        computed_torque(kp=[[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        GainError,
        "kp must be symmetric",
        remedy="pass a symmetric matrix",
    ),
    Case(
        "kp indefinite matrix",
        computed_torque(kp=np.diag([1.0, -1.0, 1.0])),
        GainError,
        "smallest eigenvalue -1",
        remedy="use positive gains",
    ),
    Case("zero kd", computed_torque(kd=0.0), GainError, "kd must be positive definite", remedy="use positive gains"),
    Case(
        "kp as text", computed_torque(kp="stiff"), GainError, "kp must be numeric", remedy="pass a number or 3 numbers"
    ),
    Case(
        "complex kp",
        computed_torque(kp=100.0 + 1j),
        GainError,
        "kp has complex values",
        remedy="pass the real part explicitly",
    ),
    Case(
        "reference with 2 components",
        computed_torque(reference=Constant(np.zeros(2))),
        InvalidInputError,
        "the reference has 2 components",
        remedy="pass a trajectory of 3 components",
    ),
    Case(
        "reference that is an array",
        computed_torque(reference=Q),
        InvalidInputError,
        "the reference must be a trajectory with evaluate(t)",
        remedy="pass a trajectory",
    ),
    Case(
        "measurement with NaN q (computed torque)",
        update(computed_torque(), q=NAN_Q),
        InvalidInputError,
        "measurement.q contains NaN or inf at index [1]",
        remedy="pass finite values",
    ),
    Case(
        "measurement q of the wrong length (computed torque)",
        update(computed_torque(), q=np.zeros(6)),
        InvalidInputError,
        "measurement.q must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "measurement q as text (computed torque)",
        update(computed_torque(), q="home"),
        InvalidInputError,
        "measurement.q must be a numeric array",
        remedy="pass 3 numbers",
    ),
    Case(
        "complex measurement v (computed torque)",
        update(computed_torque(), v=np.array([1j, 0, 0])),
        InvalidInputError,
        "measurement.v has complex values",
        remedy="pass the real part explicitly",
    ),
    Case(
        "negative adaptive k", adaptive(k=-1.0), GainError, "k must be positive definite", remedy="use positive gains"
    ),
    Case("NaN adaptive lambda", adaptive(lam=np.nan), GainError, "lam contains NaN", remedy="pass finite values"),
    Case(
        "zero adaptation gain", adaptive(adaptation_gain=0.0), GainError, "adaptation_gain", remedy="use positive gains"
    ),
    Case(
        "unknown regressor method",
        adaptive(regressor="fast"),
        InvalidInputError,
        "regressor is 'fast'",
        remedy="use one of ('two-call', 'three-call')",
    ),
    Case(
        "initial estimate of the wrong length",
        adaptive(initial_estimate=np.ones(3)),
        InvalidInputError,
        "initial_estimate must have shape (30,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "base_parameters of another type",
        adaptive(base_parameters="yes"),
        InvalidInputError,
        "base_parameters is 'yes'",
        remedy="pass True, False or a BaseParameters",
    ),
    Case(
        "measurement with NaN q (adaptive)",
        update(adaptive(), q=NAN_Q),
        InvalidInputError,
        "measurement.q contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "update earlier than the last one (adaptive)",
        update(adaptive(), t=-1.0),
        InvalidInputError,
        "before the previous one",
        remedy="call reset() to restart",
    ),
    Case("negative robust bound", robust(bound=-5.0), GainError, "the bound F must be >= 0", remedy="pass values >= 0"),
    Case(
        "unknown switching function",
        robust(switching="tanh2"),
        InvalidInputError,
        "switching is 'tanh2'",
        remedy="use one of ('sat', 'sign')",
    ),
    Case(
        "non-diagonal robust lambda",
        robust(lam=np.ones((3, 3)) + np.eye(3)),
        GainError,
        "lam must be diagonal",
        remedy="pass a vector of the diagonal",
    ),
    Case("zero robust eta", robust(eta=0.0), GainError, "eta must be > 0", remedy="pass values > 0"),
    Case(
        "measurement with infinite v (robust)",
        update(robust(), v=[0.0, np.inf, 0.0]),
        InvalidInputError,
        "measurement.v contains NaN or inf",
        remedy="pass finite values",
    ),
    Case(
        "negative impedance stiffness",
        impedance(stiffness=-500.0),
        GainError,
        "stiffness must be positive definite",
        remedy="use positive gains",
    ),
    Case(
        "impedance damping of the wrong shape",
        impedance(damping=np.ones((2, 2))),
        GainError,
        "damping has shape (2, 2)",
        remedy="pass a scalar, a vector of 3 or a 3x3 matrix",
    ),
    Case(
        "task reference with 2 components",
        impedance(reference=Constant(np.zeros(2))),
        InvalidInputError,
        "reference",
        remedy="pass a trajectory of 3 positions",
    ),
    Case(
        "unknown task frame",
        impedance(frame="tool0"),
        UnknownNameError,
        "unknown frame 'tool0'",
        remedy="use one of the known frames",
    ),
    Case(
        "negative singular threshold",
        impedance(singular_threshold=-1.0),
        InvalidInputError,
        "singular_threshold must be finite and > 0",
        remedy="pass a finite number > 0",
    ),
    Case(
        "measurement with NaN q (impedance)",
        update(impedance(), q=NAN_Q),
        InvalidInputError,
        "measurement.q contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "measurement q as a list of lists (impedance)",
        update(impedance(), q=[[0.0], [0.0], [0.0]]),
        InvalidInputError,
        "measurement.q must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "measurement without contact force (parallel)",
        update(parallel()),
        InvalidInputError,
        "needs the measured contact force",
        remedy="simulate it with an environment",
    ),
    Case(
        "NaN contact force (parallel)",
        update(parallel(), contact_force=[np.nan, 0.0, 0.0]),
        InvalidInputError,
        "measurement.contact_force contains NaN",
        remedy="pass finite values",
    ),
    Case(
        "contact force of 2 components (parallel)",
        update(parallel(), contact_force=[1.0, 0.0]),
        InvalidInputError,
        "measurement.contact_force must have shape (3,)",
        remedy="pass one value per degree of freedom",
    ),
    Case(
        "filter inertia not positive definite",
        parallel(filter_inertia=-1.0),
        GainError,
        "filter_inertia must be positive definite",
        remedy="use positive gains",
    ),
    Case(
        "zero force direction",
        parallel(force_direction=[0.0, 0.0, 0.0]),
        InvalidInputError,
        "direction must be a non-zero vector",
        remedy="give the direction of the force",
    ),
    Case(
        "an axis selected for motion and force",
        hybrid(position_selection=[1, 1, 1]),
        InvalidInputError,
        "cannot be both motion- and force-controlled",
        remedy="select each axis in one of them only",
    ),
    Case(
        "selection with 0.5",
        hybrid(force_selection=[0.5, 0, 0]),
        InvalidInputError,
        "force_selection must be a diagonal of 0/1 entries",
        remedy="pass a (3,) vector or a 3x3 diagonal of 0 and 1",
    ),
    Case(
        "rotation that is not a rotation",
        hybrid(rotation=2 * np.eye(3)),
        InvalidInputError,
        "rotation must be a proper rotation matrix",
        remedy="pass an orthonormal matrix with determinant +1",
    ),
    Case(
        "release force above engage force",
        hybrid(engage_force=1.0, release_force=2.0),
        InvalidInputError,
        "must be below engage_force",
        remedy="lower release_force",
    ),
    Case(
        "no force axis selected",
        hybrid(position_selection=[1, 1, 1], force_selection=[0, 0, 0]),
        InvalidInputError,
        "selects no axis",
        remedy="select the force axis, or use a motion controller",
    ),
    Case(
        "NaN contact force (hybrid)",
        update(hybrid(), contact_force=[0.0, np.nan, 0.0]),
        InvalidInputError,
        "measurement.contact_force contains NaN",
        remedy="pass finite values",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_controller_input(case, tmp_path):
    check_case(case, tmp_path)


@pytest.mark.parametrize(
    "build", [computed_torque(), adaptive(), robust(), impedance()], ids=["computed", "adaptive", "robust", "impedance"]
)
def test_measurements_as_lists_give_the_same_torque_as_arrays(build):
    as_arrays = update(build, q=Q + 0.1, v=Z + 0.2)(None)
    as_lists = update(build, q=(Q + 0.1).tolist(), v=(Z + 0.2).tolist())(None)
    np.testing.assert_array_equal(as_lists, as_arrays)
