"""Fixed-step closed-loop simulation of a plant model, a controller and an environment.

Each integration step of ``dt`` integrates ``y = [q, v, environment state]`` with the joint
torque held (zero-order hold). Every ``control_period`` (an integer multiple of ``dt``) the
controller receives a :class:`Measurement` and returns the next torque. The plant's dynamics
are ``H q'' + C q' + g = tau + tau_friction + J^T f_ext`` with ``f_ext`` the wrench the
environment applies at the end-effector frame (world axes).
"""

from __future__ import annotations

import time
from collections import deque
from typing import Any

import numpy as np

from puma_control.controllers.base import Controller, Measurement
from puma_control.environment.base import EndEffectorState, Environment, EnvironmentElement
from puma_control.environment.joint_limits import JointLimits
from puma_control.environment.penalty import SurfaceProperties
from puma_control.errors import InvalidInputError, JointLimitError, SimulationDivergedError
from puma_control.model.configuration import integrate
from puma_control.model.protocol import RobotModel, frame_pose_and_jacobian, without_input_checks
from puma_control.simulation.integrators import INTEGRATORS
from puma_control.simulation.plant_effects import PlantEffects
from puma_control.simulation.progress import ProgressCallback, current_progress
from puma_control.simulation.result import SimulationResult
from puma_control.validation import as_positive_scalar, as_vector


