"""Today's closed loops give the numbers stored before the speed work (``tests/golden_runs.py``),
and the simulator matches an independent, straightforward RK4 loop written here."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from golden_runs import GOLDEN_FILE, flatten, golden_runs

from puma_control import load_puma
from puma_control.controllers import ComputedTorque
from puma_control.report.setups import report_joint_trajectory
from puma_control.simulation import Simulator

SAME_NUMBERS_RTOL = 1e-12
"""Relative tolerance of "the same numbers": round-off only."""
SAME_NUMBERS_ATOL = 1e-12
"""Absolute floor for entries that are zero or nearly so."""
TASK_SPACE_RUNS = ("impedance_wall/", "parallel_wall/", "hybrid_wall/")
"""Runs whose arrays agree with the stored ones to round-off of each array's scale
(SAME_NUMBERS_ATOL times its largest magnitude; 7e-14 of it is the most seen), not entry by
entry: their controllers look their reference up in the table that prepare(times) samples in
one vectorised pass (round-off of the evaluated trajectory, tests/test_reference_samples.py),
and with the compiled step their laws are the compiled task-space laws, which factorise with
Eigen where the Python update calls LAPACK (tests/test_native_task_space*.py)."""


@pytest.fixture(scope="module", params=["compiled step where it applies", "Python step"])
def today(request):
    """Today's runs, with the compiled plant step (if installed) and with the Python step."""
    with pytest.MonkeyPatch.context() as patch:
        if request.param == "Python step":
            patch.setenv("PUMA_CONTROL_NATIVE", "0")
        return flatten(golden_runs())


def test_every_controller_reproduces_the_stored_runs(today):
    with np.load(GOLDEN_FILE, allow_pickle=False) as stored:
        assert sorted(today) == sorted(stored.files)
        for key in stored.files:
            atol = SAME_NUMBERS_ATOL
            if key.startswith(TASK_SPACE_RUNS) and stored[key].dtype.kind == "f":
                finite = stored[key][np.isfinite(stored[key])]
                atol *= max(1.0, float(np.abs(finite).max()) if finite.size else 1.0)
            np.testing.assert_allclose(today[key], stored[key], rtol=SAME_NUMBERS_RTOL, atol=atol, err_msg=key)


def test_computed_torque_run_equals_a_hand_written_rk4_loop():
    plant, model = load_puma("true"), load_puma("planar")
    reference = report_joint_trajectory()
    q0 = reference.evaluate(0.0).position + np.array([0.02, -0.01, 0.03])
    dt, steps, kp, kd = 1e-3, 200, 100.0, 20.0
    result = Simulator(plant, ComputedTorque(model, reference, kp=kp, kd=kd), dt=dt).run(steps * dt, q0=q0)

    plant_model, plant_data = plant.pinocchio_model, plant.pinocchio_model.createData()
    control_model, control_data = model.pinocchio_model, model.pinocchio_model.createData()
    ee = plant_model.getFrameId("ee")
    q, v = q0.copy(), np.zeros(3)
    for k in range(steps + 1):
        t = k * dt
        desired = reference.evaluate(t)
        u = desired.acceleration - kd * (v - desired.velocity) - kp * (q - desired.position)
        tau = pin.rnea(control_model, control_data, q, v, u)
        np.testing.assert_allclose(result.q[k], q, rtol=SAME_NUMBERS_RTOL, atol=SAME_NUMBERS_ATOL)
        np.testing.assert_allclose(result.tau[k], tau, rtol=SAME_NUMBERS_RTOL, atol=SAME_NUMBERS_ATOL)
        pin.framesForwardKinematics(plant_model, plant_data, q)
        np.testing.assert_allclose(result.ee_position[k], plant_data.oMf[ee].translation, atol=SAME_NUMBERS_ATOL)

        def rate(q_, v_, tau=tau):
            return v_, pin.aba(plant_model, plant_data, q_, v_, tau)

        dq1, dv1 = rate(q, v)
        dq2, dv2 = rate(q + 0.5 * dt * dq1, v + 0.5 * dt * dv1)
        dq3, dv3 = rate(q + 0.5 * dt * dq2, v + 0.5 * dt * dv2)
        dq4, dv4 = rate(q + dt * dq3, v + dt * dv3)
        q = q + dt / 6.0 * (dq1 + 2.0 * (dq2 + dq3) + dq4)
        v = v + dt / 6.0 * (dv1 + 2.0 * (dv2 + dv3) + dv4)
