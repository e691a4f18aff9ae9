"""Fixed-step closed-loop simulation of a plant model, a controller and an environment.

Each integration step of ``dt`` integrates ``y = [q, v, environment state]`` with the joint
torque held (zero-order hold). Every ``control_period`` (an integer multiple of ``dt``) the
controller receives a :class:`Measurement` and returns the next torque. The plant's dynamics
are ``H q'' + C q' + g = tau + tau_friction + J^T f_ext`` with ``f_ext`` the wrench the
environment applies at the end-effector frame (world axes). What a run records besides its
rows (metadata, sensed measurements, the errors of a run that stopped) is in
:mod:`puma_control.simulation.run_record`.
"""

from __future__ import annotations

import math
import time
from collections import deque

import numpy as np

from puma_control.controllers.base import Controller, Measurement
from puma_control.environment.base import EndEffectorState, Environment, EnvironmentElement
from puma_control.environment.joint_limits import JointLimits
from puma_control.errors import InvalidInputError, JointLimitError, SimulationFailedError
from puma_control.model.configuration import integrate
from puma_control.model.protocol import RobotModel, frame_pose_and_jacobian, without_input_checks
from puma_control.simulation.control_step import control_torques
from puma_control.simulation.integrators import INTEGRATORS, JOINT_STEPPERS
from puma_control.simulation.native import simulator_twin
from puma_control.simulation.native_loop import run_native_loop
from puma_control.simulation.plant_effects import PlantEffects
from puma_control.simulation.progress import ProgressCallback, current_progress
from puma_control.simulation.recorder import Recorder
from puma_control.simulation.result import SimulationResult
from puma_control.simulation.run_checks import check_run_arguments
from puma_control.simulation.run_record import (
    diverged_error,
    failed_error,
    interrupted_error,
    partial_result,
    run_metadata,
    sensed_measurement,
)
from puma_control.validation import as_positive_scalar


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
        native: Use the compiled plant step where it applies (see
            :mod:`puma_control.simulation.native`): ``None`` (default) if installed, ``False``
            never (the Python step, the reference), ``True`` always (else an error).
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
        native: bool | None = None,
    ) -> None:
        if not (callable(getattr(controller, "update", None)) and callable(getattr(controller, "reset", None))):
            raise InvalidInputError(
                f"{type(controller).__name__} is not a controller: it has no reset(t0, m) and update(t, m); "
                "pass a controller of puma_control.controllers (or one with those methods)"
            )
        if integrator not in INTEGRATORS:
            raise InvalidInputError(f"integrator is {integrator!r}; use one of {sorted(INTEGRATORS)}")
        self.plant = plant
        self._plant = without_input_checks(plant)  # the loop feeds it only arrays it made and checked
        self.controller = controller
        self.dt = as_positive_scalar(dt, "dt")
        period = self.dt if control_period is None else as_positive_scalar(control_period, "control_period")
        ratio = period / self.dt
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise InvalidInputError(
                f"control_period ({period} s) must be a whole multiple of dt ({self.dt} s); pass a multiple of dt"
            )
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
        self._native = simulator_twin(self, native)
        self._chart_origin: np.ndarray | None = None
        self._at_step_start: tuple = (None, None, None, None)  # (y, J, f_ext, env rate) at t_k

    @property
    def uses_native_step(self) -> bool:
        """Whether :meth:`run` integrates with the compiled plant step."""
        return self._native is not None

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
        twist = jacobian.dot(v)
        return EndEffectorState(pose[:3, 3], twist[:3], pose[:3, :3], twist[3:]), jacobian

    def _joint_dynamics(self, coordinates: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint accelerations at the integrated coordinates under ``tau``, the joint friction
        and the end stops, no environment."""
        q = self._configuration(coordinates)
        friction = self.effects.friction
        if friction is not None:
            tau = tau + friction.torque(v)
        if self._stops is not None:
            tau = tau + self._stops.torque(q, v)
        return self._plant.forward_dynamics(q, v, tau)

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
            accel = self._plant.forward_dynamics(q, v, tau + jacobian.T.dot(wrench))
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
            InvalidInputError: Bad arguments, before anything runs (see
                :mod:`puma_control.simulation.run_checks`).
            SimulationDivergedError: NaN, inf or a joint speed above ``max_joint_speed``; its
                ``result`` holds every row computed before the failure.
            SimulationFailedError: The controller, the environment or the plant raised inside
                the loop; the original exception is its ``__cause__`` and its ``result`` holds
                every row recorded before.
            SimulationInterruptedError: Ctrl-C (``KeyboardInterrupt``, its ``__cause__``)
                during the run; a ``KeyboardInterrupt`` itself, whose ``result`` holds every
                row finished before, with status ``"interrupted"``.
        """
        plant, n = self.plant, self.plant.nv
        duration, q0, v0, t0, steps = check_run_arguments(plant, self.dt, duration, q0, v0, t0)
        limits = self.joint_limits
        if limits is not None:
            limits.check_start(q0)
            limits.reset()
        prepare = getattr(self.controller, "prepare", None)
        if callable(prepare):  # the control instants, as the loop computes them: t0 + k dt
            prepare(t0 + np.arange(0, steps + 1, self.control_steps) * self.dt)
        environment = self.environment if self.environment else None
        step = INTEGRATORS[self.integrator]
        joint_step = JOINT_STEPPERS[self.integrator](n, self.dt)
        noise = self.effects.noise
        rng = np.random.default_rng(noise.seed) if noise is not None else None
        recorder = Recorder(steps + 1, plant.nq, n, self.control_steps, t0, self.dt)
        delayed: deque[Measurement] = deque(maxlen=self.effects.control_delay + 1)
        # Continuous joints (nq != nv): integrate the tangent displacement theta from q0,
        # q = integrate(q0, theta), whose rate is exactly v (see model/configuration.py).
        self._chart_origin = q0 if plant.nq != n else None
        start = np.zeros(n) if self._chart_origin is not None else q0
        y = np.concatenate((start, v0, self.environment.initial_state()))
        coordinates, v = y[:n], y[n : 2 * n]
        speed_squared = self.max_joint_speed * self.max_joint_speed  # inf above 1e154, where ** 2 raises
        no_contact = np.zeros(3)
        started = time.perf_counter()
        progress = progress if progress is not None else current_progress()
        report_every = max(1, steps // 100) if progress is not None else steps + 1
        delay = self.effects.control_delay
        plain = self.effects.friction is None and self._stops is None and self._chart_origin is None
        joint_dynamics = self._plant.forward_dynamics if plain else self._joint_dynamics

        t = t0
        clock = [t0]
        try:
            if self._native is not None:
                recorder.q[0], recorder.v[0] = q0, v0
                run_native_loop(self, self._native, recorder, steps, t0, progress, clock)
            for k in range(steps + 1 if self._native is None else 0):
                t = t0 + k * self.dt
                q = self._configuration(coordinates)
                recorder.q[k] = q
                recorder.v[k] = v
                contact_force = no_contact
                if environment is not None:
                    ee, jacobian = self._end_effector(q, v)
                    wrench, contact, environment_rate = environment.evaluate(t, ee, y[2 * n :])
                    self._at_step_start = (y, jacobian, wrench, environment_rate)
                    contact_force = -contact[:3]
                    recorder.interaction(k, ee, wrench, contact_force, environment.log(t, ee, y[2 * n :]))
                if k % self.control_steps == 0:
                    if noise is None and environment is None:
                        measurement = Measurement(t, q.copy(), v.copy())
                    else:
                        force = contact_force if environment is not None else None
                        measurement = sensed_measurement(t, q, v, force, noise, rng)
                    if delay:
                        delayed.append(measurement)
                        measurement = delayed[0]
                    self._tau = control_torques(self, k, t, measurement, recorder)
                recorder.rows = k + 1
                if progress is not None and (k % report_every == 0 or k == steps):
                    progress(k * self.dt, duration)
                if k == steps:
                    break
                if environment is None:
                    coordinates, v = joint_step(joint_dynamics, coordinates, v, self._tau)
                    state_square = coordinates.dot(coordinates)
                else:
                    y = step(self._derivative, t, y, self.dt, n)
                    coordinates, v = y[:n], y[n : 2 * n]
                    state_square = y.dot(y)
                if not (v.dot(v) <= speed_squared and math.isfinite(state_square)):  # quick and conservative
                    state = y if environment is not None else np.concatenate((coordinates, v))
                    if not np.isfinite(state).all() or np.abs(v).max() > self.max_joint_speed:
                        raise diverged_error(
                            self,
                            f"simulation diverged at t = {t + self.dt:.6g} s: q = {coordinates}, v = {v} (non-finite "
                            f"or a joint speed above {self.max_joint_speed:g} rad/s); lower the gains or the step",
                            t + self.dt,
                            recorder,
                        )
                if limits is not None:
                    outside = limits.check(t + self.dt, self._configuration(coordinates))
                    if outside is not None and limits.mode == "error":
                        raise JointLimitError(
                            f"a joint left its position limits at {outside}; choose joint_limits='warn' or 'spring' "
                            "to go on, or keep the motion inside the limits",
                            time=t + self.dt,
                            result=partial_result(self, recorder, "left joint limits", t + self.dt),
                        )
        except SimulationFailedError:
            raise
        except Exception as exc:  # the controller, the environment or the plant raised
            raise failed_error(self, exc, t if self._native is None else clock[0], recorder) from exc
        except KeyboardInterrupt as exc:  # Ctrl-C: stop, keeping the rows finished before
            raise interrupted_error(self, t if self._native is None else clock[0], recorder) from exc
        wall_time = time.perf_counter() - started
        return recorder.result(run_metadata(self, "completed", wall_time), None if environment else self._plant)