class Simulator:
    """Closed-loop simulator.

    Args:
        plant: The simulated robot (may differ from the controller's model).
        controller: Any object with ``reset`` and ``update`` (see
            :mod:`puma_control.controllers.base`).
        dt: Integration step, in [s].
        control_period: Controller period, in [s], an integer multiple of ``dt``
            (default ``dt``).
        integrator: ``"rk4"`` (default) or ``"semi_implicit_euler"``.
        environment: An :class:`Environment`, or a list of environment elements.
        effects: Plant imperfections (friction, torque limits, noise, delay); default none.
        max_joint_speed: Joint speed, in [rad/s], above which the run counts as diverged.
        joint_limits: What leaving the plant's position limits does: ``"warn"`` (default:
            recorded in ``metadata["joint_limits"]``), ``"error"``, ``"spring"`` (end stops),
            a :class:`JointLimits`, or ``None`` (not checked). A start outside the limits is an
            error unless the :class:`JointLimits` allows it.
    """

    def __init__(
        self,
        plant: RobotModel,
        controller: Controller,
        *,
        dt: float = 1e-3,
        control_period: float | None = None,
        integrator: str = "rk4",
        environment: Environment | list[EnvironmentElement] | None = None,
        effects: PlantEffects | None = None,
        max_joint_speed: float = 1e3,
        joint_limits: JointLimits | str | None = "warn",
    ) -> None:
        if not (callable(getattr(controller, "update", None)) and callable(getattr(controller, "reset", None))):
            raise InvalidInputError(
                f"{type(controller).__name__} is not a controller: it needs reset(t0, m) and update(t, m)"
            )
        if integrator not in INTEGRATORS:
            raise InvalidInputError(f"integrator must be one of {sorted(INTEGRATORS)}, got {integrator!r}")
        self.plant = plant
        self._plant = without_input_checks(plant)  # the loop feeds it only arrays it made and checked
        self.controller = controller
        self.dt = as_positive_scalar(dt, "dt")
        period = self.dt if control_period is None else as_positive_scalar(control_period, "control_period")
        ratio = period / self.dt
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise InvalidInputError(f"control_period ({period} s) must be a whole multiple of dt ({self.dt} s)")
        self.control_steps = int(round(ratio))
        self.integrator = integrator
        self.environment = environment if isinstance(environment, Environment) else Environment(environment or ())
        self.effects = (effects or PlantEffects()).checked(plant.nv)
        self.max_joint_speed = as_positive_scalar(max_joint_speed, "max_joint_speed")
        self.joint_limits = JointLimits(plant, joint_limits) if isinstance(joint_limits, str) else joint_limits
        self._stops = (
            self.joint_limits if self.joint_limits is not None and self.joint_limits.mode == "spring" else None
        )
        self._tau = np.zeros(plant.nv)
        self._chart_origin: np.ndarray | None = None
        self._at_step_start: tuple = (None, None, None, None)  # (y, J, f_ext, env rate) at t_k

    @property
    def control_period(self) -> float:
        """Controller period, in [s]."""
        return self.control_steps * self.dt

    # --------------------------------------------------------------------------- dynamics

    def _configuration(self, coordinates: np.ndarray) -> np.ndarray:
        """q (nq,) from the integrated coordinates: q itself, or integrate(q0, theta)."""
        if self._chart_origin is None:
            return coordinates
        return integrate(self._plant, self._chart_origin, coordinates)

    def _end_effector(self, q: np.ndarray, v: np.ndarray) -> tuple[EndEffectorState, np.ndarray]:
        pose, jacobian = frame_pose_and_jacobian(self._plant, q)
        twist = jacobian @ v
        return EndEffectorState(pose[:3, 3], twist[:3], pose[:3, :3], twist[3:]), jacobian

    def _derivative(self, t: float, y: np.ndarray) -> np.ndarray:
        n = self.plant.nv
        q, v = self._configuration(y[:n]), y[n : 2 * n]
        tau = self._tau
        friction = self.effects.friction
        if friction is not None:
            tau = tau + friction.torque(v)
        if self._stops is not None:
            tau = tau + self._stops.torque(q, v)
        if self.environment:
            cached_y, jacobian, wrench, environment_rate = self._at_step_start
            if y is not cached_y:  # the first stage of a step reuses what the logging computed
                ee, jacobian = self._end_effector(q, v)
                wrench, _, environment_rate = self.environment.evaluate(t, ee, y[2 * n :])
            accel = self._plant.forward_dynamics(q, v, tau + jacobian.T @ wrench)
            return np.concatenate((v, accel, environment_rate))
        return np.concatenate((v, self._plant.forward_dynamics(q, v, tau)))

    # --------------------------------------------------------------------------- running

    def run(
        self,
        duration: float,
        q0: np.ndarray,
        v0: np.ndarray | None = None,
        t0: float = 0.0,
        progress: ProgressCallback | None = None,
    ) -> SimulationResult:
        """Simulate from ``(q0, v0)`` at ``t0`` for ``duration`` seconds.

        Args:
            duration: Simulated time, in [s].
            q0: Initial joint positions, in [rad], shape (nq,).
            v0: Initial joint velocities, in [rad/s], shape (nv,) (default zero).
            t0: Initial time, in [s].
            progress: Called as ``progress(done, duration)`` (simulated seconds) about 100
                times along the run (default: the callback of
                :func:`~puma_control.simulation.progress.reporting_progress`, if any).

        Returns:
            The recorded :class:`SimulationResult` (``duration / dt + 1`` rows).

        Raises:
            SimulationDivergedError: NaN, inf or a joint speed above ``max_joint_speed``; its
                ``result`` holds every row computed before the failure.
        """
        plant, n = self.plant, self.plant.nv
        duration = as_positive_scalar(duration, "duration")
        q0 = as_vector(q0, plant.nq, "q0")
        v0 = np.zeros(n) if v0 is None else as_vector(v0, n, "v0")
        limits = self.joint_limits
        if limits is not None:
            limits.check_start(q0)
            limits.reset()
        steps = int(round(duration / self.dt))
        step = INTEGRATORS[self.integrator]
        noise = self.effects.noise
        rng = np.random.default_rng(noise.seed) if noise is not None else None
        recorder = _Recorder(steps + 1, plant.nq, n)
        delayed: deque[Measurement] = deque(maxlen=self.effects.control_delay + 1)
        # Continuous joints (nq != nv): integrate the tangent displacement theta from q0,
        # q = integrate(q0, theta), whose rate is exactly v (see model/configuration.py).
        self._chart_origin = q0 if plant.nq != n else None
        start = np.zeros(n) if self._chart_origin is not None else q0
        y = np.concatenate((start, v0, self.environment.initial_state()))
        limit = self.effects.torque_limit
        telemetry = getattr(self.controller, "telemetry", None)
        started = time.perf_counter()
        tau_command = np.zeros(n)
        progress = progress if progress is not None else current_progress()
        report_every = max(1, steps // 100) if progress is not None else steps + 1

        for k in range(steps + 1):
            t = t0 + k * self.dt
            q, v = self._configuration(y[:n]), y[n : 2 * n]
            ee, jacobian = self._end_effector(q, v)
            if self.environment:
                wrench, contact, environment_rate = self.environment.evaluate(t, ee, y[2 * n :])
                self._at_step_start = (y, jacobian, wrench, environment_rate)
                environment_log = self.environment.log(t, ee, y[2 * n :])
            else:
                wrench = contact = np.zeros(6)
                environment_log = {}
            if k % self.control_steps == 0:
                measurement = self._measure(t, q, v, -contact[:3], rng)
                delayed.append(measurement)
                seen = delayed[0]
                if k == 0:
                    self.controller.reset(t, seen)
                tau_command = np.asarray(self.controller.update(t, seen), dtype=np.float64)
                if tau_command.shape != (n,):
                    raise InvalidInputError(
                        f"{type(self.controller).__name__}.update returned shape {tau_command.shape}, expected ({n},)"
                    )
                if not np.isfinite(tau_command).all():
                    raise self._diverged(
                        f"the controller returned a non-finite torque {tau_command} at t = {t:.6g} s", t, recorder
                    )
                self._tau = tau_command if limit is None else np.clip(tau_command, -limit, limit)
                telemetry_now = telemetry() if telemetry is not None else {}
            recorder.record(
                k, t, q, v, self._tau, tau_command, ee, wrench, -contact[:3], telemetry_now, environment_log
            )
            if progress is not None and (k % report_every == 0 or k == steps):
                progress(k * self.dt, duration)
            if k == steps:
                break
            y = step(self._derivative, t, y, self.dt, n)
            if not np.isfinite(y).all() or np.abs(y[n : 2 * n]).max() > self.max_joint_speed:
                raise self._diverged(
                    f"simulation diverged at t = {t + self.dt:.6g} s: q = {y[:n]}, v = {y[n : 2 * n]} "
                    f"(non-finite or a joint speed above {self.max_joint_speed:g} rad/s); lower the gains or the step",
                    t + self.dt,
                    recorder,
                )
            if limits is not None:
                outside = limits.check(t + self.dt, self._configuration(y[:n]))
                if outside is not None and limits.mode == "error":
                    raise JointLimitError(
                        f"a joint left its position limits at {outside}; choose joint_limits='warn' or 'spring' "
                        "to go on, or keep the motion inside the limits",
                        time=t + self.dt,
                        result=recorder.result(self._metadata("left joint limits", float("nan"), t + self.dt)),
                    )
        wall_time = time.perf_counter() - started
        return recorder.result(self._metadata("completed", wall_time))

    def _measure(self, t: float, q: np.ndarray, v: np.ndarray, contact_force: np.ndarray, rng) -> Measurement:
        noise = self.effects.noise
        force = contact_force.copy() if self.environment else None
        q, v = q.copy(), v.copy()
        if noise is not None:
            q = q + rng.normal(0.0, 1.0, q.shape) * noise.q_std
            v = v + rng.normal(0.0, 1.0, v.shape) * noise.v_std
            if force is not None:
                force = force + rng.normal(0.0, noise.force_std, 3)
        return Measurement(t=t, q=q, v=v, contact_force=force)

    def _diverged(self, message: str, t: float, recorder: _Recorder) -> SimulationDivergedError:
        return SimulationDivergedError(
            message, time=t, result=recorder.result(self._metadata("diverged", float("nan"), t))
        )

    def _metadata(self, status: str, wall_time: float, failed_at: float | None = None) -> dict[str, Any]:
        import pinocchio

        from puma_control import __version__

        describe = getattr(self.controller, "describe", None)
        return {
            "status": status,
            "failed_at": failed_at,
            "wall_time": wall_time,
            "dt": self.dt,
            "control_period": self.control_period,
            "integrator": self.integrator,
            "plant": {
                "name": self.plant.name,
                "ee_frame": getattr(self.plant, "ee_frame", None),
                **getattr(self.plant, "metadata", {}),
            },
            "controller": describe() if describe is not None else {"controller": type(self.controller).__name__},
            "environment": [type(e).__name__ + ":" + e.name for e in self.environment.elements],
            "walls": [
                {"name": e.name, "point": e.point.tolist(), "normal": e.normal.tolist()}
                for e in self.environment.elements
                if isinstance(e, SurfaceProperties)
            ],
            "effects": self.effects.as_dict(),
            "joint_limits": self.joint_limits.summary() if self.joint_limits is not None else None,
            "versions": {"puma_control": __version__, "pinocchio": pinocchio.__version__, "numpy": np.__version__},
        }


class _Recorder:
    """Preallocated arrays for the rows of one run."""

    def __init__(self, rows: int, nq: int, nv: int) -> None:
        self.rows = 0
        self.t = np.empty(rows)
        self.q = np.empty((rows, nq))
        self.v = np.empty((rows, nv))
        self.tau = np.empty((rows, nv))
        self.tau_command = np.empty((rows, nv))
        self.ee_position = np.empty((rows, 3))
        self.ee_velocity = np.empty((rows, 3))
        self.external_wrench = np.empty((rows, 6))
        self.contact_force = np.empty((rows, 3))
        self.telemetry: dict[str, np.ndarray] = {}
        self.environment: dict[str, np.ndarray] = {}

    @staticmethod
    def _store(table: dict[str, np.ndarray], k: int, values: dict, capacity: int) -> None:
        for key, value in values.items():
            if key not in table:
                table[key] = np.full((capacity, *np.shape(value)), np.nan)
            table[key][k] = value

    def record(self, k, t, q, v, tau, tau_command, ee, wrench, contact_force, telemetry, environment) -> None:
        self.t[k] = t
        self.q[k] = q
        self.v[k] = v
        self.tau[k] = tau
        self.tau_command[k] = tau_command
        self.ee_position[k] = ee.position
        self.ee_velocity[k] = ee.velocity
        self.external_wrench[k] = wrench
        self.contact_force[k] = contact_force
        capacity = self.t.shape[0]
        self._store(self.telemetry, k, telemetry, capacity)
        self._store(self.environment, k, environment, capacity)
        self.rows = k + 1

    def result(self, metadata: dict[str, Any]) -> SimulationResult:
        n = self.rows
        return SimulationResult(
            t=self.t[:n].copy(),
            q=self.q[:n].copy(),
            v=self.v[:n].copy(),
            tau=self.tau[:n].copy(),
            tau_command=self.tau_command[:n].copy(),
            ee_position=self.ee_position[:n].copy(),
            ee_velocity=self.ee_velocity[:n].copy(),
            external_wrench=self.external_wrench[:n].copy(),
            contact_force=self.contact_force[:n].copy(),
            telemetry={k: v[:n].copy() for k, v in self.telemetry.items()},
            environment={k: v[:n].copy() for k, v in self.environment.items()},
            metadata=metadata,
        )
