"""Sliding robust control: the boundary-layer guarantee, the phi filter, the options."""

from __future__ import annotations

import numpy as np
import pytest

from puma_control import load_puma
from puma_control.analysis.boundary_layer import boundary_layer_statistics
from puma_control.controllers.base import Measurement
from puma_control.controllers.sliding_robust import SlidingRobust
from puma_control.environment import AppliedWrench
from puma_control.errors import GainError, InvalidInputError
from puma_control.model.disturbance_bound import EndEffectorForceBound
from puma_control.report.setups import report_joint_trajectory
from puma_control.report.studies.robust import D_MAX, constant_bound
from puma_control.simulation import Simulator

LAM, ETA = 50.0, 1.0
OFFSET = np.array([0.1, -0.1, 0.3])  # [rad] initial error: s(0) = lam * OFFSET starts outside the layer


@pytest.fixture(scope="module")
def planar():
    return load_puma("planar")


def _run(plant, controller, reference, duration=2.0, force=150.0, q0=None):
    environment = [AppliedWrench([force] * 3, frame="ee")] if force else None
    start = reference.evaluate(0.0).position if q0 is None else q0
    return Simulator(plant, controller, environment=environment).run(duration, q0=start)


@pytest.mark.parametrize("kind", ["constant", "varying"])
def test_matched_models_stay_in_the_layer_after_reaching_it(planar, kind):
    """The guarantee: plant = model, the force (150 N per axis) inside the 200 N design, the
    state starting outside the layer: every joint reaches its layer and never leaves it."""
    reference = report_joint_trajectory(2.0)
    bound = constant_bound()[0] if kind == "constant" else EndEffectorForceBound(planar, D_MAX)
    controller = SlidingRobust(planar, reference, bound, lam=LAM, eta=ETA)
    q0 = reference.evaluate(0.0).position + OFFSET
    result = _run(load_puma("planar"), controller, reference, q0=q0)
    s, phi = result.telemetry["s"], result.telemetry["phi"]
    assert (np.abs(s[0]) > phi[0]).all()  # a reaching phase exists
    stats = boundary_layer_statistics(result.t, s, phi)
    assert stats.stayed_inside.all(), f"in-layer fractions {stats.in_layer_fraction}, max |s|/phi {stats.max_ratio}"
    assert (stats.reach_time < 0.5).all()


def test_layer_width_converges_to_its_steady_value_for_constant_bound(planar):
    reference = report_joint_trajectory(2.0)
    values = constant_bound()[0]
    steady = (values + ETA) / LAM
    controller = SlidingRobust(planar, reference, values, lam=LAM, eta=ETA, phi0=3.0 * steady)
    result = _run(load_puma("planar"), controller, reference)
    phi = result.telemetry["phi"]
    np.testing.assert_allclose(phi[0], 3.0 * steady)
    np.testing.assert_allclose(phi[-1], steady, rtol=1e-12)  # exp(-50 * 2 s) is below round-off
    assert (np.diff(phi, axis=0) <= 0).all()  # monotone from above
    default = SlidingRobust(planar, reference, values, lam=LAM, eta=ETA)
    default.reset(0.0, Measurement(0.0, reference.evaluate(0.0).position, np.zeros(3)))
    np.testing.assert_allclose(default.telemetry()["phi"], steady)


def test_inside_the_layer_the_motion_does_not_depend_on_the_bound(planar):
    """K = lam * phi makes K sat(s/phi) = lam * s inside the layer: constant and state-varying
    F give the same run while both stay inside (why Table 2 does not differ here)."""
    reference = report_joint_trajectory(2.0)
    plant = load_puma("true")
    runs = [
        _run(plant, SlidingRobust(planar, reference, bound, lam=LAM, eta=ETA), reference)
        for bound in (constant_bound()[0], EndEffectorForceBound(planar, D_MAX))
    ]
    for result in runs:
        assert boundary_layer_statistics(result.t, result.telemetry["s"], result.telemetry["phi"]).stayed_inside.all()
    np.testing.assert_allclose(runs[0].telemetry["s"], runs[1].telemetry["s"], rtol=0, atol=1e-9)
    assert (runs[1].telemetry["phi"].mean(axis=0) < runs[0].telemetry["phi"].mean(axis=0)).all()


def test_one_update_follows_the_equations(planar):
    reference = report_joint_trajectory(2.0)

    def bound(q):
        return np.array([10.0, 20.0, 30.0]) + 5.0 * np.cos(q)

    controller = SlidingRobust(planar, reference, bound, lam=[40.0, 50.0, 60.0], eta=[1.0, 2.0, 3.0])
    lam, eta = np.array([40.0, 50.0, 60.0]), np.array([1.0, 2.0, 3.0])
    q0 = reference.evaluate(0.0).position
    controller.reset(0.0, Measurement(0.0, q0, np.zeros(3)))
    phi0 = controller.telemetry()["phi"]
    np.testing.assert_allclose(phi0, (bound(q0) + eta) / lam)
    t, dt = 0.004, 0.004
    desired = reference.evaluate(t)
    q, v = desired.position + np.array([0.01, -0.002, 0.02]), desired.velocity + 0.1
    tau = controller.update(t, Measurement(t, q, v))
    e, de = q - desired.position, v - desired.velocity
    s = de + lam * e
    decay = np.exp(-lam * dt)
    phi = decay * phi0 + (1 - decay) * (bound(q) + eta) / lam
    gain = bound(q) + eta - (bound(q) + eta - lam * phi)
    u = desired.acceleration - lam * de - gain * np.clip(s / phi, -1, 1)
    np.testing.assert_allclose(tau, planar.inverse_dynamics(q, v, u), rtol=1e-12)
    telemetry = controller.telemetry()
    np.testing.assert_allclose(telemetry["phi"], phi, rtol=1e-14)
    np.testing.assert_allclose(telemetry["k"], lam * phi, rtol=1e-12)
    np.testing.assert_allclose(telemetry["s"], s)
    with pytest.raises(InvalidInputError, match="before the previous one"):
        controller.update(0.001, Measurement(0.001, q, v))


