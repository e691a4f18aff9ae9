"""The PUMA 560 parameter table: the one place its numbers live.

Source: the consensus model of Corke & Armstrong-Helouvry (ICRA 1994), as tabulated in the
Robotics Toolbox ``Puma560`` (standard DH); masses and inertias from Armstrong, Khatib &
Burdick (1986). SI units throughout. The URDF files in ``urdf/`` are generated from this
module by :mod:`puma_control.robots.puma_urdf`, and the test suite checks that the committed
files are what the generator produces.

Conventions (standard Denavit-Hartenberg): link frame ``i`` is fixed to link ``i`` at its far
end; joint ``i`` turns about z of frame ``i-1``;
``T(i-1 -> i) = Rz(q_i) . Tz(d_i) . Tx(a_i) . Rx(alpha_i)``. The world frame is on the floor,
on the axis of joint 1, z up; gravity is 9.81 m/s^2 along -z. ``q = 0`` is the "L" pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from puma_control.errors import unknown_name

GRAVITY = 9.81
"""Magnitude of gravity, in [m/s^2], acting along world -z."""


@dataclass(frozen=True)
class DHRow:
    """One row of the standard DH table.

    Attributes:
        d: Offset along the previous z axis, in [m].
        a: Length along the new x axis, in [m].
        alpha: Twist about the new x axis, in [rad].
        lower: Lower position limit, in [rad].
        upper: Upper position limit, in [rad].
    """

    d: float
    a: float
    alpha: float
    lower: float
    upper: float


@dataclass(frozen=True)
class LinkInertial:
    """Mass properties of one link, expressed in its DH frame ``i``.

    Attributes:
        mass: Link mass, in [kg].
        com: Centre of mass in DH frame ``i``, in [m], shape (3,).
        inertia_diagonal: Principal moments about the COM along DH frame ``i``'s axes
            ``[Ixx, Iyy, Izz]``, in [kg m^2]; products of inertia are zero.
    """

    mass: float
    com: tuple[float, float, float]
    inertia_diagonal: tuple[float, float, float]


@dataclass(frozen=True)
class DriveTrainRow:
    """Motor and gearbox data of one joint, on the motor side.

    Attributes:
        motor_inertia: Rotor inertia Jm, in [kg m^2].
        gear_ratio: Gear ratio G (signed), dimensionless.
        viscous: Viscous friction B on the motor side, in [N m s/rad].
        coulomb_positive: Coulomb friction for positive velocity on the motor side, in [N m].
        coulomb_negative: Coulomb friction for negative velocity on the motor side, in [N m]
            (a negative number).
    """

    motor_inertia: float
    gear_ratio: float
    viscous: float
    coulomb_positive: float
    coulomb_negative: float

    @property
    def armature(self) -> float:
        """Reflected rotor inertia seen from the link, G^2 Jm, in [kg m^2]."""
        return self.gear_ratio**2 * self.motor_inertia

    @property
    def link_viscous(self) -> float:
        """Viscous friction seen from the link, G^2 B, in [N m s/rad]."""
        return self.gear_ratio**2 * self.viscous

    @property
    def link_coulomb(self) -> tuple[float, float]:
        """Coulomb friction seen from the link, |G| (Tc+, Tc-), in [N m]."""
        g = abs(self.gear_ratio)
        return g * self.coulomb_positive, g * self.coulomb_negative


_DEG = np.pi / 180.0

DH_TABLE: tuple[DHRow, ...] = (
    DHRow(d=0.67183, a=0.0, alpha=np.pi / 2, lower=-160 * _DEG, upper=160 * _DEG),
    DHRow(d=0.0, a=0.4318, alpha=0.0, lower=-45 * _DEG, upper=225 * _DEG),
    DHRow(d=0.15005, a=0.0203, alpha=-np.pi / 2, lower=-225 * _DEG, upper=45 * _DEG),
    DHRow(d=0.4318, a=0.0, alpha=np.pi / 2, lower=-110 * _DEG, upper=170 * _DEG),
    DHRow(d=0.0, a=0.0, alpha=-np.pi / 2, lower=-100 * _DEG, upper=100 * _DEG),
    DHRow(d=0.0, a=0.0, alpha=0.0, lower=-266 * _DEG, upper=266 * _DEG),
)
"""Standard DH parameters and position limits (Wang & Chen 1991) of joints 1-6."""

TRUE_COM_INERTIALS: tuple[LinkInertial, ...] = (
    LinkInertial(0.0, (0.0, 0.0, 0.0), (0.0, 0.35, 0.0)),
    LinkInertial(17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539)),
    LinkInertial(4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125)),
    LinkInertial(0.82, (0.0, 0.019, 0.0), (1.8e-3, 1.3e-3, 1.8e-3)),
    LinkInertial(0.34, (0.0, 0.0, 0.0), (0.3e-3, 0.4e-3, 0.3e-3)),
    LinkInertial(0.09, (0.0, 0.0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3)),
)
"""Link mass properties of the real arm ("true COM"), as published. Two rows are not
physically realisable: link 1 is massless with one non-zero moment, and link 3's moments
break the triangle inequality (0.066 + 0.0125 < 0.086). :func:`portable_inertials` gives an
equivalent set that every URDF consumer accepts."""

INERTIA_TRANSFER = 0.01
"""Moment, in [kg m^2], moved from link 1's vertical moment onto link 3's two moments
perpendicular to joint 3 by :func:`portable_inertials`."""

LINK1_MASS = 1.0
"""Mass given to link 1 by :func:`portable_inertials`, in [kg], on the joint-1 axis. Any
positive mass there is invisible to the joint-space dynamics: the point never moves."""

LINK1_HORIZONTAL_MOMENT = 0.2
"""Link 1's two horizontal moments about its COM in :func:`portable_inertials`, in [kg m^2];
joint 1 turns only about the vertical, so they do not enter the dynamics either."""

PLANAR_COM_CHANGES: dict[int, tuple[int, float]] = {
    # link index (0-based) -> (COM component, new value)
    1: (2, 0.15005),  # r2's z (along the joint-3 axis): 0.2275 -> d3
    2: (1, 0.0),  # r3's y (frame 3's y is minus the joint-3 axis): -0.0141 -> 0
}
"""The "planar COM" variant moves every COM into the vertical plane in which the forearm and
the wrist centre move (lateral offset d3 from link 2's frame). Only these two components
change; with the wrist at zero, links 4-6 already have their COMs in that plane."""

DRIVE_TRAIN: tuple[DriveTrainRow, ...] = (
    DriveTrainRow(200e-6, -62.6111, 1.48e-3, 0.395, -0.435),
    DriveTrainRow(200e-6, 107.815, 0.817e-3, 0.126, -0.071),
    DriveTrainRow(200e-6, -53.7063, 1.38e-3, 0.132, -0.105),
    DriveTrainRow(33e-6, 76.0364, 71.2e-6, 11.2e-3, -16.9e-3),
    DriveTrainRow(33e-6, 71.923, 82.6e-6, 9.26e-3, -14.5e-3),
    DriveTrainRow(33e-6, 76.686, 36.7e-6, 3.96e-3, -10.5e-3),
)
"""Motor and gearbox data of joints 1-6 (not part of the rigid-body model)."""

NAMED_CONFIGURATIONS: dict[str, tuple[float, ...]] = {
    "qz": (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    "qr": (0.0, np.pi / 2, -np.pi / 2, 0.0, 0.0, 0.0),
    "qs": (0.0, 0.0, -np.pi / 2, 0.0, 0.0, 0.0),
    "qn": (0.0, np.pi / 4, -np.pi, 0.0, np.pi / 4, 0.0),
}
"""Named joint configurations of the 6-DOF arm, in [rad]: zero angles ("L" pose: upper arm
horizontal, forearm up), ready (arm straight up), stretched (along x), nominal (away from
singularities). The 3-DOF arm uses the first three entries. The Robotics Toolbox writes qn
with q3 = +pi, outside joint 3's limits [-225, 45] deg; -pi is the same pose, inside them."""

VARIANTS = ("true", "planar")
"""Names of the two mass-property variants."""


def link_inertials(variant: str) -> tuple[LinkInertial, ...]:
    """Link mass properties of the named variant (``"true"`` or ``"planar"``).

    Args:
        variant: ``"true"`` or ``"planar"``.
    """
    if variant == "true":
        return TRUE_COM_INERTIALS
    if variant == "planar":
        rows = list(TRUE_COM_INERTIALS)
        for index, (component, value) in PLANAR_COM_CHANGES.items():
            com = list(rows[index].com)
            com[component] = value
            rows[index] = LinkInertial(rows[index].mass, tuple(com), rows[index].inertia_diagonal)  # type: ignore[arg-type]
        return tuple(rows)
    raise unknown_name("variant", variant, VARIANTS)


def portable_inertials(variant: str) -> tuple[LinkInertial, ...]:
    """Physically valid link mass properties with exactly the joint-space dynamics of
    :func:`link_inertials` (what the URDF files contain).

    Joint 1's axis (world z) is always perpendicular to joint 3's, so link 3's angular
    velocity is ``q1' z0 + (q2' + q3') z2`` with ``z0 . z2 = 0``. Adding ``dI (1 - a a^T)``
    (``a`` = joint 3's axis, DH frame 3's y) to link 3's inertia adds ``dI q1'^2 / 2`` to the
    kinetic energy, which removing ``dI`` from link 1's vertical moment (DH frame 1's y) takes
    back; link 1 gets a positive mass on its axis and horizontal moments, which never move.
    The Lagrangian, hence H, C and g of the 3- and 6-DOF arms, is unchanged.

    Args:
        variant: ``"true"`` or ``"planar"``.

    Returns:
        Six rows, each with positive mass and positive moments that satisfy the triangle
        inequality.
    """
    rows = list(link_inertials(variant))
    vertical = round(rows[0].inertia_diagonal[1] - INERTIA_TRANSFER, 12)  # 0.34, not 0.33999999999999997
    rows[0] = LinkInertial(LINK1_MASS, (0.0, 0.0, 0.0), (LINK1_HORIZONTAL_MOMENT, vertical, LINK1_HORIZONTAL_MOMENT))
    ixx, iyy, izz = rows[2].inertia_diagonal
    rows[2] = LinkInertial(rows[2].mass, rows[2].com, (ixx + INERTIA_TRANSFER, iyy, izz + INERTIA_TRANSFER))
    return tuple(rows)
