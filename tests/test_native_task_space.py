"""The compiled task-space laws (native/task_space*.cpp) against the Python controllers'
updates: TaskSpaceImpedance, ParallelForceMotion and HybridForceMotion, fed the same seeded
measurement sequences (joint states and sensed forces, hundreds of control instants, so that
the force filter, the integral and the contact switch all move), on the 3-DOF PUMA (true and
planar), the 6-DOF PUMA and the Panda, away from and near a singularity (the damped inverse).

Why a tolerance and not equality: the law computes the Python formulas in their order, but
its factorisations are Eigen's where the Python ones are LAPACK's (``H^-1 J^T`` and the LU
inverse of ``J H^-1 J^T``: ``dgesv`` against Eigen's partial-pivoting LU; ``sigma_min``:
``dgesdd`` against a Jacobi SVD) and its small matrix products sum in Eigen's order where
NumPy calls BLAS. Each of these differs by an ulp or so, which the task-space inverse
amplifies by the condition number of ``J H^-1 J^T``: the worst relative difference seen on
these sequences is 4e-15 away from singularities and 4e-13 in the damped region (where that
matrix is nearly singular, its damping aside). The tolerance, 1e-11 of each signal's scale,
leaves a factor 25 above that, and any wrong term, sign or state update is many orders of
magnitude larger.
"""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.controllers import HybridForceMotion, Measurement, ParallelForceMotion, TaskSpaceImpedance
from puma_control.controllers.compiled_spec import FinalControl
from puma_control.robots import load_example_robot
from puma_control.simulation import native
from puma_control.simulation.compiled_law import NATIVE_KIT
from puma_control.trajectories import MinimumJerk
from puma_control.trajectories.profiles import Constant, Ramp, Steps

pytestmark = pytest.mark.skipif(not native.native_available(), reason="the compiled extension is not installed")

ROUND_OFF = 1e-11
"""Relative tolerance of a compiled signal to the Python one, per signal (see the module
docstring): |compiled - Python| <= ROUND_OFF * max(1, max |Python|)."""
SAME_NUMBERS = 1e-12
"""Tolerance of a sampled reference to the evaluated one, of the signal's scale (as in
tests/test_reference_samples.py: the trajectory's vectorised sample sums in another order)."""
PERIOD = 1e-3
"""Control period of the sequences, in [s]."""
INSTANTS = 400
"""Control instants per sequence."""
NEAR_SINGULAR = np.array([0.3, -0.5, -1.53])
"""A 3-DOF PUMA configuration with the elbow nearly stretched: sigma_min of J about 3e-3 m/rad,
below the default threshold of 1e-2, so the inverse is damped."""
SWEEP = np.array([0.0, 0.0, 0.13])
"""How far the near-singular sequence bends the elbow, in [rad]: sigma_min rises through the
threshold, so the law leaves the damped inverse."""


def _models():
    fingers = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    return {
        "puma 3-DOF true": (load_puma("true"), np.array([0.2, 0.6, -2.4])),
        "puma 3-DOF planar": (load_puma("planar"), np.array([-0.1, 0.7, -2.0])),
        "puma near singular": (load_puma("true"), NEAR_SINGULAR),  # swept by SWEEP
        "puma 6-DOF": (load_puma("true", wrist="free"), np.array([0.2, 0.6, -2.4, 0.3, 0.5, -0.2])),
        "panda 7-DOF": (
            load_example_robot("panda", locked_joints=fingers),
            np.array([0.1, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7]),
        ),
    }


MODELS = _models()


def _sequence(model, q0, seed, force_scale):
    """Seeded measurements: a random walk of q around q0, random v, and a sensed force that
    rises into contact and out of it again (through the hybrid law's thresholds)."""
    rng = np.random.default_rng(seed)
    n = model.nv
    times = 0.25 + np.arange(INSTANTS) * PERIOD
    q = q0 + np.cumsum(rng.normal(0.0, 2e-3, (INSTANTS, n)), axis=0)
    if q0 is NEAR_SINGULAR:
        q = q + np.linspace(0.0, 1.0, INSTANTS)[:, None] * SWEEP
    v = rng.normal(0.0, 0.3, (INSTANTS, n))
    envelope = np.maximum(0.0, np.sin(2.0 * np.pi * np.arange(INSTANTS) / 160.0))
    force = force_scale * envelope[:, None] * np.array([1.0, 0.1, -0.05]) + rng.normal(0.0, 0.2, (INSTANTS, 3))
    return times, q, v, force


def _reference(model, q0):
    p0 = model.frame_position(q0)
    return MinimumJerk(p0, p0 + np.array([0.03, -0.02, 0.01]), 0.3, t_start=0.25)


SPD = np.array([[3.0, 0.4, 0.1], [0.4, 2.0, -0.3], [0.1, -0.3, 1.5]])
"""A symmetric positive-definite, non-diagonal shape for the gains (the 3x3 paths)."""


