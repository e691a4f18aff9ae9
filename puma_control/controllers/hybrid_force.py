"""Hybrid motion/force control: motion control along some directions of a constraint frame,
force control along the others (the source report's "Hybrid Motion/Force Control";
Siciliano et al. 2009, sec. 9.7).

Constraint frame and selection. ``R`` is the rotation constraint frame -> world (its columns
are the constraint axes in world axes); ``S_p`` and ``S_f`` are diagonal 0/1 matrices that pick
the motion- and force-controlled axes of that frame. In world axes the projectors are

    Omega_p = R S_p R^T,      Omega_f = R S_f R^T.

The report's wall: ``S_p = diag(1, 1, 0)``, ``S_f = diag(0, 0, 1)``,
``R = [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]``, so ``Omega_p = diag(0, 1, 1)`` and
``Omega_f = diag(1, 0, 0)``: force along world x (the wall's normal), motion along y and z.

Forces and signs (those of :mod:`~puma_control.controllers.task_space_base`): ``f`` is the
measured contact force and ``f_d`` the desired one, each the force the tool applies to the
environment (world axes, [N]), so the plant is ``Hp p'' + Cp p' + Gp = F - f``.

Control law (task ``p``: a frame origin, world axes, [m]):

    u_p = p_r'' + K_d (p_r' - p') + K_p (p_r - p)                    [m/s^2]
    u_f = f_d + K_f (f_d - f) - K_df p' (+ K_i int (f_d - f) dt)      [N]
    tau = J^T (Hp Omega_p u_p + Cp p' + Gp + Omega_f u_f)             in contact,
    tau = J^T (Hp u_p + Cp p' + Gp)                                   out of contact.

Sign check, along the force direction ``d`` (unit, into the wall): the robot applies
``u_f . d`` and the wall pushes back with ``f . d``. At rest ``u_f = f``, i.e.
``f_d + K_f (f_d - f) = f``, so ``f = f_d``: the measured contact force equals the desired
one. ``f_d`` is the feedforward that balances the wall's reaction, which this law (unlike the
parallel one) does not cancel; ``K_f (f_d - f)`` pushes harder when the tool presses too
little. Read with the report's own sign for ``f`` (the force on the end-effector,
``-f_contact``), ``K_f (f_d - f)`` would become ``K_f (f_d + f_contact)``: positive feedback
on the contact force, which cannot balance. With the sensor's sign it is the stabilising
feedback written here. In contact, along ``d`` the loop is a mass on the contact stiffness
``k_e``, stiffened ``(1 + K_f)`` times by the force feedback:
``m p'' + K_df p' + (1 + K_f) k_e p = (1 + K_f) f_d + ...``, lightly damped without
``K_df`` (the report's Fig. 35 oscillation); ``-K_df p'`` is the damping (Figs. 36-37).

``u_f`` is a force, added without ``Hp``: with matched models
``p'' = Omega_p u_p + Hp^-1 (Omega_f u_f - f)``, so wherever ``Hp^-1`` couples the force
direction with a motion direction (its off-diagonal terms) the force loop accelerates the
motion-controlled axes too, and the motion loop fights back: the out-of-phase force and
position errors of the report's Fig. 36. (Siciliano's formulation multiplies the force loop's
acceleration by ``Hp`` instead, which decouples the two.) At rest the law has no steady-state
error when the model's static terms (``Gp``) are right; an unknown static load on a motion
axis does leak into the force balance through ``Hp`` and leaves one, which the optional
integral term ``K_i`` removes.

Contact switch: force control engages once the measured force in the force subspace,
``|Omega_f f|``, reaches ``engage_force`` and releases when it falls below
``release_force < engage_force`` (hysteresis, so that noise or a short bounce at the
threshold does not chatter). Out of contact every axis is motion-controlled; the integral
holds its value.

Discrete time: the integral advances inside :meth:`HybridForceMotion.update` by the time
elapsed since the previous update, with the force error of that update held (zero-order hold).
"""

from __future__ import annotations

import math

import numpy as np

from puma_control.controllers.base import Measurement, elapsed, gain_matrix
from puma_control.controllers.task_space_base import (
    TASK_DIM,
    TaskSpaceBase,
    as_task_reference,
    force_reference,
    measured_contact_force,
)
from puma_control.controllers.task_space_compiled import hybrid_force_law
from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory
from puma_control.trajectories.profiles import ProfileLike
from puma_control.validation import as_matrix, as_positive_scalar


