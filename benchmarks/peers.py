"""The contenders of ``bench_peers.py``: one closed-loop computed-torque workload run by
puma-control, by a hand-written numpy + Pinocchio loop, by MuJoCo and by Drake.

Every contender simulates the same plant from the same URDF (the joints the workload locks
become fixed joints; meshes, collision shapes and joint damping are dropped, as Pinocchio
ignores them), with the same law ``tau = H u + C v + g``, ``u = a_d - kd (v - v_d) - kp (q - q_d)``
computed in Python at every 1 ms step and held over it (zero-order hold). Each returns the
joint positions of every step, shape (steps + 1, n), so the runs can be compared.
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from puma_control import load_example_robot, load_puma
from puma_control.controllers import ComputedTorque
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.setups import report_joint_trajectory
from puma_control.simulation import Simulator
from puma_control.trajectories import QuinticViaPoints

KP, KD, DT = 100.0, 20.0, 1e-3
"""The workload's gains [1/s^2], [1/s] and step [s]."""


@dataclass
class Workload:
    """One robot and its reference.

    Attributes:
        name: Case name.
        plant: The simulated model (also the controller's model).
        reference: Joint trajectory, in [rad].
        urdf: URDF text for the other engines: the plant's file with the locked joints fixed.
    """

    name: str
    plant: PinocchioModel
    reference: QuinticViaPoints
    urdf: str

    def sampled(self, steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference positions, velocities, accelerations at every step, (steps + 1, n) each."""
        point = self.reference.sample(np.arange(steps + 1) * DT)
        return point.position, point.velocity, point.acceleration


def _engine_urdf(path: str, fixed: set[str]) -> str:
    """The URDF at ``path`` with the joints ``fixed`` made fixed and without the visual,
    collision and joint-dynamics elements (which Pinocchio's dynamics ignore)."""
    root = ET.parse(path).getroot()
    for link in root.iter("link"):
        for child in [c for c in link if c.tag in ("visual", "collision")]:
            link.remove(child)
    for joint in root.iter("joint"):
        for child in [c for c in joint if c.tag in ("dynamics", "safety_controller")]:
            joint.remove(child)
        if joint.get("name") in fixed:
            joint.set("type", "fixed")
            for child in [c for c in joint if c.tag in ("limit", "axis")]:
                joint.remove(child)
    for transmission in list(root.iter("transmission")):
        root.remove(transmission)
    return ET.tostring(root, encoding="unicode")


def workloads() -> list[Workload]:
    """3-DOF PUMA (the report's arm and trajectory), 6-DOF PUMA and the 7-DOF Panda."""
    puma3 = load_puma("true")
    puma6 = load_puma("true", wrist="free")
    fingers = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    panda = load_example_robot("panda", locked_joints=fingers)
    arm = report_joint_trajectory()
    wrist = np.array([[0.0, 0.0, 0.0], [0.4, -0.3, 0.5], [-0.3, 0.4, -0.4], [0.2, 0.3, 0.6], [0.0, 0.0, 0.0]])
    six = QuinticViaPoints(arm.knot_times, np.hstack([arm.knot_positions, wrist]))
    ready = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    offsets = np.array([[0.0] * 7, [0.4, 0.3, -0.3, 0.4, 0.3, -0.3, 0.4], [-0.3, 0.5, 0.3, -0.3, -0.4, 0.3, -0.3]])
    seven = QuinticViaPoints(np.array([0.0, 2.5, 5.0, 7.5, 10.0]), ready + offsets[[0, 1, 2, 1, 0]])
    wrist_joints = {"joint4", "joint5", "joint6"}
    return [
        Workload("puma 3-DOF", puma3, arm, _engine_urdf(puma3.metadata["urdf"], wrist_joints)),
        Workload("puma 6-DOF", puma6, six, _engine_urdf(puma6.metadata["urdf"], set())),
        Workload("panda 7-DOF", panda, seven, _engine_urdf(panda.metadata["urdf"], set(fingers))),
    ]


class PythonComputedTorque(ComputedTorque):
    """The same law as a user's own Python controller: a subclass, so the simulator calls its
    ``update`` at every step instead of running the law compiled."""


def run_ours(work: Workload, steps: int, native: bool | None = None, python_law: bool = False) -> np.ndarray:
    """puma-control: ``Simulator.run`` with ``ComputedTorque`` (RK4, full logging). Where the
    extension is installed (``native=None``) the law and the plant step run compiled; with
    ``python_law`` the law's ``update`` runs in Python and only the plant step is compiled;
    ``native=False`` is all Python."""
    controller = (PythonComputedTorque if python_law else ComputedTorque)(work.plant, work.reference, kp=KP, kd=KD)
    simulator = Simulator(work.plant, controller, dt=DT, native=native)
    return simulator.run(steps * DT, q0=work.reference.evaluate(0.0).position).q


def run_floor(work: Workload, steps: int) -> np.ndarray:
    """The hand-written floor: pin.rnea for the law and four pin.aba per RK4 step, the
    reference sampled once up front, q, v and tau stored in preallocated arrays."""
    model = work.plant.pinocchio_model
    data = model.createData()
    q_d, v_d, a_d = work.sampled(steps)
    n = model.nv
    qs, vs, taus = np.empty((steps + 1, n)), np.empty((steps + 1, n)), np.empty((steps + 1, n))
    q, v = q_d[0].copy(), np.zeros(n)
    half, sixth, aba, rnea = 0.5 * DT, DT / 6.0, pin.aba, pin.rnea
    for k in range(steps + 1):
        qs[k], vs[k] = q, v
        tau = rnea(model, data, q, v, a_d[k] - KD * (v - v_d[k]) - KP * (q - q_d[k]))
        taus[k] = tau
        if k == steps:
            break
        a1 = aba(model, data, q, v, tau)
        v2 = v + half * a1
        a2 = aba(model, data, q + half * v, v2, tau)
        v3 = v + half * a2
        a3 = aba(model, data, q + half * v2, v3, tau)
        v4 = v + DT * a3
        a4 = aba(model, data, q + DT * v3, v4, tau)
        q, v = q + sixth * (v + 2.0 * (v2 + v3) + v4), v + sixth * (a1 + 2.0 * (a2 + a3) + a4)
    return qs


def mujoco_model(work: Workload, integrator: str):
    """MuJoCo model of the workload's URDF: step ``DT``, no contacts, no joint limits."""
    import mujoco

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "robot.urdf"
        path.write_text(work.urdf)
        model = mujoco.MjModel.from_xml_path(str(path))
    model.opt.timestep = DT
    model.opt.integrator = getattr(mujoco.mjtIntegrator, integrator)
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    model.jnt_limited[:] = 0
    if model.nv != work.plant.nv:
        raise RuntimeError(f"MuJoCo made {model.nv} joints of {work.name}, Pinocchio {work.plant.nv}")
    return model


def run_mujoco(work: Workload, steps: int, integrator: str = "mjINT_RK4") -> np.ndarray:
    """MuJoCo with the law in Python: ``mj_inverse`` for ``H u + C v + g``, applied as
    ``qfrc_applied`` over one ``mj_step``."""
    import mujoco

    model = mujoco_model(work, integrator)
    data = mujoco.MjData(model)
    q_d, v_d, a_d = work.sampled(steps)
    n = model.nv
    qs, vs, taus = np.empty((steps + 1, n)), np.empty((steps + 1, n)), np.empty((steps + 1, n))
    data.qpos[:] = q_d[0]
    inverse, step = mujoco.mj_inverse, mujoco.mj_step
    qpos, qvel, qacc, qfrc_inverse, qfrc_applied = data.qpos, data.qvel, data.qacc, data.qfrc_inverse, data.qfrc_applied
    for k in range(steps + 1):
        q, v = qpos.copy(), qvel.copy()
        qs[k], vs[k] = q, v
        qacc[:] = a_d[k] - KD * (v - v_d[k]) - KP * (q - q_d[k])
        inverse(model, data)
        qfrc_applied[:] = qfrc_inverse
        taus[k] = qfrc_inverse
        if k == steps:
            break
        step(model, data)
    return qs


def drake_available() -> bool:
    """Whether pydrake imports."""
    try:
        import pydrake.multibody.plant  # noqa: F401
    except ImportError:
        return False
    return True


def run_drake(work: Workload, steps: int) -> np.ndarray:
    """Drake: a continuous MultibodyPlant, fixed-step RK3 at ``DT``, the law in Python with
    ``CalcInverseDynamics`` (gravity through the force elements), the torque fixed on the
    applied-generalized-force port over each step."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import MultibodyForces
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator

    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(work.urdf, "urdf")
    root = ET.fromstring(work.urdf)
    children = {joint.find("child").get("link") for joint in root.iter("joint")}
    base = next(link.get("name") for link in root.iter("link") if link.get("name") not in children)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(base))
    plant.Finalize()
    simulator = Simulator(plant)
    context = simulator.get_mutable_context()
    integrator = ResetIntegratorFromFlags(simulator, "runge_kutta3", DT)
    integrator.set_fixed_step_mode(True)
    q_d, v_d, a_d = work.sampled(steps)
    n = plant.num_velocities()
    plant.SetPositions(context, q_d[0])
    port = plant.get_applied_generalized_force_input_port().FixValue(context, np.zeros(n))
    forces = MultibodyForces(plant)
    qs = np.empty((steps + 1, n))
    simulator.Initialize()
    for k in range(steps + 1):
        q, v = plant.GetPositions(context), plant.GetVelocities(context)
        qs[k] = q
        plant.CalcForceElementsContribution(context, forces)
        tau = plant.CalcInverseDynamics(context, a_d[k] - KD * (v - v_d[k]) - KP * (q - q_d[k]), forces)
        port.GetMutableData().get_mutable_value().SetFromVector(tau)
        if k == steps:
            break
        simulator.AdvanceTo((k + 1) * DT)
    return qs