def _controllers(model, q0):
    reference = _reference(model, q0)
    push = np.array([1.0, 0.0, 0.0])
    return {
        "impedance": lambda: TaskSpaceImpedance(model, reference, 100.0 * SPD, 20.0 * SPD),
        "parallel": lambda: ParallelForceMotion(
            model, reference, Steps([0.3, 0.45], [25.0, 10.0]), force_direction=push,
            inertia=20.0 * SPD, damping=50.0, stiffness=500.0 * SPD, filter_inertia=20.0, filter_damping=95.0 * SPD,
        ),
        "hybrid": lambda: HybridForceMotion(
            model, reference, Ramp(0.3, 0.5, 5.0, 20.0), force_direction=push,
            position_selection=(1.0, 1.0, 0.0), force_selection=(0.0, 0.0, 1.0),
            rotation=((0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
            kp=500.0, kd=50.0, kf=30.0 * SPD, kdf=100.0, ki=5.0, engage_force=3.0, release_force=1.0,
        ),
    }  # fmt: skip


def _row(spec, telemetry):
    return np.concatenate([np.ravel(np.asarray(telemetry[name], dtype=np.float64)) for name, _ in spec.telemetry])


def _assert_round_off(compiled, python, what):
    scale = max(1.0, float(np.max(np.abs(python))) if np.all(np.isfinite(python)) else 1.0)
    np.testing.assert_allclose(compiled, python, rtol=0.0, atol=ROUND_OFF * scale, err_msg=what)


def _run_both(model, q0, kind, seed):
    """The Python controller and the compiled law over one sequence; returns both controllers,
    the law, its spec and the per-instant (tau, telemetry) of each."""
    make = _controllers(model, q0)[kind]
    python, compiled = make(), make()
    times, qs, vs, forces = _sequence(model, q0, seed, 30.0)
    for controller in (python, compiled):
        controller.prepare(times)
    spec = compiled.compiled_law(NATIVE_KIT)
    assert spec is not None and spec.law.telemetry_width == spec.telemetry_width
    start = Measurement(times[0], qs[0], vs[0], forces[0])
    python.reset(times[0], start)
    compiled.reset(times[0], start)
    spec.law.reset(times[0], qs[0], vs[0], forces[0])
    steps = []
    for m, t in enumerate(times.tolist()):
        measurement = Measurement(t, qs[m], vs[m], forces[m])
        tau = python.update(t, measurement)
        steps.append((tau, _row(spec, python.telemetry()), *spec.law.update(m, t, qs[m], vs[m], forces[m])))
    last = Measurement(times[-1], qs[-1], vs[-1], forces[-1])
    return python, compiled, spec, steps, last


@pytest.mark.parametrize("kind", ["impedance", "parallel", "hybrid"])
@pytest.mark.parametrize("name", list(MODELS))
def test_the_compiled_law_gives_the_python_update(name, kind):
    model, q0 = MODELS[name]
    python, _, spec, steps, _ = _run_both(model, q0, kind, seed=7)
    for m, (tau, row, tau_compiled, row_compiled) in enumerate(steps):
        _assert_round_off(tau_compiled, tau, f"{name} {kind}: tau at instant {m}")
        _assert_round_off(row_compiled, row, f"{name} {kind}: telemetry at instant {m}")
    rows = np.array([row for _, row, _, _ in steps])
    names = [name for name, shape in spec.telemetry for _ in range(int(np.prod(shape)))]
    if name == "puma near singular":  # the damped inverse was used, and was left
        singular = rows[:, names.index("singular")]
        assert singular.any() and not singular.all()
    if kind == "hybrid":  # the switch engaged and released more than once, the integral moved
        engaged = rows[:, names.index("engaged")]
        assert rows[-1, names.index("engagements")] >= 2 and 0 < engaged.mean() < 1
        assert np.abs(python._integral).max() > 0.0


@pytest.mark.parametrize("kind", ["impedance", "parallel", "hybrid"])
def test_finish_leaves_the_controller_as_the_python_updates_do(kind):
    model, q0 = MODELS["puma 3-DOF true"]
    python, compiled, spec, steps, last = _run_both(model, q0, kind, seed=11)
    names = [name for name, _ in spec.telemetry]
    sizes = np.cumsum([0] + [int(np.prod(shape)) for _, shape in spec.telemetry])
    row = steps[-1][3]
    telemetry = {name: row[sizes[i] : sizes[i + 1]].reshape(shape) for i, (name, shape) in enumerate(spec.telemetry)}
    spec.finish(spec.law, FinalControl(last.t, last, telemetry))
    for key in names:
        _assert_round_off(np.ravel(compiled.telemetry()[key]), np.ravel(python.telemetry()[key]), key)
    # The controller continues from there in Python as the reference does.
    times, qs, vs, forces = _sequence(model, q0, 12, 30.0)
    for k in range(1, 60):
        t = last.t + k * PERIOD
        measurement = Measurement(t, qs[k], vs[k], forces[k])
        _assert_round_off(compiled.update(t, measurement), python.update(t, measurement), f"update {k} after")
        _assert_round_off(_row(spec, compiled.telemetry()), _row(spec, python.telemetry()), f"telemetry {k} after")


@pytest.mark.parametrize("kind", ["impedance", "parallel", "hybrid"])
def test_no_compiled_law_where_it_would_not_give_the_python_numbers(kind):
    model, q0 = MODELS["puma 3-DOF true"]
    make = _controllers(model, q0)[kind]
    times = np.arange(50) * PERIOD
    unprepared = make()
    assert unprepared.compiled_law(NATIVE_KIT) is None  # nothing sampled for the run

    controller = make()
    subclass = type("Adjusted", (type(controller),), {})  # its update may differ
    controller.__class__ = subclass
    controller.prepare(times)
    assert controller.compiled_law(NATIVE_KIT) is None

    class NoTwin:  # a kit whose model has no compiled twin
        module = native._native

        frame = staticmethod(NATIVE_KIT.frame)

        @staticmethod
        def plant(model):
            return None

    controller = make()
    controller.prepare(times)
    assert controller.compiled_law(NoTwin) is None
    assert controller.compiled_law(NATIVE_KIT) is not None


def test_no_parallel_law_for_instants_whose_spacing_changes():
    model, q0 = MODELS["puma 3-DOF true"]
    controller = _controllers(model, q0)["parallel"]()
    controller.prepare(np.concatenate((np.arange(10) * PERIOD, 10 * PERIOD + np.arange(10) * 2 * PERIOD)))
    assert controller.compiled_law(NATIVE_KIT) is None


@pytest.mark.parametrize("kind", ["impedance", "parallel", "hybrid"])
def test_prepared_samples_give_the_unprepared_python_numbers(kind):
    model, q0 = MODELS["puma 3-DOF planar"]
    make = _controllers(model, q0)[kind]
    times, qs, vs, forces = _sequence(model, q0, 3, 30.0)
    prepared, evaluated = make(), make()
    prepared.prepare(times)
    for controller in (prepared, evaluated):
        controller.reset(times[0], Measurement(times[0], qs[0], vs[0], forces[0]))
    for m, t in enumerate(times.tolist()):
        measurement = Measurement(t, qs[m], vs[m], forces[m])
        expected = evaluated.update(t, measurement)
        scale = max(1.0, float(np.abs(expected).max()))
        np.testing.assert_allclose(prepared.update(t, measurement), expected, rtol=0.0, atol=SAME_NUMBERS * scale)


@pytest.mark.parametrize(
    "desired_force, direction",
    [
        (Ramp(0.3, 0.5, 5.0, 20.0), [2.0, 0.0, -1.0]),  # called at each instant
        (Steps([0.3, 0.4], [12.0, 3.0], initial=1.0), [0.0, 1.0, 1.0]),  # sampled in one pass
        (Steps([0.3, 0.4], [[1.0, 2.0, 3.0], [0.5, 0.0, -2.0]]), None),
        (Constant(7.0), [1.0, 0.0, 0.0]),
        (lambda t: np.array([t, 2.0 * t, -t]), None),
    ],
)
def test_the_desired_force_samples_are_the_profile_calls(desired_force, direction):
    model, q0 = MODELS["puma 3-DOF true"]
    controller = HybridForceMotion(
        model, _reference(model, q0), desired_force, force_direction=direction,
        position_selection=(1.0, 1.0, 0.0), force_selection=(0.0, 0.0, 1.0), kp=500.0, kd=50.0, kf=30.0,
    )  # fmt: skip
    times = 0.25 + np.arange(300) * PERIOD
    controller.prepare(times)
    for t in times.tolist():
        np.testing.assert_array_equal(controller._desired_force_at(t), controller.desired_force(t))
    for t in (0.2, 0.2505, 0.6):  # off the instants: the profile itself
        np.testing.assert_array_equal(controller._desired_force_at(t), controller.desired_force(t))


@pytest.mark.parametrize("kind", ["impedance", "parallel", "hybrid"])
def test_the_law_refuses_an_instant_it_was_not_prepared_for_and_going_back(kind):
    model, q0 = MODELS["puma 3-DOF true"]
    controller = _controllers(model, q0)[kind]()
    times = np.arange(5) * PERIOD
    controller.prepare(times)
    law = controller.compiled_law(NATIVE_KIT).law
    q, v, force = q0, np.zeros(3), np.zeros(3)
    law.reset(0.0, q, v, force)
    with pytest.raises(IndexError, match="not one of the 5 prepared instants"):
        law.update(5, 5 * PERIOD, q, v, force)
    law.update(1, PERIOD, q, v, force)
    if kind != "impedance":  # the laws with states that advance in time
        with pytest.raises(ValueError, match="before the previous one"):
            law.update(0, 0.0, q, v, force)
        with pytest.raises(ValueError, match="NaN or inf"):
            law.update(2, 2 * PERIOD, q, v, np.array([np.nan, 0.0, 0.0]))
    if kind == "parallel":
        with pytest.raises(ValueError, match="control period"):
            law.update(3, 4 * PERIOD, q, v, force)