def selection_projectors(
    rotation: object, position_selection: object, force_selection: object
) -> tuple[np.ndarray, np.ndarray]:
    """World-axes projectors ``Omega_p = R S_p R^T`` and ``Omega_f = R S_f R^T``.

    Args:
        rotation: ``R``, constraint frame -> world, a proper rotation (3, 3).
        position_selection: ``S_p``, diagonal with 0/1 entries: a vector (3,) or a (3, 3)
            diagonal matrix, in constraint-frame axes.
        force_selection: ``S_f``, the same; no axis may be selected by both.

    Raises:
        InvalidInputError: ``R`` not orthonormal with determinant +1, a selection that is not
            diagonal 0/1, or an axis selected for both motion and force.
    """
    r = as_matrix(rotation, (3, 3), "rotation")
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-9) or np.linalg.det(r) < 0:
        raise InvalidInputError(
            f"rotation must be a proper rotation matrix (R^T R = I, det R = +1), got\n{r}\n; pass an orthonormal "
            "matrix with determinant +1"
        )
    selections = []
    for name, value in (("position_selection", position_selection), ("force_selection", force_selection)):
        s = np.asarray(value, dtype=np.float64)
        if s.shape == (3, 3):
            if np.any(s != np.diag(np.diag(s))):
                raise InvalidInputError(f"{name} must be diagonal, got\n{s}\n; pass a vector of 0/1 entries")
            s = np.diag(s)
        if s.shape != (3,) or not np.all((s == 0.0) | (s == 1.0)):
            raise InvalidInputError(
                f"{name} must be a diagonal of 0/1 entries, got {value!r}; pass a (3,) vector or a 3x3 diagonal of 0 and 1"
            )
        selections.append(s)
    s_p, s_f = selections
    if np.any(s_p * s_f):
        raise InvalidInputError(
            f"an axis cannot be both motion- and force-controlled: position_selection {s_p}, force_selection {s_f}; "
            "select each axis in one of them only"
        )
    return r @ np.diag(s_p) @ r.T, r @ np.diag(s_f) @ r.T


