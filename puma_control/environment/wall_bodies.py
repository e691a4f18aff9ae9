"""Wall bodies: walls with a mass that slide along their normal.

Both walls here are a plane (the contact of :mod:`puma_control.environment.penalty`) carried
by a body of mass :math:`m` that slides along the plane's normal :math:`n` (which points out of
the wall toward the robot). Their state is ``[s, s_dot]``: the plane's displacement :math:`s`
along :math:`n` from its initial position, in [m], and its rate, in [m/s]. The plane passes
through ``point + s n``; :math:`s > 0` moves the wall toward the robot.

The contact force between wall and end-effector has normal magnitude
:math:`f_c = \\max(0, k \\delta + c \\dot\\delta) \\ge 0` (zero out of contact), with
:math:`\\delta = (p_w + s n - p) \\cdot n` and :math:`\\dot\\delta = \\dot s - \\dot p \\cdot n`.
It pushes the end-effector along :math:`+n` (``f_ext = f_c n``, world axes) and, by reaction,
the wall along :math:`-n`:

- :class:`PrescribedForceWall` (the impedance study's moving wall):
  :math:`m \\ddot s = F(t) - f_c - b \\dot s`, pushed toward the robot by a prescribed force
  :math:`F(t)`;
- :class:`SpringWall` (the force-control studies' wall):
  :math:`m \\ddot s = -k_g s - b_g \\dot s - f_c`, on a spring-damper to ground.

Defaults and why (1 ms RK4 steps, an end-effector of ~13 kg apparent mass):

- contact stiffness :math:`k = 10^4` [N/m] (``DEFAULT_CONTACT_STIFFNESS``);
- wall mass :math:`m = 1` [kg], light next to the end-effector, so the wall follows it;
- contact damping ``None`` gives :math:`c = 2\\sqrt{k m} = 200` [N s/m]: the wall bouncing on
  the contact spring is critically damped. The fastest mode is that relative motion of wall
  and end-effector; its reduced mass is :math:`m M / (m + M) \\approx 0.93` [kg] for
  :math:`M = 13.4` [kg] and :math:`m` for a held end-effector, so it stays near critical
  (:math:`\\zeta \\approx 1.0`) either way, with :math:`|\\lambda| \\approx 100`-150 [1/s] and
  :math:`|\\lambda|\\,dt \\approx 0.1`-0.15: accurate and far inside RK4's stability limit
  (:math:`|\\lambda|\\,dt \\lesssim 2.8`);
- ground damping :math:`b = 10` [N s/m]: the wall's slide friction. It limits a free wall's
  speed to :math:`F / b` (2 m/s at 20 N) and does not change the steady state; while the wall
  moves it takes :math:`b \\dot s` from the force delivered (0.5 N at the impedance study's
  5 cm/s);
- :class:`SpringWall`'s ground stiffness :math:`k_g = 10^3` [N/m] (25 N compresses it 25 mm),
  natural frequency :math:`\\sqrt{k_g/m} \\approx 31.6` [rad/s] (5.0 Hz), damping ratio
  :math:`b_g / (2 \\sqrt{k_g m}) \\approx 0.16`.

With other values keep :math:`\\sqrt{(k + k_g)/m}\\,dt \\lesssim 0.3` and
:math:`(c + b)/m \\cdot dt \\lesssim 1` (at ``dt = 1 ms`` and :math:`k = 10^4`: a wall of at
least ~0.1 kg).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from puma_control.environment.base import EndEffectorState
from puma_control.environment.compiled_spec import BODY_LOG, CompiledElement, wall_element
from puma_control.environment.penalty import (
    DEFAULT_CONTACT_STIFFNESS,
    ContactState,
    PenaltyContact,
    SurfaceProperties,
    check_name,
    critical_damping,
)
from puma_control.trajectories.profiles import ProfileLike, as_profile
from puma_control.validation import as_positive_scalar

__all__ = [
    "DEFAULT_GROUND_DAMPING",
    "DEFAULT_GROUND_STIFFNESS",
    "DEFAULT_WALL_MASS",
    "PrescribedForceWall",
    "SpringWall",
]

#: Default wall mass, in [kg].
DEFAULT_WALL_MASS = 1.0
#: Default viscous damping between a wall body and the ground, in [N s/m].
DEFAULT_GROUND_DAMPING = 10.0
#: Default stiffness of :class:`SpringWall`'s spring to ground, in [N/m].
DEFAULT_GROUND_STIFFNESS = 1.0e3


class _WallBody(SurfaceProperties, ABC):
    """What both wall bodies share: the moving plane, the mass and the logging."""

    contact = True

    def __init__(
        self, point: object, normal: object, stiffness: float, damping: float | None, mass: float, name: str
    ) -> None:
        self.name = check_name(name)
        self.mass = as_positive_scalar(mass, "mass")
        k = as_positive_scalar(stiffness, "stiffness")
        c = critical_damping(k, self.mass) if damping is None else damping
        self.surface = PenaltyContact(point, normal, k, c)

    @property
    def state_size(self) -> int:
        """2: ``[s, s_dot]``, displacement along the normal in [m] and its rate in [m/s]."""
        return 2

    def initial_state(self) -> np.ndarray:
        """``[0, 0]``: the wall starts at ``point``, at rest."""
        return np.zeros(2)

    def contact_state(self, ee: EndEffectorState, state: np.ndarray) -> ContactState:
        """Depth, depth rate and normal force for the wall state ``[s, s_dot]``."""
        return self.surface.evaluate(ee, float(state[0]), float(state[1]))

    def compiled_element(self) -> CompiledElement | None:
        """This wall for the compiled step (:mod:`puma_control.environment.compiled_spec`);
        None for a subclass."""
        if type(self) is SpringWall:
            return wall_element("spring", self, BODY_LOG)
        return (
            wall_element("prescribed", self, (*BODY_LOG, ("applied_force", ())))
            if type(self) is PrescribedForceWall
            else None
        )

    @abstractmethod
    def _acceleration(self, t: float, s: float, s_dot: float, force: float) -> float:
        """The wall's acceleration [m/s^2] at offset ``s`` [m], rate ``s_dot`` [m/s] under the
        normal contact force ``force`` [N]."""

    def evaluate(self, t: float, ee: EndEffectorState, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``f_ext = f_c n`` in world axes, (6,), and ``[s_dot, s_ddot]``, (2,)."""
        s, s_dot = float(state[0]), float(state[1])
        contact = self.surface.evaluate(ee, s, s_dot)
        derivative = np.array([s_dot, self._acceleration(t, s, s_dot, contact.force)])
        return self.surface.wrench(contact.force), derivative

    def log(self, t: float, ee: EndEffectorState, state: np.ndarray) -> dict[str, float | np.ndarray]:
        """``offset`` s [m], ``velocity`` [m/s], ``depth`` [m], ``force`` (normal contact force
        magnitude, [N]), ``in_contact`` (0.0 or 1.0)."""
        s, s_dot = float(state[0]), float(state[1])
        contact = self.surface.evaluate(ee, s, s_dot)
        return {
            "offset": s,
            "velocity": s_dot,
            "depth": contact.depth,
            "force": contact.force,
            "in_contact": float(contact.in_contact),
        }


