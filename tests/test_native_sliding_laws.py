"""The compiled sliding laws (``native/sliding_laws*.cpp``) give the Python controllers' numbers:
the same torque and telemetry at every update of a long seeded measurement sequence (so the
boundary layer's and the estimate's integration are checked too), for every option the
laws compile, on the 3-DOF PUMA (true and planar), the 6-DOF PUMA and the Panda."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_example_robot, load_puma
from puma_control.controllers import SlidingAdaptive, SlidingRobust
from puma_control.controllers.base import Measurement
from puma_control.controllers.compiled_spec import FinalControl
from puma_control.model.disturbance_bound import EndEffectorForceBound
from puma_control.simulation import native
from puma_control.trajectories import MinimumJerk

SAME_NUMBERS = 1e-12
"""Tolerance of "the same numbers", relative to each signal's largest entry (and absolute below
1): round-off only. The laws' dot products and LU solve (``H⁻¹ Jᵀ`` of the force bound) sum in
another order than NumPy's BLAS and LAPACK; a linear solve's round-off is bounded normwise
(cond(H) eps ||x||), so a small entry of F next to large ones may differ by more than
1e-12 of itself (the 6-DOF PUMA's wrist rows), never by more than 1e-12 of the largest."""
UPDATES = 400
"""Updates per sequence: 0.4 s at 1 kHz, long enough for φ and â to move far from their start."""
DT = 1e-3

needs_native = pytest.mark.skipif(not native.native_available(), reason=native.native_status())


def _robots():
    fingers = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    return {
        "puma 3-DOF true": load_puma("true"),
        "puma 3-DOF planar": load_puma("planar"),
        "puma 6-DOF": load_puma("true", wrist="free"),
        "panda 7-DOF": load_example_robot("panda", locked_joints=fingers),
    }


ROBOTS = _robots()


def _reference(model):
    low, high = np.asarray(model.lower_position_limit), np.asarray(model.upper_position_limit)
    middle = 0.5 * (low + high)
    return MinimumJerk(middle - 0.3, middle + 0.3, 0.5 * UPDATES * DT)


class _Kit:
    """What the compiled loop hands ``compiled_law``: the extension and a model's twin."""

    module = native._native

    @staticmethod
    def plant(model):
        return native.native_plant(model)


KIT = _Kit()


def _close(actual, expected, what):
    """``actual`` equals ``expected`` to :data:`SAME_NUMBERS` of the latter's largest entry."""
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=SAME_NUMBERS, atol=SAME_NUMBERS * scale, err_msg=what)


def _split(spec, row):
    out, start = {}, 0
    for name, shape in spec.telemetry:
        size = int(np.prod(shape, dtype=np.int64))
        out[name] = row[start : start + size].reshape(shape)
        start += size
    assert start == row.size == spec.law.telemetry_width
    return out


def _assert_same_updates(make, seed, what):
    """Drive a Python controller and the compiled law of another one alike with one seeded
    sequence of measurements near the reference; after ``finish`` the second one is in the
    first one's state (same telemetry, same next update off the prepared instants)."""
    python, compiled = make(), make()
    nv, times = python.model.nv, DT * np.arange(UPDATES)
    python.prepare(times)
    compiled.prepare(times)
    spec = compiled.compiled_law(KIT)
    assert [name for name, _ in spec.telemetry] == ["q_desired", "q_error", *python._extra_telemetry()]
    rng = np.random.default_rng(seed)
    reference = python.reference.sample(times)
    q, v = reference.position[0] + rng.normal(0.0, 1e-3, nv), rng.normal(0.0, 1e-2, nv)
    for controller in (python, compiled):
        controller.reset(0.0, Measurement(0.0, q, v))
    spec.law.reset(0.0, q, v, np.zeros(3))
    for m, t in enumerate(times):
        q = reference.position[m] + rng.normal(0.0, 1e-3, nv)
        v = reference.velocity[m] + rng.normal(0.0, 1e-2, nv)
        tau, row = spec.law.update(m, t, q, v, np.zeros(3))
        _close(tau, python.update(t, Measurement(t, q, v)), f"{what}: tau at {m}")
        telemetry = _split(spec, row)
        for key, value in python.telemetry().items():
            _close(telemetry[key], value, f"{what}: {key} at {m}")
    spec.finish(spec.law, FinalControl(times[-1], Measurement(times[-1], q, v), telemetry))
    for key, value in python.telemetry().items():
        _close(compiled.telemetry()[key], value, f"{what}: {key} after finish")
    for state in ("_phi", "_decay", "_estimate"):  # the boundary layer, the adapted parameters
        if hasattr(python, state):
            _close(getattr(compiled, state), getattr(python, state), f"{what}: {state} after finish")
    assert compiled._t_prev == python._t_prev == times[-1]
    later = times[-1] + 0.5 * DT
    _close(compiled.update(later, Measurement(later, q, v)), python.update(later, Measurement(later, q, v)), what)
    return python, spec.law


ROBUST_OPTIONS = {
    "constant F": ({}, "constant"),
    "varying F": ({}, "ee"),
    "varying F, matrices": ({"dynamics": "matrices"}, "ee"),
    "varying F at the desired state": ({"bound_at": "desired"}, "ee"),
    "varying F, sign": ({"switching": "sign"}, "ee"),
    "constant F, sign, phi0": ({"switching": "sign", "phi0": 0.5}, "constant"),
    "wrench box, world axes, matrices": ({"dynamics": "matrices"}, "world wrench"),
    "bound on another model": ({"dynamics": "matrices", "bound_at": "desired"}, "other model"),
}


