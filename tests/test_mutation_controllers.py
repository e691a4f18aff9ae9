"""The control laws' Python update against the law written out with the model's own terms, at
seeded random states (issue 15: the controllers group's surviving mutants). These call
``update`` directly, so they test the Python reference the compiled twins are held to.

Each expected torque is built from ``mass_matrix``, ``nonlinear_effects`` (and ``gravity``)
of the controller's model, an independent path from the single RNEA call the laws make:
equal to round-off, ``TORQUE_RTOL`` relative to the torque's size.
"""

from __future__ import annotations

import numpy as np
import pytest
from joint_references import reference

from puma_control.controllers import ComputedTorque
from puma_control.controllers.base import Measurement
from puma_control.robots import load_puma

SEED = 1515
# H u + C v + g by one RNEA pass against M(q) u + h(q, v) from two: a few hundred flops on
# O(1-100) N m terms, relative 1e-12 of the largest torque.
TORQUE_RTOL = 1e-12


def close(actual: np.ndarray, expected: np.ndarray) -> None:
    scale = max(1.0, float(np.abs(expected).max()))
    np.testing.assert_allclose(actual, expected, rtol=0.0, atol=TORQUE_RTOL * scale)


def random_states(n: int, count: int = 5):
    rng = np.random.default_rng(SEED)
    for _ in range(count):
        yield rng.uniform(0.0, 2.0), rng.uniform(-1.0, 1.0, n), rng.uniform(-1.5, 1.5, n)


@pytest.mark.parametrize(
    ("kp", "kd"),
    [
        ([100.0, 80.0, 120.0], [20.0, 15.0, 25.0]),  # diagonal gains: the vector path
        (
            [[100.0, 10.0, 0.0], [10.0, 80.0, 5.0], [0.0, 5.0, 120.0]],
            [[20.0, 2.0, 0.0], [2.0, 15.0, 1.0], [0.0, 1.0, 25.0]],
        ),  # coupled gains: the matrix path
        ([100.0, 80.0, 120.0], [[20.0, 2.0, 0.0], [2.0, 15.0, 1.0], [0.0, 1.0, 25.0]]),  # one of each
        ([[100.0, 10.0, 0.0], [10.0, 80.0, 5.0], [0.0, 5.0, 120.0]], [20.0, 15.0, 25.0]),
    ],
)
@pytest.mark.parametrize("prepared", [False, True])
def test_computed_torque_is_h_u_plus_c_v_plus_g(kp, kd, prepared):
    model = load_puma("planar")
    ref = reference(model.nv)
    controller = ComputedTorque(model, ref, kp=kp, kd=kd)
    states = list(random_states(model.nv))
    if prepared:  # the simulator's path: the reference sampled at the control instants beforehand
        controller.prepare(np.array(sorted(t for t, _, _ in states)))
    kp_matrix, kd_matrix = (
        np.diag(kp) if np.ndim(kp) == 1 else np.array(kp),
        np.diag(kd) if np.ndim(kd) == 1 else np.array(kd),
    )
    controller.reset(0.0, Measurement(0.0, states[0][1], states[0][2]))
    for t, q, v in sorted(states, key=lambda state: state[0]):
        desired = ref.evaluate(t)
        u = desired.acceleration - kd_matrix @ (v - desired.velocity) - kp_matrix @ (q - desired.position)
        expected = model.mass_matrix(q) @ u + model.nonlinear_effects(q, v)
        close(controller.update(t, Measurement(t, q, v)), expected)
        telemetry = controller.telemetry()
        np.testing.assert_array_equal(telemetry["q_desired"], desired.position)
        np.testing.assert_allclose(telemetry["q_error"], q - desired.position, rtol=0, atol=1e-15)