class PrescribedForceWall(_WallBody):
    """A wall pushed toward the end-effector by a prescribed force (the impedance study's
    moving wall).

    .. math::  m \\ddot s = F(t) - f_c - b \\dot s,

    :math:`F(t) > 0` pushing the wall along :math:`+n`, into the robot's side; :math:`f_c \\ge
    0` the normal contact force (the end-effector pushing back); :math:`b` the ground damping.
    With the end-effector still and the wall at rest, :math:`f_c = F(t)`: the wall delivers
    its profile. The force on the end-effector is ``f_ext = f_c n`` (world axes); the tool's
    force sensor reads ``-f_ext``. Out of contact the wall moves freely under :math:`F`
    (toward the robot for :math:`F > 0`, away from it for :math:`F < 0`).

    For example ``PrescribedForceWall(point=p_ee0, normal=[-1, 0, 0],
    force_profile=Ramp(2.0, 6.0, 0.0, 20.0))``: the wall's surface touches the end-effector's
    start position ``p_ee0``, the wall lies beyond it along +x and pushes it toward -x with a
    force ramped from 0 to 20 N over 2-6 s (the report's impedance study).

    Args:
        point: A point of the wall's surface at the start (``s = 0``), world axes, in [m],
            (3,).
        normal: Normal pointing out of the wall toward the robot, world axes, (3,)
            (normalised); also the direction the wall slides and is pushed.
        force_profile: :math:`F(t)` in [N]: a number, a scalar profile
            (:mod:`~puma_control.trajectories.profiles`) or a callable of ``t`` in [s].
        stiffness: Contact stiffness, in [N/m].
        damping: Contact damping, in [N s/m]; ``None``: ``2 sqrt(stiffness * mass)``.
        mass: Wall mass :math:`m`, in [kg].
        ground_damping: Viscous damping :math:`b \\ge 0` of the wall's slide, in [N s/m].
        name: Prefix of its logged signals.

    Logged signals: ``offset`` s [m], ``velocity`` [m/s], ``depth`` [m], ``force`` (normal
    contact force magnitude, [N]), ``in_contact`` (0.0 or 1.0), ``applied_force`` F(t) [N].

    Raises:
        InvalidInputError: Bad shapes or values, or a force profile that is not scalar.
    """

    def __init__(
        self,
        point: object,
        normal: object,
        force_profile: ProfileLike,
        stiffness: float = DEFAULT_CONTACT_STIFFNESS,
        damping: float | None = None,
        mass: float = DEFAULT_WALL_MASS,
        ground_damping: float = DEFAULT_GROUND_DAMPING,
        name: str = "pushing_wall",
    ) -> None:
        super().__init__(point, normal, stiffness, damping, mass, name)
        self.force_profile = as_profile(force_profile, "force_profile", shapes=((),))
        self.ground_damping = as_positive_scalar(ground_damping, "ground_damping", allow_zero=True)

    def applied_force(self, t: float) -> float:
        """:math:`F(t)`, in [N]."""
        return float(self.force_profile(t))  # type: ignore[arg-type]

    def _acceleration(self, t: float, s: float, s_dot: float, force: float) -> float:
        return (self.applied_force(t) - force - self.ground_damping * s_dot) / self.mass

    def log(self, t: float, ee: EndEffectorState, state: np.ndarray) -> dict[str, float | np.ndarray]:
        """``offset``, ``velocity``, ``depth``, ``force``, ``in_contact`` and
        ``applied_force``.

        Args:
            t: Time, in [s].
            ee: End-effector state.
            state: The element's state, shape (state_size,).
        """
        out = super().log(t, ee, state)
        out["applied_force"] = self.applied_force(t)
        return out

    def __repr__(self) -> str:
        return (
            f"PrescribedForceWall(point={self.point.tolist()}, normal={self.normal.tolist()}, "
            f"force_profile={self.force_profile!r}, stiffness={self.stiffness}, damping={self.damping}, "
            f"mass={self.mass}, ground_damping={self.ground_damping}, name={self.name!r})"
        )


