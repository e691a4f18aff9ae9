"""The sliding adaptive law's Python update against the law written out by hand (issue 15: the
controllers group's surviving mutants), on every gain path: scalar and coupled K, Λ and P,
standard and base parameters, both regressor methods.

The regressor is not the law's: its columns are found from the model's own terms, one
standard parameter at a time, ``Y_SL e_i = f(pi + e_i) - f(pi)`` with
``f(pi) = H(q; pi) a_r + C(q, v; pi) v_r + g(q; pi)`` (H, Pinocchio's Christoffel C and g are
linear in the inertial parameters, so the difference is exact up to round-off).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from joint_references import reference

from puma_control.controllers.base import Measurement
from puma_control.controllers.sliding_adaptive import SlidingAdaptive, slotine_li_regressor
from puma_control.errors import PhysicalConsistencyWarning
from puma_control.robots import load_puma

SEED = 2315
# Y_SL by differences of O(10-100) N m terms: round-off about 1e-13 N m per entry; the torque
# sums 30 columns times O(1-10) parameters.
TORQUE_ATOL = 1e-9  # [N m]
# The estimate moves by dt P Y^T s: O(1e-3 - 1) per step; its round-off is relative 1e-12.
ESTIMATE_RTOL = 1e-9

# Coupled (symmetric positive-definite, not diagonal) gains for the matrix paths.
K_MATRIX = np.array([[12.0, 2.0, 0.5], [2.0, 9.0, 1.0], [0.5, 1.0, 7.0]])
LAM_MATRIX = np.array([[8.0, 1.0, 0.0], [1.0, 6.0, 0.5], [0.0, 0.5, 5.0]])


def coupled_gain(size: int, rng: np.random.Generator) -> np.ndarray:
    """A symmetric positive-definite, non-diagonal adaptation gain of the given size."""
    root = rng.uniform(-1.0, 1.0, (size, size))
    return 50.0 * np.eye(size) + 5.0 * (root @ root.T) / size


class HandRegressor:
    """Y_SL column by column from models with one standard parameter moved by 1."""

    def __init__(self, model) -> None:
        self.model = model
        parameters = model.parameters()
        with warnings.catch_warnings():  # a moved inertia entry is not a rigid body; f is still linear
            warnings.simplefilter("ignore", PhysicalConsistencyWarning)
            self.moved = [
                model.with_parameters(parameters + np.eye(parameters.size)[i], allow_nonphysical=True)
                for i in range(parameters.size)
            ]

    @staticmethod
    def terms(model, q, v, v_r, a_r) -> np.ndarray:
        return model.mass_matrix(q) @ a_r + model.coriolis_matrix(q, v) @ v_r + model.gravity(q)

    def __call__(self, q, v, v_r, a_r) -> np.ndarray:
        base = self.terms(self.model, q, v, v_r, a_r)
        return np.column_stack([self.terms(moved, q, v, v_r, a_r) - base for moved in self.moved])


@pytest.fixture(scope="module")
def model():
    return load_puma("planar")


@pytest.fixture(scope="module")
def hand_regressor(model):
    return HandRegressor(model)


def test_the_hand_regressor_is_the_dynamics(model, hand_regressor):
    """The independent Y_SL reproduces H a_r + C v_r + g at the model's parameters."""
    rng = np.random.default_rng(SEED)
    q, v, v_r, a_r = (rng.uniform(-1.0, 1.0, model.nv) for _ in range(4))
    y = hand_regressor(q, v, v_r, a_r)
    np.testing.assert_allclose(y @ model.parameters(), HandRegressor.terms(model, q, v, v_r, a_r), atol=TORQUE_ATOL)
    np.testing.assert_allclose(y, slotine_li_regressor(model, q, v, v_r, a_r), atol=1e-10)


def as_matrix(gain, size: int) -> np.ndarray:
    gain = np.asarray(gain, dtype=float)
    return gain if gain.ndim == 2 else np.eye(size) * gain


