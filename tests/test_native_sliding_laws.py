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


def _robust_law(controller: SlidingRobust):
    """The compiled twin of a prepared robust controller, built as its compiled law is."""
    twin = native.native_plant(controller.model)
    q_d, v_d, a_d = controller._samples.table()
    phi0 = np.zeros(0) if controller.phi0 is None else controller.phi0
    law = native._native.SlidingRobustLaw(
        twin, q_d, v_d, a_d, controller.lam, controller.eta, controller.switching == "sign",
        controller.bound_at == "desired", controller.dynamics == "matrices", controller._constant_values, phi0,
        controller.reference.evaluate(0.0).position,
    )  # fmt: skip
    bound = controller.bound
    if bound is not None:
        bound_twin = twin if bound.model is controller.model else native.native_plant(bound.model)
        law.set_force_bound(
            bound_twin, *native.frame_on_joint(bound.model, bound.frame), bound.d_max, bound.axes == "world",
            controller._share_mass,
        )  # fmt: skip
    return law


def _adaptive_law(controller: SlidingAdaptive):
    """The compiled twin of a prepared adaptive controller, built as its compiled law is."""
    q_d, v_d, a_d = controller._samples.table()
    columns = [] if controller.base is None else [int(c) for c in controller.base.independent]
    return native._native.SlidingAdaptiveLaw(
        native.native_plant(controller.model), q_d, v_d, a_d, controller.k, controller.lam,
        controller.adaptation_gain, columns, controller.initial_estimate, controller.regressor_method == "two-call",
    )  # fmt: skip


def _close(actual, expected, what):
    """``actual`` equals ``expected`` to :data:`SAME_NUMBERS` of the latter's largest entry."""
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=SAME_NUMBERS, atol=SAME_NUMBERS * scale, err_msg=what)


def _assert_same_updates(controller, law, seed, what):
    """Drive both with one seeded sequence of measurements near the reference."""
    nv = controller.model.nv
    times = DT * np.arange(UPDATES)
    controller.prepare(times)
    law = law(controller)
    rng = np.random.default_rng(seed)
    reference = controller.reference.sample(times)
    q0, v0 = reference.position[0] + rng.normal(0.0, 1e-3, nv), rng.normal(0.0, 1e-2, nv)
    controller.reset(0.0, Measurement(0.0, q0, v0))
    law.reset(0.0, q0, v0, np.zeros(3))
    for m, t in enumerate(times):
        q = reference.position[m] + rng.normal(0.0, 1e-3, nv)
        v = reference.velocity[m] + rng.normal(0.0, 1e-2, nv)
        tau, row = law.update(m, t, q, v, np.zeros(3))
        expected = controller.update(t, Measurement(t, q, v))
        _close(tau, expected, f"{what}: tau at {m}")
        start = 0
        for key, value in controller.telemetry().items():
            size = np.size(value)
            _close(row[start : start + size], np.ravel(value), f"{what}: {key} at {m}")
            start += size
        assert start == row.size
    return law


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
    controller = SlidingRobust(model, _reference(model), _bound(model, kind), lam=50.0, eta=1.0, **settings)
    law = _assert_same_updates(controller, _robust_law, 21, f"{name}, {option}")
    phi, _, decay_dt, t_prev = law.state()
    _close(phi, controller._phi, f"{name}, {option}: final phi")
    assert decay_dt == pytest.approx(DT) and t_prev == (UPDATES - 1) * DT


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
    controller = SlidingAdaptive(model, _reference(model), **settings)
    law = _assert_same_updates(controller, _adaptive_law, 22, f"{name}, {option}")
    _close(law.estimate, controller.estimate, f"{name}, {option}: final estimate")
    moved = np.abs(controller.estimate - controller.initial_estimate).max()
    assert moved > 1e-3, "the sequence must move the estimate, or it checks nothing of the adaptation"


@needs_native
def test_a_compiled_sliding_law_refuses_an_instant_it_was_not_prepared_for_and_time_going_back():
    model = ROBOTS["puma 3-DOF planar"]
    controller = SlidingAdaptive(model, _reference(model))
    controller.prepare(DT * np.arange(5))
    law = _adaptive_law(controller)
    q, v = np.zeros(model.nv), np.zeros(model.nv)
    law.reset(0.0, q, v, np.zeros(3))
    law.update(1, DT, q, v, np.zeros(3))
    with pytest.raises(ValueError, match="outside the prepared reference"):
        law.update(5, 5 * DT, q, v, np.zeros(3))
    with pytest.raises(ValueError, match="before the previous one"):
        law.update(0, 0.0, q, v, np.zeros(3))
    with pytest.raises(ValueError, match="q has"):
        law.update(2, 2 * DT, np.zeros(model.nv + 1), v, np.zeros(3))
