"""Joint position limits in a simulation: detect leaving them, and optionally push back.

The simulator calls :meth:`JointLimits.check` once per integration step and, in ``"spring"``
mode, adds :meth:`JointLimits.torque` to the joint torques at every stage of the integrator.
Three modes:

- ``"error"``: leaving a limit raises :class:`~puma_control.errors.JointLimitError` (with the
  result up to that step);
- ``"warn"``: the run goes on; every joint that left its range is recorded (first time, value,
  limit, largest excess) in the result's ``metadata["joint_limits"]``;
- ``"spring"``: a unilateral spring-damper at each limit, like a mechanical end stop, acts on
  the joint,

  .. math::  \\tau_i = -\\max(0, k_i \\delta_i + c_i \\dot\\delta_i) \\quad (\\delta_i > 0),

  with :math:`\\delta_i = q_i - q_i^{max}` above the upper limit (and the mirror image below the
  lower one); the excursions are recorded as in ``"warn"``.

Only joints with one position coordinate and one velocity (revolute and prismatic) and finite
limits are checked; continuous joints (``nq = 2``, ``nv = 1``) have none. A start ``q0``
outside the limits is an error unless ``allow_start_outside=True``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel
from puma_control.validation import as_positive_scalar, as_vector

LIMIT_MODES = ("error", "warn", "spring")
"""What leaving a position limit does (see the module docstring)."""
DEFAULT_STOP_BANDWIDTH = 100.0
"""Natural frequency of the end stop in ``"spring"`` mode, in [rad/s]: ``k = w^2 H_ii(q0)``,
``c = 2 w H_ii(q0)`` (critically damped for the joint's own inertia; ``w dt = 0.1`` at 1 ms)."""


def limited_joints(model: RobotModel) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The joints of ``model`` that have position limits: one coordinate, finite bounds.

    Args:
        model: Robot model (a :class:`PinocchioModel` gives the joint index maps; any other
            model must have ``nq == nv``).

    Returns:
        ``(names, q_index, v_index, lower, upper)``: names, their indices in q and v, and the
        limits in [rad] or [m].
    """
    lower_all, upper_all = np.asarray(model.lower_position_limit), np.asarray(model.upper_position_limit)
    pin_model = getattr(model, "pinocchio_model", None)
    if pin_model is not None:
        rows = [
            (pin_model.names[j], pin_model.joints[j].idx_q, pin_model.joints[j].idx_v)
            for j in range(1, pin_model.njoints)
            if pin_model.joints[j].nq == 1 and pin_model.joints[j].nv == 1
        ]
    elif model.nq == model.nv:
        rows = [(name, i, i) for i, name in enumerate(model.joint_names)]
    else:
        raise InvalidInputError(
            f"cannot map the joints of {model.name!r} (nq != nv) to their limits; pass joint_limits=None"
        )
    rows = [row for row in rows if np.isfinite(lower_all[row[1]]) and np.isfinite(upper_all[row[1]])]
    q_index = np.array([row[1] for row in rows], dtype=int)
    v_index = np.array([row[2] for row in rows], dtype=int)
    return [row[0] for row in rows], q_index, v_index, lower_all[q_index], upper_all[q_index]


class JointLimits:
    """Position limits of a model and what happens at them.

    Args:
        model: The plant (its limits; in ``"spring"`` mode also its inertia at ``q0``).
        mode: ``"error"``, ``"warn"`` or ``"spring"``.
        q0: Configuration at which the end-stop gains are scaled (default: mid-range of the
            limited joints, other coordinates neutral), shape (nq,).
        stop_bandwidth: End-stop natural frequency, in [rad/s] (``"spring"`` mode).
        allow_start_outside: Accept a start configuration outside the limits.

    Raises:
        InvalidInputError: Unknown mode or a bad bandwidth.
    """

    def __init__(
        self,
        model: RobotModel,
        mode: str = "warn",
        *,
        q0: np.ndarray | None = None,
        stop_bandwidth: float = DEFAULT_STOP_BANDWIDTH,
        allow_start_outside: bool = False,
    ) -> None:
        if mode not in LIMIT_MODES:
            raise InvalidInputError(f"joint-limit mode is {mode!r}; use one of {LIMIT_MODES}")
        self.mode = mode
        self.allow_start_outside = bool(allow_start_outside)
        self.names, self._q_index, self._v_index, self.lower, self.upper = limited_joints(model)
        self._nv = model.nv
        self.stiffness = np.zeros(len(self.names))
        self.damping = np.zeros(len(self.names))
        if mode == "spring" and self.names:
            omega = as_positive_scalar(stop_bandwidth, "stop_bandwidth")
            if q0 is None:
                pin_model = getattr(model, "pinocchio_model", None)
                q0 = np.array(pin.neutral(pin_model)) if pin_model is not None else np.zeros(model.nq)
                q0[self._q_index] = 0.5 * (self.lower + self.upper)
            inertia = np.diag(model.mass_matrix(as_vector(q0, model.nq, "q0")))[self._v_index]
            self.stiffness = omega**2 * inertia
            self.damping = 2.0 * omega * inertia
        self._first: dict[int, tuple[float, float, float]] = {}
        self._largest = np.zeros(len(self.names))

    def reset(self) -> None:
        """Forget the excursions of a previous run."""
        self._first = {}
        self._largest = np.zeros(len(self.names))

    def _excess(self, q: np.ndarray) -> np.ndarray:
        """Signed distance past the nearer limit: > 0 above the upper, < 0 below the lower."""
        values = q[self._q_index]
        return np.maximum(values - self.upper, 0.0) + np.minimum(values - self.lower, 0.0)

    def position_bounds(self, nq: int) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits of every coordinate, ``-inf``/``+inf`` where a
        coordinate has none, each of shape (nq,) (what a compiled loop checks).

        Args:
            nq: Size of q.
        """
        lower, upper = np.full(nq, -np.inf), np.full(nq, np.inf)
        lower[self._q_index], upper[self._q_index] = self.lower, self.upper
        return lower, upper

    def outside(self, q: np.ndarray) -> list[str]:
        """Names of the joints outside their limits at ``q``.

        Args:
            q: Joint positions, shape (nq,).
        """
        return [name for name, excess in zip(self.names, self._excess(q), strict=True) if excess != 0.0]

    def check_start(self, q0: np.ndarray) -> None:
        """Raise for a start outside the limits, unless ``allow_start_outside``.

        Args:
            q0: Start configuration, shape (nq,).

        Raises:
            InvalidInputError: A joint starts outside its limits.
        """
        if self.allow_start_outside:
            return
        excess = self._excess(q0)
        bad = [
            f"{name} = {value:.4g} outside [{low:.4g}, {high:.4g}]"
            for name, value, low, high, e in zip(
                self.names, q0[self._q_index], self.lower, self.upper, excess, strict=True
            )
            if e != 0.0
        ]
        if bad:
            raise InvalidInputError(
                "q0 is outside the joint limits: " + ", ".join(bad) + "; start inside them, or pass "
                "joint_limits=JointLimits(plant, allow_start_outside=True) to the simulator"
            )

    def check(self, t: float, q: np.ndarray) -> str | None:
        """Record the joints past their limits at one step.

        Args:
            t: Time, in [s].
            q: Joint positions, shape (nq,).

        Returns:
            ``None`` if every joint is inside; else a message naming the joints (the simulator
            raises it in ``"error"`` mode).
        """
        excess = self._excess(q)
        if not excess.any():
            return None
        np.maximum(self._largest, np.abs(excess), out=self._largest)
        hit = np.flatnonzero(excess)
        for i in hit:
            self._first.setdefault(int(i), (float(t), float(q[self._q_index[i]]), float(excess[i])))
        return f"t = {t:.6g} s: " + "; ".join(
            f"{self.names[i]} = {q[self._q_index[i]]:.4g} outside [{self.lower[i]:.4g}, {self.upper[i]:.4g}]"
            for i in hit
        )

    def check_rows(self, times: np.ndarray, qs: np.ndarray) -> None:
        """Record the joints past their limits at many steps at once: what :meth:`check` of
        each row in turn records, without its messages (the ``"warn"`` mode of a compiled run).

        Args:
            times: Time of each row, in [s], shape (N,).
            qs: Joint positions of each row, shape (N, nq).
        """
        values = qs[:, self._q_index]
        excess = np.maximum(values - self.upper, 0.0) + np.minimum(values - self.lower, 0.0)
        rows, joints = np.nonzero(excess)
        if not len(rows):
            return
        np.maximum(self._largest, np.abs(excess).max(axis=0), out=self._largest)
        for i in np.unique(joints):  # nonzero lists rows in order: the first hit of joint i
            row = int(rows[np.argmax(joints == i)])
            self._first.setdefault(int(i), (float(times[row]), float(values[row, i]), float(excess[row, i])))

    def torque(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """End-stop torques of ``"spring"`` mode (zero in the others), in [N m] or [N], (nv,).

        Args:
            q: Joint positions, shape (nq,).
            v: Joint velocities, shape (nv,).
        """
        out = np.zeros(self._nv)
        if self.mode != "spring":
            return out
        excess = self._excess(q)
        if not excess.any():
            return out
        rate = v[self._v_index]
        above = np.maximum(0.0, self.stiffness * excess + self.damping * rate) * (excess > 0.0)
        below = np.minimum(0.0, self.stiffness * excess + self.damping * rate) * (excess < 0.0)
        out[self._v_index] = -(above + below)
        return out

    def summary(self) -> dict[str, Any]:
        """Plain-JSON record of the run: mode, the limits and every excursion (first time
        [s], value, excess, and the largest excess, in [rad] or [m])."""
        return {
            "mode": self.mode,
            "checked_joints": list(self.names),
            "violations": [
                {
                    "joint": self.names[i],
                    "first_time": first[0],
                    "value": first[1],
                    "limit": float(self.upper[i] if first[2] > 0 else self.lower[i]),
                    "largest_excess": float(self._largest[i]),
                }
                for i, first in sorted(self._first.items())
            ],
        }

    def __repr__(self) -> str:
        return f"JointLimits(mode={self.mode!r}, joints={len(self.names)})"
