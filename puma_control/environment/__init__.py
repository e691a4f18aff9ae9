"""Environment: contact and disturbance models that push on the end-effector.

Every element returns ``f_ext``, the wrench ``[force; torque]`` the environment applies to the
end-effector, in world axes (the robot's dynamics are ``H q'' + C q' + g = tau + J^T f_ext``);
a force sensor reads ``f_contact = -f_ext`` summed over the contact elements.

- :class:`PenaltyWall`: a fixed plane with unilateral penalty contact;
- :class:`PrescribedForceWall`: a wall body pushed toward the robot by a force profile;
- :class:`SpringWall`: a wall body on a spring-damper to ground;
- :class:`AppliedWrench`: a force or wrench in world or end-effector axes (not a contact);
- profiles of time for the forces: :class:`Constant`, :class:`Ramp`, :class:`Step`,
  :class:`Steps`;
- :class:`Environment` composes elements for the simulator.

Example:
    >>> from puma_control.environment import AppliedWrench, Environment, PrescribedForceWall, Ramp
    >>> wall = PrescribedForceWall([0.6, 0.0, 0.4], [-1.0, 0.0, 0.0], Ramp(2.0, 6.0, 0.0, 20.0))
    >>> environment = Environment([wall])
    >>> environment.state_size
    2
"""

from puma_control.environment.base import EndEffectorState, Environment, EnvironmentElement
from puma_control.environment.fixed_wall import PenaltyWall
from puma_control.environment.penalty import (
    DEFAULT_CONTACT_STIFFNESS,
    ContactState,
    PenaltyContact,
    critical_damping,
    penalty_force,
)
from puma_control.environment.wall_bodies import PrescribedForceWall, SpringWall
from puma_control.environment.wrench import AppliedWrench
from puma_control.trajectories.profiles import Constant, Profile, Ramp, Step, Steps, as_profile

__all__ = [
    "DEFAULT_CONTACT_STIFFNESS",
    "AppliedWrench",
    "Constant",
    "ContactState",
    "EndEffectorState",
    "Environment",
    "EnvironmentElement",
    "PenaltyContact",
    "PenaltyWall",
    "PrescribedForceWall",
    "Profile",
    "Ramp",
    "SpringWall",
    "Step",
    "Steps",
    "as_profile",
    "critical_damping",
    "penalty_force",
]