def _bound(model, kind):
    if kind == "constant":
        return np.linspace(20.0, 300.0, model.nv)
    if kind == "world wrench":
        return EndEffectorForceBound(model, [200.0, 150.0, 100.0, 5.0, 5.0, 5.0], axes="world")
    if kind == "other model":
        return EndEffectorForceBound(model.with_parameters(1.1 * model.parameters()), 200.0)
    return EndEffectorForceBound(model, 200.0)


@needs_native
@pytest.mark.parametrize("option", sorted(ROBUST_OPTIONS))
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_compiled_robust_law_equals_the_python_update(name, option):
    model = ROBOTS[name]
    settings, kind = ROBUST_OPTIONS[option]
    bound, reference = _bound(model, kind), _reference(model)
    _assert_same_updates(
        lambda: SlidingRobust(model, reference, bound, lam=50.0, eta=1.0, **settings), 21, f"{name}, {option}"
    )


ADAPTIVE_OPTIONS = {
    "all parameters": {},
    "base parameters": {"base_parameters": True},
    "three-call regressor": {"regressor": "three-call"},
    "matrix gains": {"k": "matrix", "lam": "matrix", "adaptation_gain": "matrix"},
}


def _adaptive_settings(model, settings):
    nv, out = model.nv, dict(settings)
    coupling = np.full((nv, nv), 0.5) + np.diag(np.linspace(5.0, 10.0, nv))
    if settings.get("k") == "matrix":
        out["k"], out["lam"] = 2.0 * coupling, coupling
        size = model.parameters().shape[0]
        out["adaptation_gain"] = 1000.0 * np.eye(size) + 10.0 * np.eye(size, k=1) + 10.0 * np.eye(size, k=-1)
    return out


@needs_native
@pytest.mark.parametrize("option", sorted(ADAPTIVE_OPTIONS))
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_compiled_adaptive_law_equals_the_python_update(name, option):
    model = ROBOTS[name]
    settings = _adaptive_settings(model, ADAPTIVE_OPTIONS[option])
    reference = _reference(model)
    controller, _ = _assert_same_updates(lambda: SlidingAdaptive(model, reference, **settings), 22, f"{name}, {option}")
    moved = np.abs(controller.estimate - controller.initial_estimate).max()
    assert moved > 1e-3, "the sequence must move the estimate, or it checks nothing of the adaptation"


@needs_native
def test_a_compiled_sliding_law_refuses_an_instant_it_was_not_prepared_for_and_time_going_back():
    model = ROBOTS["puma 3-DOF planar"]
    controller = SlidingAdaptive(model, _reference(model))
    controller.prepare(DT * np.arange(5))
    law = controller.compiled_law(KIT).law
    q, v = np.zeros(model.nv), np.zeros(model.nv)
    law.reset(0.0, q, v, np.zeros(3))
    law.update(1, DT, q, v, np.zeros(3))
    with pytest.raises(ValueError, match="outside the prepared reference"):
        law.update(5, 5 * DT, q, v, np.zeros(3))
    with pytest.raises(ValueError, match="before the previous one"):
        law.update(0, 0.0, q, v, np.zeros(3))
    with pytest.raises(ValueError, match="q has"):
        law.update(2, 2 * DT, np.zeros(model.nv + 1), v, np.zeros(3))


class _OwnRobust(SlidingRobust):
    def update(self, t, measurement):
        return 2.0 * super().update(t, measurement)


class _OwnAdaptive(SlidingAdaptive):
    pass


class _OwnBound(EndEffectorForceBound):
    def __call__(self, q, mass_matrix=None):
        return 2.0 * super().__call__(q, mass_matrix)


@needs_native
def test_no_compiled_law_where_it_would_not_be_the_python_update():
    model = ROBOTS["puma 3-DOF planar"]
    reference = _reference(model)
    bound = EndEffectorForceBound(model, 200.0)
    unprepared = {
        "robust": SlidingRobust(model, reference, bound),
        "adaptive": SlidingAdaptive(model, reference),
    }
    prepared = {
        "a subclass of the robust law": _OwnRobust(model, reference, bound),
        "a subclass of the adaptive law": _OwnAdaptive(model, reference),
        "a bound function of the user's": SlidingRobust(model, reference, lambda q: np.abs(q) + 1.0),
        "a subclass of the force bound": SlidingRobust(model, reference, _OwnBound(model, 200.0)),
        "the plain robust law": SlidingRobust(model, reference, bound),
        "the plain adaptive law": SlidingAdaptive(model, reference),
    }
    for controller in prepared.values():
        controller.prepare(DT * np.arange(10))
    for what, controller in {**unprepared, **prepared}.items():
        expected = what.startswith("the plain")
        assert (controller.compiled_law(KIT) is not None) is expected, what

    class _NoTwins(_Kit):
        @staticmethod
        def plant(model):
            return None

    assert prepared["the plain robust law"].compiled_law(_NoTwins()) is None
    assert prepared["the plain adaptive law"].compiled_law(_NoTwins()) is None
