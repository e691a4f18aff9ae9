"""Parallel motion/force control: a motion loop whose reference is shifted by a force filter
(Siciliano et al. 2009, sec. 9.5.3; the source report's "Parallel Motion/Force Control").

Forces and signs (those of :mod:`~puma_control.controllers.task_space_base`): ``f`` is the
measured contact force and ``f_d`` the desired one, each the force the tool applies to the
environment (world axes, [N]), so the plant is ``Hp p'' + Cp p' + Gp = F - f``.

Control law (task ``p``: a frame origin, world axes, [m]; everything 3 x 3 and world axes):

    force filter        K_A p_f'' + K_V p_f' = f_d - f
    reference           p_r = p_d + p_f      (and its two derivatives)
    acceleration        u0  = p_r'' + Hm^-1 (D (p_r' - p') + K (p_r - p))
    torque              tau = J^T (Hp u0 + Cp p' + Gp + f).

Adding the measured ``f`` cancels the contact force, so (matched model) ``p'' = u0``: the
error ``e = p_r - p`` obeys ``Hm e'' + D e' + K e = 0`` and the end-effector follows ``p_r``.
The filter integrates the force error twice, once through its pole ``-K_V/K_A`` and once as a
pure integrator, so at rest ``p_f' = 0`` needs ``f = f_d`` exactly: zero steady-state force
error against any environment stiffness. Force has priority over motion: ``p_f`` grows until
the force is right, wherever that leaves the end-effector (with ``f_d = 0`` it leaves the
wall even if ``p_d`` lies inside it). Against a stiffness ``k_e`` (end-effector tracking
``p_r``) the force loop is ``K_A f'' + K_V f' + k_e f = k_e f_d``.

The report writes ``- f`` in the torque because its ``f`` is the force on the end-effector
(``f_ext = -f_contact``); with the sensor's sign it is ``+ f``, as in Siciliano's
``J^T h_e`` compensation.

Discrete time: the filter is advanced inside :meth:`ParallelForceMotion.update` by the time
elapsed since the previous update (the control period, as the simulator calls it), with the
exact zero-order-hold discretisation of the linear filter for the force error of the
previous update held over the interval. ``p_f''`` uses the current force error.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from puma_control.controllers.base import Measurement, elapsed, gain_matrix
from puma_control.controllers.task_space_base import (
    TASK_DIM,
    TaskSpaceBase,
    as_task_reference,
    force_reference,
    measured_contact_force,
)
from puma_control.controllers.task_space_compiled import parallel_force_law
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory
from puma_control.trajectories.profiles import ProfileLike


class ParallelForceMotion(TaskSpaceBase):
    """Parallel motion/force controller with a force-trajectory filter.

    Args:
        model: The controller's model of the robot (may differ from the plant).
        reference: Task-space position trajectory ``p_d(t)``, world axes, in [m].
        desired_force: ``f_d(t)``, the contact force the tool should apply, in [N]: a scalar
            (number, scalar profile, callable) along ``force_direction``, or a (3,) force in
            world axes (see :func:`~puma_control.controllers.task_space_base.force_reference`).
        inertia: Apparent inertia Hm of the motion loop, in [kg] (scalar, (3,) or SPD 3x3).
        damping: D, in [N s/m].
        stiffness: K, in [N/m].
        filter_inertia: K_A of the force filter, in [N s^2/m].
        filter_damping: K_V of the force filter, in [N s/m].
        force_direction: World-axes direction the tool pushes for a scalar ``desired_force``
            (into the wall: minus its outward normal).
        frame: Task frame (default: the model's end-effector frame).
        singular_threshold: Smallest singular value of J [m/rad] below which the task-space
            inverse is damped (reported as telemetry ``singular``).
        singular_damping: Dimensionless damping factor at the singularity.

    Raises:
        GainError: A gain of the wrong shape, not symmetric or not positive definite.
        InvalidInputError: A bad reference or force profile; at ``reset``, no force sensor.

    Telemetry (world axes): ``p_desired`` p_d [m], ``p_reference`` p_r [m], ``p_error``
    ``p - p_r`` [m], ``force_desired`` f_d [N], ``force_measured`` f [N], ``force_error``
    ``f_d - f`` [N], ``filter_position`` p_f [m], ``filter_velocity`` p_f' [m/s],
    ``filter_acceleration`` p_f'' [m/s^2], ``singular``, ``min_singular_value`` [m/rad].
    """

    _compiled_builder = staticmethod(parallel_force_law)  # compiled_law(): the law of native/task_space_laws.hpp

    def __init__(
        self,
        model: RobotModel,
        reference: Trajectory,
        desired_force: ProfileLike,
        *,
        inertia: object,
        damping: object,
        stiffness: object,
        filter_inertia: object,
        filter_damping: object,
        force_direction: object = None,
        frame: str | None = None,
        singular_threshold: float = 1e-2,
        singular_damping: float = 0.1,
    ) -> None:
        super().__init__(model, frame, singular_threshold, singular_damping)
        self.reference = as_task_reference(reference)
        self.desired_force = force_reference(desired_force, force_direction)
        self.inertia = gain_matrix(inertia, TASK_DIM, "inertia")
        self.damping = gain_matrix(damping, TASK_DIM, "damping")
        self.stiffness = gain_matrix(stiffness, TASK_DIM, "stiffness")
        self.filter_inertia = gain_matrix(filter_inertia, TASK_DIM, "filter_inertia")
        self.filter_damping = gain_matrix(filter_damping, TASK_DIM, "filter_damping")
        # u0 = p_r'' + Hm^-1 D (p_r' - p') + Hm^-1 K (p_r - p)
        self._hm_inv_d = np.linalg.solve(self.inertia, self.damping)
        self._hm_inv_k = np.linalg.solve(self.inertia, self.stiffness)
        self._ka_inv = np.linalg.inv(self.filter_inertia)
        self._ka_inv_kv = self._ka_inv @ self.filter_damping
        self._discrete_dt = np.nan
        self._phi = self._gamma = np.empty(0)
        self._clear(0.0)

    def _clear(self, t0: float) -> None:
        n = TASK_DIM
        self._t_last = float(t0)
        self._filter = np.zeros(2 * n)  # [p_f; p_f']
        self._filter_acceleration = np.zeros(n)
        self._held_error = np.zeros(n)
        nan = np.full(n, np.nan)
        self._p_desired = self._p_reference = self._p_error = nan
        self._f_desired = self._f_measured = self._f_error = nan

    def _discretise(self, dt: float) -> None:
        """Exact zero-order-hold discretisation of ``x' = A x + B e``, ``x = [p_f; p_f']``."""
        n = TASK_DIM
        block = np.zeros((3 * n, 3 * n))
        block[:n, n : 2 * n] = np.eye(n)
        block[n : 2 * n, n : 2 * n] = -self._ka_inv_kv
        block[n : 2 * n, 2 * n :] = self._ka_inv
        exponential = expm(block * dt)
        self._phi = exponential[: 2 * n, : 2 * n]
        self._gamma = exponential[: 2 * n, 2 * n :]
        self._discrete_dt = dt

    def _discretised_for(self, dt: float) -> None:
        """Discretise for the step ``dt`` [s] unless the held discretisation is for it (round-off
        aside); the first step always discretises."""
        if not abs(dt - self._discrete_dt) <= 1e-9 * dt:
            self._discretise(dt)

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Zero the force filter at ``t0`` [s] (``p_r = p_d``); check the force sensor."""
        measured_contact_force(measurement, type(self).__name__)
        self._clear(t0)

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Advance the filter to ``t`` [s] and return ``J^T (Hp u0 + Cp p' + Gp + f)``, in
        [N m], shape (nv,)."""
        force = measured_contact_force(measurement, "ParallelForceMotion")
        dt = elapsed(self._t_last, t)
        if dt > 0.0:
            self._discretised_for(dt)
            self._filter = self._phi.dot(self._filter) + self._gamma.dot(self._held_error)
            self._t_last = float(t)
        f_desired = self._desired_force_at(t)
        f_error = f_desired - force
        n = TASK_DIM
        p_f, v_f = self._filter[:n], self._filter[n:]
        a_f = self._ka_inv.dot(f_error) - self._ka_inv_kv.dot(v_f)
        desired = self._reference_at(t)
        p_r = desired.position + p_f
        v_r = desired.velocity + v_f
        a_r = desired.acceleration + a_f

        state = self._task_state(measurement.q, measurement.v)
        ts = state.dynamics
        p_error = state.position - p_r
        u0 = a_r + self._hm_inv_d.dot(v_r - state.velocity) - self._hm_inv_k.dot(p_error)
        task_force = ts.inertia.dot(u0) + ts.coriolis_force + ts.gravity_force + force

        self._held_error = f_error
        self._filter_acceleration = a_f
        self._p_desired, self._p_reference, self._p_error = desired.position, p_r, p_error
        self._f_desired, self._f_measured, self._f_error = f_desired, force, f_error
        return ts.jacobian.T.dot(task_force)

    @property
    def filter_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(p_f, p_f', p_f'')`` at the last update, world axes, in [m], [m/s], [m/s^2]."""
        n = TASK_DIM
        return self._filter[:n].copy(), self._filter[n:].copy(), self._filter_acceleration.copy()

    def telemetry(self) -> dict[str, object]:
        """See the class docstring for the keys."""
        n = TASK_DIM
        return {
            "p_desired": self._p_desired,
            "p_reference": self._p_reference,
            "p_error": self._p_error,
            "force_desired": self._f_desired,
            "force_measured": self._f_measured,
            "force_error": self._f_error,
            "filter_position": self._filter[:n],
            "filter_velocity": self._filter[n:],
            "filter_acceleration": self._filter_acceleration,
            **self._singularity_telemetry(),
        }

    def describe(self) -> dict[str, object]:
        return self._describe(
            "ParallelForceMotion",
            inertia=self.inertia,
            damping=self.damping,
            stiffness=self.stiffness,
            filter_inertia=self.filter_inertia,
            filter_damping=self.filter_damping,
        )
