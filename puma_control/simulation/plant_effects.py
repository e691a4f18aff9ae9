"""Imperfections of the simulated plant, all off by default: joint friction, torque limits,
measurement noise. Reflected rotor inertia (armature) belongs to the model itself:
``plant.with_armature(armature)`` (for the PUMA 560,
:func:`puma_control.robots.puma560.puma_armature`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.errors import InvalidInputError
from puma_control.validation import as_positive_scalar, as_vector


@dataclass(frozen=True)
class JointFriction:
    """Viscous and Coulomb friction at the joints, seen from the link side.

    ``tau_friction = -viscous v - coulomb_positive max(s, 0) + coulomb_negative min(s, 0)``
    with ``s = tanh(v / smoothing)``: it opposes the motion, with the Coulomb level of the
    direction of motion (``coulomb_negative`` is a negative number). The tanh smooths the sign
    at v = 0 so that fixed-step integration stays well posed; ``smoothing`` is small against
    the speeds of interest.

    Attributes:
        viscous: Viscous coefficients, in [N m s/rad], shape (nv,).
        coulomb_positive: Coulomb torque for positive velocity, in [N m] (>= 0), shape (nv,).
        coulomb_negative: Coulomb torque for negative velocity, in [N m] (<= 0), shape (nv,).
        smoothing: Velocity scale of the tanh, in [rad/s].
    """

    viscous: np.ndarray
    coulomb_positive: np.ndarray
    coulomb_negative: np.ndarray
    smoothing: float = 1e-3

    def torque(self, v: np.ndarray) -> np.ndarray:
        """Friction torque acting on the joints at velocity ``v``, in [N m], shape (nv,)."""
        s = np.tanh(v / self.smoothing)
        return (
            -self.viscous * v - self.coulomb_positive * np.maximum(s, 0.0) + self.coulomb_negative * np.minimum(s, 0.0)
        )

    def as_dict(self) -> dict[str, object]:
        return {
            "viscous": self.viscous.tolist(),
            "coulomb_positive": self.coulomb_positive.tolist(),
            "coulomb_negative": self.coulomb_negative.tolist(),
            "smoothing": self.smoothing,
        }


@dataclass(frozen=True)
class MeasurementNoise:
    """Zero-mean Gaussian noise added to what the controller measures (seeded).

    Attributes:
        q_std: Standard deviation on joint positions, in [rad] (scalar or (nq,)).
        v_std: Standard deviation on joint velocities, in [rad/s].
        force_std: Standard deviation on each contact-force component, in [N].
        seed: Seed of ``numpy.random.default_rng``.
    """

    q_std: float | np.ndarray = 0.0
    v_std: float | np.ndarray = 0.0
    force_std: float = 0.0
    seed: int = 0

    def as_dict(self) -> dict[str, object]:
        return {
            "q_std": np.asarray(self.q_std).tolist(),
            "v_std": np.asarray(self.v_std).tolist(),
            "force_std": self.force_std,
            "seed": self.seed,
        }


@dataclass(frozen=True)
class PlantEffects:
    """The plant's departures from the ideal rigid body, all off by default.

    Attributes:
        friction: Joint friction, or None.
        torque_limit: Symmetric joint torque limits, in [N m], shape (nv,), or None; the
            applied torque is clipped to them.
        noise: Measurement noise, or None.
        control_delay: Whole control periods between a measurement and the torque computed
            from it taking effect (0: none).
    """

    friction: JointFriction | None = None
    torque_limit: np.ndarray | None = None
    noise: MeasurementNoise | None = None
    control_delay: int = 0

    def checked(self, nv: int) -> PlantEffects:
        """Validate sizes and signs against a plant with ``nv`` joints; returns self.

        Args:
            nv: The plant's number of joint velocities.

        Raises:
            InvalidInputError: A wrong size, NaN or inf, a negative torque limit, friction of
                the wrong sign, a negative or non-finite noise level, a seed that is not an
                integer >= 0, or a control delay that is not a whole number >= 0.
        """
        if self.friction is not None:
            signs = {"viscous": 1.0, "coulomb_positive": 1.0, "coulomb_negative": -1.0}
            for name, sign in signs.items():
                if (sign * as_vector(getattr(self.friction, name), nv, f"friction.{name}") < 0).any():
                    bound = ">=" if sign > 0 else "<="
                    raise InvalidInputError(f"friction.{name} must be {bound} 0 at every joint; pass values {bound} 0")
            as_positive_scalar(self.friction.smoothing, "friction.smoothing")
        if self.torque_limit is not None and (as_vector(self.torque_limit, nv, "torque_limit") < 0).any():
            raise InvalidInputError(
                f"torque_limit must be >= 0 at every joint (a symmetric bound |tau| <= limit), got {self.torque_limit}; "
                "pass magnitudes >= 0"
            )
        if self.noise is not None:
            for name, size in (("q_std", nv), ("v_std", nv), ("force_std", 1)):
                raw = getattr(self.noise, name)
                try:
                    std = np.broadcast_to(np.asarray(raw, dtype=np.float64), (size,))
                except (TypeError, ValueError):
                    raise InvalidInputError(
                        f"noise.{name} is {raw!r}, not a number or {size} numbers; pass a number or {size} numbers"
                    ) from None
                if not np.isfinite(std).all() or (std < 0).any():
                    raise InvalidInputError(
                        f"noise.{name} is a standard deviation: it must be finite and >= 0, got {raw}; pass a value >= 0"
                    )
            seed = self.noise.seed
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise InvalidInputError(f"noise.seed must be an integer >= 0, got {seed!r}; pass a whole number >= 0")
        if int(self.control_delay) != self.control_delay or self.control_delay < 0:
            raise InvalidInputError(
                f"control_delay must be a whole number of control periods >= 0, got {self.control_delay}; pass 0, 1, 2, ..."
            )
        return self

    def as_dict(self) -> dict[str, object]:
        return {
            "friction": None if self.friction is None else self.friction.as_dict(),
            "torque_limit": None if self.torque_limit is None else np.asarray(self.torque_limit).tolist(),
            "noise": None if self.noise is None else self.noise.as_dict(),
            "control_delay": int(self.control_delay),
        }