def test_computed_torque_reset_gives_the_first_output():
    """reset computes the law at t0 (its telemetry is the start's error), without changing it."""
    model = load_puma("planar")
    ref = reference(model.nv)
    controller = ComputedTorque(model, ref, kp=100.0, kd=20.0)
    q, v = np.array([0.3, -0.2, 0.5]), np.array([0.1, 0.2, -0.3])
    controller.reset(0.5, Measurement(0.5, q, v))
    np.testing.assert_allclose(controller.telemetry()["q_error"], q - ref.evaluate(0.5).position, rtol=0, atol=1e-15)
    fresh = ComputedTorque(model, ref, kp=100.0, kd=20.0)
    np.testing.assert_array_equal(
        controller.update(0.5, Measurement(0.5, q, v)), fresh.update(0.5, Measurement(0.5, q, v))
    )


@pytest.mark.parametrize("argument", ["q", "v", "v_r", "a_r"])
def test_the_regressor_names_a_bad_argument(argument):
    from puma_control.controllers.slotine_li_regressor import slotine_li_regressor
    from puma_control.errors import InvalidInputError

    model = load_puma("planar")
    arguments = {name: np.zeros(model.nv) for name in ("q", "v", "v_r", "a_r")}
    arguments[argument] = np.zeros(model.nv + 1)
    with pytest.raises(InvalidInputError, match=rf"^{argument} must have shape \({model.nv},\)"):
        slotine_li_regressor(model, **arguments)


def test_the_regressor_names_an_unknown_method():
    from puma_control.controllers.slotine_li_regressor import REGRESSOR_METHODS, slotine_li_regressor
    from puma_control.errors import InvalidInputError

    model = load_puma("planar")
    zeros = np.zeros(model.nv)
    with pytest.raises(InvalidInputError, match=r"^method is 'four-call'; use one of") as error:
        slotine_li_regressor(model, zeros, zeros, zeros, zeros, method="four-call")
    assert str(REGRESSOR_METHODS) in str(error.value)


# ----------------------------------------------------------------------------------------
# Sliding robust control: the saturated law, the boundary-layer filter, the two forms
# ----------------------------------------------------------------------------------------


class CountingModel:
    """A model that counts its dynamics calls and offers no check-free twin (so a controller
    uses it, and an end-effector bound on it, as they are)."""

    COUNTED = ("mass_matrix", "inverse_dynamics", "nonlinear_effects")

    def __init__(self, model) -> None:
        self._model = model
        self.calls = dict.fromkeys(self.COUNTED, 0)

    def __getattr__(self, name: str):
        if name == "without_input_checks":
            raise AttributeError(name)
        attribute = getattr(self._model, name)
        if name in self.COUNTED:

            def counted(*args, **kwargs):
                self.calls[name] += 1
                return attribute(*args, **kwargs)

            return counted
        return attribute


def robust(model, dynamics: str = "rnea"):
    from puma_control.controllers import SlidingRobust
    from puma_control.model.disturbance_bound import EndEffectorForceBound

    return SlidingRobust(
        model, reference(model.nv), EndEffectorForceBound(model, 5.0), lam=8.0, eta=0.5, dynamics=dynamics
    )


@pytest.mark.parametrize("dynamics", ["rnea", "matrices"])
def test_sliding_robust_is_the_saturated_law_with_the_filtered_layer(dynamics):
    """tau = H (a_d - lam e' - K sat(s / phi)) + C v + g with K = lam phi (the measured bound
    feeds the filter), phi_k = d phi_{k-1} + (1 - d) (F(q_k) + eta) / lam, d = exp(-lam dt):
    states inside the layer and beyond it on either side."""
    from puma_control.model.disturbance_bound import EndEffectorForceBound

    model = load_puma("planar")
    controller = robust(model, dynamics)
    bound = EndEffectorForceBound(model, 5.0)
    ref = reference(model.nv)
    lam, eta = 8.0, 0.5
    q0 = ref.evaluate(0.0).position
    controller.reset(0.0, Measurement(0.0, q0, np.zeros(model.nv)))
    phi = (bound(q0) + eta) / lam
    rng = np.random.default_rng(SEED)
    t, ratios = 0.0, []
    for spread in (0.0, 0.05, 0.5, 2.0, 0.5, 2.0):  # s / phi from inside the layer to far outside it
        t += 0.01
        desired = ref.evaluate(t)
        q = desired.position + spread * rng.uniform(-1.0, 1.0, model.nv)
        v = desired.velocity + spread * rng.uniform(-4.0, 4.0, model.nv)
        tau = controller.update(t, Measurement(t, q, v))
        decay = np.exp(-lam * 0.01)
        phi = decay * phi + (1.0 - decay) * (bound(q) + eta) / lam
        e, e_rate = q - desired.position, v - desired.velocity
        s = e_rate + lam * e
        u = desired.acceleration - lam * e_rate - lam * phi * np.clip(s / phi, -1.0, 1.0)
        close(tau, model.mass_matrix(q) @ u + model.nonlinear_effects(q, v))
        telemetry = controller.telemetry()
        np.testing.assert_allclose(telemetry["phi"], phi, rtol=1e-12)
        np.testing.assert_allclose(telemetry["s"], s, rtol=1e-12, atol=1e-15)
        ratios += list(s / phi)
    assert min(ratios) < -1.0 and max(ratios) > 1.0 and min(np.abs(ratios)) < 1.0  # both sides and inside


