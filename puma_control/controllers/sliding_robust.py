"""Sliding robust control with a time-varying boundary layer (Slotine & Li, *Applied
Nonlinear Control*, §7.1-7.2; per joint, with the controller's own model).

With ``e = q - q_d`` and a diagonal Λ = diag(λ_j), the sliding variable is ``s = de + Λ e``.
Write the plant as ``dv/dt = f + H⁻¹ tau`` and the model's estimate of the drift as
``f̂ = -H⁻¹ (C v + g)``; the uncertainty bound F (per joint, in [rad/s²]) satisfies
``|f - f̂| <= F``: constant, or state-varying such as the end-effector force bound of
:mod:`puma_control.model.disturbance_bound`. The control law is

    tau = H(q) (a_d - Λ de - K sat(s / φ)) + C(q, v) v + g(q),

which makes ``ds_j/dt = (f - f̂)_j - K_j sat(s_j / φ_j)``. Per joint, with ``η_j > 0``:

    dφ/dt + λ φ = F + η,          K = F + η - dφ/dt            (so K = λ φ).

Outside the boundary layer ``|s| > φ`` this gives ``d|s|/dt <= dφ/dt - η``: the state reaches
the layer in finite time and, once inside, never leaves it, since on its edge ``s`` moves
slower than the edge does, by at least η. Inside it, ``ds/dt = -λ s + (f - f̂)``: s is the
first-order low-pass (corner λ) of the uncertainty, and e is s low-passed again
(``de/dt = -λ e + s``), so ``|e| <= φ / λ`` (the report's Fig. 12 cascade). For constant F,
φ converges to ``(F + η) / λ``.

The general form of §7.2.3 evaluates the filter's input at the desired state:
``dφ/dt + λ φ = F(q_d) + η`` and ``K = F(q) - F(q_d) + λ φ``; ``bound_at="desired"`` selects
it (two bound evaluations per step), ``"measured"`` (default) uses F(q) in both, as above.
``switching="sign"`` replaces ``sat(s/φ)`` by ``sign(s)`` with ``K = F + η``: the ideal sliding
mode, which chatters at the control rate.

**Discrete time.** At ``t_k`` the controller integrates φ over ``[t_{k-1}, t_k]`` exactly for
the filter input held at its value at ``t_k`` (measured now):
``φ_k = exp(-λ dt) φ_{k-1} + (1 - exp(-λ dt)) (F_k + η) / λ``, with ``dt = t_k - t_{k-1}`` from
consecutive calls; this is exact for constant F and unconditionally stable. Then
``dφ/dt_k = F_k + η - λ φ_k`` and ``K_k = F_k + η - dφ/dt_k``. The initial width is the steady
value ``φ_0 = (F(q_0) + η) / λ`` at the initial state unless ``phi0`` is given.

**Model dynamics.** ``dynamics="rnea"`` (default) evaluates ``H u + C v + g`` in one RNEA
pass; ``"matrices"`` forms ``H(q) u + (C v + g)`` from the mass matrix and the nonlinear
effects (the textbook form, term by term), and hands H to an :class:`EndEffectorForceBound`
on the same model, which then solves with it instead of computing ``H⁻¹`` itself. For a
model that offers ``without_input_checks`` both use that twin (the update checks q and v once).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from puma_control.controllers.base import Measurement, gain_matrix
from puma_control.controllers.compiled_spec import CompiledLaw, FinalControl, NativeKit
from puma_control.controllers.joint_space_base import JointSpaceController
from puma_control.errors import GainError, InvalidInputError
from puma_control.model.configuration import configuration_of
from puma_control.model.disturbance_bound import EndEffectorForceBound
from puma_control.model.protocol import RobotModel
from puma_control.trajectories import Trajectory
from puma_control.validation import as_broadcast_vector, as_vector

SWITCHING = ("sat", "sign")
"""Switching functions: the boundary-layer saturation or the discontinuous sign."""
BOUND_AT = ("measured", "desired")
"""Where the boundary-layer filter evaluates a state-varying bound."""
DYNAMICS = ("rnea", "matrices")
"""How the model's ``H u + C v + g`` is computed."""

BoundLike = np.ndarray | float | Callable[[np.ndarray], np.ndarray]