def test_options_agree_or_follow_their_definitions(planar):
    reference = report_joint_trajectory(2.0)
    design = EndEffectorForceBound(planar, D_MAX)
    rng = np.random.default_rng(4)
    desired = reference.evaluate(0.9)
    q, v = desired.position + rng.normal(0, 0.02, 3), desired.velocity + rng.normal(0, 0.2, 3)
    torques = {}
    for options in ({"dynamics": "rnea"}, {"dynamics": "matrices"}, {"bound_at": "desired"}, {"switching": "sign"}):
        controller = SlidingRobust(planar, reference, design, lam=LAM, eta=ETA, **options)
        controller.reset(0.9, Measurement(0.9, q, v))
        torques[tuple(options.values())] = (controller.update(0.9, Measurement(0.9, q, v)), controller.telemetry())
    np.testing.assert_allclose(torques[("matrices",)][0], torques[("rnea",)][0], atol=1e-10)
    # bound_at="desired": phi from F(q_d), K = F(q) - F(q_d) + lam phi.
    _, telemetry = torques[("desired",)]
    np.testing.assert_allclose(telemetry["phi"], (design(desired.position) + ETA) / LAM)
    np.testing.assert_allclose(
        telemetry["k"], design(q) - design(desired.position) + LAM * telemetry["phi"], rtol=1e-12
    )
    # sign switching: K = F + eta and sign(s).
    tau, telemetry = torques[("sign",)]
    e, de = q - desired.position, v - desired.velocity
    u = desired.acceleration - LAM * de - (design(q) + ETA) * np.sign(de + LAM * e)
    np.testing.assert_allclose(tau, planar.inverse_dynamics(q, v, u), rtol=1e-12)


def test_sign_switching_chatters(planar):
    reference = report_joint_trajectory(2.0)
    results = {
        switching: _run(
            load_puma("true"),
            SlidingRobust(planar, reference, constant_bound()[0], lam=LAM, eta=ETA, switching=switching),
            reference,
        )
        for switching in ("sign", "sat")
    }
    flips = {
        key: np.count_nonzero(np.diff(np.sign(r.telemetry["s"]), axis=0), axis=0) / 2.0 for key, r in results.items()
    }
    assert (flips["sign"] > 200).all()  # [1/s]: a large fraction of the 1 kHz rate
    assert (flips["sat"] < 5).all()
    jump = {key: np.abs(np.diff(r.tau, axis=0)).max() for key, r in results.items()}
    assert jump["sign"] > 50 * jump["sat"]


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"lam": [[50.0, 1.0, 0.0], [1.0, 50.0, 0.0], [0.0, 0.0, 50.0]]}, GainError),  # SPD, not diagonal
        ({"lam": -1.0}, GainError),
        ({"eta": 0.0}, GainError),
        ({"bound": [-1.0, 1.0, 1.0]}, GainError),
        ({"bound": [1.0, 1.0]}, InvalidInputError),
        ({"phi0": [0.0, 1.0, 1.0]}, GainError),
        ({"switching": "tanh"}, InvalidInputError),
        ({"dynamics": "aba"}, InvalidInputError),
        ({"bound_at": "future"}, InvalidInputError),
    ],
)
def test_construction_validates(planar, kwargs, error):
    options = {"bound": 10.0, **kwargs}
    bound = options.pop("bound")
    with pytest.raises(error):
        SlidingRobust(planar, report_joint_trajectory(2.0), bound, **options)


def test_a_bad_bound_function_is_a_clear_error(planar):
    reference = report_joint_trajectory(2.0)
    controller = SlidingRobust(planar, reference, lambda q: np.ones(2))
    with pytest.raises(InvalidInputError, match="the bound must return"):
        controller.reset(0.0, Measurement(0.0, reference.evaluate(0.0).position, np.zeros(3)))


def test_boundary_layer_statistics():
    t = np.linspace(0.0, 1.0, 11)
    phi = np.array([1.0, 1.0, 1.0])
    s = np.zeros((11, 3))
    s[:, 0] = np.linspace(5.0, -5.0, 11)  # reaches at t = 0.4, leaves at t = 0.7 (|s| = 2 > 1)
    s[:, 1] = 0.5  # always inside
    s[:, 2] = 3.0  # never reaches
    stats = boundary_layer_statistics(t, s, phi)
    np.testing.assert_allclose(stats.reach_time[:2], [0.4, 0.0])
    assert np.isnan(stats.reach_time[2]) and stats.in_layer_fraction[2] == 0.0
    np.testing.assert_allclose(stats.in_layer_fraction[:2], [3 / 7, 1.0])
    np.testing.assert_allclose(stats.max_ratio[:2], [5.0, 0.5])
    assert stats.stayed_inside.tolist() == [False, True, False]