def test_sliding_robust_matrices_form_shares_the_mass_matrix_with_the_bound():
    """'matrices': one H(q) per update, used for H u and handed to the end-effector bound; 'rnea':
    one RNEA pass for the torque (the bound computes its own H)."""
    calls = {}
    for dynamics in ("rnea", "matrices"):
        model = CountingModel(load_puma("planar"))
        controller = robust(model, dynamics)
        q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
        controller.reset(0.0, Measurement(0.0, q, v))
        model.calls = dict.fromkeys(CountingModel.COUNTED, 0)
        controller.update(0.01, Measurement(0.01, q, v))
        calls[dynamics] = model.calls
    assert calls["rnea"] == {"mass_matrix": 1, "inverse_dynamics": 1, "nonlinear_effects": 0}
    assert calls["matrices"] == {"mass_matrix": 1, "inverse_dynamics": 0, "nonlinear_effects": 1}


def test_sliding_robust_update_without_reset_starts_at_the_first_measurement():
    model = load_puma("planar")
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    started = robust(model)
    started.reset(0.25, Measurement(0.25, q, v))
    np.testing.assert_array_equal(
        robust(model).update(0.25, Measurement(0.25, q, v)), started.update(0.25, Measurement(0.25, q, v))
    )


def test_the_regressor_default_method_is_two_call():
    from puma_control.controllers.slotine_li_regressor import slotine_li_regressor

    model = load_puma("planar")
    rng = np.random.default_rng(SEED)
    q, v, v_r, a_r = (rng.uniform(-1.0, 1.0, model.nv) for _ in range(4))
    two_call = slotine_li_regressor(model, q, v, v_r, a_r, method="two-call")
    np.testing.assert_array_equal(slotine_li_regressor(model, q, v, v_r, a_r), two_call)
    three_call = slotine_li_regressor(model, q, v, v_r, a_r, method="three-call")
    assert not np.array_equal(three_call, two_call)  # the same matrix by other roundings: the default is seen
    np.testing.assert_allclose(three_call, two_call, rtol=0, atol=1e-12 * np.abs(two_call).max())


def test_sliding_robust_matrices_form_with_a_bound_of_q_alone():
    """A bound that is a function of q only is called with q only, in either form."""
    from puma_control.controllers import SlidingRobust

    model = load_puma("planar")
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    torques = []
    for dynamics in ("rnea", "matrices"):
        controller = SlidingRobust(
            model, reference(model.nv), lambda q: np.full(3, 2.0), lam=8.0, eta=0.5, dynamics=dynamics
        )
        controller.reset(0.0, Measurement(0.0, q, v))
        torques.append(controller.update(0.01, Measurement(0.01, q, v)))
    close(torques[1], torques[0])