class SlidingRobust(JointSpaceController):
    """Sliding robust joint-space controller with a per-joint, time-varying boundary layer.

    Args:
        model: The controller's model (H, C, g).
        reference: Joint trajectory ``q_d(t)`` with velocity and acceleration, in [rad].
        bound: The uncertainty bound F in [rad/s²]: a non-negative scalar or (nv,) vector
            (constant), or a callable ``q -> F(q)`` of shape (nv,) (state-varying), such as
            :class:`~puma_control.model.disturbance_bound.EndEffectorForceBound`.
        lam: Λ in [1/s]: positive scalar, vector (nv,) or diagonal matrix (the boundary layer
            is per joint, so Λ must be diagonal).
        eta: η in [rad/s²], > 0: scalar or (nv,); the reaching margin.
        switching: ``"sat"`` (boundary layer, default) or ``"sign"``.
        phi0: Initial boundary-layer width in [rad/s] (scalar or (nv,), > 0); default the
            steady value ``(F(q0) + η) / λ`` at :meth:`reset`.
        bound_at: ``"measured"`` (default) or ``"desired"`` (see the module docstring).
        dynamics: ``"rnea"`` (default) or ``"matrices"``.

    Telemetry (each control step): ``q_desired``, ``q_error`` [rad], ``s`` [rad/s], ``phi``
    (φ, [rad/s]), ``k`` (K, [rad/s²]) and ``bound`` (F at the measured state, [rad/s²]).

    Raises:
        GainError: Λ not positive diagonal, η not positive, a bound with negative entries.
        InvalidInputError: Unknown option, wrong sizes.
    """

    def __init__(
        self,
        model: RobotModel,
        reference: Trajectory,
        bound: BoundLike,
        *,
        lam: object = 50.0,
        eta: object = 1.0,
        switching: str = "sat",
        phi0: object | None = None,
        bound_at: str = "measured",
        dynamics: str = "rnea",
    ) -> None:
        for name, value, allowed in (
            ("switching", switching, SWITCHING),
            ("bound_at", bound_at, BOUND_AT),
            ("dynamics", dynamics, DYNAMICS),
        ):
            if value not in allowed:
                raise InvalidInputError(f"{name} is {value!r}; use one of {allowed}")
        super().__init__(model, reference)
        nv = model.nv
        lam_matrix = gain_matrix(lam, nv, "lam")
        if np.count_nonzero(lam_matrix - np.diag(np.diag(lam_matrix))):
            raise GainError(
                f"lam must be diagonal (one boundary layer per joint), got\n{lam_matrix}\n; pass a vector of the diagonal"
            )
        self.lam = np.diag(lam_matrix).copy()
        self.eta = as_broadcast_vector(eta, nv, "eta", minimum=0.0, strict=True, error=GainError)
        self.switching = switching
        self.bound_at = bound_at
        self.dynamics = dynamics
        if callable(bound):
            self.bound: Callable[..., np.ndarray] | None = bound
            self.constant_bound: np.ndarray | None = None
        else:
            self.bound = None
            self.constant_bound = as_broadcast_vector(bound, nv, "the bound F", minimum=0.0, error=GainError)
        self._constant_values = np.zeros(nv) if self.constant_bound is None else self.constant_bound
        self.phi0 = (
            None if phi0 is None else as_broadcast_vector(phi0, nv, "phi0", minimum=0.0, strict=True, error=GainError)
        )
        self._share_mass = dynamics == "matrices" and isinstance(bound, EndEffectorForceBound) and bound.model is model
        self._decay_dt = -1.0
        self._decay = np.ones(nv)
        self._phi = np.ones(nv)
        self._s = self._k = self._bound_now = np.zeros(nv)
        self._prepared_start = 0.0

    @property
    def state_varying(self) -> bool:
        """True if F depends on the state."""
        return self.bound is not None

    def _evaluate_bound(self, q: np.ndarray, mass: np.ndarray | None) -> np.ndarray:
        if self.bound is None:
            return self._constant_values
        values = self.bound(q, mass) if mass is not None else self.bound(q)
        values = np.asarray(values, dtype=np.float64)
        if values.shape != (self.model.nv,) or not np.isfinite(values).all() or (values < 0).any():
            raise InvalidInputError(
                f"the bound must return finite values >= 0 of shape ({self.model.nv},), got {values}; fix the bound function"
            )
        return values

    def prepare(self, times: np.ndarray) -> None:
        """Sample the reference at the run's control instants (and keep the first, where
        :meth:`reset` evaluates it for the compiled law).

        Args:
            times: The control instants, in [s], shape (m,).
        """
        super().prepare(times)
        values = np.asarray(times, dtype=np.float64).reshape(-1)
        self._prepared_start = float(values[0]) if values.size else 0.0

    def reset(self, t0: float, measurement: Measurement) -> None:
        """Restart at ``t0``; φ starts at ``phi0`` or at ``(F(q0) + η) / λ``.

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        q = as_vector(measurement.q, self.model.nq, "measurement.q")
        desired = self.reference.evaluate(t0)
        at = configuration_of(self.model, desired.position) if self.bound_at == "desired" else q
        self._phi = (
            self.phi0.copy() if self.phi0 is not None else (self._evaluate_bound(at, None) + self.eta) / self.lam
        )
        super().reset(t0, measurement)

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Advance φ over ``[t_prev, t]`` and return the torque in [N m], shape (nv,).

        Args:
            t: Time, in [s].
            measurement: Measured state at ``t``.
        """
        dt = self._advance(t, measurement)
        q, v, desired, error = self._track(t, measurement)
        error_rate = v - desired.velocity
        s = error_rate + self.lam * error

        mass = self._dynamics.mass_matrix(q) if self.dynamics == "matrices" else None
        bound_now = self._evaluate_bound(q, mass if self._share_mass else None)
        filter_input = (
            self._evaluate_bound(configuration_of(self.model, desired.position), None)
            if self.bound_at == "desired"
            else bound_now
        ) + self.eta
        if dt > 0.0:
            if dt != self._decay_dt:
                self._decay = np.exp(-self.lam * dt)
                self._decay_dt = dt
            self._phi = self._decay * self._phi + (1.0 - self._decay) * (filter_input / self.lam)
        phi = self._phi
        if self.switching == "sat":
            phi_rate = filter_input - self.lam * phi
            gain = bound_now + self.eta - phi_rate
            switch = np.minimum(np.maximum(s / phi, -1.0), 1.0)  # sat(s / phi); np.clip costs 3x more
        else:
            gain = bound_now + self.eta
            switch = np.sign(s)
        u = desired.acceleration - self.lam * error_rate - gain * switch
        self._s, self._k, self._bound_now = s, gain, bound_now
        if mass is None:
            return self._dynamics.inverse_dynamics(q, v, u)
        return mass.dot(u) + self._dynamics.nonlinear_effects(q, v)

    def _extra_telemetry(self) -> dict[str, np.ndarray]:
        return {
            "s": self._s,
            "phi": self._phi.copy(),
            "k": self._k,
            "bound": self._bound_now.copy(),
        }

    def compiled_law(self, native: NativeKit) -> CompiledLaw | None:
        """This law compiled (``native/sliding_laws_robust.cpp``), for the simulator's compiled
        loop (:mod:`puma_control.simulation.compiled_law`); None for a subclass, a bound
        other than a constant or an :class:`EndEffectorForceBound` itself, continuous joints,
        a model without a compiled twin or a reference not prepared for the run.

        Args:
            native: The compiled extension and the compiled twin of a model.
        """
        if type(self) is not SlidingRobust or self._samples is None or self._nq != self._nv:
            return None
        bound, twin = self.bound, native.plant(self.model)
        if twin is None or (bound is not None and not isinstance(bound, EndEffectorForceBound)):
            return None
        q_d, v_d, a_d = self._samples.table()
        law = native.module.SlidingRobustLaw(
            twin, q_d, v_d, a_d, self.lam, self.eta, self.switching == "sign", self.bound_at == "desired",
            self.dynamics == "matrices", self._constant_values, np.zeros(0) if self.phi0 is None else self.phi0,
            self.reference.evaluate(self._prepared_start).position,
        )  # fmt: skip
        if bound is not None:
            bound_twin = twin if bound.model is self.model else native.plant(bound.model)
            if not bound.compile_into(law, bound_twin, self._share_mass):
                return None
        names = ("q_desired", "q_error", "s", "phi", "k", "bound")
        return CompiledLaw(law, self.model, tuple((name, (self._nv,)) for name in names), finish=self._finish_compiled)

    def _finish_compiled(self, law: Any, last: FinalControl) -> None:
        """The boundary layer and the telemetry of the last compiled update, as after the same
        updates in Python."""
        phi, self._decay, self._decay_dt, self._t_prev = law.state()
        self._phi = phi
        telemetry = {name: value.copy() for name, value in last.telemetry.items()}
        self._desired, self._error, self._s = telemetry["q_desired"], telemetry["q_error"], telemetry["s"]
        self._k, self._bound_now = telemetry["k"], telemetry["bound"]

    def describe(self) -> dict[str, object]:
        """The gains, the bound and the options, as plain values."""
        bound = (
            self._constant_values.tolist()
            if self.bound is None
            else (self.bound.describe() if hasattr(self.bound, "describe") else repr(self.bound))
        )
        return self._describe(
            "SlidingRobust",
            lam=self.lam.tolist(),
            eta=self.eta.tolist(),
            bound=bound,
            switching=self.switching,
            bound_at=self.bound_at,
            dynamics=self.dynamics,
            phi0=None if self.phi0 is None else self.phi0.tolist(),
        )
