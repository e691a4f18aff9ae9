"""Preallocated arrays for the rows of one run, filled by :class:`~puma_control.simulation.Simulator`.

What changes only at control instants (the torques and the controller's telemetry) is written
once per control period and held over the rows in between after the run; the end-effector
quantities of a run without environment are computed after the run from the recorded
states, in one pass over the rows (:func:`frame_positions_and_velocities`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from puma_control.model.protocol import RobotModel, frame_pose_and_jacobian
from puma_control.simulation.result import SimulationResult


def frame_positions_and_velocities(
    model: RobotModel, q: np.ndarray, v: np.ndarray, frame: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Origin and linear velocity of ``frame`` at many states, world axes.

    Uses the model's own ``frame_positions_and_velocities`` where it offers one (an optional
    method of :class:`~puma_control.model.protocol.RobotModel`), else one
    :func:`~puma_control.model.protocol.frame_pose_and_jacobian` per row.

    Args:
        model: The robot model.
        q: Joint positions, in [rad], shape (N, nq).
        v: Joint velocities, in [rad/s], shape (N, nv).
        frame: Frame name (default: the model's end-effector frame).

    Returns:
        Positions in [m] and linear velocities in [m/s], each of shape (N, 3).
    """
    fused = getattr(model, "frame_positions_and_velocities", None)
    if fused is not None:
        return fused(q, v, frame)
    positions, velocities = np.empty((len(q), 3)), np.empty((len(q), 3))
    for k, (qk, vk) in enumerate(zip(q, v, strict=True)):
        pose, jacobian = frame_pose_and_jacobian(model, qk, frame)
        positions[k] = pose[:3, 3]
        velocities[k] = jacobian[:3] @ vk
    return positions, velocities


class Recorder:
    """The rows of one run, preallocated.

    Args:
        rows: Number of rows (integration steps + 1).
        nq: Size of q.
        nv: Size of v.
        control_steps: Integration steps per control period.
        t0: Time of row 0, in [s].
        dt: Time between rows, in [s].
    """

    def __init__(self, rows: int, nq: int, nv: int, control_steps: int, t0: float, dt: float) -> None:
        self.rows = 0
        self.control_steps = control_steps
        self.t = t0 + np.arange(rows) * dt  # what the loop computes as t0 + k * dt
        self.q = np.empty((rows, nq))
        self.v = np.empty((rows, nv))
        self.tau = np.empty((rows, nv))
        self.tau_command = np.empty((rows, nv))
        self.ee_position = np.empty((rows, 3))
        self.ee_velocity = np.empty((rows, 3))
        self.external_wrench = np.zeros((rows, 6))
        self.contact_force = np.zeros((rows, 3))
        self.ee_rows = 0  # leading rows whose end-effector columns are already filled
        self.command_is_applied = False  # True: tau_command is not written, it equals tau
        self.control_step: Any = None  # the run's ControlStep (simulation.control_step)
        self.telemetry: dict[str, np.ndarray] = {}
        self.environment: dict[str, np.ndarray] = {}

    @staticmethod
    def _store(table: dict[str, np.ndarray], k: int, values: dict, capacity: int) -> None:
        for key, value in values.items():
            column = table.get(key)
            if column is None:
                column = table[key] = np.full((capacity, *np.shape(value)), np.nan)
            column[k] = value

    def telemetry_column(self, key: str, value: Any) -> np.ndarray:
        """The telemetry column ``key``, created (NaN, one row per row of the run, each of
        ``value``'s shape) if it is new.

        Args:
            key: The signal's name.
            value: One sample of the signal (its shape is the column's row shape).
        """
        column = self.telemetry.get(key)
        if column is None:
            column = self.telemetry[key] = np.full((self.t.shape[0], *np.shape(value)), np.nan)
        return column

    def control(self, k: int, tau: np.ndarray, tau_command: np.ndarray, telemetry: dict) -> None:
        """Row ``k`` is a control instant: the torques and telemetry held until the next one.

        Args:
            k: Row index.
            tau: Applied torque, in [N m], shape (nv,).
            tau_command: Commanded torque, in [N m], shape (nv,).
            telemetry: The controller's signals after this update.
        """
        self.tau[k] = tau
        self.tau_command[k] = tau_command
        self._store(self.telemetry, k, telemetry, self.t.shape[0])

    def interaction(self, k: int, ee, wrench: np.ndarray, contact_force: np.ndarray, environment: dict) -> None:
        """The end-effector state and the environment's wrench and signals at row ``k``.

        Args:
            k: Row index.
            ee: :class:`~puma_control.environment.base.EndEffectorState` at row ``k``.
            wrench: ``f_ext`` on the end-effector, world axes, shape (6,).
            contact_force: The force sensor's reading, world axes, in [N], shape (3,).
            environment: The environment's signals at row ``k``.
        """
        self.ee_position[k] = ee.position
        self.ee_velocity[k] = ee.velocity
        self.external_wrench[k] = wrench
        self.contact_force[k] = contact_force
        self._store(self.environment, k, environment, self.t.shape[0])

    def result(self, metadata: dict[str, Any], plant: RobotModel | None) -> SimulationResult:
        """The first :attr:`rows` rows as a result; with ``plant``, the end-effector columns
        are computed from the recorded states first.

        Args:
            metadata: The result's metadata.
            plant: The model whose end-effector frame to log after the run, or None if the
                rows already hold it (a run with an environment).
        """
        n = self.rows
        held = (np.arange(n) // self.control_steps) * self.control_steps
        if plant is not None and n > self.ee_rows:
            self.ee_position[:n], self.ee_velocity[:n] = frame_positions_and_velocities(plant, self.q[:n], self.v[:n])
        return SimulationResult(
            t=self.t[:n].copy(),
            q=self.q[:n].copy(),
            v=self.v[:n].copy(),
            tau=self.tau[held],
            tau_command=(self.tau if self.command_is_applied else self.tau_command)[held],
            ee_position=self.ee_position[:n].copy(),
            ee_velocity=self.ee_velocity[:n].copy(),
            external_wrench=self.external_wrench[:n].copy(),
            contact_force=self.contact_force[:n].copy(),
            telemetry={key: column[held] for key, column in self.telemetry.items()},
            environment={key: column[:n].copy() for key, column in self.environment.items()},
            metadata=metadata,
        )