class SpringWall(_WallBody):
    """A wall on a spring-damper to ground, sliding along its normal (the force-control
    studies' wall).

    .. math::  m \\ddot s = -k_g s - b_g \\dot s - f_c,

    :math:`s` the displacement from the spring's rest position ``point``, :math:`f_c \\ge 0`
    the normal contact force. Alone it oscillates at :attr:`natural_frequency`
    :math:`\\omega_n = \\sqrt{k_g / m}` with damping ratio :math:`\\zeta = b_g / (2 \\sqrt{k_g
    m})` (damped frequency :math:`\\omega_n \\sqrt{1 - \\zeta^2}`). Pressed by a still
    end-effector to rest, :math:`f_c = -k_g s`: the contact and ground springs in series,
    :math:`f_c = \\frac{k k_g}{k + k_g} \\delta_0` for an end-effector :math:`\\delta_0` inside
    the wall's rest plane. The force on the end-effector is ``f_ext = f_c n`` (world axes);
    the tool's force sensor reads ``-f_ext``.

    Args:
        point: A point of the wall's surface at the spring's rest position, world axes, in
            [m], (3,).
        normal: Normal pointing out of the wall toward the robot, world axes, (3,)
            (normalised); also the direction the wall slides.
        stiffness: Contact stiffness :math:`k`, in [N/m].
        damping: Contact damping, in [N s/m]; ``None``: ``2 sqrt(stiffness * mass)``.
        mass: Wall mass :math:`m`, in [kg].
        ground_stiffness: Spring to ground :math:`k_g \\ge 0`, in [N/m].
        ground_damping: Damper to ground :math:`b_g \\ge 0`, in [N s/m].
        name: Prefix of its logged signals.

    Logged signals: ``offset`` s [m], ``velocity`` [m/s], ``depth`` [m], ``force`` (normal
    contact force magnitude, [N]), ``in_contact`` (0.0 or 1.0).

    Raises:
        InvalidInputError: Bad shapes or values.
    """

    def __init__(
        self,
        point: object,
        normal: object,
        stiffness: float = DEFAULT_CONTACT_STIFFNESS,
        damping: float | None = None,
        mass: float = DEFAULT_WALL_MASS,
        ground_stiffness: float = DEFAULT_GROUND_STIFFNESS,
        ground_damping: float = DEFAULT_GROUND_DAMPING,
        name: str = "spring_wall",
    ) -> None:
        super().__init__(point, normal, stiffness, damping, mass, name)
        self.ground_stiffness = as_positive_scalar(ground_stiffness, "ground_stiffness", allow_zero=True)
        self.ground_damping = as_positive_scalar(ground_damping, "ground_damping", allow_zero=True)

    @property
    def natural_frequency(self) -> float:
        """Undamped natural frequency of the wall alone, :math:`\\sqrt{k_g / m}`, in [rad/s]."""
        return math.sqrt(self.ground_stiffness / self.mass)

    @property
    def damping_ratio(self) -> float:
        """Damping ratio of the wall alone, :math:`b_g / (2 \\sqrt{k_g m})` (inf for
        :math:`k_g = 0 < b_g`, 0 without ground damping)."""
        if self.ground_damping == 0.0:
            return 0.0
        critical = 2.0 * math.sqrt(self.ground_stiffness * self.mass)
        return self.ground_damping / critical if critical > 0.0 else math.inf

    def _acceleration(self, t: float, s: float, s_dot: float, force: float) -> float:
        return (-self.ground_stiffness * s - self.ground_damping * s_dot - force) / self.mass

    def __repr__(self) -> str:
        return (
            f"SpringWall(point={self.point.tolist()}, normal={self.normal.tolist()}, stiffness={self.stiffness}, "
            f"damping={self.damping}, mass={self.mass}, ground_stiffness={self.ground_stiffness}, "
            f"ground_damping={self.ground_damping}, name={self.name!r})"
        )
