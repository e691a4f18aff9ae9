"""Defaults every study of the source report shares: the step, and the durations of full
and quick runs.

A study reads its time step and run length from here instead of declaring its own, so a
change of the step or of the quick-run length is one edit.
"""

from __future__ import annotations

DT = 1e-3
"""Integration step and control period of every study, in [s] (1 kHz control)."""

JOINT_TRAJECTORY_DURATION = 10.0
"""Length of the joint-space studies' trajectory and of their full runs, in [s]."""

QUICK_JOINT_DURATION = 2.0
"""Length of a quick joint-space run, in [s]: the first 2 s of the same trajectory."""


def joint_run_duration(quick: bool) -> float:
    """Run length of a joint-space study, in [s].

    Args:
        quick: A quick (shortened) run, for tests and a first look.

    Returns:
        :data:`QUICK_JOINT_DURATION` if ``quick``, else :data:`JOINT_TRAJECTORY_DURATION`.
    """
    return QUICK_JOINT_DURATION if quick else JOINT_TRAJECTORY_DURATION
