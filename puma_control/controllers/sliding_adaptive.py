"""Sliding adaptive control (Slotine & Li 1987; *Applied Nonlinear Control* §9.2).

With the tracking error ``e = q - q_d`` and a positive-definite Λ, the reference velocity, its
derivative and the sliding variable are

    v_r = v_d - Λ e,      a_r = a_d - Λ de,      s = v - v_r = de + Λ e.

The dynamics are linear in the inertial parameters pi, and so is the combination the control
law needs, through the Slotine–Li regressor ``Y_SL``:

    H(q) a_r + C(q, v) v_r + g(q) = Y_SL(q, v, v_r, a_r) pi.

The controller applies

    tau = Y_SL â - K s,            dâ/dt = -P Y_SLᵀ s,

with K and the adaptation gain P positive definite. For the rigid plant
``H dv/dt + C v + g = tau`` whose regressor structure is the controller's (same kinematics, any
inertial parameters: the true-COM PUMA, a payload), ``H ds/dt + C s = Y_SL ã - K s`` with
``ã = â - pi``, and

    V = ½ sᵀ H s + ½ ãᵀ P⁻¹ ã,     dV/dt = -sᵀ K s <= 0

(``dH/dt = C + Cᵀ``), so s -> 0 and e -> 0; â converges to the true parameters only on a
persistently exciting trajectory, and only in the base-parameter subspace (the others do not
act). See :mod:`puma_control.model.base_parameters`.

**The regressor** ``Y_SL`` is built from Pinocchio's joint-torque regressor by
polarisation, in two or three calls: see :mod:`puma_control.controllers.slotine_li_regressor`.

**Discrete time.** The controller runs at the control period ``dt = t_k - t_{k-1}`` (taken
from consecutive calls). At ``t_k`` it integrates the estimate over ``[t_{k-1}, t_k]`` with the
right-endpoint rule, ``â_k = â_{k-1} - dt P Y_SL(t_k)ᵀ s(t_k)`` (the integrand at ``t_k`` is
known: it is measured now), then applies ``tau_k = Y_SL(t_k) â_k - K s(t_k)`` until ``t_{k+1}``.
Paired with the plant's forward motion under the held torque, this is a symplectic-Euler
step of the ``s``–``ã`` oscillator ``H ds/dt = Y_SL ã - K s``, ``dã/dt = -P Y_SLᵀ s`` (frequency
``ω² = eig(H⁻¹ Y_SL P Y_SLᵀ)``), stable for ``ω dt < 2``. On the report's study (P = 1000) ω
is about 550 rad/s: the 1 kHz loop runs at ``ω dt ≈ 0.55``, a 3 ms period still works and
4 ms (``ω dt ≈ 2.2``) diverges. The left-endpoint (explicit Euler) rule, ``s`` from one
period earlier, puts a delay into that loop; on the same run it tracks about 15 times worse. The
first update after :meth:`SlidingAdaptive.reset` has ``dt = 0`` and leaves the estimate
unchanged.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.controllers.base import Measurement, diagonal_of, gain_matrix
from puma_control.controllers.compiled_spec import CompiledLaw, FinalControl, NativeKit
from puma_control.controllers.joint_space_base import JointSpaceController
from puma_control.controllers.slotine_li_regressor import (
    REGRESSOR_METHODS,
    combine_regressor_calls,
    slotine_li_regressor,
)
from puma_control.errors import InvalidInputError
from puma_control.model.base_parameters import BaseParameters
from puma_control.model.base_parameters import base_parameters as find_base_parameters
from puma_control.model.protocol import RobotModel
from puma_control.model.run_kinematics import mass_matrices
from puma_control.trajectories import Trajectory
from puma_control.validation import as_vector

if TYPE_CHECKING:  # controllers do not depend on the simulation package at run time
    from puma_control.simulation.result import SimulationResult

__all__ = ["REGRESSOR_METHODS", "SlidingAdaptive", "slotine_li_regressor"]


class SlidingAdaptive(JointSpaceController):
    """Slotine–Li sliding adaptive joint-space controller.

    Args:
        model: The controller's model: its kinematics give the regressor, its inertial
            parameters the initial estimate.
        reference: Joint trajectory ``q_d(t)`` with velocity and acceleration, in [rad].
        k: Feedback gain K on s, in [N m s/rad]: scalar, vector (nv,) or SPD matrix.
        lam: Λ, in [1/s]: scalar, vector (nv,) or SPD matrix (the sliding surface
            ``s = de + Λ e``; each error decays as ``exp(-λ t)`` on it).
        adaptation_gain: P, in [(parameter unit)² / (N m rad)] (``dâ/dt = -P Y_SLᵀ s``):
            scalar, vector of one value per adapted parameter, or an SPD matrix of that size.
        base_parameters: ``False``: adapt all ``10 * nbodies`` standard parameters;
            ``True``: adapt only the base parameters (found from the model's regressor with
            :func:`~puma_control.model.base_parameters.base_parameters`); or a
            :class:`BaseParameters` to use.
        initial_estimate: Initial â (standard or base, as adapted); default: from ``model``.
        regressor: ``"two-call"`` (default) or ``"three-call"`` Slotine–Li regressor.

    Telemetry (each control step): ``q_desired`` and ``q_error`` [rad], ``s`` [rad/s], and
    ``parameter_estimate`` (the adapted vector â after this step's update).

    Raises:
        GainError: A gain of the wrong shape or not symmetric positive definite.
        InvalidInputError: Wrong ``initial_estimate`` size or an unknown ``regressor``.
    """

    def __init__(
        self,
        model: RobotModel,
        reference: Trajectory,
        *,
        k: object = 10.0,
        lam: object = 10.0,
        adaptation_gain: object = 1000.0,
        base_parameters: bool | BaseParameters = False,
        initial_estimate: np.ndarray | None = None,
        regressor: str = "two-call",
    ) -> None:
        if regressor not in REGRESSOR_METHODS:
            raise InvalidInputError(f"regressor is {regressor!r}; use one of {REGRESSOR_METHODS}")
        super().__init__(model, reference)
        nv = model.nv
        self.regressor_method = regressor
        self.k = gain_matrix(k, nv, "k")
        self.lam = gain_matrix(lam, nv, "lam")
        self._k_diagonal, self._lam_diagonal = diagonal_of(self.k), diagonal_of(self.lam)
        standard = np.asarray(model.parameters(), dtype=np.float64)
        if base_parameters is True:
            self.base: BaseParameters | None = find_base_parameters(model)
        elif isinstance(base_parameters, BaseParameters):
            if base_parameters.size != standard.shape[0]:
                raise InvalidInputError(
                    f"the base-parameter set is for {base_parameters.size} standard parameters, "
                    f"the model has {standard.shape[0]}; pass find_base_parameters(model) of this model"
                )
            self.base = base_parameters
        elif base_parameters is False:
            self.base = None
        else:
            raise InvalidInputError(
                f"base_parameters is {base_parameters!r}; pass True, False or a BaseParameters (find_base_parameters)"
            )
        self.model_parameters = standard
        size = standard.shape[0] if self.base is None else self.base.rank
        self.adaptation_gain = gain_matrix(adaptation_gain, size, "adaptation_gain")
        self._gain_diagonal = diagonal_of(self.adaptation_gain)
        self.adaptation_gain_inverse = np.linalg.inv(self.adaptation_gain)
        default = standard if self.base is None else self.base.from_standard(standard)
        self.initial_estimate = (
            default.copy() if initial_estimate is None else as_vector(initial_estimate, size, "initial_estimate")
        )
        self._call = self._dynamics.regressor
        self._columns = None if self.base is None else self.base.independent
        self._zeros = np.zeros(nv)
        self._estimate = self.initial_estimate.copy()
        self._s = np.zeros(nv)
        self._gradient = np.empty(size)

    # ------------------------------------------------------------------------------ state
    @property
    def parameter_count(self) -> int:
        """Number of adapted parameters (standard or base)."""
        return int(self.initial_estimate.shape[0])

    @property
    def estimate(self) -> np.ndarray:
        """The current estimate â (a copy), standard or base parameters, shape (n,)."""
        return self._estimate.copy()

    def estimated_parameters(self) -> np.ndarray:
        """The current estimate as standard parameters (for base adaptation: the dependent
        ones held at the model's values, which the dynamics do not see), shape (10 nbodies,)."""
        if self.base is None:
            return self._estimate.copy()
        return self.base.to_standard(self._estimate, self.model_parameters)

    def estimated_model(self) -> RobotModel:
        """The controller's model with the current estimate as its inertial parameters (an
        estimate need not be physically possible: such a model is built with a warning)."""
        return self.model.with_parameters(self.estimated_parameters(), allow_nonphysical=True)

    def true_estimate_of(self, parameters: np.ndarray) -> np.ndarray:
        """What â converges to for a plant with standard parameters ``parameters``: the
        parameters themselves, or their base combination.

        Args:
            parameters: The plant's standard inertial parameters, shape (10 nbodies,).
        """
        values = as_vector(parameters, self.model_parameters.shape[0], "parameters")
        return values.copy() if self.base is None else self.base.from_standard(values)

    # ------------------------------------------------------------------------------ control
    def reset(self, t0: float, measurement: Measurement) -> None:
        """Restart at ``t0`` from the initial estimate.

        Args:
            t0: Start time, in [s].
            measurement: The state at ``t0``.
        """
        self._estimate = self.initial_estimate.copy()
        super().reset(t0, measurement)
        self._sliding(t0, measurement)

    def _sliding(self, t: float, measurement: Measurement):
        q, v, desired, error = self._track(t, measurement)
        error_rate = v - desired.velocity
        if self._lam_diagonal is not None:
            v_r = desired.velocity - self._lam_diagonal * error
            a_r = desired.acceleration - self._lam_diagonal * error_rate
        else:
            v_r = desired.velocity - self.lam.dot(error)
            a_r = desired.acceleration - self.lam.dot(error_rate)
        self._s = v - v_r
        return q, v, v_r, a_r

    def update(self, t: float, measurement: Measurement) -> np.ndarray:
        """Advance the estimate over ``[t_prev, t]`` and return ``tau = Y_SL â - K s``.

        Args:
            t: Time, in [s].
            measurement: Measured state at ``t``.

        Returns:
            Joint torques, in [N m], shape (nv,).
        """
        dt = self._advance(t, measurement)
        q, v, v_r, a_r = self._sliding(t, measurement)
        y_sl = combine_regressor_calls(self._call, q, v, v_r, a_r, self.regressor_method, self._zeros)
        if self._columns is not None:
            y_sl = y_sl[:, self._columns]
        s = self._s
        if dt > 0.0:
            np.matmul(y_sl.T, s, out=self._gradient)  # Y_SL^T s
            if self._gain_diagonal is not None:
                self._gradient *= self._gain_diagonal
                self._gradient *= dt
                self._estimate -= self._gradient
            else:
                self._estimate -= dt * self.adaptation_gain.dot(self._gradient)
        feedback = self._k_diagonal * s if self._k_diagonal is not None else self.k.dot(s)
        return y_sl.dot(self._estimate) - feedback

    def _extra_telemetry(self) -> dict[str, np.ndarray]:
        return {"s": self._s, "parameter_estimate": self._estimate.copy()}

    def compiled_law(self, native: NativeKit) -> CompiledLaw | None:
        """This law compiled (``native/sliding_laws_adaptive.cpp``), for the simulator's compiled
        loop (:mod:`puma_control.simulation.compiled_law`); None for a subclass, continuous
        joints, a model without a compiled twin or a reference not prepared for the run.

        Args:
            native: The compiled extension and the compiled twin of a model.
        """
        twin = native.plant(self.model)
        if type(self) is not SlidingAdaptive or self._samples is None or self._nq != self._nv or twin is None:
            return None
        columns = [] if self._columns is None else [int(column) for column in self._columns]
        law = native.module.SlidingAdaptiveLaw(
            twin, *self._samples.table(), self.k, self.lam, self.adaptation_gain, columns, self.initial_estimate,
            self.regressor_method == "two-call",
        )  # fmt: skip
        n, signals = self._nv, ("q_desired", "q_error", "s")
        telemetry = (*((name, (n,)) for name in signals), ("parameter_estimate", (self.parameter_count,)))
        return CompiledLaw(law, self.model, telemetry, finish=self._finish_compiled)

    def _finish_compiled(self, law: Any, last: FinalControl) -> None:
        """The estimate and the telemetry of the last compiled update, as after them in Python."""
        self._estimate, self._t_prev = law.estimate, law.t_prev
        self._desired, self._error, self._s = (last.telemetry[name].copy() for name in ("q_desired", "q_error", "s"))

    def describe(self) -> dict[str, object]:
        """The gains, the adapted parameter set and the initial estimate, as plain values."""
        return self._describe(
            "SlidingAdaptive",
            k=self.k.tolist(),
            lam=self.lam.tolist(),
            adaptation_gain=np.diag(self.adaptation_gain).tolist()
            if self._gain_diagonal is not None
            else self.adaptation_gain.tolist(),
            parameters="base" if self.base is not None else "standard",
            parameter_count=self.parameter_count,
            regressor=self.regressor_method,
            initial_estimate=self.initial_estimate.tolist(),
        )

    # ------------------------------------------------------------------------------ analysis
    def lyapunov(
        self, result: SimulationResult, plant: RobotModel, true_parameters: np.ndarray | None = None
    ) -> np.ndarray:
        """The Lyapunov function ``V = ½ sᵀ H s + ½ ãᵀ P⁻¹ ã`` along a run of this controller.

        Args:
            result: A run with this controller's telemetry (``s``, ``parameter_estimate``).
            plant: The simulated robot (its H(q) and, by default, its parameters).
            true_parameters: Standard parameters of the plant (default ``plant.parameters()``).

        Returns:
            V at every row of ``result``, in [J], shape (N,).
        """
        truth = self.true_estimate_of(plant.parameters() if true_parameters is None else true_parameters)
        s, error = result.telemetry["s"], result.telemetry["parameter_estimate"] - truth
        if len(s) != len(result.q) or len(error) != len(result.q):
            raise InvalidInputError("the run's telemetry has not one row per state; pass the run's own result")
        kinetic = ((s[:, None, :] @ mass_matrices(plant, result.q)) @ s[:, :, None])[:, 0, 0]  # s_k^T H(q_k) s_k
        return 0.5 * kinetic + 0.5 * np.einsum("ij,jk,ik->i", error, self.adaptation_gain_inverse, error)
