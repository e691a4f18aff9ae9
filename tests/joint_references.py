"""A joint reference for controller tests: every joint's position, velocity and acceleration
non-zero and different, so that a law that drops or swaps a term shows it."""

from __future__ import annotations

import numpy as np

from puma_control.trajectories import Sinusoid


def reference(n: int) -> Sinusoid:
    """A sinusoid per joint for ``n`` joints (offsets 0.1-0.4 rad, amplitudes 0.3-0.6 rad,
    0.3-0.7 Hz, phases 0.2-1.2 rad)."""
    return Sinusoid(
        offset=np.linspace(0.1, 0.4, n),
        amplitude=np.linspace(0.3, 0.6, n),
        frequency=np.linspace(0.3, 0.7, n),
        phase=np.linspace(0.2, 1.2, n),
    )