@pytest.mark.parametrize("regressor", ["two-call", "three-call"])
@pytest.mark.parametrize("base", [False, True], ids=["standard", "base"])
@pytest.mark.parametrize(
    "coupled",
    [(), ("k",), ("lam",), ("adaptation_gain",), ("k", "lam", "adaptation_gain")],
    ids=["diagonal", "k", "lam", "p", "all"],
)
def test_sliding_adaptive_update_is_the_law_written_out(model, hand_regressor, regressor, base, coupled):
    """Per update: v_r = v_d - Λ e, a_r = a_d - Λ e', s = e' + Λ e; for dt > 0
    â_k = â_{k-1} - dt P Y_SLᵀ s, and tau = Y_SL â_k - K s; at dt = 0 (the first update at the
    reset time) â is left as it is. Steps of different lengths, states off the reference."""
    rng = np.random.default_rng(SEED)
    n = model.nv
    gains = {"k": np.array([11.0, 9.0, 7.0]), "lam": np.array([8.0, 6.0, 5.0])}
    probe = SlidingAdaptive(model, reference(n), base_parameters=base)
    size = probe.parameter_count
    gains["adaptation_gain"] = np.linspace(20.0, 80.0, size)
    overrides = {"k": K_MATRIX, "lam": LAM_MATRIX, "adaptation_gain": coupled_gain(size, rng)}
    gains.update({name: overrides[name] for name in coupled})
    controller = SlidingAdaptive(model, reference(n), base_parameters=base, regressor=regressor, **gains)
    k, lam, p = (as_matrix(gains[name], size if name == "adaptation_gain" else n) for name in gains)
    columns = controller.base.independent if base else np.arange(size)
    ref = reference(n)
    estimate = controller.estimate
    np.testing.assert_array_equal(estimate, probe.initial_estimate)
    t = 0.2
    controller.reset(t, Measurement(t, ref.evaluate(t).position, ref.evaluate(t).velocity))
    moved = False
    for dt in (0.0, 0.01, 0.003, 0.02):
        t += dt
        desired = ref.evaluate(t)
        q = desired.position + rng.uniform(-0.2, 0.2, n)
        v = desired.velocity + rng.uniform(-0.8, 0.8, n)
        tau = controller.update(t, Measurement(t, q, v))
        e, e_rate = q - desired.position, v - desired.velocity
        v_r, a_r = desired.velocity - lam @ e, desired.acceleration - lam @ e_rate
        s = e_rate + lam @ e
        y = hand_regressor(q, v, v_r, a_r)[:, columns]
        if dt > 0.0:
            step = dt * p @ (y.T @ s)
            estimate = estimate - step
            moved = moved or np.abs(step).max() > 1e-3
        np.testing.assert_allclose(controller.estimate, estimate, rtol=ESTIMATE_RTOL, atol=1e-12)
        np.testing.assert_allclose(tau, y @ estimate - k @ s, rtol=0, atol=TORQUE_ATOL)
        telemetry = controller.telemetry()
        np.testing.assert_allclose(telemetry["s"], s, rtol=1e-12, atol=1e-14)
        np.testing.assert_array_equal(telemetry["parameter_estimate"], controller.estimate)
    assert moved  # the adaptation moved the estimate by more than the tolerance


def test_sliding_adaptive_update_without_reset_starts_at_the_first_measurement(model):
    """A first update without reset resets at its own time and measurement (dt = 0)."""
    ref = reference(model.nv)
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    started = SlidingAdaptive(model, ref)
    started.reset(0.25, Measurement(0.25, q, v))
    fresh = SlidingAdaptive(model, ref)
    np.testing.assert_array_equal(
        fresh.update(0.25, Measurement(0.25, q, v)), started.update(0.25, Measurement(0.25, q, v))
    )
    np.testing.assert_array_equal(fresh.estimate, fresh.initial_estimate)


@pytest.mark.parametrize("method", ["two-call", "three-call"])
def test_sliding_adaptive_uses_the_regressor_method_it_was_given(model, method):
    """The law's Y_SL is the chosen method's to the last bit (the two methods are the same
    matrix by different roundings: the check sees which one ran); two-call by default."""
    ref = reference(model.nv)
    chosen = SlidingAdaptive(model, ref) if method == "two-call" else SlidingAdaptive(model, ref, regressor=method)
    t, q, v = 0.4, np.array([0.25, -0.35, 0.45]), np.array([0.3, -0.1, 0.2])
    chosen.reset(t, Measurement(t, q, v))
    tau = chosen.update(t, Measurement(t, q, v))
    desired = ref.evaluate(t)
    e, e_rate = q - desired.position, v - desired.velocity
    v_r, a_r = desired.velocity - 10.0 * e, desired.acceleration - 10.0 * e_rate
    s = v - v_r
    by_method = {
        name: slotine_li_regressor(model, q, v, v_r, a_r, method=name).dot(chosen.estimate) - 10.0 * s
        for name in ("two-call", "three-call")
    }
    assert not np.array_equal(by_method["two-call"], by_method["three-call"])
    np.testing.assert_array_equal(tau, by_method[method])