def test_sliding_robust_accepts_a_zero_bound_and_rejects_a_negative_one():
    """F = 0 on a joint is a bound (no disturbance expected there); F < 0 is not."""
    from puma_control.controllers import SlidingRobust
    from puma_control.errors import InvalidInputError

    model = load_puma("planar")
    q, v = np.array([0.2, -0.3, 0.4]), np.array([0.1, 0.0, -0.2])
    zero = SlidingRobust(model, reference(model.nv), lambda q: np.array([0.0, 1.0, 0.0]), lam=8.0, eta=0.5)
    zero.reset(0.0, Measurement(0.0, q, v))
    assert np.isfinite(zero.update(0.01, Measurement(0.01, q, v))).all()
    negative = SlidingRobust(model, reference(model.nv), lambda q: np.array([0.0, -1.0, 0.0]), lam=8.0, eta=0.5)
    with pytest.raises(InvalidInputError, match="the bound must return finite values >= 0"):
        negative.reset(0.0, Measurement(0.0, q, v))


# ----------------------------------------------------------------------------------------
# Hybrid force/motion: the force integral and the sensor check
# ----------------------------------------------------------------------------------------


def hybrid(**overrides):
    from puma_control.controllers import HybridForceMotion
    from puma_control.report.studies.hybrid_force import FORCE_SELECTION, GAINS, POSITION_SELECTION, ROTATION
    from puma_control.trajectories import Constant

    model = load_puma("planar")
    q0 = model.named_configurations["qn"]
    options = {"position_selection": POSITION_SELECTION, "force_selection": FORCE_SELECTION, "rotation": ROTATION}
    options.update({**GAINS, **overrides})
    controller = HybridForceMotion(
        model, Constant(model.frame_position(q0)), 25.0, force_direction=np.array([1.0, 0.0, 0.0]), **options
    )
    return controller, q0


@pytest.mark.parametrize("ki", [0.0, 40.0])
def test_hybrid_force_integral_sums_the_held_error_while_engaged_and_integrating(ki):
    """The integral grows by dt times the force error held from the previous update, only
    while engaged and only for a law with an integral gain (else it stays 0 in the telemetry)."""
    controller, q0 = hybrid(ki=ki)
    v = np.zeros(3)
    forces = [np.array([-20.0, 0.0, 0.0]), np.array([-22.0, 0.0, 0.0]), np.array([-24.0, 0.0, 0.0])]
    controller.reset(0.0, Measurement(0.0, q0, v, contact_force=forces[0]))
    expected, held, t = np.zeros(3), None, 0.0
    for force in forces:
        t += 0.001
        controller.update(t, Measurement(t, q0, v, contact_force=force))
        if held is not None and ki:
            expected = expected + 0.001 * held
        telemetry = controller.telemetry()
        assert telemetry["engaged"] == 1.0
        np.testing.assert_allclose(telemetry["force_integral"], expected, rtol=1e-12, atol=1e-15)
        held = controller.omega_f @ (telemetry["force_desired"] - force)
    assert (np.abs(expected).max() > 0.0) == bool(ki)


def test_hybrid_force_without_a_sensor_names_itself():
    from puma_control.errors import InvalidInputError

    controller, q0 = hybrid()
    with pytest.raises(InvalidInputError, match=r"^HybridForceMotion needs the measured contact force"):
        controller.update(0.0, Measurement(0.0, q0, np.zeros(3)))


def test_hybrid_force_engages_at_its_engage_force_and_holds_down_to_its_release_force():
    """Both thresholds are inclusive ("at least"): values exactly representable, so the edge is the edge."""
    controller, q0 = hybrid(
        position_selection=[0.0, 1.0, 1.0],
        force_selection=[1.0, 0.0, 0.0],
        rotation=np.eye(3),
        engage_force=1.0,
        release_force=0.5,
    )
    v = np.zeros(3)

    def engaged_after(t: float, push: float) -> float:
        controller.update(t, Measurement(t, q0, v, contact_force=np.array([push, 0.0, 0.0])))
        return controller.telemetry()["engaged"]

    controller.reset(0.0, Measurement(0.0, q0, v, contact_force=np.zeros(3)))
    assert engaged_after(0.001, 0.75) == 0.0  # below the engage force
    assert engaged_after(0.002, 1.0) == 1.0  # at it
    assert engaged_after(0.003, 0.5) == 1.0  # at the release force: still engaged
    assert engaged_after(0.004, 0.25) == 0.0  # below it
