"""Reference trajectories in joint and task space: position, velocity and acceleration.

A trajectory is a vector signal; the same classes serve joint space (positions in [rad], or
[m] for prismatic joints) and task space (positions in [m] of a frame's origin, world axes).
Every class follows the :class:`Trajectory` protocol:

- ``evaluate(t)`` at one time ``t`` in [s] returns a :class:`TrajectoryPoint`
  ``(position, velocity, acceleration)`` of arrays of shape ``(n,)`` (cheap enough to call at
  every control step);
- ``sample(t)`` at an array of times returns arrays of shape ``(len(t), n)`` (for plots);
- ``dim``, ``t_start``, ``t_end``, ``duration``; before ``t_start`` and after ``t_end`` the
  trajectory holds its start or end position with zero velocity and acceleration.

Classes: :class:`Constant`, :class:`Quintic` (point to point, optional boundary velocities and
accelerations), :class:`MinimumJerk` (the rest-to-rest quintic), :class:`QuinticViaPoints`
(C2 piecewise quintic through via points), :class:`Sinusoid`, :class:`FourierSeries`
(finite Fourier series, the exciting trajectories of identification), and :class:`Sum`.

Example:
    >>> import numpy as np
    >>> from puma_control.trajectories import MinimumJerk
    >>> reference = MinimumJerk(np.zeros(3), np.array([0.5, -0.2, 0.1]), duration=2.0)
    >>> reference.evaluate(1.0).position
    array([ 0.25, -0.1 ,  0.05])
"""

from puma_control.trajectories.constant import Constant
from puma_control.trajectories.fourier import FourierSeries
from puma_control.trajectories.quintic import MinimumJerk, Quintic
from puma_control.trajectories.sinusoid import Sinusoid
from puma_control.trajectories.sum import Sum
from puma_control.trajectories.trajectory import Trajectory, TrajectoryPoint
from puma_control.trajectories.via_points import QuinticViaPoints, via_point_derivatives

__all__ = [
    "Constant",
    "FourierSeries",
    "MinimumJerk",
    "Quintic",
    "QuinticViaPoints",
    "Sinusoid",
    "Sum",
    "Trajectory",
    "TrajectoryPoint",
    "via_point_derivatives",
]