class HybridForceMotion(TaskSpaceBase):
    """Hybrid motion/force controller with a contact switch.

    Args:
        model: The controller's model of the robot (may differ from the plant).
        reference: Task-space position trajectory ``p_r(t)``, world axes, in [m].
        desired_force: ``f_d(t)``, the contact force the tool should apply, in [N]: a scalar
            (number, scalar profile, callable) along ``force_direction``, or a (3,) force in
            world axes (see :func:`~puma_control.controllers.task_space_base.force_reference`).
        position_selection: ``S_p`` (constraint-frame axes), diagonal 0/1, (3,) or (3, 3).
        force_selection: ``S_f``, likewise, disjoint from ``S_p``.
        rotation: ``R``, constraint frame -> world (default identity).
        kp: K_p, in [1/s^2] (scalar, (3,) or SPD 3x3).
        kd: K_d, in [1/s].
        kf: K_f, force feedback gain, dimensionless [N/N].
        kdf: K_df, force-loop damping, in [N s/m] (positive semi-definite; default 0).
        ki: K_i, integral force gain, in [1/s] (positive semi-definite; default 0: off).
        force_direction: World-axes direction the tool pushes for a scalar ``desired_force``.
        engage_force: ``|Omega_f f|`` in [N] at which force control engages.
        release_force: ``|Omega_f f|`` in [N] below which it releases, ``< engage_force``.
        frame: Task frame (default: the model's end-effector frame).
        singular_threshold: Smallest singular value of J [m/rad] below which the task-space
            inverse is damped (reported as telemetry ``singular``).
        singular_damping: Dimensionless damping factor at the singularity.

    Raises:
        GainError: Bad gains (shape, symmetry, definiteness).
        InvalidInputError: Bad selection, rotation, thresholds, reference or force profile;
            at ``reset``, no force sensor.

    Telemetry (world axes): ``p_desired`` [m], ``p_error`` ``p - p_r`` [m], ``force_desired``
    [N], ``force_measured`` [N], ``force_error`` ``f_d - f`` [N], ``force_command``
    ``Omega_f u_f`` [N] (zero out of contact), ``force_integral`` ``int Omega_f (f_d - f) dt``
    [N s], ``engaged`` (1.0 in force control), ``engagements`` (how many times it engaged so
    far), ``singular``, ``min_singular_value`` [m/rad].
    """

    _compiled_builder = staticmethod(hybrid_force_law)  # compiled_law(): the law of native/task_space_laws.hpp

    def __init__(
        self,
        model: RobotModel,
        reference: Trajectory,
        desired_force: ProfileLike,
        *,
        position_selection: object,
        force_selection: object,
        rotation: object = None,
        kp: object,
        kd: object,
        kf: object,
        kdf: object = 0.0,
        ki: object = 0.0,
        force_direction: object = None,
        engage_force: float = 1.0,
        release_force: float = 0.1,
        frame: str | None = None,
        singular_threshold: float = 1e-2,
        singular_damping: float = 0.1,
    ) -> None:
        super().__init__(model, frame, singular_threshold, singular_damping)
        self.reference = as_task_reference(reference)
        self.desired_force = force_reference(desired_force, force_direction)
        self.rotation = np.eye(3) if rotation is None else as_matrix(rotation, (3, 3), "rotation")
        self.omega_p, self.omega_f = selection_projectors(self.rotation, position_selection, force_selection)
        self.kp = gain_matrix(kp, TASK_DIM, "kp")
        self.kd = gain_matrix(kd, TASK_DIM, "kd")
        self.kf = gain_matrix(kf, TASK_DIM, "kf")
        self.kdf = gain_matrix(kdf, TASK_DIM, "kdf", allow_zero=True)
        self.ki = gain_matrix(ki, TASK_DIM, "ki", allow_zero=True)
        self.engage_force = as_positive_scalar(engage_force, "engage_force")
        self.release_force = as_positive_scalar(release_force, "release_force", allow_zero=True)
        if not self.release_force < self.engage_force:
            raise InvalidInputError(
                f"release_force ({self.release_force} N) must be below engage_force ({self.engage_force} N) "
                "for hysteresis; lower release_force"
            )
        if not np.any(self.omega_f):
            raise InvalidInputError(
                "force_selection selects no axis; select the force axis, or use a motion controller"
            )
        self._integrating = bool(np.any(self.ki))
        self._clear(0.0)

    def _clear(self, t0: float) -> None:
        n = TASK_DIM
        self._t_last = float(t0)
        self._engaged = False
        self._engagements = 0
        self._integral = np.zeros(n)
        self._held_error = np.zeros(n)
        self._command = np.zeros(n)
        nan = np.full(n, np.nan)
        self._p_desired = self._p_error = self._f_desired = self._f_measured = self._f_error = nan

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Start at ``t0`` [s] out of contact (motion control), integral zero; check the
        force sensor."""
        measured_contact_force(measurement, type(self).__name__)
        self._clear(t0)

    @property
    def engaged(self) -> bool:
        """True while force control is engaged (in contact)."""
        return self._engaged

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Update the contact switch (and integral) and return the joint torques, in [N m],
        shape (nv,)."""
        force = measured_contact_force(measurement, "HybridForceMotion")
        dt = elapsed(self._t_last, t)
        if self._engaged and self._integrating and dt > 0.0:
            self._integral = self._integral + dt * self._held_error
        self._t_last = t

        normal_force = self.omega_f.dot(force)
        normal = math.sqrt(normal_force.dot(normal_force))  # as numpy.linalg.norm, without its overhead
        if self._engaged:
            self._engaged = normal >= self.release_force
        elif normal >= self.engage_force:
            self._engaged = True
            self._engagements += 1

        desired = self._reference_at(t)
        state = self._task_state(measurement.q, measurement.v)
        ts = state.dynamics
        p_error = state.position - desired.position
        u_p = desired.acceleration + self.kd.dot(desired.velocity - state.velocity) - self.kp.dot(p_error)
        f_desired = self._desired_force_at(t)
        f_error = f_desired - force
        if self._engaged:
            u_f = f_desired + self.kf.dot(f_error) - self.kdf.dot(state.velocity)
            if self._integrating:
                u_f = u_f + self.ki.dot(self._integral)
            command = self.omega_f.dot(u_f)
            task_force = ts.inertia.dot(self.omega_p.dot(u_p)) + ts.coriolis_force + ts.gravity_force + command
            self._held_error = self.omega_f.dot(f_error)
        else:
            command = np.zeros(TASK_DIM)
            task_force = ts.inertia.dot(u_p) + ts.coriolis_force + ts.gravity_force
            self._held_error = np.zeros(TASK_DIM)

        self._command = command
        self._p_desired, self._p_error = desired.position, p_error
        self._f_desired, self._f_measured, self._f_error = f_desired, force, f_error
        return ts.jacobian.T.dot(task_force)

    def telemetry(self) -> dict[str, object]:
        """See the class docstring for the keys."""
        return {
            "p_desired": self._p_desired,
            "p_error": self._p_error,
            "force_desired": self._f_desired,
            "force_measured": self._f_measured,
            "force_error": self._f_error,
            "force_command": self._command,
            "force_integral": self._integral,
            "engaged": 1.0 if self._engaged else 0.0,
            "engagements": float(self._engagements),
            **self._singularity_telemetry(),
        }

    def describe(self) -> dict[str, object]:
        out = self._describe(
            "HybridForceMotion",
            rotation=self.rotation,
            omega_p=self.omega_p,
            omega_f=self.omega_f,
            kp=self.kp,
            kd=self.kd,
            kf=self.kf,
            kdf=self.kdf,
            ki=self.ki,
        )
        out.update(engage_force=self.engage_force, release_force=self.release_force)
        return out
